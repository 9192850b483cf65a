// SPDX-License-Identifier: BSD-3-Clause
#include "planning/edge_decomposer.h"

#include <gtest/gtest.h>

#include "planning/plan_validator.h"
#include "tests/planning/query_fixture.h"

namespace dexplan {
namespace {

using test::QueryFixture;
using test::Translated;

// A roadmap of two nodes, the start (node 0) and `goal` (node 1), joined by the GS_n linear
// path between them.
Roadmap TwoNodeRoadmap(QueryFixture* q, const ManipulationConfiguration& goal) {
  Roadmap roadmap(NodeMetric{}, 0.01);
  roadmap.graph().AddNode(q->start);
  roadmap.graph().AddNode(goal);
  LocalPathResult path = q->local.CheckLinearPath(q->start, goal);
  EXPECT_TRUE(path.valid);
  roadmap.AddGsPathEdge(0, 1, std::move(path.configurations));
  return roadmap;
}

// The goal: the start moved 5 mm with finger 1's contact slid along the surface.
ManipulationConfiguration SlidGoal(QueryFixture* q) {
  ManipulationConfiguration goal = q->WithContact(q->start, 1, q->TurnedDirection(1, 0.12));
  goal.X_WO = Translated(q->start.X_WO, {0.005, 0.0, 0.0});
  EXPECT_TRUE(q->checker.Check(&goal).valid());
  return goal;
}

TEST(EdgeDecomposerTest, EveryMethodTurnsAGsPathIntoAValidPlan) {
  struct Variant {
    DecompositionMethod method;
    bool lookahead;
    const char* name;
  };
  for (const Variant& v : {Variant{DecompositionMethod::kLazy, true, "lazy, look-ahead"},
                           Variant{DecompositionMethod::kLazy, false, "lazy, nearest"},
                           Variant{DecompositionMethod::kDichotomic, false, "dichotomic"}}) {
    SCOPED_TRACE(v.name);
    QueryFixture q("sphere_reorientation");
    const ManipulationConfiguration goal = SlidGoal(&q);
    Roadmap roadmap = TwoNodeRoadmap(&q, goal);
    EdgeDecomposer decomposer(&roadmap, &q.sequencer, v.method, 1.0 / 64.0, v.lookahead);
    const std::optional<std::vector<PlanStep>> steps = decomposer.StepsOf({0});
    ASSERT_TRUE(steps.has_value());
    EXPECT_GE(CountRegrasps(*steps), 1);  // finger 1's contact changes
    EXPECT_TRUE(SameContacts(EndOf(steps->back()), goal));
    EXPECT_TRUE(steps->back().waypoints.back().X_WO.isApprox(goal.X_WO, 1e-12));
    const PlanValidationReport report =
        ValidatePlan(q.EndingAt(goal), Plan{"t", "dmp", 1, *steps, {}});
    EXPECT_TRUE(report.passed) << report.DescribeFailures();
    EXPECT_FALSE(roadmap.Blocked(0, 1));
    EXPECT_FALSE(roadmap.graph().removed(0));
  }
}

TEST(EdgeDecomposerTest, AnEdgeThatFailsIsBlockedAndRemoved) {
  QueryFixture q("sphere_reorientation");
  const ManipulationConfiguration goal = SlidGoal(&q);
  Roadmap roadmap = TwoNodeRoadmap(&q, goal);
  EdgeDecomposer decomposer(&roadmap, &q.sequencer, DecompositionMethod::kLazy, 1.0 / 64.0,
                            true);
  q.time_up = true;  // no motion is planned: the edge cannot be decomposed
  EXPECT_FALSE(decomposer.StepsOf({0}).has_value());
  EXPECT_TRUE(roadmap.Blocked(0, 1));
  EXPECT_TRUE(roadmap.Blocked(1, 0));
  EXPECT_TRUE(roadmap.graph().removed(0));
  EXPECT_FALSE(roadmap.graph().ShortestPath(0, 1).has_value());
}

TEST(EdgeDecomposerTest, AStoredSequenceRunsForwardsAndBackwards) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration b = q.WithContact(q.start, 2, q.TurnedDirection(2, 0.12));
  b.X_WO = Translated(q.start.X_WO, {0.0, 0.004, 0.0});
  MotionSequence s = q.sequencer.TransferRegraspEitherOrder(q.start, b);
  ASSERT_TRUE(s.complete);
  // Stored from node 1 (b) to node 0 (start), walked from 0 to 1: backwards.
  Roadmap roadmap(NodeMetric{}, 0.01);
  roadmap.graph().AddNode(q.start);
  roadmap.graph().AddNode(s.end);
  MotionSequence back{true, Reversed(s.steps), q.start};
  roadmap.AddSequenceEdge(1, 0, back);
  EdgeDecomposer decomposer(&roadmap, &q.sequencer, DecompositionMethod::kLazy, 1.0 / 64.0,
                            true);
  const std::optional<std::vector<PlanStep>> steps = decomposer.StepsOf({0});
  ASSERT_TRUE(steps.has_value());
  ASSERT_EQ(steps->size(), s.steps.size());
  for (std::size_t i = 0; i < steps->size(); ++i) {
    EXPECT_EQ((*steps)[i].type, s.steps[i].type);
    EXPECT_EQ((*steps)[i].waypoints.size(), s.steps[i].waypoints.size());
  }
  const PlanValidationReport report =
      ValidatePlan(q.EndingAt(s.end), Plan{"t", "dmp", 1, *steps, {}});
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
}

// RelocateToUnblock's facts for a valid grasp `start` in which `blocking` cannot let go.
void ExpectUnblocked(QueryFixture* q, Roadmap* roadmap, const ManipulationConfiguration& start,
                 int blocking) {
  EdgeDecomposer off(roadmap, &q->sequencer, DecompositionMethod::kLazy, 1.0 / 64.0, true);
  ManipulationConfiguration unchanged = start;
  std::vector<PlanStep> none;
  EXPECT_FALSE(off.RelocateToUnblock(start, blocking, &unchanged, &none));
  EXPECT_TRUE(none.empty());

  std::vector<std::vector<PlanStep>> moves;
  for (int copy = 0; copy < 2; ++copy) {
    EdgeDecomposer decomposer(roadmap, &q->sequencer, DecompositionMethod::kLazy,
                              1.0 / 64.0, true);
    decomposer.set_unblock_draws(40, 77);
    ManipulationConfiguration relocated = start;
    std::vector<PlanStep> steps;
    ASSERT_TRUE(decomposer.RelocateToUnblock(start, blocking, &relocated, &steps))
        << "finger " << blocking;
    ASSERT_EQ(steps.size(), 1u);
    EXPECT_EQ(steps[0].type, PlanStep::Type::kRegrasp);
    EXPECT_NE(steps[0].finger, blocking);
    // Only the moved finger's contact changed, and now the blocking finger can let go.
    for (int f = 0; f < start.num_fingers(); ++f) {
      if (f == steps[0].finger) continue;
      EXPECT_TRUE(relocated.contacts[f]->p_OS.isApprox(start.contacts[f]->p_OS, 0.0));
    }
    EXPECT_FALSE(relocated.contacts[steps[0].finger]->p_OS.isApprox(
        start.contacts[steps[0].finger]->p_OS, 1e-6));
    EXPECT_TRUE(q->sequencer.Releasable(relocated, blocking));
    EXPECT_TRUE(SameContacts(EndOf(steps.back()), relocated));
    Problem problem = q->EndingAt(relocated);
    problem.X_WO_start = start.X_WO;
    problem.start_grasp.contacts.clear();
    for (int f = 0; f < start.num_fingers(); ++f) {
      problem.start_grasp.contacts.push_back({f, *start.contacts[f]});
    }
    const PlanValidationReport report = ValidatePlan(problem, Plan{"t", "dmp", 1, steps, {}});
    EXPECT_TRUE(report.passed) << report.DescribeFailures();
    moves.push_back(std::move(steps));
  }
  ASSERT_EQ(moves[0].size(), moves[1].size());
  EXPECT_EQ(moves[0][0].finger, moves[1][0].finger);
  EXPECT_TRUE(moves[0][0].waypoints.back().q[moves[0][0].finger].isApprox(
      moves[1][0].waypoints.back().q[moves[1][0].finger], 0.0));
}

// Where a finger cannot let go (the others are not force closure without it),
// RelocateToUnblock moves another finger, in one valid regrasp, to a contact at which it can;
// a decomposer of the same seed makes the same move, and with no draws none is made.
TEST(EdgeDecomposerTest, AnotherFingerMovesSoThatTheBlockingOneCanLetGo) {
  for (const char* name : {"sphere_reorientation"}) {
    SCOPED_TRACE(name);
    QueryFixture q(name);
    Roadmap roadmap(NodeMetric{}, 0.01);
    // Valid grasps near the start (one contact moved towards a neighbouring face or side,
    // by radial ray casts) in which some finger cannot let go.
    int tried = 0;
    std::vector<Eigen::Vector3d> directions;
    for (int axis = 0; axis < 2; ++axis) {
      for (double sign : {1.0, -1.0}) {
        for (double off : {0.0, 0.4, -0.4}) {
          Eigen::Vector3d d(0.0, 0.0, -0.3);
          d[axis] = sign;
          d[1 - axis] = off;
          directions.push_back(d);
        }
      }
    }
    for (const Eigen::Vector3d& direction : directions) {
      for (int g = 0; g < q.start.num_fingers(); ++g) {
        ManipulationConfiguration c = q.WithContact(q.start, g, direction);
        if (!q.checker.Check(&c).valid()) continue;
        for (int blocking = 0; blocking < c.num_fingers(); ++blocking) {
          if (!q.sequencer.Releasable(c, blocking) && tried < 3) {
            ++tried;
            SCOPED_TRACE("finger " + std::to_string(g) + " moved, finger " +
                         std::to_string(blocking) + " blocking");
            ExpectUnblocked(&q, &roadmap, c, blocking);
          }
        }
      }
    }
    EXPECT_GE(tried, 1) << "no grasp tried has a finger that cannot let go";
  }
}

TEST(SpliceTest, JoinsOnlyWhereThePlanIs) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration b = q.start;
  b.X_WO = Translated(q.start.X_WO, {0.003, 0.0, 0.0});
  const MotionSequence s = q.sequencer.TransferRegrasp(q.start, b, true);
  ASSERT_TRUE(s.complete);

  // Joints 5e-8 rad off: spliced, and the first waypoint takes the plan's joints exactly.
  ManipulationConfiguration current = q.start;
  current.q[0][0] += 5e-8;
  std::vector<PlanStep> steps;
  ASSERT_TRUE(Splice(s.steps, q.start, s.end, &current, &steps));
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].waypoints.front().q[0][0], q.start.q[0][0] + 5e-8);
  EXPECT_TRUE(current.X_WO.isApprox(s.end.X_WO, 0.0));

  // 1e-6 rad off, another pose or other contacts: not spliced, nothing changed.
  for (int k = 0; k < 3; ++k) {
    ManipulationConfiguration other = q.start;
    if (k == 0) other.q[0][0] += 1e-6;
    if (k == 1) other.X_WO = Translated(other.X_WO, {1e-6, 0.0, 0.0});
    if (k == 2) other = q.WithContact(other, 3, q.TurnedDirection(3, 0.1));
    const ManipulationConfiguration before = other;
    std::vector<PlanStep> none;
    EXPECT_FALSE(Splice(s.steps, q.start, s.end, &other, &none)) << k;
    EXPECT_TRUE(none.empty());
    EXPECT_TRUE(other.X_WO.isApprox(before.X_WO, 0.0));
  }
}

}  // namespace
}  // namespace dexplan
