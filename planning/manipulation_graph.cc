// SPDX-License-Identifier: BSD-3-Clause
#include "planning/manipulation_graph.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

#include <ompl/datastructures/NearestNeighborsGNAT.h>

#include "core/errors.h"
#include "core/option_table.h"
#include "core/se3.h"

namespace dexplan {

double NodeMetric::PoseDistance(const ManipulationConfiguration& a,
                                const ManipulationConfiguration& b) const {
  return dexplan::PoseDistance(a.X_WO, b.X_WO, length_scale);
}

double NodeMetric::Distance(const ManipulationConfiguration& a,
                            const ManipulationConfiguration& b) const {
  double d = PoseDistance(a, b);
  const int n = std::min(a.num_fingers(), b.num_fingers());
  for (int f = 0; f < n; ++f) {
    if (a.contacts[f] && b.contacts[f]) {
      d += contact_weight * (a.contacts[f]->p_OS - b.contacts[f]->p_OS).norm();
    }
  }
  return d;
}

const OptionTable<NodeMetric>& NodeMetricTable() {
  static const OptionTable<NodeMetric> table =
      OptionTable<NodeMetric>()
          .Number("length_scale", &NodeMetric::length_scale,
                  NonNegative("a number >= 0 (m per rad)"))
          .Number("contact_weight", &NodeMetric::contact_weight, NonNegative("a number >= 0"));
  return table;
}

void NodeMetric::Validate(const std::string& where) const {
  NodeMetricTable().Validate(*this, where);
}

// GNAT stores node ids; id -1 stands for the configuration of the current query.
struct ManipulationGraph::Index {
  ompl::NearestNeighborsGNAT<int> gnat;
  const ManipulationConfiguration* query = nullptr;
};

ManipulationGraph::ManipulationGraph(NodeMetric metric)
    : metric_(metric), index_(std::make_unique<Index>()) {
  index_->gnat.setDistanceFunction([this](const int& a, const int& b) {
    const ManipulationConfiguration& ca = a < 0 ? *index_->query : nodes_[a];
    const ManipulationConfiguration& cb = b < 0 ? *index_->query : nodes_[b];
    return metric_.Distance(ca, cb);
  });
}

ManipulationGraph::~ManipulationGraph() = default;
// The distance function captures `this`: moving a graph would leave it dangling, so the
// move operations rebuild the index.
ManipulationGraph::ManipulationGraph(ManipulationGraph&& other) noexcept
    : ManipulationGraph(other.metric_) {
  *this = std::move(other);
}
ManipulationGraph& ManipulationGraph::operator=(ManipulationGraph&& other) noexcept {
  if (this == &other) return *this;
  metric_ = other.metric_;
  nodes_ = std::move(other.nodes_);
  edges_ = std::move(other.edges_);
  removed_ = std::move(other.removed_);
  adjacency_ = std::move(other.adjacency_);
  parent_ = std::move(other.parent_);
  size_ = std::move(other.size_);
  num_components_ = other.num_components_;
  index_->gnat.clear();
  for (int i = 0; i < num_nodes(); ++i) index_->gnat.add(i);
  return *this;
}

int ManipulationGraph::AddNode(ManipulationConfiguration config) {
  const int id = num_nodes();
  nodes_.push_back(std::move(config));
  adjacency_.emplace_back();
  parent_.push_back(id);
  size_.push_back(1);
  ++num_components_;
  index_->gnat.add(id);
  return id;
}

int ManipulationGraph::Component(int node) {
  int root = node;
  while (parent_[root] != root) root = parent_[root];
  while (parent_[node] != root) {
    const int next = parent_[node];
    parent_[node] = root;
    node = next;
  }
  return root;
}

int ManipulationGraph::AddEdge(const GraphEdge& edge) {
  DEXPLAN_DEMAND(edge.a >= 0 && edge.a < num_nodes() && edge.b >= 0 && edge.b < num_nodes());
  DEXPLAN_DEMAND(edge.cost >= 0.0);
  const int id = num_edges();
  edges_.push_back(edge);
  removed_.push_back(0);
  adjacency_[edge.a].push_back(id);
  if (edge.b != edge.a) adjacency_[edge.b].push_back(id);
  Union(edge.a, edge.b);
  return id;
}

void ManipulationGraph::Union(int a, int b) {
  int ra = Component(a), rb = Component(b);
  if (ra == rb) return;
  if (size_[ra] < size_[rb]) std::swap(ra, rb);
  parent_[rb] = ra;
  size_[ra] += size_[rb];
  --num_components_;
}

void ManipulationGraph::RemoveEdge(int id) {
  DEXPLAN_DEMAND(id >= 0 && id < num_edges());
  if (removed_[id]) return;
  removed_[id] = 1;
  for (int i = 0; i < num_nodes(); ++i) {
    parent_[i] = i;
    size_[i] = 1;
  }
  num_components_ = num_nodes();
  for (int e = 0; e < num_edges(); ++e) {
    if (!removed_[e]) Union(edges_[e].a, edges_[e].b);
  }
}

std::vector<int> ManipulationGraph::Components() {
  std::vector<int> roots;
  for (int i = 0; i < num_nodes(); ++i) {
    if (Component(i) == i) roots.push_back(i);
  }
  return roots;
}

std::vector<int> ManipulationGraph::Nearest(const ManipulationConfiguration& config,
                                            int k) const {
  std::vector<int> out;
  if (k <= 0 || nodes_.empty()) return out;
  index_->query = &config;
  index_->gnat.nearestK(-1, static_cast<std::size_t>(k), out);
  if (!out.empty()) {
    // GNAT's order among nodes at equal distances depends on its tree, whose pivots come
    // from OMPL's process-wide RNG: take every node within the k-th distance and order
    // them by (distance, id), so that ties (coinciding nodes) break the same way every run.
    // The radius is widened by a hair: GNAT prunes with the triangle inequality in floating
    // point, and at exactly the k-th distance it could drop that node itself, depending on
    // its tree, which would make the result short or empty at random and the same seed give
    // different plans in different processes; the nodes the margin adds are cut below.
    const double radius = metric_.Distance(config, nodes_[out.back()]) * (1.0 + 1e-9) + 1e-12;
    index_->gnat.nearestR(-1, radius, out);
    std::vector<std::pair<double, int>> ranked;
    ranked.reserve(out.size());
    for (int i : out) ranked.emplace_back(metric_.Distance(config, nodes_[i]), i);
    std::sort(ranked.begin(), ranked.end());
    if (ranked.size() > static_cast<std::size_t>(k)) ranked.resize(static_cast<std::size_t>(k));
    out.clear();
    for (const auto& [distance, i] : ranked) out.push_back(i);
  }
  index_->query = nullptr;
  return out;
}

std::vector<int> ManipulationGraph::NearestOutside(int node, int k) {
  DEXPLAN_DEMAND(node >= 0 && node < num_nodes());
  std::vector<int> out;
  if (k <= 0) return out;
  const int own = Component(node);
  const ManipulationConfiguration& from = nodes_[node];
  // The k smallest (distance, id) pairs so far, as a max-heap. A node whose translation and
  // contact terms alone exceed the k-th distance cannot enter: the rotation term is >= 0.
  // Such nodes skip the rotation term (a 3x3 product and an atan2), most of a Distance()
  // call; this linear scan runs for every connection attempt. The margin covers the
  // different rounding of the partial sum; the result is that of the full scan (tested).
  std::vector<std::pair<double, int>> best;
  best.reserve(static_cast<std::size_t>(k) + 1);
  for (int i = 0; i < num_nodes(); ++i) {
    if (Component(i) == own) continue;
    const ManipulationConfiguration& to = nodes_[i];
    if (best.size() == static_cast<std::size_t>(k)) {
      double lower = (from.X_WO.translation() - to.X_WO.translation()).norm();
      const int n = std::min(from.num_fingers(), to.num_fingers());
      for (int f = 0; f < n; ++f) {
        if (from.contacts[f] && to.contacts[f]) {
          lower += metric_.contact_weight * (from.contacts[f]->p_OS - to.contacts[f]->p_OS).norm();
        }
      }
      if (lower > best.front().first * (1.0 + 1e-9)) continue;
    }
    const std::pair<double, int> candidate(metric_.Distance(from, to), i);
    if (best.size() < static_cast<std::size_t>(k)) {
      best.push_back(candidate);
      std::push_heap(best.begin(), best.end());
    } else if (candidate < best.front()) {
      std::pop_heap(best.begin(), best.end());
      best.back() = candidate;
      std::push_heap(best.begin(), best.end());
    }
  }
  std::sort_heap(best.begin(), best.end());
  for (const auto& [distance, i] : best) out.push_back(i);
  return out;
}

std::vector<int> ManipulationGraph::Members(int component) {
  std::vector<int> out;
  for (int i = 0; i < num_nodes(); ++i) {
    if (Component(i) == component) out.push_back(i);
  }
  return out;
}

std::optional<std::vector<int>> ManipulationGraph::ShortestPath(
    int start, int goal, const std::vector<double>& cost_scale) const {
  return ShortestPathToAny(start, {goal}, cost_scale);
}

std::optional<std::vector<int>> ManipulationGraph::ShortestPathToAny(
    int start, const std::vector<int>& goals, const std::vector<double>& cost_scale) const {
  DEXPLAN_DEMAND(start >= 0 && start < num_nodes() && !goals.empty());
  for (int goal : goals) DEXPLAN_DEMAND(goal >= 0 && goal < num_nodes());
  DEXPLAN_DEMAND(cost_scale.empty() || static_cast<int>(cost_scale.size()) == num_edges());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> g(num_nodes(), kInf);
  std::vector<int> via(num_nodes(), -1);  // edge that reached each node
  std::vector<char> closed(num_nodes(), 0);
  std::vector<char> is_goal(num_nodes(), 0);
  for (int goal : goals) is_goal[goal] = 1;
  // The distance to the nearest goal, computed once per node (a node is pushed once per
  // better path, and the goals may be many).
  std::vector<double> h(num_nodes(), -1.0);
  auto heuristic = [&](int v) {
    if (h[v] < 0.0) {
      h[v] = kInf;
      for (int goal : goals) h[v] = std::min(h[v], metric_.PoseDistance(nodes_[v], nodes_[goal]));
    }
    return h[v];
  };
  using Entry = std::pair<double, int>;  // (f = g + h, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  g[start] = 0.0;
  open.emplace(heuristic(start), start);
  int reached = -1;
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (is_goal[u]) {
      reached = u;
      break;
    }
    for (int e : adjacency_[u]) {
      if (removed_[e]) continue;
      const GraphEdge& edge = edges_[e];
      const int v = edge.a == u ? edge.b : edge.a;
      // A closed node keeps its parent: with zero-cost edges, a tie could otherwise point
      // parents around a cycle.
      if (closed[v]) continue;
      const double candidate =
          g[u] + (cost_scale.empty() ? edge.cost : edge.cost * cost_scale[e]);
      // Ties go to the lower edge id, so the result does not depend on heap order.
      if (candidate < g[v] || (candidate == g[v] && via[v] > e)) {
        g[v] = candidate;
        via[v] = e;
        open.emplace(candidate + heuristic(v), v);
      }
    }
  }
  if (reached < 0) return std::nullopt;
  std::vector<int> path;
  for (int v = reached; v != start;) {
    const GraphEdge& edge = edges_[via[v]];
    path.push_back(via[v]);
    v = edge.a == v ? edge.b : edge.a;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace dexplan
