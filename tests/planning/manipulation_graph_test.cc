// SPDX-License-Identifier: BSD-3-Clause
#include "planning/manipulation_graph.h"

#include <algorithm>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "core/random.h"
#include "core/se3.h"

namespace dexplan {
namespace {

// Random configurations with 3 fingers, 2 of them grasping somewhere on a unit-ish sphere.
ManipulationConfiguration RandomNode(RandomGenerator* rng) {
  ManipulationConfiguration c;
  c.X_WO = RandomPoseNear(Eigen::Isometry3d::Identity(), 0.1, std::numbers::pi, rng);
  c.contacts.resize(3);
  c.q.resize(3, FingerJointVector::Zero(3));
  for (int f = 0; f < 2; ++f) {
    SurfacePoint p;
    p.p_OS = 0.03 * rng->UnitVector();
    c.contacts[f] = p;
  }
  return c;
}

TEST(ManipulationGraphTest, ComponentsMergeWithEdges) {
  RandomGenerator rng(1);
  ManipulationGraph graph;
  for (int i = 0; i < 6; ++i) graph.AddNode(RandomNode(&rng));
  EXPECT_EQ(graph.num_components(), 6);
  graph.AddEdge({0, 1, GraphEdgeType::kGsPath, graph.metric().Distance(graph.node(0), graph.node(1)), -1});
  graph.AddEdge({2, 3, GraphEdgeType::kGsPath, 1.0, -1});
  graph.AddEdge({3, 4, GraphEdgeType::kTransferRegrasp, 1.0, 7});
  EXPECT_EQ(graph.num_components(), 3);
  EXPECT_TRUE(graph.SameComponent(2, 4));
  EXPECT_FALSE(graph.SameComponent(0, 4));
  EXPECT_FALSE(graph.SameComponent(5, 0));
  graph.AddEdge({1, 4, GraphEdgeType::kGsPath, 1.0, -1});
  EXPECT_EQ(graph.num_components(), 2);
  EXPECT_TRUE(graph.SameComponent(0, 3));
  EXPECT_EQ(graph.Components().size(), 2u);
  EXPECT_EQ(graph.edge(2).payload, 7);
  EXPECT_EQ(graph.edges_at(4).size(), 2u);
}

TEST(ManipulationGraphTest, NearestAgreesWithBruteForce) {
  RandomGenerator rng(2);
  ManipulationGraph graph;
  for (int i = 0; i < 400; ++i) graph.AddNode(RandomNode(&rng));
  for (int trial = 0; trial < 50; ++trial) {
    const ManipulationConfiguration query = RandomNode(&rng);
    std::vector<std::pair<double, int>> all;
    for (int i = 0; i < graph.num_nodes(); ++i) {
      all.emplace_back(graph.metric().Distance(query, graph.node(i)), i);
    }
    std::sort(all.begin(), all.end());
    const std::vector<int> nearest = graph.Nearest(query, 7);
    ASSERT_EQ(nearest.size(), 7u);
    for (int k = 0; k < 7; ++k) EXPECT_EQ(nearest[k], all[k].second) << "trial " << trial;
  }
  EXPECT_TRUE(graph.Nearest(RandomNode(&rng), 0).empty());
}

// As the planner uses it: nodes added one at a time (GNAT rebuilds its tree as it grows, with
// pivots drawn from OMPL's process-wide RNG), queried between additions near existing nodes.
// GNAT prunes with the triangle inequality in floating point; at exactly the k-th distance
// it used to drop that very node now and then, so that Nearest came back short or empty.
TEST(ManipulationGraphTest, NearestIsNeverShortWhileTheGraphGrows) {
  int queries = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    RandomGenerator rng(seed);
    ManipulationGraph graph;
    for (int i = 0; i < 300; ++i) {
      // Clustered like a planner's graph: most nodes are on an earlier one or a little away
      // along one direction (as the stops of a transfer are), where the triangle inequality
      // is tight.
      const Eigen::Vector3d along = Eigen::Vector3d(1, 2, 3).normalized();
      ManipulationConfiguration node = RandomNode(&rng);
      if (i > 0 && rng.Uniform01() < 0.8) {
        node = graph.node(static_cast<int>(rng.UniformIndex(i)));
        if (rng.Uniform01() < 0.7) node.X_WO.translation() += rng.Uniform(-1e-3, 1e-3) * along;
      }
      graph.AddNode(node);
      for (int trial = 0; trial < 3; ++trial) {
        ManipulationConfiguration query = graph.node(static_cast<int>(rng.UniformIndex(i + 1)));
        query.X_WO.translation() += rng.Uniform(-1e-3, 1e-3) * trial * along;
        std::vector<std::pair<double, int>> all;
        for (int n = 0; n < graph.num_nodes(); ++n) {
          all.emplace_back(graph.metric().Distance(query, graph.node(n)), n);
        }
        std::sort(all.begin(), all.end());
        for (int k : {1, 9}) {
          const std::vector<int> nearest = graph.Nearest(query, k);
          const std::size_t expected = std::min<std::size_t>(k, all.size());
          ASSERT_EQ(nearest.size(), expected) << "seed " << seed << ", " << i + 1 << " nodes";
          for (std::size_t j = 0; j < expected; ++j) {
            ASSERT_EQ(nearest[j], all[j].second) << "seed " << seed << ", " << i + 1 << " nodes";
          }
          ++queries;
        }
      }
    }
  }
  EXPECT_EQ(queries, 6 * 300 * 3 * 2);
}

// Coinciding nodes (partial connections can reach the same configuration twice) come out in
// ascending id order whatever GNAT's tree looks like: runs are reproducible.
TEST(ManipulationGraphTest, NearestBreaksTiesByIdAmongCoincidingNodes) {
  RandomGenerator rng(3);
  ManipulationGraph graph;
  const ManipulationConfiguration twin = RandomNode(&rng);
  std::vector<int> twins;
  for (int i = 0; i < 300; ++i) {
    if (i % 10 == 3) {
      twins.push_back(graph.AddNode(twin));
    } else {
      graph.AddNode(RandomNode(&rng));
    }
  }
  ASSERT_EQ(twins.size(), 30u);
  const std::vector<int> nearest = graph.Nearest(twin, 12);
  ASSERT_EQ(nearest.size(), 12u);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(nearest[k], twins[k]);
}

TEST(ManipulationGraphTest, MetricIsSymmetricAndZeroOnItself) {
  RandomGenerator rng(3);
  const NodeMetric metric;
  for (int i = 0; i < 50; ++i) {
    const ManipulationConfiguration a = RandomNode(&rng), b = RandomNode(&rng);
    EXPECT_NEAR(metric.Distance(a, b), metric.Distance(b, a), 1e-15);
    EXPECT_EQ(metric.Distance(a, a), 0.0);
    EXPECT_LE(metric.PoseDistance(a, b), metric.Distance(a, b));
  }
}

// Bellman-Ford: an implementation of shortest paths independent of the A* under test.
double BellmanFord(const ManipulationGraph& g, int start, int goal) {
  std::vector<double> d(g.num_nodes(), std::numeric_limits<double>::infinity());
  d[start] = 0;
  for (int round = 0; round < g.num_nodes(); ++round) {
    for (int e = 0; e < g.num_edges(); ++e) {
      const GraphEdge& edge = g.edge(e);
      d[edge.b] = std::min(d[edge.b], d[edge.a] + edge.cost);
      d[edge.a] = std::min(d[edge.a], d[edge.b] + edge.cost);
    }
  }
  return d[goal];
}

TEST(ManipulationGraphTest, AStarFindsCheapestPaths) {
  RandomGenerator rng(4);
  int connected = 0, disconnected = 0;
  for (int trial = 0; trial < 20; ++trial) {
    ManipulationGraph graph;
    for (int i = 0; i < 60; ++i) graph.AddNode(RandomNode(&rng));
    // Dense graphs (start and goal connected) and sparse ones (often not).
    const int num_edges = trial % 2 == 0 ? 120 : 40;
    for (int e = 0; e < num_edges; ++e) {
      const int a = static_cast<int>(rng.UniformIndex(60));
      const int b = static_cast<int>(rng.UniformIndex(60));
      // Costs at least the pose distance (the heuristic stays admissible), sometimes more.
      const double cost = graph.metric().PoseDistance(graph.node(a), graph.node(b)) *
                          rng.Uniform(1.0, 3.0);
      graph.AddEdge({a, b, GraphEdgeType::kGsPath, cost, -1});
    }
    const int start = 0, goal = 59;
    const double expected = BellmanFord(graph, start, goal);
    const auto path = graph.ShortestPath(start, goal);
    if (std::isinf(expected)) {
      EXPECT_FALSE(path.has_value());
      EXPECT_FALSE(graph.SameComponent(start, goal));
      ++disconnected;
      continue;
    }
    ASSERT_TRUE(path.has_value());
    double cost = 0.0;
    int at = start;
    for (int e : *path) {
      const GraphEdge& edge = graph.edge(e);
      ASSERT_TRUE(edge.a == at || edge.b == at);  // the edges chain from start to goal
      at = edge.a == at ? edge.b : edge.a;
      cost += edge.cost;
    }
    EXPECT_EQ(at, goal);
    EXPECT_NEAR(cost, expected, 1e-12);
    ++connected;
  }
  // Both branches ran: the costs were compared on real paths, and A* saw unreachable goals.
  EXPECT_GT(connected, 0);
  EXPECT_GT(disconnected, 0);
  RecordProperty("connected", connected);
  RecordProperty("disconnected", disconnected);
}

TEST(ManipulationGraphTest, PathToItselfIsEmptyAndMoveKeepsTheIndex) {
  RandomGenerator rng(5);
  ManipulationGraph graph;
  for (int i = 0; i < 10; ++i) graph.AddNode(RandomNode(&rng));
  ASSERT_TRUE(graph.ShortestPath(3, 3).has_value());
  EXPECT_TRUE(graph.ShortestPath(3, 3)->empty());
  const ManipulationConfiguration query = RandomNode(&rng);
  const std::vector<int> before = graph.Nearest(query, 3);
  ManipulationGraph moved = std::move(graph);
  EXPECT_EQ(moved.Nearest(query, 3), before);
}

// Duplicate nodes joined by zero-cost edges (in both insertion orders) must not make A*
// loop: the path found is finite, connected and of the cheapest cost.
TEST(ManipulationGraphTest, ZeroCostEdgesBetweenDuplicatesGiveAFinitePath) {
  RandomGenerator rng(6);
  ManipulationGraph graph;
  const ManipulationConfiguration a = RandomNode(&rng);
  const ManipulationConfiguration b = RandomNode(&rng);
  graph.AddNode(a);  // 0: start
  graph.AddNode(b);  // 1: goal
  graph.AddNode(a);  // 2: duplicate of the start
  graph.AddNode(a);  // 3: another
  const double d = graph.metric().Distance(a, b);
  // The edge between the duplicates has the lower id than the edge that reaches them from
  // the start: a tie rule that also updated closed nodes would point 2 and 3 at each other.
  graph.AddEdge({2, 3, GraphEdgeType::kTransferRegrasp, 0.0, -1});  // e0
  graph.AddEdge({0, 2, GraphEdgeType::kTransferRegrasp, 0.0, -1});  // e1
  graph.AddEdge({3, 1, GraphEdgeType::kGsPath, d, -1});              // e2
  const auto path = graph.ShortestPath(0, 1);
  ASSERT_TRUE(path.has_value());
  ASSERT_LE(path->size(), 4u);
  double cost = 0.0;
  int at = 0;
  for (int e : *path) {
    const GraphEdge& edge = graph.edge(e);
    ASSERT_TRUE(edge.a == at || edge.b == at);
    at = edge.a == at ? edge.b : edge.a;
    cost += edge.cost;
  }
  EXPECT_EQ(at, 1);
  EXPECT_DOUBLE_EQ(cost, d);
}

TEST(ManipulationGraphTest, RemovedEdgesSplitComponentsAndAreNotSearched) {
  RandomGenerator rng(8);
  ManipulationGraph graph;
  for (int i = 0; i < 4; ++i) graph.AddNode(RandomNode(&rng));
  auto cost = [&](int a, int b) { return graph.metric().Distance(graph.node(a), graph.node(b)); };
  const int direct = graph.AddEdge({0, 3, GraphEdgeType::kGsPath, cost(0, 3), -1});
  graph.AddEdge({0, 1, GraphEdgeType::kGsPath, cost(0, 1) + 1.0, -1});
  const int bridge = graph.AddEdge({1, 2, GraphEdgeType::kGsPath, cost(1, 2) + 1.0, -1});
  graph.AddEdge({2, 3, GraphEdgeType::kGsPath, cost(2, 3) + 1.0, -1});
  EXPECT_EQ(graph.num_components(), 1);
  EXPECT_EQ(*graph.ShortestPath(0, 3), std::vector<int>{direct});
  graph.RemoveEdge(direct);
  EXPECT_TRUE(graph.removed(direct));
  EXPECT_EQ(graph.num_components(), 1);
  EXPECT_EQ(graph.ShortestPath(0, 3)->size(), 3u);
  graph.RemoveEdge(bridge);
  EXPECT_EQ(graph.num_components(), 2);
  EXPECT_FALSE(graph.SameComponent(0, 3));
  EXPECT_TRUE(graph.SameComponent(2, 3));
  EXPECT_FALSE(graph.ShortestPath(0, 3).has_value());
  EXPECT_EQ(graph.num_edges(), 4);
}

TEST(ManipulationGraphTest, NearestOutsideSkipsTheOwnComponent) {
  RandomGenerator rng(7);
  ManipulationGraph graph;
  for (int i = 0; i < 30; ++i) graph.AddNode(RandomNode(&rng));
  for (int i = 1; i < 10; ++i) graph.AddEdge({0, i, GraphEdgeType::kGsPath, 1.0, -1});
  const std::vector<int> near = graph.NearestOutside(0, 5);
  ASSERT_EQ(near.size(), 5u);
  std::vector<std::pair<double, int>> expected;
  for (int i = 10; i < 30; ++i) {
    expected.emplace_back(graph.metric().Distance(graph.node(0), graph.node(i)), i);
  }
  std::sort(expected.begin(), expected.end());
  for (int k = 0; k < 5; ++k) EXPECT_EQ(near[k], expected[k].second);
  EXPECT_EQ(graph.Members(graph.Component(3)).size(), 10u);
  EXPECT_TRUE(graph.NearestOutside(0, 100).size() == 20u);
}

// NearestOutside skips the rotation term of nodes that cannot be among the k nearest; the
// result must be that of the plain scan: the k smallest (distance, id) pairs, in order.
TEST(ManipulationGraphTest, NearestOutsideEqualsTheFullScan) {
  RandomGenerator rng(11);
  ManipulationGraph graph;
  for (int i = 0; i < 400; ++i) graph.AddNode(RandomNode(&rng));
  // Duplicated nodes give ties, broken by the lower id.
  for (int i = 0; i < 20; ++i) graph.AddNode(graph.node(i));
  for (int i = 0; i < 120; ++i) {
    const int a = static_cast<int>(rng.UniformIndex(420));
    const int b = static_cast<int>(rng.UniformIndex(420));
    if (a != b) graph.AddEdge({a, b, GraphEdgeType::kGsPath, 1.0, -1});
  }
  int checked = 0;
  for (int node = 0; node < 420; node += 7) {
    for (int k : {1, 3, 8, 50}) {
      std::vector<std::pair<double, int>> all;
      for (int i = 0; i < graph.num_nodes(); ++i) {
        if (graph.SameComponent(node, i)) continue;
        all.emplace_back(graph.metric().Distance(graph.node(node), graph.node(i)), i);
      }
      std::sort(all.begin(), all.end());
      all.resize(std::min(all.size(), static_cast<std::size_t>(k)));
      std::vector<int> expected;
      for (const auto& [distance, i] : all) expected.push_back(i);
      ASSERT_EQ(graph.NearestOutside(node, k), expected) << "node " << node << ", k " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 240);
  EXPECT_TRUE(graph.NearestOutside(0, 0).empty());
}

}  // namespace
}  // namespace dexplan
