// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/force_closure_lp.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/errors.h"

namespace dexplan {
namespace {

constexpr int kRows = ForceClosureLp::kRows;

// Row stride for n + 1 columns: a multiple of 4 doubles (32 bytes), so every row starts on
// the same alignment as the first and the rows of a small problem are packed together.
int StrideFor(int n) { return (n + 1 + 3) & ~3; }

}  // namespace

ForceClosureLp::ForceClosureLp(int max_cols, const DenseLpOptions& options)
    : max_cols_(max_cols), options_(options) {
  DEXPLAN_DEMAND(max_cols >= 1);
  tableau_.setZero(static_cast<Eigen::Index>(kRows + 1) * StrideFor(max_cols));
  x_.setZero(max_cols);
  ones_.setOnes(max_cols);
}

namespace {

// The pivot update of DenseLpSolver::Pivot() on the 7-row tableau: the pivot row is divided
// by the pivot (as a multiplication by its reciprocal), every other row i loses T(i, col)
// times it, and the entering column is set to the exact unit vector; each entry sees the
// same two roundings as there. Rows are updated over the whole stride (a multiple of 4, so
// the loops have no remainder; the padding beyond column n stays 0 - f * 0 = 0).
//
// Two copies are compiled (GCC/Clang function multi-versioning, chosen once at load time by
// the CPU): AVX2, 4 doubles per instruction, and the x86-64 baseline SSE2, 2 per
// instruction. AVX2 brings no fused multiply-add (that is the separate FMA extension, not
// enabled here), so both copies round exactly as DenseLpSolver does.
#if defined(__x86_64__) && defined(__GNUC__) && defined(__ELF__)
#define DEXPLAN_PIVOT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define DEXPLAN_PIVOT_CLONES
#endif
DEXPLAN_PIVOT_CLONES void PivotTableau(double* tableau, int stride, int row, int col) {
  double* __restrict pivot_row = tableau + static_cast<std::ptrdiff_t>(row) * stride;
  const double inverse = 1.0 / pivot_row[col];
  for (int j = 0; j < stride; ++j) pivot_row[j] *= inverse;
  for (int i = 0; i <= kRows; ++i) {
    if (i == row) continue;
    double* __restrict t = tableau + static_cast<std::ptrdiff_t>(i) * stride;
    const double factor = t[col];
    // Not skipped when factor == 0: 0 * inf would be NaN there too.
    for (int j = 0; j < stride; ++j) t[j] -= factor * pivot_row[j];
    t[col] = 0.0;
  }
  pivot_row[col] = 1.0;
}
#undef DEXPLAN_PIVOT_CLONES

}  // namespace

void ForceClosureLp::Pivot(int row, int col) {
  PivotTableau(tableau_.data(), stride_, row, col);
  basis_[row] = col;
}

// DenseLpSolver::PickLeavingRow(), unchanged: minimum ratio, Bland's tie-break.
bool ForceClosureLp::PickLeavingRow(int n, int col, int* row, bool* degenerate) const {
  int best = -1;
  double best_ratio = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kRows; ++i) {
    const double* t = Row(i);
    const double a = t[col];
    if (a <= options_.pivot_tolerance) continue;
    const double ratio = std::max(t[n], 0.0) / a;
    if (best < 0 || ratio < best_ratio - 1e-12 * (1.0 + best_ratio)) {
      best = i;
      best_ratio = ratio;
    } else if (ratio <= best_ratio + 1e-12 * (1.0 + best_ratio) && basis_[i] < basis_[best]) {
      best = i;
      best_ratio = std::min(best_ratio, ratio);
    }
  }
  *row = best;
  *degenerate = best >= 0 && best_ratio <= 1e-14;
  return best >= 0;
}

namespace {

// DenseLpSolver::RunPhase()'s entering column: Dantzig's rule takes the first column of the
// most negative reduced cost below `threshold` (its scan replaces the candidate only on a
// strictly smaller value), Bland's the first column below it; -1 if none. Dantzig's is found
// in two passes, the minimum and then its first column, instead of one pass with a branch
// per column: the first pass vectorises.
int EnteringColumn(const double* __restrict cost, int n, double threshold, bool bland) {
  if (bland) {
    for (int j = 0; j < n; ++j) {
      if (cost[j] < threshold) return j;
    }
    return -1;
  }
  // The minimum ignoring NaN entries (never taken there either); Eigen computes it with
  // packed minimum instructions, and a minimum is exact in any order.
  const double least =
      Eigen::Map<const Eigen::ArrayXd>(cost, n).minCoeff<Eigen::PropagateNumbers>();
  if (!(least < threshold)) return -1;
  for (int j = 0; j < n; ++j) {
    if (cost[j] == least) return j;
  }
  return -1;  // not reached
}

}  // namespace

// DenseLpSolver::RunPhase(), unchanged: Dantzig's rule, Bland's after a degenerate run.
ForceClosureLp::PhaseOutcome ForceClosureLp::RunPhase(int n, int* iterations) {
  int degenerate_run = 0;
  while (true) {
    const bool bland = degenerate_run >= options_.degenerate_pivots_before_bland;
    const int col = EnteringColumn(Row(kRows), n, -options_.optimality_tolerance, bland);
    if (col < 0) return PhaseOutcome::kOptimal;
    int row = -1;
    bool degenerate = false;
    if (!PickLeavingRow(n, col, &row, &degenerate)) return PhaseOutcome::kUnbounded;
    if (*iterations >= options_.max_iterations) return PhaseOutcome::kMaxIterations;
    Pivot(row, col);
    ++*iterations;
    degenerate_run = degenerate ? degenerate_run + 1 : 0;
  }
}

DenseLpResult ForceClosureLp::Solve(const Eigen::Ref<const WrenchMatrix>& W,
                                    const Eigen::Matrix<double, 6, 1>& mean) {
  const int n = static_cast<int>(W.cols());
  DEXPLAN_DEMAND(n >= 1 && n <= max_cols_);
  stride_ = StrideFor(n);
  x_.head(n).setZero();
  DenseLpResult result;

  // Phase 1 tableau: row i is sign_i [W(i, :) - w̄_i, -w̄_i] with sign_i = -1 where
  // b_i = -w̄_i < 0 (DenseLpSolver's sign * A.row(i), A = W.colwise() - w̄: the same
  // subtraction, and a sign change is exact). Artificial a_i basic in row i. Filled column by
  // column: W is column-major, so each step reads one contiguous wrench.
  std::array<double, kRows> sign;
  std::array<double*, kRows> rows;
  // DenseLpSolver rejects a non-finite A or b before it starts. W is finite here, but
  // W - w̄ can still overflow; probe_i = sum_j T(i, j) * 0 is NaN iff row i has a
  // non-finite entry (in whatever order it is summed), and costs no more than the fill.
  std::array<double, kRows> probe;
  double b_norm = 0.0;  // |b|_inf, as b.lpNorm<Eigen::Infinity>()
  for (int i = 0; i < kRows; ++i) {
    const double b = -mean(i);
    sign[i] = b < 0.0 ? -1.0 : 1.0;
    rows[i] = Row(i);
    rows[i][n] = sign[i] * b;
    std::fill(rows[i] + n + 1, rows[i] + stride_, 0.0);
    probe[i] = rows[i][n] * 0.0;
    basis_[i] = n + i;
    b_norm = std::max(b_norm, std::abs(b));
  }
  for (int j = 0; j < n; ++j) {
    const double* w = W.col(j).data();
    for (int i = 0; i < kRows; ++i) {
      const double t = sign[i] * (w[i] - mean(i));
      rows[i][j] = t;
      probe[i] += t * 0.0;
    }
  }
  bool finite = true;
  for (int i = 0; i < kRows; ++i) finite = finite && probe[i] == 0.0;
  if (!finite) {
    result.status = SolverStatus::kNumericalFailure;
    return result;
  }

  // Phase 1 reduced costs: T(6, j) = -sum_i T(i, j), summed in the order in which
  // DenseLpSolver's -T.topRows(6).colwise().sum() sums (Eigen 3.4 on its row-major tableau,
  // whose row 6 is 16-byte aligned): columns in pairs by the vectorised partial reduction,
  // (t0 + ((t1 + t2) + (t3 + t4))) + t5; a last unpaired column by the scalar one, in row
  // order. The order only matters for reduced costs that tie to the last bit, but then it
  // picks the entering column, so it is kept.
  {
    double* __restrict cost = Row(kRows);
    const double* t0 = Row(0);
    const double* t1 = Row(1);
    const double* t2 = Row(2);
    const double* t3 = Row(3);
    const double* t4 = Row(4);
    const double* t5 = Row(5);
    const int paired = ((n + 1) / 2) * 2;
    for (int j = 0; j < paired; ++j) {
      cost[j] = -((t0[j] + ((t1[j] + t2[j]) + (t3[j] + t4[j]))) + t5[j]);
    }
    for (int j = paired; j <= n; ++j) {
      cost[j] = -(((((t0[j] + t1[j]) + t2[j]) + t3[j]) + t4[j]) + t5[j]);
    }
    std::fill(cost + n + 1, cost + stride_, 0.0);
  }

  PhaseOutcome outcome = RunPhase(n, &result.iterations);
  if (outcome == PhaseOutcome::kMaxIterations) {
    result.status = SolverStatus::kMaxIterations;
    return result;
  }
  const double infeasibility = -Row(kRows)[n];
  if (outcome != PhaseOutcome::kOptimal || !std::isfinite(infeasibility)) {
    result.status = SolverStatus::kNumericalFailure;
    return result;
  }
  if (infeasibility > options_.feasibility_tolerance * (1.0 + b_norm)) {
    result.status = SolverStatus::kInfeasible;
    return result;
  }

  // Drive the remaining (zero) artificials out; a row without a usable pivot is dependent
  // and dropped.
  for (int i = 0; i < kRows; ++i) {
    if (basis_[i] < n) continue;
    double* t = Row(i);
    int best = -1;
    double best_abs = options_.pivot_tolerance;
    for (int j = 0; j < n; ++j) {
      if (std::abs(t[j]) > best_abs) {
        best = j;
        best_abs = std::abs(t[j]);
      }
    }
    if (best >= 0) {
      Pivot(i, best);
      ++result.iterations;
    } else {
      std::fill(t, t + stride_, 0.0);
      basis_[i] = -1;
      ++result.redundant_rows;
    }
  }

  // Phase 2 reduced costs of c = 1: T(6, :) = [1' 0] minus the basic rows, in row order
  // (DenseLpSolver's T.row(m) -= c(basis(i)) * T.row(i) with c = 1).
  {
    double* __restrict cost = Row(kRows);
    std::fill(cost, cost + n, 1.0);
    cost[n] = 0.0;
    for (int i = 0; i < kRows; ++i) {
      if (basis_[i] < 0) continue;
      const double* t = Row(i);
      for (int j = 0; j < stride_; ++j) cost[j] -= t[j];  // the padding stays 0
    }
  }
  outcome = RunPhase(n, &result.iterations);
  if (outcome == PhaseOutcome::kMaxIterations) {
    result.status = SolverStatus::kMaxIterations;
    return result;
  }
  if (outcome == PhaseOutcome::kUnbounded) {
    result.status = SolverStatus::kInfeasible;
    result.unbounded = true;
    return result;
  }
  for (int i = 0; i < kRows; ++i) {
    if (basis_[i] >= 0) x_(basis_[i]) = std::max(Row(i)[n], 0.0);
  }
  const double objective = ones_.head(n).dot(x_.head(n));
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
