// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/ipopt_finger_ik.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "bench/micro/allegro_index_hand.h"
#include "core/random.h"
#include "solvers/finger_ik.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::RedundantHand;
using test::FourFingerHand;
using test::RandomInLimits;

class FingerIkNlpDerivativesTest : public ::testing::TestWithParam<bool> {};

// Gradient, constraint Jacobian and Lagrangian Hessian against central differences, on the
// seed finger and on a 4-joint finger.
TEST_P(FingerIkNlpDerivativesTest, MatchCentralDifferences) {
  const HandModel hand = GetParam() ? RedundantHand(0) : FourFingerHand();
  const int finger = 0;
  FingerIkNlp nlp(hand, finger);
  const int n = nlp.num_variables();
  RandomGenerator rng(5001);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    nlp.set_q_ref(RandomInLimits(hand, finger, &rng));
    const Eigen::VectorXd q = RandomInLimits(hand, finger, &rng);
    const double sigma = rng.Uniform(0.1, 2.0);
    const Eigen::Vector3d lambda(rng.Normal(), rng.Normal(), rng.Normal());

    Eigen::VectorXd gradient(n);
    nlp.ObjectiveGradient(q, gradient);
    FingerJacobian J;
    nlp.ConstraintJacobian(q, &J);
    Eigen::MatrixXd H(n, n);
    nlp.LagrangianHessian(q, sigma, lambda, H);
    EXPECT_LT((H - H.transpose()).norm(), 1e-15);

    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      EXPECT_NEAR(gradient[k], (nlp.Objective(qp) - nlp.Objective(qm)) / (2 * h), 1e-7);
      const Eigen::Vector3d dg = (nlp.Constraints(qp) - nlp.Constraints(qm)) / (2 * h);
      EXPECT_LT((J.col(k) - dg).norm(), 1e-8) << "column " << k;
      // Column k of the Hessian = d/dq_k of the Lagrangian gradient σ∇f + Jᵀλ.
      Eigen::VectorXd grad_p(n), grad_m(n);
      nlp.ObjectiveGradient(qp, grad_p);
      nlp.ObjectiveGradient(qm, grad_m);
      FingerJacobian Jp, Jm;
      nlp.ConstraintJacobian(qp, &Jp);
      nlp.ConstraintJacobian(qm, &Jm);
      const Eigen::VectorXd lag_p = sigma * grad_p + Jp.transpose() * lambda;
      const Eigen::VectorXd lag_m = sigma * grad_m + Jm.transpose() * lambda;
      const Eigen::VectorXd column = (lag_p - lag_m) / (2 * h);
      EXPECT_LT((H.col(k) - column).norm(), 1e-7) << "column " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SeedAndRedundantFinger, FingerIkNlpDerivativesTest,
                         ::testing::Values(false, true));

TEST(IpoptFingerIkTest, ReachesFkImagesOfRandomConfigurations) {
  const HandModel hand = FourFingerHand();
  IpoptFingerIk ik(hand, 1);
  RandomGenerator rng(5002);
  int successes = 0;
  const int trials = 60;
  for (int i = 0; i < trials; ++i) {
    const FingerJointVector q_true = RandomInLimits(hand, 1, &rng);
    const Eigen::Vector3d p_WT = FingertipPosition(hand, 1, q_true);
    const FingerIkResult result = ik.Solve(p_WT, hand.MidConfiguration(1));
    ASSERT_TRUE(hand.WithinLimits(1, result.q));
    EXPECT_NEAR(result.residual, (FingertipPosition(hand, 1, result.q) - p_WT).norm(), 1e-15);
    if (result.status == SolverStatus::kSuccess) {
      ++successes;
      EXPECT_LE(result.residual, 1e-9);
      EXPECT_GT(result.iterations, 0);
    }
  }
  EXPECT_GE(successes, trials - 1);
}

// Same problem, same solution: on the seed finger the in-limit solution is unique, so both
// backends must return it, to within what their residuals allow at the Jacobian's
// conditioning (|Δq| <= (r_a + r_b) / σ_min to first order; near-straight fingers are
// ill-conditioned).
TEST(IpoptFingerIkTest, AgreesWithTheFastBackend) {
  const HandModel hand = FourFingerHand();
  IpoptFingerIk ipopt(hand, 2);
  FastFingerIk fast(hand, 2);
  FingerIkNlp nlp(hand, 2);
  RandomGenerator rng(5003);
  int compared = 0;
  for (int i = 0; i < 40; ++i) {
    const FingerJointVector q_true = RandomInLimits(hand, 2, &rng);
    const Eigen::Vector3d p_WT = FingertipPosition(hand, 2, q_true);
    const FingerIkResult a = fast.Solve(p_WT, hand.MidConfiguration(2));
    const FingerIkResult b = ipopt.Solve(p_WT, hand.MidConfiguration(2));
    if (a.status != SolverStatus::kSuccess || b.status != SolverStatus::kSuccess) continue;
    ++compared;
    FingerJacobian J;
    nlp.ConstraintJacobian(b.q, &J);
    const Eigen::Matrix3d JtJ = J.transpose() * J;
    const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(JtJ).eigenvalues()[0];
    const double sigma_min = std::sqrt(std::max(lambda_min, 1e-300));
    EXPECT_LT((a.q - b.q).norm(), 2.0 * (a.residual + b.residual) / sigma_min + 1e-9) << i;
    EXPECT_LT((a.q - q_true).norm(), 1e-4) << i;
  }
  EXPECT_GE(compared, 38);
}

// On a redundant finger the Ipopt backend minimises |q − q_ref|² exactly: its objective is
// no larger than the fast backend's (a local approximation), and both are feasible.
TEST(IpoptFingerIkTest, RedundantFingerObjectiveIsNoWorseThanTheFastBackend) {
  const HandModel hand = RedundantHand(0);
  IpoptFingerIk ipopt(hand, 0);
  FastFingerIk fast(hand, 0);
  FingerIkNlp nlp(hand, 0);
  RandomGenerator rng(5004);
  int compared = 0;
  for (int i = 0; i < 30; ++i) {
    const FingerJointVector q_ref = RandomInLimits(hand, 0, &rng);
    const Eigen::Vector3d p_WT = FingertipPosition(hand, 0, RandomInLimits(hand, 0, &rng));
    const FingerIkResult a = fast.Solve(p_WT, q_ref);
    const FingerIkResult b = ipopt.Solve(p_WT, q_ref);
    if (a.status != SolverStatus::kSuccess || b.status != SolverStatus::kSuccess) continue;
    ++compared;
    nlp.set_q_ref(q_ref);
    EXPECT_LE(nlp.Objective(b.q), nlp.Objective(a.q) + 1e-6) << i;
  }
  EXPECT_GE(compared, 25);
}

// The 4-joint finger of BM_Ik4Joint (an Allegro-like index finger), cold from mid-range and
// warm from the configuration the target came from moved 0.05 rad per joint: where both
// backends succeed, the fast backend's solution is as close to q_ref as Ipopt's, which
// minimises |q − q_ref|² to its own tolerance.
TEST(IpoptFingerIkTest, FastBackendReachesIpoptsDistanceOnTheAllegroFinger) {
  const HandModel hand = AllegroIndexHand();
  FastFingerIk fast(hand, 0);
  FingerIkOptions options;
  options.ipopt_warm_start = false;
  IpoptFingerIk ipopt(hand, 0, options);
  const FingerJointVector lower = hand.LowerLimits(0), upper = hand.UpperLimits(0);
  RandomGenerator rng(5006);
  int compared = 0;
  for (int i = 0; i < 200; ++i) {
    const FingerJointVector q_true = RandomInLimits(hand, 0, &rng);
    FingerJointVector q_ref = hand.MidConfiguration(0);
    if (i % 2 == 1) {
      q_ref = q_true;
      for (int k = 0; k < q_ref.size(); ++k) q_ref[k] += rng.Uniform01() < 0.5 ? -0.05 : 0.05;
      q_ref = q_ref.cwiseMax(lower).cwiseMin(upper);
    }
    const Eigen::Vector3d p_WT = FingertipPosition(hand, 0, q_true);
    const FingerIkResult a = fast.Solve(p_WT, q_ref);
    const FingerIkResult b = ipopt.Solve(p_WT, q_ref);
    if (a.status != SolverStatus::kSuccess || b.status != SolverStatus::kSuccess) continue;
    ++compared;
    EXPECT_LE((a.q - q_ref).norm(), (b.q - q_ref).norm() + 1e-5) << i;
  }
  EXPECT_GE(compared, 190);
}

// Stepping along a path (target moved <= 1 mm), the warm-started solves (previous solution
// and multipliers) take fewer Ipopt iterations than cold solves of the same targets from
// mid-range.
TEST(IpoptFingerIkTest, WarmStartNeedsFewerIterations) {
  const HandModel hand = FourFingerHand();
  FingerIkOptions warm_options;
  FingerIkOptions cold_options;
  cold_options.ipopt_warm_start = false;
  IpoptFingerIk warm(hand, 0, warm_options);
  IpoptFingerIk cold(hand, 0, cold_options);
  FingerJointVector q_path = hand.MidConfiguration(0);
  FingerJointVector q_warm = q_path;
  ASSERT_EQ(warm.Solve(FingertipPosition(hand, 0, q_path), q_warm).status,
            SolverStatus::kSuccess);
  int warm_iterations = 0, cold_iterations = 0;
  for (int step = 0; step < 30; ++step) {
    q_path += FingerJointVector::Constant(3, 0.004);  // tip moves well under 1 mm
    const Eigen::Vector3d p_WT = FingertipPosition(hand, 0, q_path);
    const FingerIkResult w = warm.Solve(p_WT, q_warm);
    const FingerIkResult c = cold.Solve(p_WT, hand.MidConfiguration(0));
    ASSERT_EQ(w.status, SolverStatus::kSuccess) << step;
    ASSERT_EQ(c.status, SolverStatus::kSuccess) << step;
    EXPECT_LT((w.q - q_path).norm(), 1e-6);
    EXPECT_LT((c.q - q_path).norm(), 1e-6);
    warm_iterations += w.iterations;
    cold_iterations += c.iterations;
    q_warm = w.q;
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(IpoptFingerIkTest, TargetOutOfReachIsAStatusNotAnException) {
  const HandModel hand = FourFingerHand();
  IpoptFingerIk ik(hand, 3);
  const Eigen::Vector3d p_WB = (hand.X_WH() * hand.finger(3).X_HB).translation();
  FingerIkResult result;
  ASSERT_NO_THROW(result = ik.Solve(p_WB + Eigen::Vector3d(0, 0, 0.2), hand.MidConfiguration(3)));
  EXPECT_NE(result.status, SolverStatus::kSuccess);
  EXPECT_GE(result.residual, 0.095 - 1e-9);  // nothing in reach is closer
  EXPECT_TRUE(hand.WithinLimits(3, result.q));
  // The application is still usable after a failed solve.
  RandomGenerator rng(5005);
  const FingerJointVector q_true = RandomInLimits(hand, 3, &rng);
  EXPECT_EQ(ik.Solve(FingertipPosition(hand, 3, q_true), hand.MidConfiguration(3)).status,
            SolverStatus::kSuccess);
}

}  // namespace
}  // namespace dexplan
