// SPDX-License-Identifier: BSD-3-Clause
#include "planning/motion_sequences.h"

#include <gtest/gtest.h>

#include "planning/plan_validator.h"
#include "tests/planning/query_fixture.h"

namespace dexplan {
namespace {

using test::QueryFixture;
using test::Translated;

TEST(MotionSequencerTest, ASmallMoveIsOneTransferWithTheSameContacts) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration b = q.start;
  b.X_WO = Translated(q.start.X_WO, {0.004, 0.0, 0.0});
  const MotionSequence s = q.sequencer.TransferRegrasp(q.start, b, /*transfer_first=*/true);
  ASSERT_TRUE(s.complete);
  ASSERT_EQ(s.steps.size(), 1u);
  EXPECT_EQ(s.steps[0].type, PlanStep::Type::kTransfer);
  EXPECT_TRUE(s.end.X_WO.isApprox(b.X_WO, 1e-12));
  EXPECT_TRUE(SameContacts(s.end, q.start));
  EXPECT_TRUE(ValidatePlan(q.EndingAt(s.end), Plan{"t", "dmp", 1, s.steps, {}}).passed);
}

TEST(MotionSequencerTest, RelocateMovesOnlyTheFingersWhoseContactsDiffer) {
  QueryFixture q("sphere_reorientation");
  const ManipulationConfiguration target = q.WithContact(q.start, 1, q.TurnedDirection(1, 0.15));
  ManipulationConfiguration current = q.start;
  std::vector<PlanStep> steps;
  int moves = -1;
  ASSERT_TRUE(q.sequencer.Relocate(&current, target, -1, 10, &steps, &moves));
  EXPECT_EQ(moves, 1);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].type, PlanStep::Type::kRegrasp);
  EXPECT_EQ(steps[0].finger, 1);
  EXPECT_TRUE(SameContact(steps[0].from, *q.start.contacts[1]));
  EXPECT_TRUE(SameContact(steps[0].to, *target.contacts[1]));
  EXPECT_TRUE(SameContacts(current, target));
  EXPECT_TRUE(SameContacts(EndOf(steps[0]), target));
  EXPECT_TRUE(SameContacts(StartOf(steps[0]), q.start));
  const PlanValidationReport report =
      ValidatePlan(q.EndingAt(current), Plan{"t", "dmp", 1, steps, {}});
  EXPECT_TRUE(report.passed) << report.DescribeFailures();

  // Nothing to relocate: no step, true.
  std::vector<PlanStep> none;
  ManipulationConfiguration same = q.start;
  EXPECT_TRUE(q.sequencer.Relocate(&same, q.start, -1, 10, &none, &moves));
  EXPECT_EQ(moves, 0);
  EXPECT_TRUE(none.empty());
}

// A finger the skip predicate rejects is not tried (no regrasp planned for it): the next
// pending finger moves instead, and with every finger rejected nothing moves.
TEST(MotionSequencerTest, RelocateDoesNotTryTheFingersSkipRejects) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration target = q.WithContact(q.start, 0, q.TurnedDirection(0, 0.15));
  target = q.WithContact(target, 1, q.TurnedDirection(1, 0.15));
  std::vector<int> asked;
  auto skip_finger_0 = [&](const ManipulationConfiguration& before, int f) {
    EXPECT_TRUE(SameContacts(before, q.start));
    asked.push_back(f);
    return f == 0;
  };
  ManipulationConfiguration current = q.start;
  std::vector<PlanStep> steps;
  int moves = -1;
  const std::int64_t checks_before = q.checker.counters().collision_checks;
  EXPECT_FALSE(q.sequencer.Relocate(&current, target, 0, 1, &steps, &moves, skip_finger_0));
  EXPECT_EQ(asked, (std::vector<int>{0, 1}));  // finger 0 first, as `first`
  EXPECT_EQ(moves, 1);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].finger, 1);
  EXPECT_TRUE(SameContact(*current.contacts[1], *target.contacts[1]));
  EXPECT_TRUE(SameContact(*current.contacts[0], *q.start.contacts[0]));
  EXPECT_GT(q.checker.counters().collision_checks, checks_before);

  ManipulationConfiguration unmoved = q.start;
  std::vector<PlanStep> none;
  const std::int64_t checks_skipped = q.checker.counters().collision_checks;
  EXPECT_FALSE(q.sequencer.Relocate(&unmoved, target, -1, 10, &none, &moves,
                                    [](const ManipulationConfiguration&, int) { return true; }));
  EXPECT_EQ(moves, 0);
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(SameContacts(unmoved, q.start));
  EXPECT_EQ(q.checker.counters().collision_checks, checks_skipped);  // nothing planned
}

// Releasable() is the regrasp's own first check: where it says a finger cannot let go,
// PlanRegrasp fails with "the other fingers are not force closure", and where it says the
// finger can, PlanRegrasp gets past that check. At the seed tasks' starts every one of the
// four fingers can let go; with one of them already lifted, none of the other three can
// (two point contacts do not hold the object).
TEST(MotionSequencerTest, ReleasableAgreesWithTheRegraspsForceClosureCheck) {
  for (const char* name : {"sphere_reorientation", "box_reorientation", "pencil_inverting"}) {
    SCOPED_TRACE(name);
    QueryFixture q(name);
    ManipulationConfiguration three = q.start;
    const int lifted = three.num_fingers() - 1;
    three.contacts[lifted].reset();
    for (const ManipulationConfiguration* c : {&q.start, &three}) {
      int releasable = 0;
      for (int f = 0; f < c->num_fingers(); ++f) {
        if (!c->grasping(f)) continue;
        const ManipulationConfiguration target = q.WithContact(*c, f, q.TurnedDirection(f, 0.1));
        const RegraspResult r = q.sequencer.PlanRegrasp(*c, f, *target.contacts[f]);
        const bool not_fc = !r.valid && r.message == "the other fingers are not force closure";
        EXPECT_EQ(q.sequencer.Releasable(*c, f), !not_fc) << "finger " << f;
        releasable += q.sequencer.Releasable(*c, f) ? 1 : 0;
      }
      EXPECT_EQ(releasable, c == &q.start ? 4 : 0);
    }
  }
}

TEST(MotionSequencerTest, TimeUpLeavesTheSequenceIncompleteAfterItsTransfer) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration b = q.WithContact(q.start, 2, q.TurnedDirection(2, 0.15));
  b.X_WO = Translated(q.start.X_WO, {0.0, 0.004, 0.0});
  q.time_up = true;
  const MotionSequence s = q.sequencer.TransferRegraspEitherOrder(q.start, b);
  EXPECT_FALSE(s.complete);
  ASSERT_EQ(s.steps.size(), 1u);  // the transfer; the relocation polls the clock first
  EXPECT_EQ(s.steps[0].type, PlanStep::Type::kTransfer);
  EXPECT_TRUE(s.end.X_WO.isApprox(b.X_WO, 1e-12));
  EXPECT_TRUE(SameContacts(s.end, q.start));

  q.time_up = false;
  const MotionSequence done = q.sequencer.TransferRegraspEitherOrder(q.start, b);
  ASSERT_TRUE(done.complete);
  EXPECT_TRUE(SameContacts(done.end, b));
  EXPECT_EQ(CountRegrasps(done.steps), 1);
}

TEST(MotionSequencerTest, TheSameSeedGivesTheSameRegrasps) {
  QueryFixture a("sphere_reorientation", 7), b("sphere_reorientation", 7);
  const ManipulationConfiguration target = a.WithContact(a.start, 0, a.TurnedDirection(0, -0.2));
  for (int k = 0; k < 3; ++k) {
    const RegraspResult ra = a.sequencer.PlanRegrasp(a.start, 0, *target.contacts[0]);
    const RegraspResult rb = b.sequencer.PlanRegrasp(b.start, 0, *target.contacts[0]);
    ASSERT_EQ(ra.valid, rb.valid);
    EXPECT_EQ(ra.joint_path, rb.joint_path);
  }
}

TEST(StepHelpersTest, ReversedSwapsARegraspsContactsAndReversesTheOrder) {
  QueryFixture q("sphere_reorientation");
  ManipulationConfiguration b = q.WithContact(q.start, 1, q.TurnedDirection(1, 0.15));
  b.X_WO = Translated(q.start.X_WO, {0.003, 0.0, 0.0});
  const MotionSequence s = q.sequencer.TransferRegrasp(q.start, b, true);
  ASSERT_TRUE(s.complete);
  ASSERT_EQ(s.steps.size(), 2u);
  const std::vector<PlanStep> back = Reversed(s.steps);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].type, PlanStep::Type::kRegrasp);
  EXPECT_TRUE(SameContact(back[0].from, s.steps[1].to));
  EXPECT_TRUE(SameContact(back[0].to, s.steps[1].from));
  EXPECT_TRUE(SameContacts(StartOf(back[0]), s.end));
  EXPECT_TRUE(SameContacts(EndOf(back[1]), q.start));
  EXPECT_TRUE(EndOf(back[1]).X_WO.isApprox(q.start.X_WO, 1e-12));
  EXPECT_NEAR(ObjectPathLength(back, 0.035), ObjectPathLength(s.steps, 0.035), 1e-15);
  EXPECT_NEAR(ObjectPathLength(s.steps, 0.035), 0.003, 1e-9);
  // Run backwards from where the forward sequence ended, the steps make a valid plan back
  // to the start.
  Problem there = q.EndingAt(q.start);
  there.X_WO_start = s.end.X_WO;
  there.start_grasp = q.EndingAt(s.end).goal_grasp;
  const PlanValidationReport report = ValidatePlan(there, Plan{"t", "dmp", 1, back, {}});
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
}

}  // namespace
}  // namespace dexplan
