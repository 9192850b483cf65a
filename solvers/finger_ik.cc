// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/finger_ik.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <fmt/format.h>

#include "core/errors.h"
#include "core/option_table.h"
#include "solvers/ipopt_finger_ik.h"

namespace dexplan {
namespace {

constexpr int kTaskDim = 3;
using JointMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxFingerJoints, kMaxFingerJoints>;
constexpr double kMinDamping = 1e-14;  // m², floor of the adapted damping
// An accepted step that improves the residual by less than this fraction counts as a stall
// (the iteration sits at a local minimum of the residual in the box).
constexpr double kMinRelativeImprovement = 1e-7;
// Redundant chains (PolishRedundant). A joint within this distance (rad) of a limit is at it.
constexpr double kAtLimit = 1e-12;
// A solution whose next step is shorter than this (rad) is stationary: near the optimum the
// steps shrink quadratically, and one this short would bring the solution closer to q_ref
// by about its square (1e-12 rad), not worth another forward kinematics.
constexpr double kPolishStepTolerance = 1e-6;
// The smallest pivot of the reduced Hessian taken as positive definite; below it the
// Newton step is replaced by the projected gradient. The Hessian is the identity minus
// curvature terms, so its scale is 1.
constexpr double kMinReducedCurvature = 1e-3;

// Radical inverse of `index` in `base`: the Halton sequence's coordinate.
double RadicalInverse(int index, int base) {
  double result = 0.0;
  double f = 1.0 / base;
  for (int i = index; i > 0; i /= base) {
    result += f * (i % base);
    f /= base;
  }
  return result;
}

void ClampToBox(const FingerJointVector& lower, const FingerJointVector& upper,
                FingerJointVector* q) {
  *q = q->cwiseMax(lower).cwiseMin(upper);
}

// One bounded damped-least-squares step: minimises |J dq − e|² + λ|dq|² with joints that
// press against a limit (or whose step would cross it) held at that limit.
void BoundedStep(const FingerJacobian& J, const Eigen::Vector3d& e, const FingerJointVector& q,
                 const FingerJointVector& lower, const FingerJointVector& upper, double lambda,
                 double max_step, FingerJointVector* dq) {
  const int n = static_cast<int>(q.size());
  std::array<bool, kMaxFingerJoints> is_free{};
  const FingerJointVector gradient = J.transpose() * e;  // descent direction of |e|²
  dq->setZero(n);
  for (int k = 0; k < n; ++k) {
    is_free[k] = !((q[k] <= lower[k] && gradient[k] < 0.0) ||
                   (q[k] >= upper[k] && gradient[k] > 0.0));
  }
  FingerJacobian J_free(kTaskDim, n);
  FingerJointVector step(n);
  for (int pass = 0; pass <= n; ++pass) {
    for (int k = 0; k < n; ++k) {
      if (is_free[k]) {
        J_free.col(k) = J.col(k);
      } else {
        J_free.col(k).setZero();
      }
    }
    const Eigen::Vector3d rhs = e - J * (*dq);
    int num_free = 0;
    for (int k = 0; k < n; ++k) num_free += is_free[k] ? 1 : 0;
    if (num_free <= kTaskDim) {
      // At most as many free joints as task rows: joint-space normal equations (the
      // task-space form would invert a rank-deficient J Jᵀ + λI and amplify rounding).
      JointMatrix M = J_free.transpose() * J_free;
      M.diagonal().array() += lambda;
      step = M.ldlt().solve(J_free.transpose() * rhs);
    } else {
      const Eigen::Matrix3d A =
          J_free * J_free.transpose() + lambda * Eigen::Matrix3d::Identity();
      step.noalias() = J_free.transpose() * A.ldlt().solve(rhs);
    }
    bool violated = false;
    for (int k = 0; k < n; ++k) {
      if (!is_free[k]) continue;
      if (q[k] + step[k] < lower[k]) {
        (*dq)[k] = lower[k] - q[k];
        is_free[k] = false;
        violated = true;
      } else if (q[k] + step[k] > upper[k]) {
        (*dq)[k] = upper[k] - q[k];
        is_free[k] = false;
        violated = true;
      } else {
        (*dq)[k] = step[k];
      }
    }
    if (!violated) break;
  }
  // Trust region: a long Newton step far from the target overshoots into another basin
  // (e.g. from one joint limit to the opposite one); cap the largest joint move.
  const double largest = dq->cwiseAbs().maxCoeff();
  if (largest > max_step) *dq *= max_step / largest;
}

// One step of sequential quadratic programming (Nocedal & Wright, Numerical Optimization,
// 2nd ed., §18.1, solved by the null-space method of §16.2) on
// min ½|q − q_ref|² s.t. p_WT(q) = p_WT_target, from q with residual e = target − p_WT(q):
// the minimiser of ½ dqᵀ H dq + (q − q_ref)ᵀ dq subject to J dq = e over the joints not held
// at a limit, H the Hessian of the Lagrangian at the least-squares multipliers, or the
// identity where its reduced form is not positive definite. A joint at a limit that the step
// pushes against is held there and the step solved again. Where the held joints leave no
// redundancy, the step is a Gauss–Newton step on the task alone with an active set of its
// own (the limits that the objective pushes against need not be the ones that restoring the
// task does). The step is then shortened to stay in the box and to `max_step`. No step
// (dq = 0) at a singular configuration of the free joints.
void MinimumDistanceStep(const FingerData& data, const FingerJacobian& J,
                         const Eigen::Vector3d& e, const FingerJointVector& q,
                         const FingerJointVector& q_ref, const FingerJointVector& lower,
                         const FingerJointVector& upper, double max_step, FingerJointVector* dq) {
  // Jᵀ of the free joints: one row per free joint.
  using FreeJacobianT =
      Eigen::Matrix<double, Eigen::Dynamic, kTaskDim, 0, kMaxFingerJoints, kTaskDim>;
  const int n = static_cast<int>(q.size());
  std::array<bool, kMaxFingerJoints> held{};
  std::array<int, kMaxFingerJoints> free{};
  FreeJacobianT Jt;
  FingerJointVector g, step, z;
  JointMatrix H, Q, M;
  FingerHessian H_tip;
  dq->setZero(n);
  bool restore = false;
  // At most n passes hold joints for the objective, then n + 1 for the task alone.
  for (int pass = 0; pass <= 2 * n + 1; ++pass) {
    int num_free = 0;
    for (int k = 0; k < n; ++k) {
      if (!held[k]) free[num_free++] = k;
    }
    if (!restore && num_free <= kTaskDim) {
      restore = true;
      held.fill(false);
      continue;
    }
    if (num_free == 0) return;
    Jt.resize(num_free, kTaskDim);
    g.resize(num_free);
    for (int i = 0; i < num_free; ++i) {
      Jt.row(i) = J.col(free[i]).transpose();
      g[i] = q[free[i]] - q_ref[free[i]];
    }
    if (num_free <= kTaskDim) {
      M = Jt * Jt.transpose();
      M.diagonal().array() += kMinDamping;
      step = M.ldlt().solve(Jt * e);
    } else {
      // Jᵀ = Q [R; 0]: the first three columns of Q (Q1) span the rows of J, the others
      // (Z) its null space. J dq = e for dq = Q1 R⁻ᵀ e, the shortest such step.
      const Eigen::HouseholderQR<FreeJacobianT> qr(Jt);
      const Eigen::Matrix3d R =
          qr.matrixQR().topRows<kTaskDim>().triangularView<Eigen::Upper>();
      const Eigen::Vector3d R_diagonal = R.diagonal().cwiseAbs();
      if (!(R_diagonal.minCoeff() > 1e-9 * R_diagonal.maxCoeff())) return;
      Q = qr.householderQ();
      const auto Q1 = Q.leftCols(kTaskDim);
      const auto Z = Q.rightCols(num_free - kTaskDim);
      step = Q1 * R.transpose().triangularView<Eigen::Lower>().solve(e);
      if (!restore) {
        // The multipliers λ = argmin |Jᵀλ − g| and the Hessian of the Lagrangian
        // ½|q − q_ref|² − λᵀ p_WT(q) over the free joints.
        const Eigen::Vector3d lambda =
            R.triangularView<Eigen::Upper>().solve(Q1.transpose() * g);
        FingertipHessian(data, lambda, &H_tip);
        H.resize(num_free, num_free);
        for (int i = 0; i < num_free; ++i) {
          for (int j = 0; j < num_free; ++j) H(i, j) = -H_tip(free[i], free[j]);
          H(i, i) += 1.0;
        }
        M = Z.transpose() * H * Z;
        const Eigen::LDLT<JointMatrix> reduced(M);
        if (reduced.info() == Eigen::Success &&
            reduced.vectorD().minCoeff() > kMinReducedCurvature) {
          z = reduced.solve(-Z.transpose() * (H * step + g));
        } else {
          z = -Z.transpose() * g;
        }
        step += Z * z;
      }
    }
    bool more_held = false;
    for (int i = 0; i < num_free; ++i) {
      const int k = free[i];
      if ((q[k] <= lower[k] + kAtLimit && step[i] < 0.0) ||
          (q[k] >= upper[k] - kAtLimit && step[i] > 0.0)) {
        held[k] = true;
        more_held = true;
      }
    }
    if (!more_held) {
      for (int i = 0; i < num_free; ++i) (*dq)[free[i]] = step[i];
      break;
    }
  }
  // The longest step along dq that stays in the box (a joint that reaches its limit is held
  // there by the next step if that pushes on), and at most max_step.
  double alpha = 1.0;
  for (int k = 0; k < n; ++k) {
    if (q[k] + (*dq)[k] < lower[k]) alpha = std::min(alpha, (lower[k] - q[k]) / (*dq)[k]);
    if (q[k] + (*dq)[k] > upper[k]) alpha = std::min(alpha, (upper[k] - q[k]) / (*dq)[k]);
  }
  const double largest = dq->cwiseAbs().maxCoeff();
  if (alpha * largest > max_step) alpha = max_step / largest;
  *dq *= alpha;
}

}  // namespace

const OptionTable<FingerIkOptions>& FingerIkOptionsTable() {
  using O = FingerIkOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Number("tolerance", &O::tolerance, Positive())
          .Integer("max_iterations", &O::max_iterations, AtLeast(1))
          .Integer("max_restarts", &O::max_restarts, AtLeast(0))
          .Number("initial_damping", &O::initial_damping, Positive())
          .Number("max_damping", &O::max_damping, Positive())
          .Number("max_step", &O::max_step, Positive())
          .Number("descent_damping", &O::descent_damping, NonNegative())
          .Integer("ipopt_max_iterations", &O::ipopt_max_iterations, AtLeast(1))
          .Flag("ipopt_warm_start", &O::ipopt_warm_start)
          .Number("fallback_max_residual", &O::fallback_max_residual,
                  NonNegativeOrInfinity("a distance >= 0 (m)"))
          .Flag("quick_out_of_reach", &O::quick_out_of_reach)
          .Check([](const O& o, const std::string& where) {
            if (o.max_damping < o.initial_damping) {
              throw InputError(fmt::format("{}: expected a value >= initial_damping ({}), got {}",
                                           JoinKeyPath(where, "max_damping"), o.initial_damping,
                                           o.max_damping));
            }
          });
  return table;
}

void FingerIkOptions::Validate(const std::string& where) const {
  FingerIkOptionsTable().Validate(*this, where);
}

FingerIkSolver::FingerIkSolver(const HandModel& hand, int finger, const FingerIkOptions& options)
    : hand_(&hand), finger_(finger), options_(options) {
  DEXPLAN_DEMAND(finger >= 0 && finger < hand.num_fingers());
  options_.Validate();
}

FingerIkSolver::~FingerIkSolver() = default;

FastFingerIk::FastFingerIk(const HandModel& hand, int finger, const FingerIkOptions& options)
    : FingerIkSolver(hand, finger, options),
      lower_(hand.LowerLimits(finger)),
      upper_(hand.UpperLimits(finger)),
      J_(kTaskDim, hand.num_joints(finger)) {
  static constexpr std::array<int, kMaxFingerJoints> kPrimes = {2, 3, 5, 7, 11, 13, 17, 19};
  const int n = hand.num_joints(finger);
  // Revolute joints: the first joint's origin does not move, and the tip is at most the
  // sum of the link offsets from it.
  const FingerModel& model = hand.finger(finger);
  p_WJ0_ = (hand.X_WH() * model.X_HB * model.joints[0].X_PJ).translation();
  max_reach_ = model.p_LT.norm();
  for (int k = 1; k < model.num_links(); ++k) {
    max_reach_ += model.joints[k].X_PJ.translation().norm();
  }
  restart_seeds_.reserve(options_.max_restarts);
  for (int s = 1; s <= options_.max_restarts; ++s) {
    FingerJointVector seed(n);
    for (int k = 0; k < n; ++k) {
      seed[k] = lower_[k] + RadicalInverse(s, kPrimes[k]) * (upper_[k] - lower_[k]);
    }
    restart_seeds_.push_back(seed);
  }
}

FastFingerIk::Attempt FastFingerIk::Run(const Eigen::Vector3d& p_WT_target,
                                        const FingerJointVector& q_ref, double damping_floor,
                                        int max_iterations, FingerJointVector* q) {
  const int n = static_cast<int>(q->size());
  ClampToBox(lower_, upper_, q);
  UpdateFingerKinematics(*hand_, finger_, *q, &data_);
  Eigen::Vector3d e = p_WT_target - data_.p_WT;
  double r = e.norm();
  double lambda = std::max(options_.initial_damping, damping_floor);
  FingerJointVector dq(n), q_trial(n);
  int it = 0;
  Attempt attempt{r, 0, false};
  bool done = false;
  for (; it < max_iterations && !done; ++it) {
    if (r <= options_.tolerance) break;
    FingertipJacobian(data_, &J_);
    while (true) {
      BoundedStep(J_, e, *q, lower_, upper_, lambda, options_.max_step, &dq);
      q_trial = *q + dq;
      ClampToBox(lower_, upper_, &q_trial);
      UpdateFingerKinematics(*hand_, finger_, q_trial, &data_);
      const Eigen::Vector3d e_trial = p_WT_target - data_.p_WT;
      const double r_trial = e_trial.norm();
      if (r_trial < r) {
        const bool tiny = r - r_trial < kMinRelativeImprovement * r;
        *q = q_trial;
        e = e_trial;
        r = r_trial;
        lambda = std::max(lambda * 0.1, damping_floor);
        if (tiny && r > options_.tolerance) {
          attempt.stalled = true;  // crawling at a local minimum of the distance
          done = true;
        }
        break;
      }
      lambda *= 10.0;
      if (lambda > std::max(options_.max_damping, 1e3 * damping_floor)) {
        // No step reduces the residual: a local minimum of the distance in the box.
        UpdateFingerKinematics(*hand_, finger_, *q, &data_);
        attempt.stalled = true;
        done = true;
        break;
      }
    }
  }
  attempt.residual = r;
  attempt.iterations = it;
  if (r <= options_.tolerance && n > kTaskDim) {
    // Every way out of the loop above leaves data_ at *q.
    attempt.iterations += PolishRedundant(p_WT_target, q_ref, q, &attempt.residual);
  }
  return attempt;
}

int FastFingerIk::PolishRedundant(const Eigen::Vector3d& p_WT_target,
                                  const FingerJointVector& q_ref, FingerJointVector* q,
                                  double* residual) {
  // Sequential quadratic programming from the solution q (MinimumDistanceStep): each step
  // both restores the task and moves towards q_ref, so the iterates leave the task's
  // manifold by the curvature of a step and come back; the closest iterate that meets the
  // tolerance is kept. data_ holds the kinematics at q (Run's invariant).
  const int n = static_cast<int>(q->size());
  FingerJointVector x = *q, dq(n);
  double closest = (x - q_ref).norm();
  int iterations = 0;
  while (true) {
    const Eigen::Vector3d e = p_WT_target - data_.p_WT;
    const double r = e.norm();
    if (r <= options_.tolerance) {
      const double distance = (x - q_ref).norm();
      if (distance < closest) {
        closest = distance;
        *q = x;
        *residual = r;
      }
    }
    FingertipJacobian(data_, &J_);
    MinimumDistanceStep(data_, J_, e, x, q_ref, lower_, upper_, options_.max_step, &dq);
    if (r <= options_.tolerance && dq.norm() <= kPolishStepTolerance) break;
    if (iterations == options_.max_iterations) break;
    x += dq;
    ClampToBox(lower_, upper_, &x);
    ++iterations;
    UpdateFingerKinematics(*hand_, finger_, x, &data_);
  }
  return iterations;
}

FingerIkResult FastFingerIk::Solve(const Eigen::Vector3d& p_WT_target,
                                   const FingerJointVector& q_ref) {
  const int n = hand_->num_joints(finger_);
  DEXPLAN_DEMAND(q_ref.size() == n);
  FingerIkResult result;
  result.q = q_ref;
  ClampToBox(lower_, upper_, &result.q);
  if (!p_WT_target.allFinite() || !q_ref.allFinite()) {
    result.q = hand_->MidConfiguration(finger_);
    result.status = SolverStatus::kNumericalFailure;
    result.residual = std::numeric_limits<double>::infinity();
    return result;
  }
  // Beyond the chain's reach from its first joint no attempt can succeed: return at once
  // with that lower bound on the residual (FingerIkOptions::quick_out_of_reach).
  const double beyond = (p_WT_target - p_WJ0_).norm() - max_reach_;
  if (options_.quick_out_of_reach && beyond > options_.tolerance) {
    result.status = SolverStatus::kInfeasible;
    result.residual = beyond;
    return result;
  }
  FingerJointVector q = q_ref;
  Attempt best = Run(p_WT_target, q_ref, kMinDamping, options_.max_iterations, &q);
  result.q = q;
  result.iterations = best.iterations;
  result.attempts = 1;
  const auto try_from = [&](const FingerJointVector& seed, bool descent_first) {
    q = seed;
    Attempt attempt{0.0, 0, false};
    if (descent_first) {
      attempt = Run(p_WT_target, q_ref, options_.descent_damping, options_.max_iterations, &q);
      result.iterations += attempt.iterations;
    }
    attempt = Run(p_WT_target, q_ref, kMinDamping, options_.max_iterations, &q);
    result.iterations += attempt.iterations;
    ++result.attempts;
    if (attempt.residual < best.residual) {
      best = attempt;
      result.q = q;
    }
  };
  // Gauss–Newton steps from the seeds first (fast when the target is reachable) ...
  for (const FingerJointVector& seed : restart_seeds_) {
    if (best.residual <= options_.tolerance) break;
    try_from(seed, false);
  }
  // ... then, for a target that still looks out of reach, heavily damped (gradient-like)
  // descent from q_ref and the seeds before the Gauss–Newton polish: Gauss–Newton aims at
  // the unreachable target and ends at whichever local minimum of the distance lies that
  // way, the gradient flow ends in the basin of the seed.
  if (best.residual > options_.tolerance && options_.descent_damping > 0.0) {
    try_from(q_ref, true);
    for (const FingerJointVector& seed : restart_seeds_) {
      if (best.residual <= options_.tolerance) break;
      try_from(seed, true);
    }
  }
  result.residual = best.residual;
  if (best.residual <= options_.tolerance) {
    result.status = SolverStatus::kSuccess;
  } else if (best.stalled) {
    result.status = SolverStatus::kInfeasible;
  } else {
    result.status = SolverStatus::kMaxIterations;
  }
  return result;
}

CombinedFingerIk::CombinedFingerIk(const HandModel& hand, int finger,
                                   const FingerIkOptions& options)
    : FingerIkSolver(hand, finger, options), fast_(hand, finger, options) {}

CombinedFingerIk::~CombinedFingerIk() = default;

FingerIkResult CombinedFingerIk::Solve(const Eigen::Vector3d& p_WT_target,
                                       const FingerJointVector& q_ref) {
  FingerIkResult fast = fast_.Solve(p_WT_target, q_ref);
  if (fast.status == SolverStatus::kSuccess ||
      fast.status == SolverStatus::kNumericalFailure ||
      !(fast.residual <= options_.fallback_max_residual)) {
    return fast;
  }
  if (ipopt_ == nullptr) {
    // The fallback's previous solve is unrelated to this one: no warm start.
    FingerIkOptions ipopt_options = options_;
    ipopt_options.ipopt_warm_start = false;
    ipopt_ = std::make_unique<IpoptFingerIk>(*hand_, finger_, ipopt_options);
  }
  FingerIkResult ipopt = ipopt_->Solve(p_WT_target, q_ref);
  ipopt.used_fallback = true;
  ipopt.attempts = fast.attempts;
  ipopt.iterations += fast.iterations;
  if (ipopt.status == SolverStatus::kSuccess) return ipopt;
  if (ipopt.residual < fast.residual) {
    ipopt.status = fast.status;
    return ipopt;
  }
  fast.used_fallback = true;
  fast.iterations = ipopt.iterations;
  return fast;
}

}  // namespace dexplan
