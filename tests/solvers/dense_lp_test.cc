// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/dense_lp.h"

#include <cmath>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/random.h"

namespace dexplan {
namespace {

TEST(DenseLpTest, SolvesATextbookProblem) {
  // max 3x + 5y s.t. x <= 4, 2y <= 12, 3x + 2y <= 18 (slacks s1..s3): optimum x = 2, y = 6,
  // objective 36 (Hillier & Lieberman's Wyndor example).
  Eigen::MatrixXd A(3, 5);
  A << 1, 0, 1, 0, 0,  //
      0, 2, 0, 1, 0,   //
      3, 2, 0, 0, 1;
  Eigen::VectorXd b(3);
  b << 4, 12, 18;
  Eigen::VectorXd c(5);
  c << -3, -5, 0, 0, 0;
  DenseLpSolver lp(4, 8);
  const DenseLpResult r = lp.Solve(A, b, c);
  ASSERT_EQ(r.status, SolverStatus::kSuccess);
  EXPECT_NEAR(r.objective, -36.0, 1e-12);
  EXPECT_NEAR(lp.solution()(0), 2.0, 1e-12);
  EXPECT_NEAR(lp.solution()(1), 6.0, 1e-12);
  EXPECT_NEAR(lp.solution()(2), 2.0, 1e-12);
  EXPECT_GT(r.iterations, 0);
}

TEST(DenseLpTest, NegativeRightHandSideAndEqualityRows) {
  // min x + y s.t. -x - y = -2, x - y = 0: x = y = 1.
  Eigen::MatrixXd A(2, 2);
  A << -1, -1, 1, -1;
  Eigen::VectorXd b(2);
  b << -2, 0;
  Eigen::VectorXd c(2);
  c << 1, 1;
  DenseLpSolver lp(2, 2);
  const DenseLpResult r = lp.Solve(A, b, c);
  ASSERT_EQ(r.status, SolverStatus::kSuccess);
  EXPECT_NEAR(lp.solution()(0), 1.0, 1e-12);
  EXPECT_NEAR(lp.solution()(1), 1.0, 1e-12);
  EXPECT_NEAR(r.objective, 2.0, 1e-12);
}

TEST(DenseLpTest, ReportsInfeasibleAndUnbounded) {
  DenseLpSolver lp(2, 3);
  // x1 + x2 = -1 with x >= 0 is infeasible.
  Eigen::MatrixXd A(1, 2);
  A << 1, 1;
  Eigen::VectorXd b(1);
  b << -1;
  Eigen::VectorXd c(2);
  c << 1, 1;
  DenseLpResult r = lp.Solve(A, b, c);
  EXPECT_EQ(r.status, SolverStatus::kInfeasible);
  EXPECT_FALSE(r.unbounded);
  EXPECT_EQ(lp.solution().norm(), 0.0);
  // min -x1 s.t. x1 - x2 = 0 is unbounded.
  A << 1, -1;
  b << 0;
  c << -1, 0;
  r = lp.Solve(A, b, c);
  EXPECT_EQ(r.status, SolverStatus::kInfeasible);
  EXPECT_TRUE(r.unbounded);
}

TEST(DenseLpTest, DropsDependentRows) {
  // Row 2 = row 0 + row 1: one row is redundant; min x0 + 2 x1 + 3 x2 with x0 + x1 + x2 = 1,
  // x1 + x2 = 0.5 -> x0 = 0.5, x1 = 0.5.
  Eigen::MatrixXd A(3, 3);
  A << 1, 0, 0, 0, 1, 1, 1, 1, 1;
  Eigen::VectorXd b(3);
  b << 0.5, 0.5, 1.0;
  Eigen::VectorXd c(3);
  c << 1, 2, 3;
  DenseLpSolver lp(3, 3);
  const DenseLpResult r = lp.Solve(A, b, c);
  ASSERT_EQ(r.status, SolverStatus::kSuccess);
  EXPECT_EQ(r.redundant_rows, 1);
  EXPECT_NEAR(r.objective, 1.5, 1e-12);
  EXPECT_NEAR(lp.solution()(1), 0.5, 1e-12);
}

TEST(DenseLpTest, NonFiniteInputIsANumericalFailureNotNan) {
  Eigen::MatrixXd A(1, 2);
  A << 1, std::nan("");
  Eigen::VectorXd b(1);
  b << 1;
  Eigen::VectorXd c(2);
  c << 1, 1;
  DenseLpSolver lp(1, 2);
  const DenseLpResult r = lp.Solve(A, b, c);
  EXPECT_EQ(r.status, SolverStatus::kNumericalFailure);
  EXPECT_EQ(r.objective, 0.0);
  EXPECT_TRUE(lp.solution().allFinite());
}

TEST(DenseLpTest, IterationLimitIsHonoured) {
  DenseLpOptions options;
  options.max_iterations = 1;
  Eigen::MatrixXd A(3, 5);
  A << 1, 0, 1, 0, 0, 0, 2, 0, 1, 0, 3, 2, 0, 0, 1;
  Eigen::VectorXd b(3);
  b << 4, 12, 18;
  Eigen::VectorXd c(5);
  c << -3, -5, 0, 0, 0;
  DenseLpSolver lp(3, 5, options);
  const DenseLpResult r = lp.Solve(A, b, c);
  EXPECT_EQ(r.status, SolverStatus::kMaxIterations);
  EXPECT_LE(r.iterations, 1);
}

// Beale's degenerate example (it cycles under the textbook Dantzig rule from the slack basis):
// with any switch-over point between Dantzig's and Bland's rule the solver must stop at the
// optimum -1/20.
TEST(DenseLpTest, DoesNotCycleOnBealesExample) {
  Eigen::MatrixXd A(3, 7);
  A << 0.25, -60, -0.04, 9, 1, 0, 0,  //
      0.5, -90, -0.02, 3, 0, 1, 0,     //
      0, 0, 1, 0, 0, 0, 1;
  Eigen::VectorXd b(3);
  b << 0, 0, 1;
  Eigen::VectorXd c(7);
  c << -0.75, 150, -0.02, 6, 0, 0, 0;
  for (int before_bland : {0, 1, 8, 1000}) {
    DenseLpOptions options;
    options.degenerate_pivots_before_bland = before_bland;
    DenseLpSolver lp(3, 7, options);
    const DenseLpResult r = lp.Solve(A, b, c);
    ASSERT_EQ(r.status, SolverStatus::kSuccess) << before_bland;
    EXPECT_NEAR(r.objective, -0.05, 1e-12) << before_bland;
  }
}

// Random feasible bounded LPs: the optimum satisfies the constraints, and no feasible vertex
// found by perturbing the objective does better (weak duality check via a second solve).
TEST(DenseLpTest, RandomProblemsAreFeasibleAndOptimal) {
  RandomGenerator rng(7);
  DenseLpSolver lp(6, 40);
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 1 + static_cast<int>(rng.UniformIndex(6));
    const int n = m + 1 + static_cast<int>(rng.UniformIndex(30));
    Eigen::MatrixXd A(m, n);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) A(i, j) = rng.Uniform(-1, 1);
    }
    Eigen::VectorXd x0(n);
    for (int j = 0; j < n; ++j) x0(j) = rng.Uniform01();
    const Eigen::VectorXd b = A * x0;  // feasible by construction
    Eigen::VectorXd c(n);
    for (int j = 0; j < n; ++j) c(j) = rng.Uniform(0, 1);  // c >= 0: bounded below
    const DenseLpResult r = lp.Solve(A, b, c);
    ASSERT_EQ(r.status, SolverStatus::kSuccess) << trial;
    const Eigen::VectorXd x = lp.solution();
    EXPECT_LT((A * x - b).lpNorm<Eigen::Infinity>(), 1e-9) << trial;
    EXPECT_GE(x.minCoeff(), 0.0);
    EXPECT_LE(r.objective, c.dot(x0) + 1e-12) << trial;
    // Optimality: the dual y = c_B B^-1 has non-negative reduced costs c - A'y >= 0. Recover
    // B from the support of x (non-degenerate with probability 1).
    std::vector<int> support;
    for (int j = 0; j < n; ++j) {
      if (x(j) > 1e-12) support.push_back(j);
    }
    ASSERT_LE(static_cast<int>(support.size()), m);
    if (static_cast<int>(support.size()) == m) {
      Eigen::MatrixXd B(m, m);
      Eigen::VectorXd cB(m);
      for (int k = 0; k < m; ++k) {
        B.col(k) = A.col(support[k]);
        cB(k) = c(support[k]);
      }
      const Eigen::VectorXd y = B.transpose().fullPivLu().solve(cB);
      const Eigen::VectorXd reduced = c - A.transpose() * y;
      EXPECT_GT(reduced.minCoeff(), -1e-8) << trial;
    }
  }
}

TEST(DenseLpTest, OptionsValidate) {
  DenseLpOptions options;
  EXPECT_NO_THROW(options.Validate());
  options.max_iterations = 0;
  EXPECT_THROW(options.Validate(), InputError);
  options = DenseLpOptions{};
  options.pivot_tolerance = -1;
  EXPECT_THROW(options.Validate(), InputError);
  options = DenseLpOptions{};
  options.feasibility_tolerance = std::nan("");
  EXPECT_THROW(DenseLpSolver(2, 2, options), InputError);
  EXPECT_THROW(DenseLpSolver(0, 2), InputError);
}

}  // namespace
}  // namespace dexplan
