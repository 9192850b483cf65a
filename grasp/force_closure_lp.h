// SPDX-License-Identifier: BSD-3-Clause
// The force-closure LP's own simplex: DenseLpSolver's algorithm specialised to 6 rows and
// unit costs, for the planner's inner loop. Internal to grasp/ (force_closure.cc, its tests).
#pragma once

#include <array>

#include <Eigen/Core>

#include "grasp/wrench.h"
#include "solvers/dense_lp.h"

namespace dexplan {

/// Solves the force-closure LP of TestForceClosure(),
///
///     min 1'μ  s.t.  (W - w̄ 1') μ = -w̄,  μ >= 0,      W: 6 x N,  w̄: the mean wrench,
///
/// by exactly the algorithm and floating-point operations of DenseLpSolver::Solve() on
/// A = W - w̄ 1', b = -w̄, c = 1 (the same pivots in the same order, the same roundings, so
/// the same objective, status and pivot count, bit for bit; tests/grasp/force_closure_lp_test.cc
/// checks that against DenseLpSolver). What differs is only how the work is laid out:
///  - the 7-row tableau is filled straight from W and w̄ (no copy of A, no sign pass), with
///    the phase 1 reduced costs summed in the same loop;
///  - its rows are stored with a stride of N + 1 rounded up to a multiple of 8, so the whole
///    tableau of a typical call (N = 32) is 7 x 40 doubles in consecutive memory and the
///    pivot update runs over whole vector registers (AVX-512, AVX2 or SSE2, whichever the
///    CPU has, all without fused multiply-add);
///  - the row count is a compile-time 6, so the pivot update, the ratio test and the cost
///    rows are plain loops the compiler unrolls and vectorises, with none of the block and
///    expression bookkeeping of the general m x n solver; the Dantzig scan is a packed
///    minimum followed by a search for its first column.
/// Like DenseLpSolver: allocation-free within max_cols, never NaN, never hangs.
class ForceClosureLp {
 public:
  static constexpr int kRows = 6;

  /// A solver for up to `max_cols` >= 1 wrenches. `options` as DenseLpSolver's.
  ForceClosureLp(int max_cols, const DenseLpOptions& options);

  int max_cols() const { return max_cols_; }

  /// Solves the LP for W (6 x N, N <= max_cols(), N >= 1, finite) and mean = W's row mean
  /// (as computed by W.rowwise().mean()). Returns what DenseLpSolver::Solve() returns on the
  /// same problem.
  DenseLpResult Solve(const Eigen::Ref<const WrenchMatrix>& W,
                      const Eigen::Matrix<double, 6, 1>& mean);

 private:
  enum class PhaseOutcome { kOptimal, kUnbounded, kMaxIterations };
  double* Row(int i) { return tableau_.data() + static_cast<Eigen::Index>(i) * stride_; }
  const double* Row(int i) const {
    return tableau_.data() + static_cast<Eigen::Index>(i) * stride_;
  }
  PhaseOutcome RunPhase(int n, int* iterations);
  bool PickLeavingRow(int n, int col, int* row, bool* degenerate) const;
  void Pivot(int row, int col);

  int max_cols_ = 0;
  DenseLpOptions options_;
  // Rows 0..5 constraints, row 6 reduced costs; columns 0..n-1 structural, column n the
  // right-hand side (row 6: minus the objective); row i starts at i * stride_.
  Eigen::VectorXd tableau_;
  int stride_ = 0;
  // basis_[i] >= n: artificial; -1: dropped (dependent) row. As DenseLpSolver's.
  std::array<int, kRows> basis_{};
  Eigen::VectorXd x_;
  // c = 1, kept as a vector so that the objective c'x is summed by the same Eigen dot
  // product, in the same order, as DenseLpSolver's.
  Eigen::VectorXd ones_;
};

}  // namespace dexplan
