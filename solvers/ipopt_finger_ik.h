// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <memory>

#include <Eigen/Core>

#include "core/hand_model.h"
#include "solvers/finger_ik.h"

namespace dexplan {

/// The finger IK problem as a smooth NLP with exact derivatives (DESIGN.md §3):
/// variables q (n = the finger's joint count), objective f(q) = |q − q_ref|², constraints
/// g(q) = fk(q) ∈ R³ (the fingertip in W) with g = target, bounds q_lo ≤ q ≤ q_hi.
/// IpoptFingerIk hands exactly these functions to Ipopt; they are public so that tests can
/// check them against finite differences. The hand must outlive the object.
class FingerIkNlp {
 public:
  FingerIkNlp(const HandModel& hand, int finger);

  int num_variables() const { return num_joints_; }
  void set_q_ref(const FingerJointVector& q_ref) { q_ref_ = q_ref; }
  const FingerJointVector& q_ref() const { return q_ref_; }

  /// f(q) = |q − q_ref|² (rad²).
  double Objective(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// ∇f(q) = 2 (q − q_ref).
  void ObjectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& q,
                         Eigen::Ref<Eigen::VectorXd> gradient) const;
  /// g(q) = fk(q), the fingertip position in W (m).
  Eigen::Vector3d Constraints(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// ∂g/∂q = the fingertip Jacobian (3 x n).
  void ConstraintJacobian(const Eigen::Ref<const Eigen::VectorXd>& q, FingerJacobian* J);
  /// Hessian of the Lagrangian σ f + λᵀ g, n x n, symmetric (both triangles filled). For a
  /// revolute chain ∂²p/∂q_i∂q_j = a_i × (a_j × (p − o_j)) for i ≤ j (a: joint axes,
  /// o: joint origins, p: fingertip, all in W).
  void LagrangianHessian(const Eigen::Ref<const Eigen::VectorXd>& q, double sigma,
                         const Eigen::Vector3d& lambda, Eigen::Ref<Eigen::MatrixXd> H);

 private:
  const HandModel* hand_;
  int finger_;
  int num_joints_;
  FingerJointVector q_ref_;
  FingerData data_;
};

/// The Ipopt backend of the finger IK (Ipopt 3.11, MUMPS): FingerIkNlp through the DenseNlp
/// bridge (ipopt_nlp.h) with exact first and second derivatives, one IpoptApplication reused
/// for every solve of this object, quiet (print_level 0, no banner). When
/// `options.ipopt_warm_start` is set and the previous solve succeeded, the next solve starts
/// from the given q_ref with the previous multipliers (`warm_start_init_point yes`, small
/// `mu_init`). The general solver for redundant or hard cases and the fallback of
/// CombinedFingerIk; milliseconds per solve, too slow for inner loops (docs/BENCHMARKS.md,
/// "Finger IK"). Ipopt 3.11 + MUMPS is not thread-safe: never run two of these at once in
/// one process.
class IpoptFingerIk final : public FingerIkSolver {
 public:
  /// Throws InputError if `options` are invalid; std::runtime_error if Ipopt fails to
  /// initialise.
  IpoptFingerIk(const HandModel& hand, int finger, const FingerIkOptions& options = {});
  ~IpoptFingerIk() override;
  FingerIkResult Solve(const Eigen::Vector3d& p_WT_target,
                       const FingerJointVector& q_ref) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dexplan
