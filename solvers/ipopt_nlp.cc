// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/ipopt_nlp.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "solvers/ipopt_nlp_internal.h"

namespace dexplan {

using Ipopt::Index;
using Ipopt::Number;

bool DenseNlp::LagrangianHessian(const Eigen::VectorXd&, double, const Eigen::VectorXd&,
                                 Eigen::MatrixXd*) {
  return false;
}

std::vector<std::pair<int, int>> DenseNlp::JacobianStructure() const {
  std::vector<std::pair<int, int>> entries;
  for (int r = 0; r < num_constraints(); ++r) {
    for (int c = 0; c < num_variables(); ++c) entries.emplace_back(r, c);
  }
  return entries;
}

std::vector<std::pair<int, int>> DenseNlp::HessianStructure() const {
  std::vector<std::pair<int, int>> entries;
  for (int r = 0; r < num_variables(); ++r) {
    for (int c = 0; c <= r; ++c) entries.emplace_back(r, c);
  }
  return entries;
}

bool DenseNlp::OnIteration(int, double, double, double) { return true; }

namespace internal {

IpoptBridge::IpoptBridge(DenseNlp* nlp)
    : nlp_(nlp),
      jacobian_structure_(nlp->JacobianStructure()),
      hessian_structure_(nlp->has_exact_hessian() ? nlp->HessianStructure()
                                                  : std::vector<std::pair<int, int>>{}) {
  const int n = nlp_->num_variables();
  const int m = nlp_->num_constraints();
  x0_.setZero(n);
  x_ = x0_;
  z_L_.setZero(n);
  z_U_.setZero(n);
  lambda_.setZero(m);
  x_work_.resize(n);
  lambda_work_.resize(m);
}

void IpoptBridge::set_starting_point(const Eigen::VectorXd& x0) {
  x0_ = x0;
  x_ = x0_;
  solver_return_ = Ipopt::UNASSIGNED;
}

bool IpoptBridge::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                               IndexStyleEnum& index_style) {
  n = nlp_->num_variables();
  m = nlp_->num_constraints();
  nnz_jac_g = static_cast<Index>(jacobian_structure_.size());
  nnz_h_lag = static_cast<Index>(hessian_structure_.size());
  index_style = C_STYLE;
  return true;
}

bool IpoptBridge::get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                                  Number* g_u) {
  Eigen::VectorXd x_lower, x_upper, g_lower, g_upper;
  nlp_->Bounds(&x_lower, &x_upper, &g_lower, &g_upper);
  for (Index k = 0; k < n; ++k) {
    x_l[k] = x_lower[k];
    x_u[k] = x_upper[k];
  }
  for (Index c = 0; c < m; ++c) {
    g_l[c] = g_lower[c];
    g_u[c] = g_upper[c];
  }
  return true;
}

bool IpoptBridge::get_starting_point(Index n, bool init_x, Number* x, bool init_z,
                                     Number* z_L, Number* z_U, Index m, bool init_lambda,
                                     Number* lambda) {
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

bool IpoptBridge::eval_f(Index n, const Number* x, bool, Number& obj_value) {
  Load(n, x);
  return nlp_->Objective(x_work_, &obj_value);
}

bool IpoptBridge::eval_grad_f(Index n, const Number* x, bool, Number* grad_f) {
  Load(n, x);
  if (!nlp_->ObjectiveGradient(x_work_, &gradient_)) return false;
  for (Index k = 0; k < n; ++k) grad_f[k] = gradient_[k];
  return true;
}

bool IpoptBridge::eval_g(Index n, const Number* x, bool, Index m, Number* g) {
  Load(n, x);
  if (!nlp_->Constraints(x_work_, &g_)) return false;
  for (Index c = 0; c < m; ++c) g[c] = g_[c];
  return true;
}

bool IpoptBridge::eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* iRow,
                             Index* jCol, Number* values) {
  if (values != nullptr) {
    Load(n, x);
    if (!nlp_->ConstraintJacobian(x_work_, &J_)) return false;
  }
  WriteEntries(jacobian_structure_, J_, iRow, jCol, values);
  return true;
}

bool IpoptBridge::eval_h(Index n, const Number* x, bool, Number obj_factor, Index m,
                         const Number* lambda, bool, Index, Index* iRow, Index* jCol,
                         Number* values) {
  if (!nlp_->has_exact_hessian()) return false;
  if (values != nullptr) {
    Load(n, x);
    for (Index c = 0; c < m; ++c) lambda_work_[c] = lambda[c];
    if (!nlp_->LagrangianHessian(x_work_, obj_factor, lambda_work_, &H_)) return false;
  }
  WriteEntries(hessian_structure_, H_, iRow, jCol, values);
  return true;
}

void IpoptBridge::WriteEntries(const std::vector<std::pair<int, int>>& structure,
                               const Eigen::MatrixXd& matrix, Index* iRow, Index* jCol,
                               Number* values) {
  for (std::size_t e = 0; e < structure.size(); ++e) {
    if (values == nullptr) {
      iRow[e] = structure[e].first;
      jCol[e] = structure[e].second;
    } else {
      values[e] = matrix(structure[e].first, structure[e].second);
    }
  }
}

void IpoptBridge::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                                    const Number* z_L, const Number* z_U, Index m,
                                    const Number*, const Number* lambda, Number,
                                    const Ipopt::IpoptData*,
                                    Ipopt::IpoptCalculatedQuantities*) {
  solver_return_ = status;
  x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  z_L_ = Eigen::Map<const Eigen::VectorXd>(z_L, n);
  z_U_ = Eigen::Map<const Eigen::VectorXd>(z_U, n);
  lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
}

bool IpoptBridge::intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj_value,
                                        Number inf_pr, Number inf_du, Number, Number, Number,
                                        Number, Number, Index, const Ipopt::IpoptData*,
                                        Ipopt::IpoptCalculatedQuantities*) {
  return nlp_->OnIteration(iter, obj_value, inf_pr, inf_du);
}

void IpoptBridge::Load(Index n, const Number* x) {
  for (Index k = 0; k < n; ++k) x_work_[k] = x[k];
}

std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeIpoptApplication(const IpoptOptions& options,
                                                               std::string_view owner) {
  const std::lock_guard<std::mutex> lock(IpoptMutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("max_iter", options.max_iterations);
  o.SetNumericValue("tol", options.tolerance);
  o.SetNumericValue("constr_viol_tol", options.constraint_violation_tolerance);
  o.SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  o.SetNumericValue("acceptable_constr_viol_tol",
                    options.acceptable_constraint_violation_tolerance);
  if (options.limited_memory_hessian) {
    o.SetStringValue("hessian_approximation", "limited-memory");
  }
  for (const auto& [name, value] : options.numeric_options) o.SetNumericValue(name, value);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error(fmt::format("{}: Ipopt failed to initialise", owner));
  }
  return app;
}

IpoptOptions ResidualSolveOptions(int max_iterations, double tolerance,
                                  double acceptable_tolerance, double residual_tolerance) {
  IpoptOptions options;
  options.max_iterations = max_iterations;
  options.tolerance = tolerance;
  options.constraint_violation_tolerance = 0.1 * residual_tolerance;
  options.acceptable_tolerance = acceptable_tolerance;
  options.acceptable_constraint_violation_tolerance = 0.1 * residual_tolerance;
  return options;
}

SolverStatus ToSolverStatus(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return SolverStatus::kSuccess;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return SolverStatus::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
    case Ipopt::User_Requested_Stop:
      return SolverStatus::kMaxIterations;
    default:
      return SolverStatus::kNumericalFailure;
  }
}

SolverStatus ResidualStatus(Ipopt::ApplicationReturnStatus status, double residual,
                            double tolerance) {
  if (!std::isfinite(residual)) return SolverStatus::kNumericalFailure;
  if (residual <= tolerance) return SolverStatus::kSuccess;
  const SolverStatus ipopt = ToSolverStatus(status);
  return ipopt == SolverStatus::kSuccess ? SolverStatus::kInfeasible : ipopt;
}

}  // namespace internal
}  // namespace dexplan
