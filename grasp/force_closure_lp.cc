// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/force_closure_lp.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/errors.h"

namespace dexplan {
namespace {

constexpr int kRows = ForceClosureLp::kRows;

// Row stride for n + 1 columns: a multiple of 8 doubles (64 bytes, one AVX-512 register),
// so every row starts on the same alignment as the first and the rows of a small problem
// are packed together.
int StrideFor(int n) { return (n + 1 + 7) & ~7; }

// GCC: the rows of one tableau are distinct, which it cannot see through the one base
// pointer (it would otherwise add a run-time overlap check and a scalar fallback per row).
#if defined(__GNUC__) && !defined(__clang__)
#define DEXPLAN_NO_OVERLAP _Pragma("GCC ivdep")
#else
#define DEXPLAN_NO_OVERLAP
#endif

// True iff t[0..4 * blocks) are all finite: t * 0 is 0 for a finite t and NaN otherwise, and
// a sum of such terms is NaN iff one of them is, in whatever order it is summed, so four
// independent lanes (which vectorise) give the exact answer.
bool AllFinite(const double* t, int blocks) {
  double lane[4] = {0.0, 0.0, 0.0, 0.0};
  for (int b = 0; b < blocks; ++b) {
    for (int k = 0; k < 4; ++k) lane[k] += t[4 * b + k] * 0.0;
  }
  return (lane[0] + lane[1]) + (lane[2] + lane[3]) == 0.0;
}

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
// same two roundings as there. Rows are updated over the whole stride (a multiple of 8, so
// the loops have no remainder; the padding beyond column n stays 0 - f * 0 = 0).
//
// Three copies are compiled (GCC function multi-versioning, chosen once at load time
// by the CPU): AVX-512, 8 doubles per instruction, AVX2, 4, and the x86-64 baseline SSE2, 2.
// This file is compiled with -ffp-contract=off (grasp/CMakeLists.txt), so no copy fuses a
// multiply and an add (the avx512f target implies FMA): all round exactly as DenseLpSolver.
// GCC only (the Release build's compiler; the clang builds are the sanitizer and fuzzer
// ones), and not in GCC sanitizer builds: the clones' resolver runs while the dynamic loader
// relocates the program, before a sanitizer's runtime is set up. Those builds get the
// baseline copy.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define DEXPLAN_PIVOT_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define DEXPLAN_PIVOT_CLONES
#endif
DEXPLAN_PIVOT_CLONES void PivotTableau(double* tableau, int stride, int row, int col) {
  // The stride is a multiple of 8: loops over blocks of 8 have no remainder to handle.
  const int blocks = stride / 8;
  double* pivot_row = tableau + static_cast<std::ptrdiff_t>(row) * stride;
  const double inverse = 1.0 / pivot_row[col];
  for (int b = 0; b < blocks; ++b) {
    for (int k = 0; k < 8; ++k) pivot_row[8 * b + k] *= inverse;
  }
  for (int i = 0; i <= kRows; ++i) {
    if (i == row) continue;
    double* t = tableau + static_cast<std::ptrdiff_t>(i) * stride;
    const double factor = t[col];
    // Not skipped when factor == 0: 0 * inf would be NaN there too.
    DEXPLAN_NO_OVERLAP
    for (int b = 0; b < blocks; ++b) {
      for (int k = 0; k < 8; ++k) t[8 * b + k] -= factor * pivot_row[8 * b + k];
    }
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
#if defined(__SSE2__)
  // The minimum by packed minimum instructions: _mm_min_pd(a, m) is a < m ? a : m per lane,
  // so, as there, a NaN entry is never taken (m starts at the finite threshold and never
  // becomes NaN). A minimum is exact in any order.
  __m128d m0 = _mm_set1_pd(threshold);
  __m128d m1 = m0;
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    m0 = _mm_min_pd(_mm_loadu_pd(cost + j), m0);
    m1 = _mm_min_pd(_mm_loadu_pd(cost + j + 2), m1);
  }
  m0 = _mm_min_pd(m0, m1);
  double least = _mm_cvtsd_f64(m0);
  const double high = _mm_cvtsd_f64(_mm_unpackhi_pd(m0, m0));
  least = high < least ? high : least;
  for (; j < n; ++j) least = cost[j] < least ? cost[j] : least;
  if (!(least < threshold)) return -1;
  // Its first column, two at a time.
  const __m128d target = _mm_set1_pd(least);
  for (j = 0; j + 2 <= n; j += 2) {
    const int equal = _mm_movemask_pd(_mm_cmpeq_pd(_mm_loadu_pd(cost + j), target));
    if (equal != 0) return (equal & 1) != 0 ? j : j + 1;
  }
  if (j < n && cost[j] == least) return j;
#else
  double least = threshold;
  for (int j = 0; j < n; ++j) least = cost[j] < least ? cost[j] : least;
  if (!(least < threshold)) return -1;
  for (int j = 0; j < n; ++j) {
    if (cost[j] == least) return j;
  }
#endif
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
  // subtraction, and a sign change is exact). Artificial a_i basic in row i.
  std::array<double, kRows> sign;
  double b_norm = 0.0;  // |b|_inf, as b.lpNorm<Eigen::Infinity>()
  for (int i = 0; i < kRows; ++i) {
    const double b = -mean(i);
    sign[i] = b < 0.0 ? -1.0 : 1.0;
    double* t = Row(i);
    t[n] = sign[i] * b;
    std::fill(t + n + 1, t + stride_, 0.0);
    basis_[i] = n + i;
    b_norm = std::max(b_norm, std::abs(b));
  }
  // The phase 1 reduced costs T(6, j) = -sum_i T(i, j), in the loop that fills column j,
  // summed in the order in which DenseLpSolver's -T.topRows(6).colwise().sum() sums (Eigen
  // 3.4 on its row-major tableau, whose row 6 is 16-byte aligned): the columns of whole
  // packet pairs by the vectorised partial reduction, (t0 + ((t1 + t2) + (t3 + t4))) + t5,
  // a last unpaired column (the right-hand side, when N + 1 is odd) by the scalar one, in row
  // order. The order only matters for reduced costs that tie to the last bit, but then it
  // picks the entering column, so it is kept.
  double* t0 = Row(0);
  double* t1 = Row(1);
  double* t2 = Row(2);
  double* t3 = Row(3);
  double* t4 = Row(4);
  double* t5 = Row(5);
  double* cost = Row(kRows);
  const double* w = W.data();
  const Eigen::Index w_stride = W.outerStride();
  DEXPLAN_NO_OVERLAP
  for (int j = 0; j < n; ++j) {
    const double* c = w + j * w_stride;
    const double a0 = sign[0] * (c[0] - mean(0));
    const double a1 = sign[1] * (c[1] - mean(1));
    const double a2 = sign[2] * (c[2] - mean(2));
    const double a3 = sign[3] * (c[3] - mean(3));
    const double a4 = sign[4] * (c[4] - mean(4));
    const double a5 = sign[5] * (c[5] - mean(5));
    t0[j] = a0;
    t1[j] = a1;
    t2[j] = a2;
    t3[j] = a3;
    t4[j] = a4;
    t5[j] = a5;
    cost[j] = -((a0 + ((a1 + a2) + (a3 + a4))) + a5);
  }
  cost[n] = (n + 1) % 2 == 0
                ? -((t0[n] + ((t1[n] + t2[n]) + (t3[n] + t4[n]))) + t5[n])
                : -(((((t0[n] + t1[n]) + t2[n]) + t3[n]) + t4[n]) + t5[n]);
  std::fill(cost + n + 1, cost + stride_, 0.0);

  // DenseLpSolver rejects a non-finite A or b before it starts. W is finite here, but
  // W - w̄ can still overflow. A non-finite entry makes its column's sum non-finite, so a
  // finite cost row clears the whole tableau; only otherwise are the rows checked.
  if (!AllFinite(cost, stride_ / 4)) {
    for (int i = 0; i < kRows; ++i) {
      if (!AllFinite(Row(i), stride_ / 4)) {
        result.status = SolverStatus::kNumericalFailure;
        return result;
      }
    }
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
  bool x_finite = true;  // x.allFinite(): x is 0 but for the basic values
  for (int i = 0; i < kRows; ++i) {
    if (basis_[i] < 0) continue;
    const double value = std::max(Row(i)[n], 0.0);  // NaN stays NaN
    x_(basis_[i]) = value;
    x_finite = x_finite && std::isfinite(value);
  }
  const double objective = ones_.head(n).dot(x_.head(n));
  if (!std::isfinite(objective) || !x_finite) {
    x_.head(n).setZero();
    result.status = SolverStatus::kNumericalFailure;
    return result;
  }
  result.objective = objective;
  result.status = SolverStatus::kSuccess;
  return result;
}

}  // namespace dexplan
