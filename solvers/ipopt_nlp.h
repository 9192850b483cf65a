// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

// The one Ipopt layer of dexplan, public part: the dense NLP interface that the solvers'
// problems implement and the options of an Ipopt application. The TNLP bridge, the
// application factory and the status map are in ipopt_nlp_internal.h.

namespace dexplan {

/// A smooth nonlinear program for Ipopt, with derivatives returned as dense matrices:
///
///     min f(x)  subject to  g_lower ≤ g(x) ≤ g_upper,  x_lower ≤ x ≤ x_upper,
///
/// x ∈ Rⁿ (n = num_variables()), g(x) ∈ Rᵐ (m = num_constraints()). Each evaluation returns
/// false if x is outside the functions' domain; Ipopt then shortens its step. The sparsity
/// handed to Ipopt is JacobianStructure() and HessianStructure(): only those entries of the
/// dense matrices are read.
class DenseNlp {
 public:
  virtual ~DenseNlp() = default;

  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;

  /// Bounds on x (size n) and on g (size m); ±1e20 means none (Ipopt's default).
  virtual void Bounds(Eigen::VectorXd* x_lower, Eigen::VectorXd* x_upper,
                      Eigen::VectorXd* g_lower, Eigen::VectorXd* g_upper) const = 0;

  /// f(x).
  virtual bool Objective(const Eigen::VectorXd& x, double* f) = 0;
  /// ∇f(x), size n.
  virtual bool ObjectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) = 0;
  /// g(x), size m.
  virtual bool Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) = 0;
  /// ∂g/∂x, m x n.
  virtual bool ConstraintJacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J) = 0;
  /// Hessian of σ f + λᵀ g, n x n (only the lower-triangle entries of HessianStructure()
  /// are read). Called only if has_exact_hessian(); the default returns false.
  virtual bool LagrangianHessian(const Eigen::VectorXd& x, double sigma,
                                 const Eigen::VectorXd& lambda, Eigen::MatrixXd* H);
  /// False: Ipopt approximates the Hessian (limited-memory BFGS, set by
  /// IpoptOptions::limited_memory_hessian) and never calls LagrangianHessian().
  virtual bool has_exact_hessian() const { return true; }

  /// Structural nonzeros (row, col) of the Jacobian, in the order handed to Ipopt. Default:
  /// all m x n entries, row by row.
  virtual std::vector<std::pair<int, int>> JacobianStructure() const;
  /// Structural nonzeros (row, col), row ≥ col, of the Hessian's lower triangle. Default:
  /// the whole lower triangle, row by row.
  virtual std::vector<std::pair<int, int>> HessianStructure() const;

  /// Called at each Ipopt iteration (0: the starting point) with its objective and primal
  /// and dual infeasibilities; returning false stops the solve (Ipopt's
  /// User_Requested_Stop). The default continues.
  virtual bool OnIteration(int iteration, double objective, double primal_infeasibility,
                           double dual_infeasibility);
};

/// Settings of an IpoptApplication, applied by internal::MakeIpoptApplication() in
/// this order. The defaults are Ipopt's.
struct IpoptOptions {
  int max_iterations = 3000;                 ///< `max_iter`
  double tolerance = 1e-8;                   ///< `tol`
  double constraint_violation_tolerance = 1e-4;             ///< `constr_viol_tol`
  double acceptable_tolerance = 1e-6;                       ///< `acceptable_tol`
  double acceptable_constraint_violation_tolerance = 1e-2;  ///< `acceptable_constr_viol_tol`
  /// `hessian_approximation limited-memory`, for NLPs without an exact Hessian.
  bool limited_memory_hessian = false;
  /// Further numeric options (name, value), set last in this order.
  std::vector<std::pair<std::string, double>> numeric_options;
};

}  // namespace dexplan
