// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <mutex>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include "solvers/ipopt_nlp.h"
#include "solvers/solver_status.h"

// The one Ipopt layer of dexplan, Ipopt part: the TNLP bridge of a DenseNlp, the
// application factory and the status map. It includes Ipopt's headers, so only code that
// links Ipopt (the solvers library and its tests) may include it.

namespace dexplan::internal {

/// The Ipopt TNLP of a DenseNlp. It starts from set_starting_point() and keeps the last
/// solution's primal point and multipliers: a warm start (Ipopt option
/// `warm_start_init_point yes`) starts from those multipliers, zeros before the first solve.
/// One bridge may be solved many times (Ipopt's ReOptimizeTNLP needs the same TNLP object);
/// the NLP must keep its dimensions and outlive the bridge.
class IpoptBridge final : public Ipopt::TNLP {
 public:
  explicit IpoptBridge(DenseNlp* nlp);

  /// The primal starting point (size n) of the next solve; forgets whether a solution was
  /// finalized.
  void set_starting_point(const Eigen::VectorXd& x0);

  /// True if Ipopt returned a point since set_starting_point() (it may not when it stops
  /// in its set-up).
  bool finalized() const { return solver_return_ != Ipopt::UNASSIGNED; }
  /// Ipopt's SolverReturn of that point (UNASSIGNED if none).
  Ipopt::SolverReturn solver_return() const { return solver_return_; }
  /// The returned point (the starting point if none).
  const Eigen::VectorXd& x() const { return x_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda,
              Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter,
                             Ipopt::Number obj_value, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du,
                             Ipopt::Number alpha_pr, Ipopt::Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  void Load(Ipopt::Index n, const Ipopt::Number* x);
  // Writes the structure's rows and columns, or (when values is non-null) the entries of
  // `matrix` at the structure's positions.
  static void WriteEntries(const std::vector<std::pair<int, int>>& structure,
                           const Eigen::MatrixXd& matrix, Ipopt::Index* iRow,
                           Ipopt::Index* jCol, Ipopt::Number* values);

  DenseNlp* nlp_;
  std::vector<std::pair<int, int>> jacobian_structure_, hessian_structure_;
  Eigen::VectorXd x0_, x_, z_L_, z_U_, lambda_;
  Eigen::VectorXd x_work_, lambda_work_, gradient_, g_;
  Eigen::MatrixXd J_, H_;
  Ipopt::SolverReturn solver_return_ = Ipopt::UNASSIGNED;
};

/// The mutex every call of dexplan into Ipopt holds: creating, running and destroying an
/// IpoptApplication. Ipopt 3.11 with the sequential MUMPS keeps solver state in
/// process-wide Fortran module variables, so two solves at once, in two threads, crash in
/// MUMPS (DESIGN.md §5); with the mutex, planner threads (DmpPlannerOptions::threads) may
/// each own solvers. Not recursive: code that holds it must not call MakeIpoptApplication.
std::mutex& IpoptMutex();

/// A quiet (`print_level 0`, no banner) IpoptApplication with `options`, initialised.
/// Takes IpoptMutex() while it builds the application.
/// @param owner names the caller in the error message.
/// @throws std::runtime_error "<owner>: Ipopt failed to initialise" if Initialize() fails.
Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeIpoptApplication(const IpoptOptions& options,
                                                               std::string_view owner);

/// dexplan's status of Ipopt's return status: Solve_Succeeded and
/// Solved_To_Acceptable_Level are kSuccess; Infeasible_Problem_Detected, Restoration_Failed
/// and Search_Direction_Becomes_Too_Small (no progress possible from the last point, the
/// stall of a target out of reach) are kInfeasible; Maximum_Iterations_Exceeded,
/// Maximum_CpuTime_Exceeded and User_Requested_Stop (a budget) are kMaxIterations;
/// everything else is kNumericalFailure.
SolverStatus ToSolverStatus(Ipopt::ApplicationReturnStatus status);

/// Options of a solve judged by its own residual (ResidualStatus) against
/// `residual_tolerance` (m): Ipopt's strict and acceptable constraint-violation tolerances
/// are a tenth of it, so that Ipopt's feasible points pass the residual test.
/// @param tolerance Ipopt's `tol`; @param acceptable_tolerance its `acceptable_tol`.
IpoptOptions ResidualSolveOptions(int max_iterations, double tolerance,
                                  double acceptable_tolerance, double residual_tolerance);

/// The status of a solve that is judged by its own residual (m) against `tolerance`, as
/// the finger IK and the sample projection are: kNumericalFailure if the residual is not
/// finite; kSuccess if it is within the tolerance, whatever Ipopt returned; kInfeasible if
/// Ipopt converged to its own tolerance but not to ours; else ToSolverStatus(status).
SolverStatus ResidualStatus(Ipopt::ApplicationReturnStatus status, double residual,
                            double tolerance);

}  // namespace dexplan::internal
