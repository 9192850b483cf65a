// SPDX-License-Identifier: BSD-3-Clause
#include "planning/local_paths.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/problem.h"
#include "core/random.h"
#include "core/se3.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::kDeg;

class SphereLocalPathTest : public ::testing::Test {
 protected:
  SphereLocalPathTest()
      : problem_(test::SeedProblem("sphere_reorientation")),
        checker_(problem_.hand, problem_.object),
        paths_(problem_.object),
        planner_(&checker_, &paths_),
        start_(MakeConfiguration(problem_.hand, problem_.X_WO_start, problem_.start_grasp)) {
    EXPECT_TRUE(checker_.Check(&start_).valid());
  }

  // `start_` with the object translated by `offset` and every contact moved so that the
  // fingertips stay on the same world points (radially re-cast on the sphere).
  ManipulationConfiguration Moved(const Eigen::Vector3d& offset, double angle_about_z = 0) {
    ManipulationConfiguration c = start_;
    c.X_WO.translation() += offset;
    c.X_WO.linear() = Eigen::AngleAxisd(angle_about_z, Eigen::Vector3d::UnitZ()) *
                      c.X_WO.linear();
    for (int f : c.GraspingFingers()) {
      const Eigen::Vector3d p_W = start_.X_WO * start_.contacts[f]->p_OS;
      const Eigen::Vector3d u_O = c.X_WO.inverse() * p_W;
      c.contacts[f] = problem_.object.RadialRayCast(u_O);
    }
    return c;
  }

  Problem problem_;
  ValidityChecker checker_;
  SurfacePathFactory paths_;
  LocalPlanner planner_;
  ManipulationConfiguration start_;
};

TEST_F(SphereLocalPathTest, ShortGs4PathIsValidAndDense) {
  ManipulationConfiguration end = Moved({0.004, 0.0, 0.005}, 10 * kDeg);
  ASSERT_TRUE(checker_.Check(&end).valid());
  const LocalPathResult r = planner_.CheckLinearPath(start_, end);
  ASSERT_TRUE(r.valid) << r.reason.Describe(problem_.hand) << " at s = " << r.invalid_s;
  // 10 degrees at 2 degrees per step needs at least 5 pieces; the contacts slide too.
  EXPECT_GE(r.configurations.size(), 6u);
  EXPECT_GT(r.spent.ik_solves, 0);
  EXPECT_EQ(r.spent.fc_tests, static_cast<std::int64_t>(r.configurations.size()) - 2);
  // Every checked configuration has its fingertips on its contacts, and consecutive ones
  // are within the resolution.
  for (std::size_t i = 0; i < r.configurations.size(); ++i) {
    const ManipulationConfiguration& c = r.configurations[i];
    for (int f : c.GraspingFingers()) {
      EXPECT_LT((FingertipPosition(problem_.hand, f, c.q[f]) - c.X_WO * c.contacts[f]->p_OS)
                    .norm(),
                1e-6);
      if (i > 0) {
        const ManipulationConfiguration& p = r.configurations[i - 1];
        EXPECT_LE((c.X_WO * c.contacts[f]->p_OS - p.X_WO * p.contacts[f]->p_OS).norm(),
                  planner_.options().resolution.fingertip_step + 1e-9);
      }
    }
  }
}

TEST_F(SphereLocalPathTest, PathLeavingTheReachIsRejectedWhereReachIsLost) {
  // Raise the object: find by bisection the height at which some finger loses its contact
  // (the fingers are nearly stretched there), then ask for a path to 1.6 times that height.
  double reachable = 0.0, unreachable = 0.06;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (reachable + unreachable);
    ManipulationConfiguration c = start_;
    c.X_WO.translation().z() += mid;
    (checker_.Check(&c).valid() ? reachable : unreachable) = mid;
  }
  ASSERT_GT(reachable, 0.003);
  ASSERT_LT(reachable, 0.05);
  ManipulationConfiguration end = start_;
  end.X_WO.translation().z() += 1.6 * reachable;
  const LocalPathResult r = planner_.CheckLinearPath(start_, end);
  ASSERT_FALSE(r.valid);
  EXPECT_EQ(r.reason.failure, ValidityFailure::kIk) << r.reason.Describe(problem_.hand);
  // It failed beyond the last reachable height, and within one resolution step of where
  // reach is lost... or further along, never before.
  EXPECT_GT(r.invalid_s * 1.6 * reachable, reachable - 1e-9);
  EXPECT_TRUE(r.configurations.empty());
}

TEST_F(SphereLocalPathTest, TransferKeepsContactsFixedInTheObjectFrame) {
  Eigen::Isometry3d X_end = start_.X_WO;
  X_end.translation() += Eigen::Vector3d(0.003, -0.002, 0.004);
  X_end.linear() = Eigen::AngleAxisd(4 * kDeg, Eigen::Vector3d::UnitY()) * X_end.linear();
  const LocalPathResult r = planner_.CheckTransfer(start_, X_end);
  ASSERT_TRUE(r.valid) << r.reason.Describe(problem_.hand) << " at s = " << r.invalid_s;
  EXPECT_EQ(r.spent.fc_tests, 1);  // the grasp does not change
  EXPECT_TRUE(r.configurations.back().X_WO.isApprox(X_end, 1e-12));
  for (const ManipulationConfiguration& c : r.configurations) {
    for (int f : c.GraspingFingers()) {
      EXPECT_EQ(c.contacts[f]->p_OS, start_.contacts[f]->p_OS);
    }
  }
}

TEST_F(SphereLocalPathTest, ASingleDescentTransferPassesOnlyWhereTheFullIkPasses) {
  // Transfers from the start to random poses up to 3 cm and 90 degrees away, checked with
  // each IkEffort (LocalPlannerOptions::transfer_ik) on its own checker. The single descent
  // is the full IK's first attempt: a transfer it passes, the full IK passes with the same
  // joints at every step; the full IK's restarts may pass more. Both checkers stop the IK
  // at the acceptance tolerance: with the defaults a first attempt that ends between the
  // two (1e-9 and 1e-6) is accepted by the descent while the full IK restarts and may return
  // other joints.
  ValidityOptions exact;
  exact.ik.tolerance = exact.ik_tolerance;
  ValidityChecker single_checker(problem_.hand, problem_.object, exact);
  ValidityChecker full_checker(problem_.hand, problem_.object, exact);
  LocalPlanner single(&single_checker, &paths_);
  LocalPlannerOptions full_options;
  full_options.transfer_ik = IkEffort::kFull;
  LocalPlanner full(&full_checker, &paths_, full_options);
  ASSERT_EQ(single.options().transfer_ik, IkEffort::kSingleDescent);  // the default
  RandomGenerator rng(7);
  int single_valid = 0;
  int full_valid = 0;
  constexpr int kTransfers = 200;
  for (int i = 0; i < kTransfers; ++i) {
    const Eigen::Isometry3d X_end = RandomPoseNear(start_.X_WO, 0.03, 90 * kDeg, &rng);
    const LocalPathResult a = single.CheckTransfer(start_, X_end);
    const LocalPathResult b = full.CheckTransfer(start_, X_end);
    single_valid += a.valid;
    full_valid += b.valid;
    if (!a.valid) continue;
    ASSERT_TRUE(b.valid) << "transfer " << i;
    ASSERT_EQ(a.configurations.size(), b.configurations.size());
    for (std::size_t k = 0; k < a.configurations.size(); ++k) {
      for (int f : start_.GraspingFingers()) {
        EXPECT_LT((a.configurations[k].q[f] - b.configurations[k].q[f]).norm(), 1e-9)
            << "transfer " << i << ", step " << k << ", finger " << f;
      }
    }
  }
  // The sample holds both outcomes. The restarts' extra passes are rare and depend on the
  // compiler's floating point, so only the inequality is asserted.
  EXPECT_GT(single_valid, kTransfers / 10);
  EXPECT_LT(full_valid, kTransfers);
  EXPECT_GE(full_valid, single_valid);
}

TEST_F(SphereLocalPathTest, TransferIntoThePalmIsRejected) {
  Eigen::Isometry3d X_end = start_.X_WO;
  X_end.translation().z() = 0.02;  // the ball's bottom 1.5 cm below the palm top
  const LocalPathResult r = planner_.CheckTransfer(start_, X_end);
  ASSERT_FALSE(r.valid);
  // The fingers cannot follow that far down (or the ball meets the palm): either is a reason.
  EXPECT_TRUE(r.reason.failure == ValidityFailure::kIk ||
              r.reason.failure == ValidityFailure::kCollision)
      << r.reason.Describe(problem_.hand);
}

TEST(TransferThroughThePalmTest, FingerDrivenIntoThePalmIsRejectedWithThatReason) {
  // The seed hand's fingers stand on top of the palm, where no transfer of an object held
  // above the palm can push a link into it. Mount the east finger beside the palm instead
  // (base at x = 8 cm, 2 cm below the palm top, next to its edge at x = 7 cm): flexing it
  // inwards by more than about 10 degrees swings its proximal link into the palm's edge.
  Problem problem = test::SeedProblem("sphere_reorientation");
  std::vector<FingerModel> fingers = problem.hand.fingers();
  const int east = problem.hand.FindFinger("east");
  fingers[east].X_HB.translation() = Eigen::Vector3d(0.08, 0, -0.02);
  problem.hand = HandModel("side_mounted_east", problem.hand.X_WH(), problem.hand.palm(),
                           fingers, "test");
  ValidityChecker checker(problem.hand, problem.object);
  SurfacePathFactory paths(problem.object);
  LocalPlanner planner(&checker, &paths);
  // The ball 1.5 cm towards east, so that the east finger reaches it nearly upright.
  ManipulationConfiguration start =
      MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
  start.X_WO.translation().x() += 0.015;
  const ValidityReport at_start = checker.Check(&start);
  ASSERT_TRUE(at_start.valid()) << at_start.Describe(problem.hand);
  // Carry the ball 1 cm back west: the east finger has to lean in further and hits the palm.
  Eigen::Isometry3d X_end = start.X_WO;
  X_end.translation().x() -= 0.01;
  const LocalPathResult r = planner.CheckTransfer(start, X_end);
  ASSERT_FALSE(r.valid);
  ASSERT_EQ(r.reason.failure, ValidityFailure::kCollision) << r.reason.Describe(problem.hand);
  EXPECT_EQ(r.reason.Describe(problem.hand), "collision: east link 1 / palm");
  EXPECT_GT(r.invalid_s, 0.0);
}

TEST_F(SphereLocalPathTest, RegraspAroundTheObjectStaysOutsideIt) {
  // East relocates 40 degrees around the ball towards north, at the same latitude. The
  // straight joint-space motion between the lifted points would sweep the fingertip
  // capsule through the ball, so RRT-Connect has to go around.
  const int east = problem_.hand.FindFinger("east");
  const std::optional<SurfacePoint> target = problem_.object.RadialRayCast(
      Eigen::Vector3d(0.9397 * std::cos(40 * kDeg), 0.9397 * std::sin(40 * kDeg), -0.342));
  ASSERT_TRUE(target.has_value());
  const RegraspResult r = planner_.PlanRegrasp(start_, east, *target, 11);
  ASSERT_TRUE(r.valid) << r.message;
  EXPECT_GT(r.lift_end, 0);
  EXPECT_GT(r.land_start, r.lift_end);
  EXPECT_EQ(r.end.contacts[east]->face, target->face);
  EXPECT_LT((FingertipPosition(problem_.hand, east, r.joint_path.back()) -
             start_.X_WO * target->p_OS).norm(), 1e-6);
  EXPECT_GT(r.spent.collision_checks, 0);

  // Dense re-check, 8 times finer than the planner's joint resolution: the fingertip never
  // enters the ball, and between lift-off and landing the whole free finger (its tip
  // included) keeps clear of the ball, the palm and the other fingers.
  ManipulationConfiguration held = start_;
  held.contacts[east].reset();
  CollisionWorld& world = checker_.collision_world();
  checker_.PlaceInWorld(held);
  FingerData data;
  const double step = planner_.options().finger_motion.resolution / 8;
  for (std::size_t i = 0; i + 1 < r.joint_path.size(); ++i) {
    const FingerJointVector& qa = r.joint_path[i];
    const FingerJointVector& qb = r.joint_path[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((qb - qa).cwiseAbs().maxCoeff() / step)));
    for (int k = 0; k <= n; ++k) {
      const FingerJointVector q = qa + (qb - qa) * (static_cast<double>(k) / n);
      UpdateFingerKinematics(problem_.hand, east, q, &data);
      const Eigen::Vector3d p_O = start_.X_WO.inverse() * data.p_WT;
      const std::optional<SurfacePoint> surface = problem_.object.RadialRayCast(p_O);
      ASSERT_TRUE(surface.has_value());
      EXPECT_GE(p_O.norm(), surface->p_OS.norm() - 1e-9) << "segment " << i;
      const bool middle = static_cast<int>(i) >= r.lift_end && static_cast<int>(i) < r.land_start;
      world.SetFinger(east, data, /*grasping=*/!middle);
      EXPECT_FALSE(world.CheckFinger(east).in_collision) << "segment " << i << " step " << k;
    }
  }
}

// PlanRegrasp reuses the lift-off of a recent regrasp of the same finger from the same
// configuration; the results must be those of a planner that computes everything afresh.
TEST_F(SphereLocalPathTest, RegraspsThatReuseALiftOffEqualFreshOnes) {
  const int east = problem_.hand.FindFinger("east");
  const int north = problem_.hand.FindFinger("north");
  std::vector<SurfacePoint> targets;
  for (double degrees : {20.0, 40.0, -25.0}) {
    const std::optional<SurfacePoint> t = problem_.object.RadialRayCast(Eigen::Vector3d(
        0.9397 * std::cos(degrees * kDeg), 0.9397 * std::sin(degrees * kDeg), -0.342));
    ASSERT_TRUE(t.has_value());
    targets.push_back(*t);
  }
  // The same finger of one configuration towards three contacts, another finger, and a
  // configuration whose object is 1 nm away, with the same joints and contacts (which must
  // not reuse anything: its fingertip lines start 1 nm away).
  ManipulationConfiguration nudged = start_;
  nudged.X_WO.translation().x() += 1e-9;
  struct Query {
    const ManipulationConfiguration* from;
    int finger;
    SurfacePoint to;
  };
  const std::vector<Query> queries = {{&start_, east, targets[0]}, {&start_, east, targets[1]},
                                      {&start_, north, targets[0]}, {&start_, east, targets[2]},
                                      {&nudged, east, targets[1]}, {&start_, east, targets[1]}};
  int valid = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Query& q = queries[i];
    const RegraspResult reused = planner_.PlanRegrasp(*q.from, q.finger, q.to, 5 + i);
    ValidityChecker checker(problem_.hand, problem_.object);
    LocalPlanner fresh_planner(&checker, &paths_);
    const RegraspResult fresh = fresh_planner.PlanRegrasp(*q.from, q.finger, q.to, 5 + i);
    EXPECT_EQ(reused.valid, fresh.valid) << "query " << i;
    EXPECT_EQ(reused.message, fresh.message) << "query " << i;
    EXPECT_EQ(reused.lift_end, fresh.lift_end) << "query " << i;
    EXPECT_EQ(reused.land_start, fresh.land_start) << "query " << i;
    ASSERT_EQ(reused.joint_path.size(), fresh.joint_path.size()) << "query " << i;
    for (std::size_t k = 0; k < fresh.joint_path.size(); ++k) {
      EXPECT_EQ(reused.joint_path[k], fresh.joint_path[k]) << "query " << i << ", waypoint " << k;
    }
    valid += reused.valid;
  }
  EXPECT_GE(valid, 4);  // the comparison is of real regrasps, not of failures
}

TEST_F(SphereLocalPathTest, RegraspNeedsTheOtherFingersToHold) {
  // With north and south free, east and west alone are not force closure: west cannot move.
  ManipulationConfiguration two = start_;
  for (const char* name : {"north", "south"}) {
    const int f = problem_.hand.FindFinger(name);
    two.contacts[f].reset();
    two.q[f] = Eigen::Vector3d(0, -0.5, 0);
  }
  const int west = problem_.hand.FindFinger("west");
  const RegraspResult r = planner_.PlanRegrasp(two, west, *start_.contacts[west], 1);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.reason.failure, ValidityFailure::kForceClosure);
  EXPECT_EQ(r.message, "the other fingers are not force closure");
}

TEST(LocalPlannerOptionsTest, RejectsNonsense) {
  LocalPlannerOptions options;
  EXPECT_NO_THROW(options.Validate("lp"));
  options.resolution.rotation_step = 0;
  EXPECT_THROW(options.Validate("lp"), InputError);
  options = {};
  options.lift_height = -0.01;
  EXPECT_THROW(options.Validate("lp"), InputError);
}

}  // namespace
}  // namespace dexplan
