// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/ipopt_finger_ik.h"

#include <limits>
#include <mutex>

#include <coin/IpSolveStatistics.hpp>

#include "core/errors.h"
#include "solvers/ipopt_nlp_internal.h"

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
  FingerHessian H_fk;
  FingertipHessian(data_, lambda, &H_fk);
  H.topLeftCorner(n, n) = H_fk;
  for (int j = 0; j < n; ++j) H(j, j) += 2.0 * sigma;
}

namespace {

// FingerIkNlp for one target: g(q) = fk(q) = target, q within the joint limits, with the
// dense structure of a 3 x n Jacobian and the n x n Hessian's lower triangle.
class FingerIkTargetNlp final : public DenseNlp {
 public:
  FingerIkTargetNlp(const HandModel& hand, int finger)
      : nlp_(hand, finger), lower_(hand.LowerLimits(finger)), upper_(hand.UpperLimits(finger)) {}

  void set_target(const Eigen::Vector3d& target, const FingerJointVector& q_ref) {
    target_ = target;
    nlp_.set_q_ref(q_ref);
  }

  int num_variables() const override { return nlp_.num_variables(); }
  int num_constraints() const override { return 3; }

  void Bounds(Eigen::VectorXd* x_lower, Eigen::VectorXd* x_upper, Eigen::VectorXd* g_lower,
              Eigen::VectorXd* g_upper) const override {
    *x_lower = lower_;
    *x_upper = upper_;
    *g_lower = target_;
    *g_upper = target_;
  }

  bool Objective(const Eigen::VectorXd& x, double* f) override {
    *f = nlp_.Objective(x);
    return true;
  }

  bool ObjectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) override {
    gradient->resize(x.size());
    nlp_.ObjectiveGradient(x, *gradient);
    return true;
  }

  bool Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) override {
    *g = nlp_.Constraints(x);
    return true;
  }

  bool ConstraintJacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J) override {
    nlp_.ConstraintJacobian(x, &J_);
    *J = J_;
    return true;
  }

  bool LagrangianHessian(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                         Eigen::MatrixXd* H) override {
    H->resize(x.size(), x.size());
    nlp_.LagrangianHessian(x, sigma, lambda.head<3>(), *H);
    return true;
  }

 private:
  FingerIkNlp nlp_;
  FingerJointVector lower_, upper_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  FingerJacobian J_;
};

}  // namespace

struct IpoptFingerIk::Impl {
  Impl(const HandModel& hand, int finger) : nlp(hand, finger) {}
  // The application's solver structures go with it (MUMPS' among them): under the lock.
  ~Impl() {
    const std::lock_guard<std::mutex> lock(internal::IpoptMutex());
    app = nullptr;
    bridge = nullptr;
  }
  FingerIkTargetNlp nlp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<internal::IpoptBridge> bridge;
  bool solved_once = false;
  bool last_success = false;
};

IpoptFingerIk::IpoptFingerIk(const HandModel& hand, int finger, const FingerIkOptions& options)
    : FingerIkSolver(hand, finger, options), impl_(std::make_unique<Impl>(hand, finger)) {
  impl_->bridge = new internal::IpoptBridge(&impl_->nlp);
  IpoptOptions ipopt = internal::ResidualSolveOptions(options_.ipopt_max_iterations, 1e-10,
                                                      1e-8, options_.tolerance);
  // Warm-start pushes: keep the given point and multipliers nearly as they are.
  ipopt.numeric_options = {{"warm_start_bound_push", 1e-9},
                           {"warm_start_bound_frac", 1e-9},
                           {"warm_start_slack_bound_push", 1e-9},
                           {"warm_start_slack_bound_frac", 1e-9},
                           {"warm_start_mult_bound_push", 1e-9}};
  impl_->app = internal::MakeIpoptApplication(ipopt, "IpoptFingerIk");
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
  const FingerJointVector lower = hand_->LowerLimits(finger_);
  const FingerJointVector upper = hand_->UpperLimits(finger_);
  impl_->nlp.set_target(p_WT_target, q_ref);
  impl_->bridge->set_starting_point(q_ref.cwiseMax(lower).cwiseMin(upper));
  const bool warm = options_.ipopt_warm_start && impl_->last_success;
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  o.SetNumericValue("mu_init", warm ? 1e-6 : 0.1);
  // ReOptimizeTNLP reuses the adapter and the linear solver's structures; it is only valid
  // after a first OptimizeTNLP on the same TNLP object (DESIGN.md §5).
  std::unique_lock<std::mutex> lock(internal::IpoptMutex());
  const Ipopt::ApplicationReturnStatus status = impl_->solved_once
                                                    ? impl_->app->ReOptimizeTNLP(impl_->bridge)
                                                    : impl_->app->OptimizeTNLP(impl_->bridge);
  impl_->solved_once = true;
  // The starting point if Ipopt stopped before producing an iterate (e.g. an exception in
  // set-up). Ipopt honours the original bounds on return; clamp anyway against rounding.
  result.q = impl_->bridge->x().cwiseMax(lower).cwiseMin(upper);
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl_->app->Statistics();
  result.iterations = IsValid(stats) ? stats->IterationCount() : 0;
  lock.unlock();
  result.attempts = 1;
  result.residual = (FingertipPosition(*hand_, finger_, result.q) - p_WT_target).norm();
  result.status = internal::ResidualStatus(status, result.residual, options_.tolerance);
  impl_->last_success = result.status == SolverStatus::kSuccess;
  return result;
}

}  // namespace dexplan
