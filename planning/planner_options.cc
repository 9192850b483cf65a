// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner_options.h"

#include <cmath>

#include <fmt/format.h>

#include "core/errors.h"

namespace dexplan {

void DmpPlannerOptions::Validate(const std::string& where) const {
  auto in01 = [&](double v, const char* name) {
    if (!(v > 0.0 && v < 1.0)) {
      throw InputError(fmt::format("{}: {}: expected a number in (0, 1)", where, name));
    }
  };
  in01(alpha_start, "alpha_start");
  in01(alpha_end, "alpha_end");
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InputError(fmt::format("{}: {}: expected a positive number", where, name));
    }
  };
  positive(alpha_half_life, "alpha_half_life");
  positive(max_connection_distance, "max_connection_distance");
  positive(contact_cone_angle, "contact_cone_angle");
  positive(min_decomposition_fraction, "min_decomposition_fraction");
  if (!(position_margin >= 0.0) || !std::isfinite(position_margin)) {
    throw InputError(fmt::format("{}: position_margin: expected a distance >= 0 (m)", where));
  }
  if (!(regrasp_cost >= 0.0) || !std::isfinite(regrasp_cost)) {
    throw InputError(fmt::format("{}: regrasp_cost: expected a number >= 0", where));
  }
  if (neighbors < 1) throw InputError(fmt::format("{}: neighbors: expected >= 1", where));
  if (connect_neighbors < 1) {
    throw InputError(fmt::format("{}: connect_neighbors: expected >= 1", where));
  }
  if (max_nodes < 2) throw InputError(fmt::format("{}: max_nodes: expected >= 2", where));
  if (smoothing_window < 2) {
    throw InputError(fmt::format("{}: smoothing_window: expected >= 2", where));
  }
  if (smoothing_attempts < 0) {
    throw InputError(fmt::format("{}: smoothing_attempts: expected >= 0", where));
  }
  if (!(smoothing_time >= 0.0)) {
    throw InputError(fmt::format("{}: smoothing_time: expected a number of seconds >= 0 (or inf)", where));
  }
  // NodeMetric must be a metric (nearest neighbours, the A* heuristic and the pruning of
  // ManipulationGraph::NearestOutside rely on its terms being >= 0).
  if (!(metric.length_scale >= 0.0) || !std::isfinite(metric.length_scale)) {
    throw InputError(
        fmt::format("{}: metric.length_scale: expected a number >= 0 (m per rad)", where));
  }
  if (!(metric.contact_weight >= 0.0) || !std::isfinite(metric.contact_weight)) {
    throw InputError(fmt::format("{}: metric.contact_weight: expected a number >= 0", where));
  }
  validity.Validate(where + ".validity");
  local.Validate(where + ".local");
  projection.Validate();
}

}  // namespace dexplan
