// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/ipopt_nlp.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <coin/IpSolveStatistics.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "solvers/ipopt_nlp_internal.h"

namespace dexplan {
namespace {

using internal::IpoptBridge;
using internal::MakeIpoptApplication;
using internal::ResidualStatus;
using internal::ToSolverStatus;

// Hock–Schittkowski problem 71: min x0 x3 (x0 + x1 + x2) + x2 subject to x0 x1 x2 x3 ≥ 25,
// |x|² = 40, 1 ≤ x ≤ 5, from (1, 5, 5, 1). Solution x* ≈ (1, 4.743, 3.8211, 1.3794),
// f* ≈ 17.014.
class Hs071 final : public DenseNlp {
 public:
  explicit Hs071(bool exact_hessian) : exact_hessian_(exact_hessian) {}

  int num_variables() const override { return 4; }
  int num_constraints() const override { return 2; }
  bool has_exact_hessian() const override { return exact_hessian_; }

  void Bounds(Eigen::VectorXd* x_lower, Eigen::VectorXd* x_upper, Eigen::VectorXd* g_lower,
              Eigen::VectorXd* g_upper) const override {
    x_lower->setConstant(4, 1.0);
    x_upper->setConstant(4, 5.0);
    *g_lower = Eigen::Vector2d(25.0, 40.0);
    *g_upper = Eigen::Vector2d(2e19, 40.0);
  }
  bool Objective(const Eigen::VectorXd& x, double* f) override {
    *f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    return true;
  }
  bool ObjectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) override {
    gradient->resize(4);
    *gradient << x[3] * (2.0 * x[0] + x[1] + x[2]), x[0] * x[3], x[0] * x[3] + 1.0,
        x[0] * (x[0] + x[1] + x[2]);
    return true;
  }
  bool Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) override {
    *g = Eigen::Vector2d(x.prod(), x.squaredNorm());
    return true;
  }
  bool ConstraintJacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J) override {
    J->resize(2, 4);
    J->row(0) << x[1] * x[2] * x[3], x[0] * x[2] * x[3], x[0] * x[1] * x[3], x[0] * x[1] * x[2];
    J->row(1) = 2.0 * x.transpose();
    return true;
  }
  bool LagrangianHessian(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                         Eigen::MatrixXd* H) override {
    ++hessian_calls;
    Eigen::Matrix4d F = Eigen::Matrix4d::Zero();  // ∇²f
    F(0, 0) = 2.0 * x[3];
    F(1, 0) = F(2, 0) = x[3];
    F(3, 0) = 2.0 * x[0] + x[1] + x[2];
    F(3, 1) = F(3, 2) = x[0];
    Eigen::Matrix4d G = Eigen::Matrix4d::Zero();  // ∇²(x0 x1 x2 x3)
    G(1, 0) = x[2] * x[3];
    G(2, 0) = x[1] * x[3];
    G(2, 1) = x[0] * x[3];
    G(3, 0) = x[1] * x[2];
    G(3, 1) = x[0] * x[2];
    G(3, 2) = x[0] * x[1];
    const Eigen::Matrix4d lower = sigma * F + lambda[0] * G;
    *H = lower + lower.transpose();
    H->diagonal() = sigma * F.diagonal() + 2.0 * lambda[1] * Eigen::Vector4d::Ones();
    return true;
  }
  bool OnIteration(int iteration, double, double, double) override {
    iterations_seen = iteration;
    return iteration < stop_after;
  }

  int stop_after = 1 << 30;
  int iterations_seen = -1;
  int hessian_calls = 0;

 private:
  bool exact_hessian_;
};

const Eigen::Vector4d kHs071Start(1.0, 5.0, 5.0, 1.0);
const Eigen::Vector4d kHs071Solution(1.0, 4.74299963, 3.82114998, 1.37940829);

IpoptOptions Hs071Options(bool exact_hessian) {
  IpoptOptions options;
  options.limited_memory_hessian = !exact_hessian;
  return options;
}

class IpoptBridgeTest : public ::testing::TestWithParam<bool> {};

TEST_P(IpoptBridgeTest, SolvesHs071) {
  const bool exact = GetParam();
  Hs071 nlp(exact);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
      MakeIpoptApplication(Hs071Options(exact), "test");
  Ipopt::SmartPtr<IpoptBridge> bridge = new IpoptBridge(&nlp);
  bridge->set_starting_point(kHs071Start);
  EXPECT_FALSE(bridge->finalized());
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(bridge);
  EXPECT_EQ(ToSolverStatus(status), SolverStatus::kSuccess);
  ASSERT_TRUE(bridge->finalized());
  EXPECT_EQ(bridge->solver_return(), Ipopt::SUCCESS);
  EXPECT_LT((bridge->x() - kHs071Solution).norm(), 1e-6);
  double f = 0.0;
  nlp.Objective(bridge->x(), &f);
  EXPECT_NEAR(f, 17.0140173, 1e-6);
  // Only the exact variant evaluates the Hessian.
  EXPECT_EQ(nlp.hessian_calls > 0, exact);
}

INSTANTIATE_TEST_SUITE_P(ExactAndLimitedMemoryHessian, IpoptBridgeTest,
                         ::testing::Values(true, false));

// From the solution with its multipliers, a warm start stops at once.
TEST(IpoptBridgeTest, WarmStartFromTheLastSolutionTakesFewIterations) {
  Hs071 nlp(true);
  IpoptOptions options;
  options.numeric_options = {{"warm_start_bound_push", 1e-9},
                             {"warm_start_mult_bound_push", 1e-9}};
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = MakeIpoptApplication(options, "test");
  Ipopt::SmartPtr<IpoptBridge> bridge = new IpoptBridge(&nlp);
  bridge->set_starting_point(kHs071Start);
  ASSERT_EQ(app->OptimizeTNLP(bridge), Ipopt::Solve_Succeeded);
  const int cold = app->Statistics()->IterationCount();
  const Eigen::VectorXd solution = bridge->x();
  app->Options()->SetStringValue("warm_start_init_point", "yes");
  app->Options()->SetNumericValue("mu_init", 1e-9);
  bridge->set_starting_point(solution);
  ASSERT_EQ(app->ReOptimizeTNLP(bridge), Ipopt::Solve_Succeeded);
  EXPECT_LT(app->Statistics()->IterationCount(), cold);
  EXPECT_LT((bridge->x() - kHs071Solution).norm(), 1e-6);
}

TEST(IpoptBridgeTest, OnIterationFalseStopsTheSolve) {
  Hs071 nlp(true);
  nlp.stop_after = 2;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = MakeIpoptApplication({}, "test");
  Ipopt::SmartPtr<IpoptBridge> bridge = new IpoptBridge(&nlp);
  bridge->set_starting_point(kHs071Start);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(bridge);
  EXPECT_EQ(status, Ipopt::User_Requested_Stop);
  EXPECT_EQ(nlp.iterations_seen, 2);
  EXPECT_EQ(ToSolverStatus(status), SolverStatus::kMaxIterations);
}

TEST(DenseNlpTest, DefaultStructuresAreDenseRowByRow) {
  Hs071 nlp(true);
  const std::vector<std::pair<int, int>> jacobian = nlp.JacobianStructure();
  ASSERT_EQ(jacobian.size(), 8u);
  EXPECT_EQ(jacobian[0], std::make_pair(0, 0));
  EXPECT_EQ(jacobian[3], std::make_pair(0, 3));
  EXPECT_EQ(jacobian[4], std::make_pair(1, 0));
  const std::vector<std::pair<int, int>> hessian = nlp.HessianStructure();
  ASSERT_EQ(hessian.size(), 10u);
  EXPECT_EQ(hessian[0], std::make_pair(0, 0));
  EXPECT_EQ(hessian[1], std::make_pair(1, 0));
  EXPECT_EQ(hessian[2], std::make_pair(1, 1));
  EXPECT_EQ(hessian[9], std::make_pair(3, 3));
  for (const auto& [row, col] : hessian) EXPECT_GE(row, col);
}

TEST(MakeIpoptApplicationTest, SetsTheOptionsInOrder) {
  IpoptOptions options;
  options.max_iterations = 17;
  options.tolerance = 1e-9;
  options.constraint_violation_tolerance = 2e-9;
  options.acceptable_tolerance = 3e-7;
  options.acceptable_constraint_violation_tolerance = 4e-9;
  options.limited_memory_hessian = true;
  // A later entry overrides an earlier one.
  options.numeric_options = {{"mu_init", 0.5}, {"tol", 5e-9}};
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = MakeIpoptApplication(options, "test");
  const Ipopt::OptionsList& o = *app->Options();
  int integer = 0;
  double number = 0.0;
  std::string text;
  ASSERT_TRUE(o.GetIntegerValue("max_iter", integer, ""));
  EXPECT_EQ(integer, 17);
  ASSERT_TRUE(o.GetIntegerValue("print_level", integer, ""));
  EXPECT_EQ(integer, 0);
  ASSERT_TRUE(o.GetNumericValue("tol", number, ""));
  EXPECT_EQ(number, 5e-9);
  ASSERT_TRUE(o.GetNumericValue("constr_viol_tol", number, ""));
  EXPECT_EQ(number, 2e-9);
  ASSERT_TRUE(o.GetNumericValue("acceptable_tol", number, ""));
  EXPECT_EQ(number, 3e-7);
  ASSERT_TRUE(o.GetNumericValue("acceptable_constr_viol_tol", number, ""));
  EXPECT_EQ(number, 4e-9);
  ASSERT_TRUE(o.GetNumericValue("mu_init", number, ""));
  EXPECT_EQ(number, 0.5);
  ASSERT_TRUE(o.GetStringValue("hessian_approximation", text, ""));
  EXPECT_EQ(text, "limited-memory");
}

TEST(ToSolverStatusTest, MapsEveryIpoptStatus) {
  const std::vector<std::pair<Ipopt::ApplicationReturnStatus, SolverStatus>> expected = {
      {Ipopt::Solve_Succeeded, SolverStatus::kSuccess},
      {Ipopt::Solved_To_Acceptable_Level, SolverStatus::kSuccess},
      {Ipopt::Infeasible_Problem_Detected, SolverStatus::kInfeasible},
      {Ipopt::Search_Direction_Becomes_Too_Small, SolverStatus::kInfeasible},
      {Ipopt::Restoration_Failed, SolverStatus::kInfeasible},
      {Ipopt::Maximum_Iterations_Exceeded, SolverStatus::kMaxIterations},
      {Ipopt::Maximum_CpuTime_Exceeded, SolverStatus::kMaxIterations},
      {Ipopt::User_Requested_Stop, SolverStatus::kMaxIterations},
      {Ipopt::Diverging_Iterates, SolverStatus::kNumericalFailure},
      {Ipopt::Feasible_Point_Found, SolverStatus::kNumericalFailure},
      {Ipopt::Error_In_Step_Computation, SolverStatus::kNumericalFailure},
      {Ipopt::Not_Enough_Degrees_Of_Freedom, SolverStatus::kNumericalFailure},
      {Ipopt::Invalid_Problem_Definition, SolverStatus::kNumericalFailure},
      {Ipopt::Invalid_Option, SolverStatus::kNumericalFailure},
      {Ipopt::Invalid_Number_Detected, SolverStatus::kNumericalFailure},
      {Ipopt::Unrecoverable_Exception, SolverStatus::kNumericalFailure},
      {Ipopt::NonIpopt_Exception_Thrown, SolverStatus::kNumericalFailure},
      {Ipopt::Insufficient_Memory, SolverStatus::kNumericalFailure},
      {Ipopt::Internal_Error, SolverStatus::kNumericalFailure},
  };
  for (const auto& [ipopt, status] : expected) {
    EXPECT_EQ(ToSolverStatus(ipopt), status) << static_cast<int>(ipopt);
  }
}

TEST(ResidualStatusTest, TheResidualDecidesSuccessAndIpoptTheRest) {
  constexpr double kTolerance = 1e-8;
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Non-finite residual: numerical failure whatever Ipopt says.
  EXPECT_EQ(ResidualStatus(Ipopt::Solve_Succeeded, inf, kTolerance),
            SolverStatus::kNumericalFailure);
  EXPECT_EQ(ResidualStatus(Ipopt::Solve_Succeeded, nan, kTolerance),
            SolverStatus::kNumericalFailure);
  // Within the tolerance: success, even if Ipopt stopped.
  EXPECT_EQ(ResidualStatus(Ipopt::Maximum_Iterations_Exceeded, kTolerance, kTolerance),
            SolverStatus::kSuccess);
  EXPECT_EQ(ResidualStatus(Ipopt::Restoration_Failed, 0.0, kTolerance), SolverStatus::kSuccess);
  // Converged to Ipopt's tolerance but not ours: infeasible.
  EXPECT_EQ(ResidualStatus(Ipopt::Solve_Succeeded, 2e-8, kTolerance), SolverStatus::kInfeasible);
  EXPECT_EQ(ResidualStatus(Ipopt::Solved_To_Acceptable_Level, 2e-8, kTolerance),
            SolverStatus::kInfeasible);
  // Otherwise Ipopt's status.
  EXPECT_EQ(ResidualStatus(Ipopt::Search_Direction_Becomes_Too_Small, 1.0, kTolerance),
            SolverStatus::kInfeasible);
  EXPECT_EQ(ResidualStatus(Ipopt::Maximum_Iterations_Exceeded, 1.0, kTolerance),
            SolverStatus::kMaxIterations);
  EXPECT_EQ(ResidualStatus(Ipopt::Error_In_Step_Computation, 1.0, kTolerance),
            SolverStatus::kNumericalFailure);
}

}  // namespace
}  // namespace dexplan
