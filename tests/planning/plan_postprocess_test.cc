// SPDX-License-Identifier: BSD-3-Clause
#include "planning/plan_postprocess.h"

#include <chrono>

#include <gtest/gtest.h>

#include "planning/plan_validator.h"
#include "tests/planning/query_fixture.h"

namespace dexplan {
namespace {

using test::QueryFixture;
using test::Translated;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void ExpectValid(const Problem& problem, const std::vector<PlanStep>& steps) {
  const PlanValidationReport report = ValidatePlan(problem, Plan{"t", "dmp", 1, steps, {}});
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
}

// Finger 1 relocated twice in a row, to c1 and then to c2.
std::vector<PlanStep> TwoRegraspsOfOneFinger(QueryFixture* q, ManipulationConfiguration* end) {
  const ManipulationConfiguration c1 = q->WithContact(q->start, 1, q->TurnedDirection(1, 0.1));
  const ManipulationConfiguration c2 = q->WithContact(q->start, 1, q->TurnedDirection(1, 0.2));
  std::vector<PlanStep> steps;
  *end = q->start;
  EXPECT_TRUE(q->sequencer.Relocate(end, c1, -1, 1, &steps));
  EXPECT_TRUE(q->sequencer.Relocate(end, c2, -1, 1, &steps));
  EXPECT_EQ(steps.size(), 2u);
  return steps;
}

TEST(MinimiseRegraspsTest, MergesConsecutiveRegraspsOfOneFinger) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration end;
  std::vector<PlanStep> steps = TwoRegraspsOfOneFinger(&q, &end);
  const PlanWaypoint last = steps.back().waypoints.back();
  EXPECT_EQ(MinimiseRegrasps(&q.sequencer, &steps), 1);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].finger, 1);
  EXPECT_TRUE(SameContact(steps[0].from, *q.start.contacts[1]));
  EXPECT_TRUE(SameContact(steps[0].to, *end.contacts[1]));
  EXPECT_EQ(steps[0].waypoints.back().q, last.q);  // the next step starts exactly there
  ExpectValid(q.EndingAt(end), steps);
  // Nothing left to merge.
  EXPECT_EQ(MinimiseRegrasps(&q.sequencer, &steps), 0);
}

TEST(RemoveRedundantRegraspsTest, DropsARelocationUndoneLater) {
  QueryFixture q("sphere_reorientation");
  const ManipulationConfiguration c1 = q.WithContact(q.start, 1, q.TurnedDirection(1, 0.1));
  const ManipulationConfiguration c2 = q.WithContact(q.start, 1, q.TurnedDirection(1, 0.2));
  std::vector<PlanStep> steps;
  ManipulationConfiguration current = q.start;
  ASSERT_TRUE(q.sequencer.Relocate(&current, c1, -1, 1, &steps));
  ManipulationConfiguration moved = current;
  moved.X_WO = Translated(current.X_WO, {0.003, 0.0, 0.0});
  const MotionSequence t = q.sequencer.TransferRegrasp(current, moved, true);
  ASSERT_TRUE(t.complete);
  steps.insert(steps.end(), t.steps.begin(), t.steps.end());
  current = t.end;
  ASSERT_TRUE(q.sequencer.Relocate(&current, c2, -1, 1, &steps));
  ASSERT_EQ(steps.size(), 3u);  // regrasp, transfer, regrasp of finger 1
  ExpectValid(q.EndingAt(current), steps);

  EXPECT_EQ(RemoveRedundantRegrasps(&q.sequencer, &steps), 1);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].type, PlanStep::Type::kTransfer);
  EXPECT_TRUE(SameContact(*steps[0].contacts[1], *q.start.contacts[1]));
  EXPECT_EQ(steps[1].type, PlanStep::Type::kRegrasp);
  EXPECT_TRUE(SameContact(steps[1].from, *q.start.contacts[1]));
  EXPECT_TRUE(SameContact(steps[1].to, *c2.contacts[1]));
  ExpectValid(q.EndingAt(current), steps);
}

// Finger 1 relocated to c1, a 3 mm transfer along x, finger 1 relocated again to c2, a 3 mm
// transfer along y: two regrasps where one would do.
std::vector<PlanStep> RelocatedTwiceAcrossATransfer(QueryFixture* q,
                                                    ManipulationConfiguration* end) {
  const ManipulationConfiguration c1 = q->WithContact(q->start, 1, q->TurnedDirection(1, 0.1));
  const ManipulationConfiguration c2 = q->WithContact(q->start, 1, q->TurnedDirection(1, 0.2));
  std::vector<PlanStep> steps;
  *end = q->start;
  EXPECT_TRUE(q->sequencer.Relocate(end, c1, -1, 1, &steps));
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(0.003, 0.0, 0.0), Eigen::Vector3d(0.0, 0.003, 0.0)}) {
    ManipulationConfiguration moved = *end;
    moved.X_WO = Translated(end->X_WO, d);
    const MotionSequence t = q->sequencer.TransferRegrasp(*end, moved, true);
    EXPECT_TRUE(t.complete);
    steps.insert(steps.end(), t.steps.begin(), t.steps.end());
    *end = t.end;
    if (steps.size() == 2) {
      EXPECT_TRUE(q->sequencer.Relocate(end, c2, -1, 1, &steps));
    }
  }
  EXPECT_EQ(steps.size(), 4u);
  EXPECT_EQ(CountRegrasps(steps), 2);
  return steps;
}

TEST(BridgeStretchesTest, ReplacesAStretchByOneTransferAndTheRelocationsItNeeds) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration end;
  std::vector<PlanStep> steps = RelocatedTwiceAcrossATransfer(&q, &end);
  ExpectValid(q.EndingAt(end), steps);
  const PlanWaypoint last = steps.back().waypoints.back();

  // Steps [0, 3) hold two regrasps between ends that differ in finger 1's contact alone:
  // the first candidate saving one, and the nearest of them. It becomes the first
  // transfer with the start's contacts, then finger 1 straight to c2.
  EXPECT_EQ(BridgeStretches(&q.sequencer, 1000, 0.035, &steps), 1);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(CountRegrasps(steps), 1);
  EXPECT_EQ(steps[0].type, PlanStep::Type::kTransfer);
  EXPECT_TRUE(SameContact(*steps[0].contacts[1], *q.start.contacts[1]));
  EXPECT_EQ(steps[1].type, PlanStep::Type::kRegrasp);
  EXPECT_EQ(steps[1].finger, 1);
  EXPECT_TRUE(SameContact(steps[1].to, *end.contacts[1]));
  EXPECT_TRUE(steps.back().waypoints.back().X_WO.isApprox(last.X_WO, 1e-12));
  EXPECT_EQ(steps.back().waypoints.back().q, last.q);
  ExpectValid(q.EndingAt(end), steps);
  // One regrasp for one finger whose contact differs: nothing left to save.
  EXPECT_EQ(BridgeStretches(&q.sequencer, 1000, 0.035, &steps), 0);
  EXPECT_EQ(steps.size(), 3u);
}

TEST(BridgeStretchesTest, NoAttemptsChangeNothingAndANegativeCountThrows) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration end;
  std::vector<PlanStep> steps = RelocatedTwiceAcrossATransfer(&q, &end);
  EXPECT_EQ(BridgeStretches(&q.sequencer, 0, 0.035, &steps), 0);
  EXPECT_EQ(steps.size(), 4u);
  EXPECT_THROW(BridgeStretches(&q.sequencer, -1, 0.035, &steps), InputError);
}

TEST(SmoothTest, ReplacesADetourByOneStraightTransfer) {
  QueryFixture q("sphere_reorientation");
  // Two transfers: 4 mm along x, then 4 mm along y; the straight one is 5.7 mm.
  ManipulationConfiguration a = q.start;
  a.X_WO = Translated(q.start.X_WO, {0.004, 0.0, 0.0});
  ManipulationConfiguration b = q.start;
  b.X_WO = Translated(q.start.X_WO, {0.004, 0.004, 0.0});
  std::vector<PlanStep> steps;
  MotionSequence s1 = q.sequencer.TransferRegrasp(q.start, a, true);
  ASSERT_TRUE(s1.complete);
  MotionSequence s2 = q.sequencer.TransferRegrasp(s1.end, b, true);
  ASSERT_TRUE(s2.complete);
  steps = s1.steps;
  steps.insert(steps.end(), s2.steps.begin(), s2.steps.end());
  const PlanWaypoint end = steps.back().waypoints.back();
  const double before = ObjectPathLength(steps, 0.035);
  EXPECT_NEAR(before, 0.008, 1e-9);

  RandomGenerator rng(3);
  SmoothingOptions options;
  options.length_scale = 0.035;
  EXPECT_EQ(Smooth(&q.sequencer, &rng, options, Now, &steps), 1);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_NEAR(ObjectPathLength(steps, 0.035), std::sqrt(2.0) * 0.004, 1e-9);
  EXPECT_TRUE(steps.back().waypoints.back().X_WO.isApprox(end.X_WO, 1e-12));
  EXPECT_EQ(steps.back().waypoints.back().q, end.q);
  ExpectValid(q.EndingAt(s2.end), steps);
}

TEST(SmoothTest, ZeroAttemptsChangeNothingAndBadOptionsThrow) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration a = q.start;
  a.X_WO = Translated(q.start.X_WO, {0.004, 0.0, 0.0});
  std::vector<PlanStep> steps = q.sequencer.TransferRegrasp(q.start, a, true).steps;
  RandomGenerator rng(1);
  SmoothingOptions options;
  options.attempts = 0;
  EXPECT_EQ(Smooth(&q.sequencer, &rng, options, Now, &steps), 0);
  EXPECT_EQ(steps.size(), 1u);
  options.window = 1;
  EXPECT_THROW(Smooth(&q.sequencer, &rng, options, Now, &steps), InputError);
}

}  // namespace
}  // namespace dexplan
