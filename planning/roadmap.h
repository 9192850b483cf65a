// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <set>
#include <utility>
#include <vector>

#include "planning/manipulation_graph.h"
#include "planning/motion_sequences.h"
#include "planning/plan.h"

namespace dexplan {

/// The planner's graph together with the motions its edges stand for: the checked
/// configurations of every GS_n edge, the steps of every transfer-regrasp edge, and the
/// node pairs whose edge could not be turned into elementary motions (blocked: never joined
/// the same way again).
class Roadmap {
 public:
  /// `regrasp_cost` (m per regrasp, >= 0) is added to the metric length of a
  /// transfer-regrasp edge for A*.
  Roadmap(const NodeMetric& metric, double regrasp_cost);

  ManipulationGraph& graph() { return graph_; }
  const ManipulationGraph& graph() const { return graph_; }

  /// Adds a GS_n edge u -> v whose linear path was checked at `path` (u's configuration
  /// first); its A* cost is the metric distance of its ends.
  void AddGsPathEdge(int u, int v, std::vector<ManipulationConfiguration> path);

  /// Adds a transfer-regrasp edge u -> v carrying `sequence`'s steps, which start in u's
  /// configuration and end in `sequence.end` (v's configuration, or one within 1e-9 of it).
  /// Its A* cost is the metric distance plus regrasp_cost per regrasp.
  void AddSequenceEdge(int u, int v, MotionSequence sequence);

  /// The checked configurations of a GS_n edge, from its `a` end to its `b` end.
  const std::vector<ManipulationConfiguration>& gs_path(const GraphEdge& edge) const {
    return gs_paths_[edge.payload];
  }
  /// The steps of a transfer-regrasp edge, from its `a` end ...
  const std::vector<PlanStep>& sequence(const GraphEdge& edge) const {
    return sequences_[edge.payload];
  }
  /// ... and the configuration they end in.
  const ManipulationConfiguration& sequence_end(const GraphEdge& edge) const {
    return sequence_ends_[edge.payload];
  }

  /// Removes edge `e` (it could not be turned into elementary motions) and blocks its pair
  /// of nodes.
  void Block(int e);
  /// True if nodes u and v (either order) were blocked.
  bool Blocked(int u, int v) const;

 private:
  ManipulationGraph graph_;
  double regrasp_cost_;
  std::vector<std::vector<ManipulationConfiguration>> gs_paths_;
  std::vector<std::vector<PlanStep>> sequences_;
  std::vector<ManipulationConfiguration> sequence_ends_;
  std::set<std::pair<int, int>> blocked_;
};

}  // namespace dexplan
