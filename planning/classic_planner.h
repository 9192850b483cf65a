// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>

#include "planning/dmp_planner.h"

namespace dexplan {

/// The "classic method" the seed paper compares against (Section III): a PRM over GS_n
/// configurations whose local planner is one transfer and the relocations of the fingers
/// whose contacts differ, in either order ("transfer + regrasp" or "regrasp + transfer").
/// It shares every sampler, check, the graph, A*, regrasp minimisation and smoothing with
/// DmpPlanner, whose options it takes (alpha, connect_neighbors, keep_partial_connections
/// and the decomposition method do not apply: there are no GS_n edges and no
/// connect_components()); only the local planner differs, so comparisons are fair. Its plans
/// carry `planner: classic`.
class ClassicPlanner {
 public:
  /// Throws InputError if the options are invalid. `problem` must outlive the planner.
  ClassicPlanner(const Problem& problem, const DmpPlannerOptions& options, std::uint64_t seed)
      : planner_(problem, options, seed, true) {}

  /// Plans from the problem's start to its goal.
  PlanResult Solve(const Termination& termination) { return planner_.Solve(termination); }

 private:
  DmpPlanner planner_;
};

}  // namespace dexplan
