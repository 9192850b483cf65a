// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string>

#include <Eigen/Core>

#include "solvers/solver_status.h"

namespace dexplan {

template <typename Options>
class OptionTable;

/// Options of DenseLpSolver. Tolerances are absolute on a problem whose entries are O(1)
/// (the force-closure LP's wrenches are); scale the problem if yours are not.
struct DenseLpOptions {
  /// Pivot limit per solve (both phases together). The solver never exceeds it; with Bland's
  /// rule as anti-cycling fallback a solve of m rows and n columns normally needs a few
  /// times m + n pivots, so 1000 is far above what the force-closure LP (m = 6) needs.
  int max_iterations = 1000;
  /// Largest sum of artificial variables (relative to 1 + |b|_inf) accepted as feasible.
  double feasibility_tolerance = 1e-9;
  /// A reduced cost above -optimality_tolerance counts as non-negative (optimal).
  double optimality_tolerance = 1e-10;
  /// Smallest magnitude of a tableau entry used as a pivot.
  double pivot_tolerance = 1e-10;
  /// After this many consecutive degenerate pivots the entering rule switches from
  /// Dantzig's (most negative reduced cost) to Bland's (smallest index), which cannot cycle.
  int degenerate_pivots_before_bland = 8;

  /// Throws InputError naming `where` if a field is out of range (non-positive limits or
  /// tolerances, non-finite values).
  void Validate(const std::string& where = "DenseLpOptions") const;
};

/// The fields of DenseLpOptions: YAML keys and accepted ranges (core/option_table.h).
const OptionTable<DenseLpOptions>& DenseLpOptionsTable();

/// Outcome of DenseLpSolver::Solve().
struct DenseLpResult {
  /// kSuccess: optimal; kInfeasible: no x >= 0 with Ax = b (or, with `unbounded`, the
  /// objective is unbounded below); kMaxIterations: pivot limit reached;
  /// kNumericalFailure: non-finite input or a non-finite tableau.
  SolverStatus status = SolverStatus::kNumericalFailure;
  /// True when status is kInfeasible because the objective is unbounded below.
  bool unbounded = false;
  /// c'x at the returned x (0 unless status is kSuccess).
  double objective = 0.0;
  /// Pivots performed in phase 1 and phase 2 together.
  int iterations = 0;
  /// Constraint rows found linearly dependent (and dropped) at the end of phase 1.
  int redundant_rows = 0;
};

/// A dense two-phase primal simplex for small linear programs in standard form
///
///     min c'x  s.t.  A x = b,  x >= 0,      A: m x n.
///
/// Written for the force-closure LP of DESIGN.md §3 (m = 6 rows, n = tens to a few hundred
/// columns), where a general LP library spends about a millisecond on set-up alone. The
/// tableau (m+1) x (n+1) is allocated once, for the largest size, by the constructor;
/// Solve() does not allocate. Phase 1 minimises the sum of artificial variables (rows with
/// b_i < 0 are negated first), drives artificials out of the basis and drops dependent rows
/// (an artificial never re-enters, so its tableau column is not stored);
/// phase 2 minimises c'x. Entering variable by Dantzig's rule, switching to Bland's rule after
/// a run of degenerate pivots; leaving variable by the minimum ratio with Bland's tie-break.
/// Never hangs (pivot limit) and never returns NaN (non-finite values give
/// kNumericalFailure). Not thread-safe: use one solver per thread.
class DenseLpSolver {
 public:
  /// A solver for problems up to `max_rows` x `max_cols` (both >= 1). Throws InputError if
  /// the sizes or the options are invalid.
  DenseLpSolver(int max_rows, int max_cols, DenseLpOptions options = {});

  int max_rows() const { return max_rows_; }
  int max_cols() const { return max_cols_; }
  const DenseLpOptions& options() const { return options_; }

  /// Solves min c'x s.t. Ax = b, x >= 0. Preconditions (DEXPLAN_DEMAND): A is at most
  /// max_rows x max_cols, b has A.rows() entries, c has A.cols() entries.
  DenseLpResult Solve(const Eigen::Ref<const Eigen::MatrixXd>& A,
                      const Eigen::Ref<const Eigen::VectorXd>& b,
                      const Eigen::Ref<const Eigen::VectorXd>& c);

  /// The solution of the last Solve() (its first A.cols() entries; zero unless it succeeded).
  Eigen::Ref<const Eigen::VectorXd> solution() const { return x_.head(num_cols_); }

 private:
  enum class PhaseOutcome { kOptimal, kUnbounded, kMaxIterations };
  PhaseOutcome RunPhase(int m, int n, int* iterations);
  void Pivot(int m, int n, int row, int col);
  bool PickLeavingRow(int m, int n, int col, int* row, bool* degenerate) const;

  int max_rows_ = 0;
  int max_cols_ = 0;
  DenseLpOptions options_;
  // Tableau: rows 0..m-1 constraints, row m reduced costs; columns 0..n-1 structural,
  // column n the right-hand side (row m: minus the objective). basis_[i] >= n marks an
  // artificial variable, -1 a dropped (dependent) row.
  // Row-major: a pivot is a rank-1 update of m+1 contiguous rows of n+1 entries, which
  // vectorises far better than n+1 columns of m+1 entries (the pivot update dominates the
  // force-closure test).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> tableau_;
  Eigen::VectorXi basis_;
  Eigen::VectorXd pivot_column_;
  Eigen::RowVectorXd pivot_row_;
  Eigen::VectorXd x_;
  int num_cols_ = 0;
};

}  // namespace dexplan
