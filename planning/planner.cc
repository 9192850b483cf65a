// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner.h"

#include <cmath>

#include <fmt/format.h>

#include "core/errors.h"
#include "planning/dmp_planner.h"

namespace dexplan {

std::string PlanResult::BriefReport() const {
  const PlanStatistics& s = stats;
  std::string out = fmt::format("status      {}{}\n", ToString(status),
                                message.empty() ? "" : " (" + message + ")");
  out += fmt::format(
      "time        {:.3f} s (graph {:.3f} of which sampling {:.3f}, search {:.3f}, "
      "decompose {:.3f}, minimise {:.3f}, smooth {:.3f}, validate {:.3f})\n",
      s.time_total, s.time_graph, s.time_sampling, s.time_search, s.time_decompose,
      s.time_minimise, s.time_smooth, s.time_validate);
  out += fmt::format("graph       {} nodes, {} edges, {} components ({} samples tried)\n",
                     s.nodes, s.edges, s.components, s.samples);
  out += fmt::format("work        {} IK solves, {} force-closure tests, {} collision checks\n",
                     s.counters.ik_solves, s.counters.fc_tests, s.counters.collision_checks);
  if (plan) {
    out += fmt::format(
        "plan        {} steps, {} regrasps ({} before minimisation), object path {:.3f} "
        "({:.3f} before smoothing)\n",
        plan->steps.size(), s.regrasps, s.regrasps_before_minimisation, s.path_length,
        s.path_length_before_smoothing);
    out += fmt::format(
        "shape       regrasps >= {} (fingers whose goal contact differs), object turned "
        "{:.1f} deg for a {:.1f} deg start-goal rotation, {} transfers under 1 mm and 1 deg\n",
        s.regrasps_lower_bound, s.rotation_travelled * 180.0 / M_PI,
        s.start_goal_angle * 180.0 / M_PI, s.short_transfers);
    out += fmt::format(
        "margins     smallest eps_L1 {:.3g}; every grasp holds down to mu = {:.3g}; steepest "
        "fingertip approach {:.1f} deg from the normal\n",
        s.min_eps_l1, s.min_friction, s.max_approach_angle * 180.0 / M_PI);
    if (s.max_tip_slide > 0.0) {
      out += fmt::format(
          "fingertips  contacts slide up to {:.2f} mm over a round fingertip in one transfer\n",
          s.max_tip_slide * 1e3);
    }
    out += fmt::format(
        "cost        {:.3f} (regrasps x weight + object path), first plan {:.3f} at {:.3f} s; "
        "{} rounds of improvement, {} better plans\n",
        s.final_cost, s.first_cost, s.first_cost_time, s.optimise_rounds,
        s.cost_history.empty() ? 0 : s.cost_history.size() - 1);
  }
  return out;
}

std::vector<std::string> PlannerNames() { return {"dmp", "classic"}; }

std::unique_ptr<Planner> MakePlanner(std::string_view name, const Problem& problem,
                                     const DmpPlannerOptions& options, std::uint64_t seed) {
  if (name == "dmp") {
    return std::make_unique<DmpPlanner>(problem, options, seed, ConnectionStrategy::kGsPaths);
  }
  if (name == "classic") {
    return std::make_unique<DmpPlanner>(problem, options, seed,
                                        ConnectionStrategy::kTransferRegrasp);
  }
  throw InputError(fmt::format("unknown planner '{}' (planners: dmp, classic)", name));
}

}  // namespace dexplan
