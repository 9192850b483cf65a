// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/ipopt_finger_ik.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include "core/errors.h"

namespace dexplan {

FingerIkNlp::FingerIkNlp(const HandModel& hand, int finger)
    : hand_(&hand), finger_(finger), num_joints_(hand.num_joints(finger)) {
  q_ref_ = hand.MidConfiguration(finger);
}

double FingerIkNlp::Objective(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  return (q - q_ref_).squaredNorm();
}

void FingerIkNlp::ObjectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    Eigen::Ref<Eigen::VectorXd> gradient) const {
  gradient = 2.0 * (q - q_ref_);
}

Eigen::Vector3d FingerIkNlp::Constraints(const Eigen::Ref<const Eigen::VectorXd>& q) {
  UpdateFingerKinematics(*hand_, finger_, q, &data_);
  return data_.p_WT;
}

void FingerIkNlp::ConstraintJacobian(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     FingerJacobian* J) {
  UpdateFingerKinematics(*hand_, finger_, q, &data_);
  FingertipJacobian(data_, J);
}

void FingerIkNlp::LagrangianHessian(const Eigen::Ref<const Eigen::VectorXd>& q, double sigma,
                                    const Eigen::Vector3d& lambda,
                                    Eigen::Ref<Eigen::MatrixXd> H) {
  UpdateFingerKinematics(*hand_, finger_, q, &data_);
  const int n = num_joints_;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d a_j_cross_r = data_.axis_W[j].cross(data_.p_WT - data_.p_WJ[j]);
    for (int i = 0; i <= j; ++i) {
      const double value = lambda.dot(data_.axis_W[i].cross(a_j_cross_r));
      H(i, j) = value;
      H(j, i) = value;
    }
    H(j, j) += 2.0 * sigma;
  }
}

namespace {

using Ipopt::Index;
using Ipopt::Number;

// The TNLP adapter of FingerIkNlp. Multipliers of the last solve are kept for warm starts.
class FingerIkTnlp final : public Ipopt::TNLP {
 public:
  FingerIkTnlp(const HandModel& hand, int finger)
      : nlp_(hand, finger),
        lower_(hand.LowerLimits(finger)),
        upper_(hand.UpperLimits(finger)),
        n_(hand.num_joints(finger)) {
    x0_ = hand.MidConfiguration(finger);
    x_ = x0_;
    z_L_.setZero(n_);
    z_U_.setZero(n_);
    lambda_.setZero();
  }

  void Prepare(const Eigen::Vector3d& target, const FingerJointVector& q_ref) {
    target_ = target;
    nlp_.set_q_ref(q_ref);
    x0_ = q_ref.cwiseMax(lower_).cwiseMin(upper_);
    x_ = x0_;
    solver_return_ = Ipopt::UNASSIGNED;
  }

  const FingerJointVector& x() const { return x_; }
  Ipopt::SolverReturn solver_return() const { return solver_return_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = 3;
    nnz_jac_g = 3 * n_;
    nnz_h_lag = n_ * (n_ + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index k = 0; k < n; ++k) {
      x_l[k] = lower_[k];
      x_u[k] = upper_[k];
    }
    for (Index c = 0; c < m; ++c) g_l[c] = g_u[c] = target_[c];
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                          Number* z_U, Index m, bool init_lambda, Number* lambda) override {
    if (init_x) {
      for (Index k = 0; k < n; ++k) x[k] = x0_[k];
    }
    if (init_z) {
      for (Index k = 0; k < n; ++k) {
        z_L[k] = z_L_[k];
        z_U[k] = z_U_[k];
      }
    }
    if (init_lambda) {
      for (Index c = 0; c < m; ++c) lambda[c] = lambda_[c];
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    obj_value = nlp_.Objective(Eigen::Map<const Eigen::VectorXd>(x, n));
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    nlp_.ObjectiveGradient(Eigen::Map<const Eigen::VectorXd>(x, n),
                           Eigen::Map<Eigen::VectorXd>(grad_f, n));
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    const Eigen::Vector3d p_WT = nlp_.Constraints(Eigen::Map<const Eigen::VectorXd>(x, n));
    for (int c = 0; c < 3; ++c) g[c] = p_WT[c];
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      Index e = 0;
      for (Index c = 0; c < 3; ++c) {
        for (Index k = 0; k < n; ++k, ++e) {
          iRow[e] = c;
          jCol[e] = k;
        }
      }
      return true;
    }
    nlp_.ConstraintJacobian(Eigen::Map<const Eigen::VectorXd>(x, n), &J_);
    Index e = 0;
    for (Index c = 0; c < 3; ++c) {
      for (Index k = 0; k < n; ++k) values[e++] = J_(c, k);
    }
    return true;
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number* lambda,
              bool, Index, Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      Index e = 0;
      for (Index i = 0; i < n; ++i) {
        for (Index j = 0; j <= i; ++j, ++e) {
          iRow[e] = i;
          jCol[e] = j;
        }
      }
      return true;
    }
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxFingerJoints, kMaxFingerJoints>
        H(n, n);
    nlp_.LagrangianHessian(Eigen::Map<const Eigen::VectorXd>(x, n), obj_factor,
                           Eigen::Map<const Eigen::Vector3d>(lambda), H);
    Index e = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j) values[e++] = H(i, j);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                         const Number* z_L, const Number* z_U, Index m, const Number*,
                         const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solver_return_ = status;
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    // Ipopt honours the original bounds on return; clamp anyway against rounding.
    x_ = x_.cwiseMax(lower_).cwiseMin(upper_);
    z_L_ = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    z_U_ = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    for (Index c = 0; c < m; ++c) lambda_[c] = lambda[c];
  }

 private:
  FingerIkNlp nlp_;
  FingerJointVector lower_, upper_;
  int n_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  FingerJointVector x0_, x_, z_L_, z_U_;
  Eigen::Vector3d lambda_;
  FingerJacobian J_;
  Ipopt::SolverReturn solver_return_ = Ipopt::UNASSIGNED;
};

SolverStatus StatusOf(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return SolverStatus::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolverStatus::kMaxIterations;
    default:
      return SolverStatus::kNumericalFailure;
  }
}

}  // namespace

struct IpoptFingerIk::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<FingerIkTnlp> tnlp;
  bool solved_once = false;
  bool last_success = false;
};

IpoptFingerIk::IpoptFingerIk(const HandModel& hand, int finger, const FingerIkOptions& options)
    : FingerIkSolver(hand, finger, options), impl_(std::make_unique<Impl>()) {
  impl_->app = IpoptApplicationFactory();
  impl_->tnlp = new FingerIkTnlp(hand, finger);
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("max_iter", options_.ipopt_max_iterations);
  o.SetNumericValue("tol", 1e-10);
  o.SetNumericValue("constr_viol_tol", 0.1 * options_.tolerance);
  o.SetNumericValue("acceptable_tol", 1e-8);
  o.SetNumericValue("acceptable_constr_viol_tol", 0.1 * options_.tolerance);
  // Warm-start pushes: keep the given point and multipliers nearly as they are.
  o.SetNumericValue("warm_start_bound_push", 1e-9);
  o.SetNumericValue("warm_start_bound_frac", 1e-9);
  o.SetNumericValue("warm_start_slack_bound_push", 1e-9);
  o.SetNumericValue("warm_start_slack_bound_frac", 1e-9);
  o.SetNumericValue("warm_start_mult_bound_push", 1e-9);
  if (impl_->app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("IpoptFingerIk: Ipopt failed to initialise");
  }
}

IpoptFingerIk::~IpoptFingerIk() = default;

FingerIkResult IpoptFingerIk::Solve(const Eigen::Vector3d& p_WT_target,
                                    const FingerJointVector& q_ref) {
  const int n = hand_->num_joints(finger_);
  DEXPLAN_DEMAND(q_ref.size() == n);
  FingerIkResult result;
  if (!p_WT_target.allFinite() || !q_ref.allFinite()) {
    result.q = hand_->MidConfiguration(finger_);
    result.residual = std::numeric_limits<double>::infinity();
    result.status = SolverStatus::kNumericalFailure;
    return result;
  }
  impl_->tnlp->Prepare(p_WT_target, q_ref);
  const bool warm = options_.ipopt_warm_start && impl_->last_success;
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  o.SetNumericValue("mu_init", warm ? 1e-6 : 0.1);
  // ReOptimizeTNLP reuses the adapter and the linear solver's structures; it is only valid
  // after a first OptimizeTNLP on the same TNLP object (DESIGN.md §5).
  const Ipopt::ApplicationReturnStatus status = impl_->solved_once
                                                    ? impl_->app->ReOptimizeTNLP(impl_->tnlp)
                                                    : impl_->app->OptimizeTNLP(impl_->tnlp);
  impl_->solved_once = true;
  if (impl_->tnlp->solver_return() == Ipopt::UNASSIGNED) {
    // Ipopt stopped before producing an iterate (e.g. an exception in setup).
    result.q = q_ref.cwiseMax(hand_->LowerLimits(finger_)).cwiseMin(hand_->UpperLimits(finger_));
  } else {
    result.q = impl_->tnlp->x();
  }
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl_->app->Statistics();
  result.iterations = IsValid(stats) ? stats->IterationCount() : 0;
  result.attempts = 1;
  result.residual = (FingertipPosition(*hand_, finger_, result.q) - p_WT_target).norm();
  if (!std::isfinite(result.residual)) {
    result.status = SolverStatus::kNumericalFailure;
  } else if (result.residual <= options_.tolerance) {
    result.status = SolverStatus::kSuccess;
  } else if (status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level) {
    // Converged to Ipopt's tolerance but not to ours: count as a stall at the target's edge.
    result.status = SolverStatus::kInfeasible;
  } else {
    result.status = StatusOf(status);
  }
  impl_->last_success = result.status == SolverStatus::kSuccess;
  return result;
}

}  // namespace dexplan
