// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/dense_lp.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/option_table.h"

namespace dexplan {

const OptionTable<DenseLpOptions>& DenseLpOptionsTable() {
  static const OptionTable<DenseLpOptions> table =
      OptionTable<DenseLpOptions>()
          .Integer("max_iterations", &DenseLpOptions::max_iterations, AtLeast(1))
          .Number("feasibility_tolerance", &DenseLpOptions::feasibility_tolerance, Positive())
          .Number("optimality_tolerance", &DenseLpOptions::optimality_tolerance, Positive())
          .Number("pivot_tolerance", &DenseLpOptions::pivot_tolerance, Positive())
          .Integer("degenerate_pivots_before_bland",
                   &DenseLpOptions::degenerate_pivots_before_bland, AtLeast(0));
  return table;
}

void DenseLpOptions::Validate(const std::string& where) const {
  DenseLpOptionsTable().Validate(*this, where);
}

DenseLpSolver::DenseLpSolver(int max_rows, int max_cols, DenseLpOptions options)
    : max_rows_(max_rows), max_cols_(max_cols), options_(options) {
  if (max_rows < 1 || max_cols < 1) {
    throw InputError("DenseLpSolver: expected max_rows >= 1 and max_cols >= 1, got " +
                     std::to_string(max_rows) + " x " + std::to_string(max_cols));
  }
  options_.Validate();
  tableau_.setZero(max_rows + 1, max_cols + 1);
  basis_.setZero(max_rows);
  pivot_column_.setZero(max_rows + 1);
  pivot_row_.setZero(max_cols + 1);
  x_.setZero(max_cols);
}

void DenseLpSolver::Pivot(int m, int n, int row, int col) {
  auto T = tableau_.topLeftCorner(m + 1, n + 1);
  const double inverse = 1.0 / T(row, col);
  pivot_row_.head(n + 1) = T.row(row) * inverse;
  pivot_column_.head(m + 1) = T.col(col);
  pivot_column_(row) = 0.0;
  T.noalias() -= pivot_column_.head(m + 1) * pivot_row_.head(n + 1);
  T.row(row) = pivot_row_.head(n + 1);
  // Exact unit column: removes the rounding the update leaves in the entering column.
  T.col(col).setZero();
  T(row, col) = 1.0;
  basis_(row) = col;
}

bool DenseLpSolver::PickLeavingRow(int m, int n, int col, int* row, bool* degenerate) const {
  const auto T = tableau_.topLeftCorner(m + 1, n + 1);
  int best = -1;
  double best_ratio = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    const double a = T(i, col);
    if (a <= options_.pivot_tolerance) continue;
    // Rounding can leave a basic value at -1e-17; it is a zero.
    const double ratio = std::max(T(i, n), 0.0) / a;
    if (best < 0 || ratio < best_ratio - 1e-12 * (1.0 + best_ratio)) {
      best = i;
      best_ratio = ratio;
    } else if (ratio <= best_ratio + 1e-12 * (1.0 + best_ratio) && basis_(i) < basis_(best)) {
      best = i;  // Bland's tie-break: smallest basic index leaves
      best_ratio = std::min(best_ratio, ratio);
    }
  }
  *row = best;
  *degenerate = best >= 0 && best_ratio <= 1e-14;
  return best >= 0;
}

DenseLpSolver::PhaseOutcome DenseLpSolver::RunPhase(int m, int n, int* iterations) {
  const auto T = tableau_.topLeftCorner(m + 1, n + 1);
  int degenerate_run = 0;
  while (true) {
    const bool bland = degenerate_run >= options_.degenerate_pivots_before_bland;
    int col = -1;
    double most_negative = -options_.optimality_tolerance;
    for (int j = 0; j < n; ++j) {
      const double r = T(m, j);
      if (r < most_negative) {
        col = j;
        if (bland) break;
        most_negative = r;
      }
    }
    if (col < 0) return PhaseOutcome::kOptimal;
    int row = -1;
    bool degenerate = false;
    if (!PickLeavingRow(m, n, col, &row, &degenerate)) return PhaseOutcome::kUnbounded;
    if (*iterations >= options_.max_iterations) return PhaseOutcome::kMaxIterations;
    Pivot(m, n, row, col);
    ++*iterations;
    degenerate_run = degenerate ? degenerate_run + 1 : 0;
  }
}

DenseLpResult DenseLpSolver::Solve(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                   const Eigen::Ref<const Eigen::VectorXd>& b,
                                   const Eigen::Ref<const Eigen::VectorXd>& c) {
  const int m = static_cast<int>(A.rows());
  const int n = static_cast<int>(A.cols());
  DEXPLAN_DEMAND(m >= 1 && m <= max_rows_ && n >= 0 && n <= max_cols_);
  DEXPLAN_DEMAND(b.size() == m && c.size() == n);
  num_cols_ = n;
  x_.head(n).setZero();
  DenseLpResult result;
  if (!A.allFinite() || !b.allFinite() || !c.allFinite()) {
    result.status = SolverStatus::kNumericalFailure;
    return result;
  }

  // Phase 1: artificial a_i basic in row i, objective sum(a).
  auto T = tableau_.topLeftCorner(m + 1, n + 1);
  for (int i = 0; i < m; ++i) {
    const double sign = b(i) < 0.0 ? -1.0 : 1.0;
    T.row(i).head(n) = sign * A.row(i);
    T(i, n) = sign * b(i);
    basis_(i) = n + i;
  }
  T.row(m) = -T.topRows(m).colwise().sum();

  PhaseOutcome outcome = RunPhase(m, n, &result.iterations);
  if (outcome == PhaseOutcome::kMaxIterations) {
    result.status = SolverStatus::kMaxIterations;
    return result;
  }
  // Phase 1 is bounded below by 0, so kUnbounded cannot happen but would mean breakdown.
  const double infeasibility = -T(m, n);
  if (outcome != PhaseOutcome::kOptimal || !std::isfinite(infeasibility)) {
    result.status = SolverStatus::kNumericalFailure;
    return result;
  }
  if (infeasibility > options_.feasibility_tolerance * (1.0 + b.lpNorm<Eigen::Infinity>())) {
    result.status = SolverStatus::kInfeasible;
    return result;
  }

  // Drive the remaining (zero) artificials out of the basis; a row without a usable pivot is
  // a linear combination of the others and is dropped.
  for (int i = 0; i < m; ++i) {
    if (basis_(i) < n) continue;
    int best = -1;
    double best_abs = options_.pivot_tolerance;
    for (int j = 0; j < n; ++j) {
      if (std::abs(T(i, j)) > best_abs) {
        best = j;
        best_abs = std::abs(T(i, j));
      }
    }
    if (best >= 0) {
      Pivot(m, n, i, best);
      ++result.iterations;
    } else {
      T.row(i).setZero();
      basis_(i) = -1;
      ++result.redundant_rows;
    }
  }

  // Phase 2: reduced costs of c for the current basis.
  T.row(m).head(n) = c.transpose();
  T(m, n) = 0.0;
  for (int i = 0; i < m; ++i) {
    if (basis_(i) >= 0) T.row(m) -= c(basis_(i)) * T.row(i);
  }
  outcome = RunPhase(m, n, &result.iterations);
  if (outcome == PhaseOutcome::kMaxIterations) {
    result.status = SolverStatus::kMaxIterations;
    return result;
  }
  if (outcome == PhaseOutcome::kUnbounded) {
    result.status = SolverStatus::kInfeasible;
    result.unbounded = true;
    return result;
  }
  for (int i = 0; i < m; ++i) {
    if (basis_(i) >= 0) x_(basis_(i)) = std::max(T(i, n), 0.0);
  }
  const double objective = c.dot(x_.head(n));
  if (!std::isfinite(objective) || !x_.head(n).allFinite()) {
    x_.head(n).setZero();
    result.status = SolverStatus::kNumericalFailure;
    return result;
  }
  result.objective = objective;
  result.status = SolverStatus::kSuccess;
  return result;
}

}  // namespace dexplan
