// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>

#include "core/problem.h"
#include "planning/plan_validator.h"
#include "planning/planner.h"
#include "planning/planner_options.h"

namespace dexplan {

/// How Algorithm 1 joins a new node to its neighbours.
enum class ConnectionStrategy {
  /// The seed paper's method: linear paths inside GS_n (explore()), with components joined
  /// by transfer + regrasp sequences (connect_components()), alpha choosing between the two.
  kGsPaths,
  /// The classic PRM the seed paper compares against (Section III): every new node is
  /// joined to its neighbours by one transfer and the relocations of the fingers whose
  /// contacts differ, in either order; there are no GS_n edges and no
  /// connect_components() (alpha, connect_neighbors, keep_partial_connections and the
  /// decomposition method do not apply).
  kTransferRegrasp,
};

/// The options of the planner's final check of every plan it returns (ValidatePlan with
/// the planner's contact model); `stop` is left unset.
PlanValidationOptions FinalCheckOptions(const DmpPlannerOptions& options);

/// The dexterous manipulation planner of Saut, Sahbani, El-Khoury and Perdereau (IROS 2007):
/// a PRM-style graph over GS_n built by Algorithm 1 (GsNodeSampler samples, connected by
/// the ConnectionStrategy) until start and goal share a component; then A* on the graph,
/// the decomposition of the path's edges into transfers and regrasps (EdgeDecomposer; lazy
/// by default, DmpPlannerOptions::decomposition), and post-processing (MinimiseRegrasps,
/// RemoveRedundantRegrasps, Smooth). When a path's edge cannot be decomposed it is blocked
/// and the graph grows further.
///
/// With ConnectionStrategy::kTransferRegrasp it is the seed paper's classic baseline
/// (name `classic`); it shares every sampler, check, the graph, A* and the post-processing,
/// so comparisons are fair. See Planner for reuse and thread-safety.
class DmpPlanner final : public Planner {
 public:
  /// `problem` must outlive the planner.
  /// @throws InputError if the options are invalid.
  DmpPlanner(const Problem& problem, const DmpPlannerOptions& options, std::uint64_t seed,
             ConnectionStrategy strategy = ConnectionStrategy::kGsPaths);
  ~DmpPlanner() override;

  /// `dmp`, or `classic` with ConnectionStrategy::kTransferRegrasp.
  std::string_view name() const override;

  PlanResult Solve(const Termination& termination) override;

 private:
  const Problem& problem_;
  DmpPlannerOptions options_;
  std::uint64_t seed_;
  ConnectionStrategy strategy_;
};

}  // namespace dexplan
