// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/configuration.h"

namespace dexplan {

template <typename Options>
class OptionTable;

/// The metric on manipulation-graph nodes used for nearest neighbours and the A* heuristic:
///   d(a, b) = |p_a - p_b| + length_scale * angle(R_a^T R_b)
///             + contact_weight * sum over fingers grasping in both of |p_OC,a - p_OC,b|
/// (metres). The first two terms are PoseDistance (object motion), the last the contacts'
/// displacement in the object frame (a lower bound of their travel along the surface).
struct NodeMetric {
  double length_scale = 0.035;  ///< m per rad (default: the seed sphere's radius)
  double contact_weight = 0.5;

  double Distance(const ManipulationConfiguration& a, const ManipulationConfiguration& b) const;
  /// The object-motion part alone: a lower bound of Distance() when contact_weight >= 0.
  double PoseDistance(const ManipulationConfiguration& a,
                      const ManipulationConfiguration& b) const;

  /// @throws InputError naming the bad field under `where` if a weight is negative or not
  /// finite (nearest neighbours, the A* heuristic and the pruning of
  /// ManipulationGraph::NearestOutside rely on the terms being >= 0).
  void Validate(const std::string& where = "metric") const;
};

/// The fields of NodeMetric: YAML keys and accepted ranges (core/option_table.h).
const OptionTable<NodeMetric>& NodeMetricTable();

/// How an edge of the manipulation graph was made.
enum class GraphEdgeType {
  kGsPath,          ///< a linear path inside GS_n (explore())
  kTransferRegrasp, ///< transfer + regrasps or regrasps + transfer (connect_components())
};

/// An undirected edge. `payload` indexes data the planner keeps for it (the checked path or
/// the sequence of elementary motions).
struct GraphEdge {
  int a = -1;
  int b = -1;
  GraphEdgeType type = GraphEdgeType::kGsPath;
  double cost = 0.0;  ///< >= the metric's pose distance between a and b
  int payload = -1;
};

/// The dexterous manipulation graph of the seed paper (§II.B.3): nodes are configurations
/// in GS_n, edges local paths between them. Keeps connected components incrementally
/// (union-find with path compression and union by size) and a nearest-neighbour structure
/// (OMPL's GNAT) under NodeMetric.
class ManipulationGraph {
 public:
  explicit ManipulationGraph(NodeMetric metric = {});
  ~ManipulationGraph();
  ManipulationGraph(ManipulationGraph&&) noexcept;
  ManipulationGraph& operator=(ManipulationGraph&&) noexcept;

  /// Adds a node in a component of its own; returns its id (0, 1, 2, ...).
  int AddNode(ManipulationConfiguration config);
  /// Adds an edge and merges the components of its ends; returns its id.
  int AddEdge(const GraphEdge& edge);
  /// Removes edge `id` from the graph (its id stays taken; A* no longer uses it) and
  /// recomputes the components over the remaining edges, O(nodes + edges): union-find
  /// cannot split a component. The nearest-neighbour index is untouched.
  void RemoveEdge(int id);
  bool removed(int edge) const { return removed_.at(edge) != 0; }

  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  /// Edges ever added (removed ones included).
  int num_edges() const { return static_cast<int>(edges_.size()); }
  int num_components() const { return num_components_; }
  const ManipulationConfiguration& node(int id) const { return nodes_.at(id); }
  const GraphEdge& edge(int id) const { return edges_.at(id); }
  /// Edge ids at a node (removed ones included: check removed()).
  const std::vector<int>& edges_at(int node) const { return adjacency_.at(node); }
  const NodeMetric& metric() const { return metric_; }

  /// The component id (a representative node) of `node`.
  int Component(int node);
  bool SameComponent(int a, int b) { return Component(a) == Component(b); }
  /// Representative node of every component, ascending.
  std::vector<int> Components();

  /// The k nodes nearest to `config` under the metric, nearest first.
  std::vector<int> Nearest(const ManipulationConfiguration& config, int k) const;
  /// The k nodes nearest to node `node` that are not in its component, nearest first (ties:
  /// lower id first). A linear scan: OMPL's nearest-neighbour structures have no filtered
  /// query, and one scan of a few thousand nodes costs well under a millisecond.
  std::vector<int> NearestOutside(int node, int k);
  /// The nodes of the component with representative `component`, ascending.
  std::vector<int> Members(int component);

  /// A* from `start` to `goal` with edge costs and the metric's pose distance to the goal as
  /// heuristic (admissible: every edge costs at least the pose distance of its ends).
  /// @return the edge ids of a cheapest path in order, nullopt if none exists, an empty
  /// list when start == goal. If `cost_scale` is not empty it holds a factor >= 1 for every
  /// edge (num_edges() of them), and each edge costs its cost times its factor (the
  /// heuristic stays admissible): the anytime improvement draws them at random for paths
  /// other than the cheapest.
  std::optional<std::vector<int>> ShortestPath(int start, int goal,
                                               const std::vector<double>& cost_scale = {}) const;
  /// ShortestPath() to the cheapest of several goals (non-empty): the heuristic is the pose
  /// distance to the nearest of them (admissible), and the search ends at the first goal it
  /// closes. With one goal it is ShortestPath().
  std::optional<std::vector<int>> ShortestPathToAny(
      int start, const std::vector<int>& goals, const std::vector<double>& cost_scale = {}) const;

 private:
  NodeMetric metric_;
  std::vector<ManipulationConfiguration> nodes_;
  std::vector<GraphEdge> edges_;
  std::vector<char> removed_;
  std::vector<std::vector<int>> adjacency_;
  std::vector<int> parent_;
  std::vector<int> size_;
  int num_components_ = 0;
  struct Index;
  std::unique_ptr<Index> index_;

  void Union(int a, int b);
};

}  // namespace dexplan
