// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/finger_ik.h"

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/micro/allegro_index_hand.h"
#include "core/errors.h"
#include "core/random.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::RedundantHand;
using test::FourFingerHand;
using test::RandomInLimits;
using test::InputErrorMessage;

using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(FingerIkOptionsTest, DefaultsAreValid) { EXPECT_NO_THROW(FingerIkOptions{}.Validate()); }

TEST(FingerIkOptionsTest, ValidateNamesTheBadField) {
  FingerIkOptions options;
  options.tolerance = 0.0;
  EXPECT_THAT(InputErrorMessage([&] { options.Validate(); }), HasSubstr("tolerance"));
  options = {};
  options.max_iterations = 0;
  EXPECT_THAT(InputErrorMessage([&] { options.Validate(); }), HasSubstr("max_iterations"));
  options = {};
  options.max_restarts = -1;
  EXPECT_THAT(InputErrorMessage([&] { options.Validate(); }), HasSubstr("max_restarts"));
  options = {};
  options.max_damping = options.initial_damping / 2;
  EXPECT_THAT(InputErrorMessage([&] { options.Validate(); }), HasSubstr("max_damping"));
  options = {};
  options.initial_damping = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(InputErrorMessage([&] { options.Validate(); }), HasSubstr("initial_damping"));
  const HandModel hand = FourFingerHand();
  options = {};
  options.tolerance = -1.0;
  EXPECT_THROW(FastFingerIk(hand, 0, options), InputError);
}

// Cold solves from mid-range on FK images of random in-limit configurations of every
// finger of the seed hand: the target of BM_IkCold (>= 99.5 %) is asserted here too.
TEST(FastFingerIkTest, ColdSolvesReachFkImagesOfRandomConfigurations) {
  const HandModel hand = FourFingerHand();
  FingerIkOptions options;
  RandomGenerator rng(4001);
  int successes = 0, total = 0;
  for (int finger = 0; finger < hand.num_fingers(); ++finger) {
    FastFingerIk ik(hand, finger, options);
    const FingerJointVector q_mid = hand.MidConfiguration(finger);
    for (int i = 0; i < 500; ++i) {
      const FingerJointVector q_true = RandomInLimits(hand, finger, &rng);
      const Eigen::Vector3d p_WT = FingertipPosition(hand, finger, q_true);
      const FingerIkResult result = ik.Solve(p_WT, q_mid);
      ++total;
      ASSERT_TRUE(hand.WithinLimits(finger, result.q)) << "finger " << finger << " i " << i;
      EXPECT_NEAR(result.residual, (FingertipPosition(hand, finger, result.q) - p_WT).norm(),
                  1e-15);
      if (result.status == SolverStatus::kSuccess) {
        ++successes;
        EXPECT_LE(result.residual, options.tolerance);
      }
    }
  }
  EXPECT_GE(static_cast<double>(successes) / total, 0.995) << successes << " / " << total;
}

// The seed finger has one in-limit solution per reachable target (distal >= 0 deg
// fixes the elbow, abduction in +-30 deg the plane), so a successful solve recovers q_true.
TEST(FastFingerIkTest, RecoversTheUniqueInLimitSolution) {
  const HandModel hand = FourFingerHand();
  FastFingerIk ik(hand, 1);
  RandomGenerator rng(4002);
  for (int i = 0; i < 200; ++i) {
    const FingerJointVector q_true = RandomInLimits(hand, 1, &rng);
    if (q_true[2] < 5 * kDeg) continue;  // near-straight finger: ill-conditioned
    const FingerIkResult result = ik.Solve(FingertipPosition(hand, 1, q_true),
                                           hand.MidConfiguration(1));
    ASSERT_EQ(result.status, SolverStatus::kSuccess) << i;
    EXPECT_LT((result.q - q_true).norm(), 1e-5) << i;
  }
}

// Warm-started steps along a path (target moved <= 1 mm) converge in a few Newton steps
// and stay on the branch of the previous solution.
TEST(FastFingerIkTest, WarmStartedStepsConvergeInFewIterations) {
  const HandModel hand = FourFingerHand();
  FastFingerIk ik(hand, 0);
  RandomGenerator rng(4003);
  FingerJointVector q = hand.MidConfiguration(0);
  FingerJointVector q_path = q;
  int max_iterations = 0;
  for (int step = 0; step < 300; ++step) {
    FingerJointVector dq(3);
    for (int k = 0; k < 3; ++k) dq[k] = rng.Uniform(-0.01, 0.01);
    const FingerJointVector margin = FingerJointVector::Constant(3, 0.1);
    FingerJointVector q_next = (q_path + dq)
                                   .cwiseMax(hand.LowerLimits(0) + margin)
                                   .cwiseMin(hand.UpperLimits(0) - margin);
    const Eigen::Vector3d p_prev = FingertipPosition(hand, 0, q_path);
    Eigen::Vector3d p_next = FingertipPosition(hand, 0, q_next);
    while ((p_next - p_prev).norm() > 1e-3) {  // halve the joint step until the tip moves <= 1 mm
      q_next = 0.5 * (q_next + q_path);
      p_next = FingertipPosition(hand, 0, q_next);
    }
    q_path = q_next;
    const FingerIkResult result = ik.Solve(p_next, q);
    ASSERT_EQ(result.status, SolverStatus::kSuccess) << step;
    EXPECT_EQ(result.attempts, 1);
    EXPECT_LT((result.q - q_path).norm(), 1e-6) << step;
    max_iterations = std::max(max_iterations, result.iterations);
    q = result.q;
  }
  EXPECT_LE(max_iterations, 5);
}

// Straight up from the first joint at 20 cm: the closest reachable point is the fully
// stretched finger (q = 0, in limits: distal at its lower limit), 10.5 cm above the base,
// so the closest residual is 9.5 cm.
TEST(FastFingerIkTest, TargetOutOfReachIsInfeasibleWithTheClosestResidual) {
  const HandModel hand = FourFingerHand();
  const int finger = 3;
  const Eigen::Vector3d p_WB = (hand.X_WH() * hand.finger(finger).X_HB).translation();
  const Eigen::Vector3d p_WT_target = p_WB + Eigen::Vector3d(0, 0, 0.2);
  FingerIkOptions options;
  options.quick_out_of_reach = false;
  FastFingerIk ik(hand, finger, options);
  const FingerIkResult result = ik.Solve(p_WT_target, hand.MidConfiguration(finger));
  EXPECT_EQ(result.status, SolverStatus::kInfeasible);
  EXPECT_NEAR(result.residual, 0.095, 1e-6);
  EXPECT_LT(result.q.norm(), 1e-2);
  EXPECT_TRUE(hand.WithinLimits(finger, result.q));
}

// The quick answer for a target beyond reach: infeasible at once (no attempt), with a
// residual that bounds the closest one from below and the reference configuration. The
// full search agrees that it is out of reach and finds a residual at least as large.
TEST(FastFingerIkTest, QuickOutOfReachIsALowerBoundOfTheClosestResidual) {
  const HandModel hand = FourFingerHand();
  RandomGenerator rng(7);
  FingerIkOptions full_options;
  full_options.quick_out_of_reach = false;
  int quick_answers = 0;
  for (int finger = 0; finger < hand.num_fingers(); ++finger) {
    FastFingerIk quick(hand, finger);
    FastFingerIk full(hand, finger, full_options);
    const Eigen::Vector3d p_WB = (hand.X_WH() * hand.finger(finger).X_HB).translation();
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d target = p_WB + rng.UnitVector() * rng.Uniform(0.13, 0.3);
      const FingerIkResult a = quick.Solve(target, hand.MidConfiguration(finger));
      const FingerIkResult b = full.Solve(target, hand.MidConfiguration(finger));
      EXPECT_NE(b.status, SolverStatus::kSuccess);
      EXPECT_NE(a.status, SolverStatus::kSuccess);
      EXPECT_LE(a.residual, b.residual + 1e-9);
      if (a.attempts == 0) {
        ++quick_answers;
        EXPECT_GT(a.residual, 0.0);
        EXPECT_TRUE(a.q == hand.MidConfiguration(finger));
      }
    }
  }
  EXPECT_GT(quick_answers, 40);  // most of these targets are beyond the chain's reach
}

// A target in the workspace of the unlimited chain but not of the limited one (behind the
// finger, which would need proximal < -45 deg): the closest residual matches a dense grid
// search over the joint box.
TEST(FastFingerIkTest, TargetBeyondTheLimitsGetsTheGridMinimumResidual) {
  const HandModel hand = FourFingerHand();
  const int finger = 2;  // west: bends towards +x
  const Eigen::Vector3d p_WT_target(-0.11, 0.0, 0.03);
  const FingerJointVector lower = hand.LowerLimits(finger), upper = hand.UpperLimits(finger);
  double grid_min = std::numeric_limits<double>::infinity();
  const int steps = 120;
  for (int a = 0; a <= steps; ++a) {
    for (int b = 0; b <= steps; ++b) {
      for (int c = 0; c <= steps; ++c) {
        const Eigen::Vector3d q(lower[0] + (upper[0] - lower[0]) * a / steps,
                                lower[1] + (upper[1] - lower[1]) * b / steps,
                                lower[2] + (upper[2] - lower[2]) * c / steps);
        grid_min = std::min(grid_min, (FingertipPosition(hand, finger, q) - p_WT_target).norm());
      }
    }
  }
  ASSERT_GT(grid_min, 0.005);  // really out of reach
  FastFingerIk ik(hand, finger);
  const FingerIkResult result = ik.Solve(p_WT_target, hand.MidConfiguration(finger));
  EXPECT_EQ(result.status, SolverStatus::kInfeasible);
  EXPECT_LE(result.residual, grid_min + 1e-9);
  // The grid (1 deg spacing, links <= 10.5 cm) is within 2 mm of the true minimum.
  EXPECT_GE(result.residual, grid_min - 2e-3);
  EXPECT_TRUE(hand.WithinLimits(finger, result.q));
}

TEST(FastFingerIkTest, NonFiniteTargetIsANumericalFailure) {
  const HandModel hand = FourFingerHand();
  FastFingerIk ik(hand, 0);
  const FingerIkResult result =
      ik.Solve(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0.05),
               hand.MidConfiguration(0));
  EXPECT_EQ(result.status, SolverStatus::kNumericalFailure);
  EXPECT_TRUE(hand.WithinLimits(0, result.q));
}

TEST(FastFingerIkTest, RedundantFingerReachesTargetsWithinLimits) {
  const HandModel hand = RedundantHand(2);
  ASSERT_EQ(hand.num_joints(0), 4);
  FastFingerIk ik(hand, 0);
  RandomGenerator rng(4004);
  int successes = 0;
  for (int i = 0; i < 300; ++i) {
    const FingerJointVector q_true = RandomInLimits(hand, 0, &rng);
    const Eigen::Vector3d p_WT = FingertipPosition(hand, 0, q_true);
    const FingerIkResult result = ik.Solve(p_WT, hand.MidConfiguration(0));
    ASSERT_TRUE(hand.WithinLimits(0, result.q));
    if (result.status == SolverStatus::kSuccess) {
      ++successes;
      EXPECT_LE((FingertipPosition(hand, 0, result.q) - p_WT).norm(), 1e-9);
    }
  }
  EXPECT_GE(successes, 297);
}

// With q_ref itself a solution, the redundant solver returns q_ref (zero objective).
TEST(FastFingerIkTest, RedundantFingerKeepsAReferenceThatIsASolution) {
  const HandModel hand = RedundantHand(2);
  FastFingerIk ik(hand, 0);
  RandomGenerator rng(4005);
  const FingerJointVector q_ref = RandomInLimits(hand, 0, &rng);
  const FingerIkResult result = ik.Solve(FingertipPosition(hand, 0, q_ref), q_ref);
  ASSERT_EQ(result.status, SolverStatus::kSuccess);
  EXPECT_LT((result.q - q_ref).norm(), 1e-12);
}

// The 4-joint finger of BM_Ik4Joint (an Allegro-like index finger), cold from mid-range
// on FK images of random in-limit configurations: >= 99 % succeed, every result is within
// limits and reports its true residual, and every success puts the tip on the target.
TEST(FastFingerIkTest, AllegroIndexFingerColdSolvesReachFkImages) {
  const HandModel hand = AllegroIndexHand();
  ASSERT_EQ(hand.num_joints(0), 4);
  FingerIkOptions options;
  FastFingerIk ik(hand, 0, options);
  const FingerJointVector q_mid = hand.MidConfiguration(0);
  RandomGenerator rng(4007);
  int successes = 0;
  const int count = 1000;
  for (int i = 0; i < count; ++i) {
    const FingerJointVector q_true = RandomInLimits(hand, 0, &rng);
    const Eigen::Vector3d p_WT = FingertipPosition(hand, 0, q_true);
    const FingerIkResult result = ik.Solve(p_WT, q_mid);
    ASSERT_TRUE(hand.WithinLimits(0, result.q)) << i << ": " << result.q.transpose();
    const double residual = (FingertipPosition(hand, 0, result.q) - p_WT).norm();
    EXPECT_NEAR(result.residual, residual, 1e-15) << i;
    if (result.status == SolverStatus::kSuccess) {
      ++successes;
      EXPECT_LE(residual, options.tolerance) << i;
    }
  }
  EXPECT_GE(successes, 0.99 * count) << successes << " / " << count;
}

TEST(CombinedFingerIkTest, SolvesWhatTheFastBackendSolvesWithoutFallback) {
  const HandModel hand = FourFingerHand();
  CombinedFingerIk ik(hand, 0);
  RandomGenerator rng(4006);
  for (int i = 0; i < 50; ++i) {
    const FingerJointVector q_true = RandomInLimits(hand, 0, &rng);
    const FingerIkResult result =
        ik.Solve(FingertipPosition(hand, 0, q_true), hand.MidConfiguration(0));
    ASSERT_EQ(result.status, SolverStatus::kSuccess);
    EXPECT_FALSE(result.used_fallback);
  }
}

TEST(CombinedFingerIkTest, UnreachableTargetTriesTheFallbackAndStaysInfeasible) {
  const HandModel hand = FourFingerHand();
  FingerIkOptions options;
  options.fallback_max_residual = std::numeric_limits<double>::infinity();
  CombinedFingerIk ik(hand, 3, options);
  const Eigen::Vector3d p_WB = (hand.X_WH() * hand.finger(3).X_HB).translation();
  const FingerIkResult result =
      ik.Solve(p_WB + Eigen::Vector3d(0, 0, 0.2), hand.MidConfiguration(3));
  EXPECT_EQ(result.status, SolverStatus::kInfeasible);
  EXPECT_TRUE(result.used_fallback);
  EXPECT_NEAR(result.residual, 0.095, 1e-6);
  EXPECT_TRUE(hand.WithinLimits(3, result.q));
}

TEST(CombinedFingerIkTest, FarMissSkipsTheFallback) {
  const HandModel hand = FourFingerHand();
  CombinedFingerIk ik(hand, 3);  // default: fallback only within 0.1 mm of the target
  const Eigen::Vector3d p_WB = (hand.X_WH() * hand.finger(3).X_HB).translation();
  const FingerIkResult result =
      ik.Solve(p_WB + Eigen::Vector3d(0, 0, 0.2), hand.MidConfiguration(3));
  EXPECT_EQ(result.status, SolverStatus::kInfeasible);
  EXPECT_FALSE(result.used_fallback);
  EXPECT_NEAR(result.residual, 0.095, 1e-6);
}

TEST(FingerIkOptionsTest, RejectsNegativeFallbackResidual) {
  FingerIkOptions options;
  options.fallback_max_residual = -1.0;
  EXPECT_THROW(options.Validate(), InputError);
}

}  // namespace
}  // namespace dexplan
