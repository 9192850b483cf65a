// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner_options.h"

#include "core/option_table.h"

namespace dexplan {

const OptionTable<DmpPlannerOptions>& DmpPlannerOptionsTable() {
  using O = DmpPlannerOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Number("alpha_start", &O::alpha_start, OpenUnitInterval("a number in (0, 1)"))
          .Number("alpha_end", &O::alpha_end, OpenUnitInterval("a number in (0, 1)"))
          .Number("alpha_half_life", &O::alpha_half_life, Positive("a positive number"))
          .Integer("neighbors", &O::neighbors, AtLeast(1, ">= 1"))
          .Number("max_connection_distance", &O::max_connection_distance,
                  Positive("a positive number"))
          .Integer("connect_neighbors", &O::connect_neighbors, AtLeast(1, ">= 1"))
          .Flag("keep_partial_connections", &O::keep_partial_connections)
          .Number("position_margin", &O::position_margin, NonNegative("a distance >= 0 (m)"))
          .Number("contact_cone_angle", &O::contact_cone_angle, Positive("a positive number"))
          .Number("informed_fraction", &O::informed_fraction, Interval(0.0, true, 1.0, true, "a number in [0, 1]"))
          .Number("informed_slack", &O::informed_slack, Positive("a positive number (rad)"))
          .Choice("contact_sampling", &O::contact_sampling,
                  {{"facing_bases", ContactSampling::kFacingBases},
                   {"reachable", ContactSampling::kReachable}})
          .Choice("node_projection", &O::node_projection,
                  {{"free_pose", NodeProjection::kFreePose},
                   {"fixed_pose", NodeProjection::kFixedPose}})
          .Choice("sample_ik", &O::sample_ik,
                  IkEffortNames())
          .Integer("max_nodes", &O::max_nodes, AtLeast(2, ">= 2"))
          .Number("regrasp_cost", &O::regrasp_cost, NonNegative("a number >= 0"))
          .Number("regrasp_weight", &O::regrasp_weight, NonNegative("a number >= 0"))
          .Number("optimise_growth", &O::optimise_growth, Positive("a positive number"))
          .Integer("optimise_restart_rounds", &O::optimise_restart_rounds, AtLeast(0, ">= 0"))
          .Choice("decomposition", &O::decomposition,
                  {{"lazy", DecompositionMethod::kLazy},
                   {"dichotomic", DecompositionMethod::kDichotomic}})
          .Number("min_decomposition_fraction", &O::min_decomposition_fraction,
                  Positive("a positive number"))
          .Flag("lookahead_relocation", &O::lookahead_relocation)
          .Integer("unblock_draws", &O::unblock_draws, AtLeast(0, ">= 0"))
          .Flag("shortcut_paths", &O::shortcut_paths)
          .Integer("bridge_attempts", &O::bridge_attempts, AtLeast(0, ">= 0"))
          .Integer("smoothing_attempts", &O::smoothing_attempts, AtLeast(0, ">= 0"))
          .Integer("smoothing_window", &O::smoothing_window, AtLeast(2, ">= 2"))
          .Number("smoothing_time", &O::smoothing_time,
                  NonNegativeOrInfinity("a number of seconds >= 0 (or inf)"))
          .Flag("validate_plan", &O::validate_plan)
          .Flag("tune_allocator", &O::tune_allocator)
          .Integer("threads", &O::threads, Interval(1.0, true, 64.0, true, "an integer in [1, 64]"))
          .Struct("metric", &O::metric, NodeMetricTable())
          .Struct("validity", &O::validity, ValidityOptionsTable())
          .Struct("local", &O::local, LocalPlannerOptionsTable())
          .Struct("projection", &O::projection, GsProjectionOptionsTable());
  return table;
}

void DmpPlannerOptions::Validate(const std::string& where) const {
  DmpPlannerOptionsTable().Validate(*this, where);
}

}  // namespace dexplan
