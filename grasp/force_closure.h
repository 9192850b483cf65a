// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <span>
#include <string>

#include <Eigen/Core>

#include "grasp/contact_model.h"
#include "grasp/force_closure_lp.h"
#include "grasp/wrench.h"
#include "solvers/dense_lp.h"
#include "solvers/solver_status.h"

namespace dexplan {

template <typename Options>
class OptionTable;

/// Options of the force-closure test.
struct ForceClosureOptions {
  /// The grasp is force closure only if d* > margin_tolerance (dimensionless, like λ; d* is at
  /// most 1/N for N primitive wrenches). Default 1e-9.
  double margin_tolerance = 1e-9;
  /// rank(W) counts the pivots of the diagonally pivoted LDL^T factorisation of W W^T above
  /// rank_tolerance² × the largest pivot; the pivots track the squared singular values of W,
  /// so this is "singular values above rank_tolerance × the largest" (tests check it against
  /// an SVD). Default 1e-6: well above the ~1e-8 relative resolution of working with W W^T,
  /// far below the singular values of any grasp one would call force closure.
  double rank_tolerance = 1e-6;
  /// Options of the dense simplex that solves the LP.
  DenseLpOptions lp;

  /// Throws InputError naming `where` if a tolerance is not a finite number in (0, 1).
  void Validate(const std::string& where = "force_closure") const;
};

/// The fields of ForceClosureOptions: YAML keys and accepted ranges (core/option_table.h).
const OptionTable<ForceClosureOptions>& ForceClosureOptionsTable();

/// Verdict of the force-closure test of DESIGN.md §3.
struct ForceClosureResult {
  /// True iff rank(W) = 6 and d* > margin_tolerance (and the LP was solved).
  bool force_closure = false;
  /// d* = max d s.t. W λ = 0, 1'λ = 1, λ_i >= d: positive iff the origin is in the relative
  /// interior of conv{w_i}. -infinity when the LP has no optimum (status kInfeasible: the
  /// origin is not in the affine hull of the wrenches, e.g. coincident contacts; or a solver
  /// failure). Never NaN.
  double d_star = 0.0;
  /// Numerical rank of W (0..6), see ForceClosureOptions::rank_tolerance.
  int rank = 0;
  /// Status of the LP solve. kInfeasible is an ordinary outcome (not force closure).
  SolverStatus status = SolverStatus::kNumericalFailure;
  /// N, the number of primitive wrenches tested.
  int num_wrenches = 0;
  /// Simplex pivots used.
  int lp_iterations = 0;
};

/// Preallocated storage for TestForceClosure(): the wrench matrix, the LP data and the dense
/// simplex. Sized for up to `max_wrenches` primitive wrenches; a larger call grows it once
/// (allocation), every call within the size allocates nothing. One per thread.
class ForceClosureWorkspace {
 public:
  /// Throws InputError if max_wrenches < 1 or the options are invalid.
  explicit ForceClosureWorkspace(int max_wrenches = 256, ForceClosureOptions options = {});

  const ForceClosureOptions& options() const { return options_; }
  int max_wrenches() const { return static_cast<int>(W_.cols()); }
  /// The wrench matrix of the last contact-based test (its first num_wrenches columns).
  const WrenchMatrix& wrenches() const { return W_; }

 private:
  friend ForceClosureResult TestForceClosure(const Eigen::Ref<const WrenchMatrix>& W,
                                             ForceClosureWorkspace* workspace);
  friend ForceClosureResult TestForceClosure(std::span<const PointContact> contacts,
                                             const ContactModelOptions& model,
                                             const WrenchScale& scale,
                                             ForceClosureWorkspace* workspace);
  friend ForceClosureResult TestForceClosureReference(const Eigen::Ref<const WrenchMatrix>& W,
                                                      ForceClosureWorkspace* workspace);
  friend ForceClosureResult TestForceClosureReference(std::span<const PointContact> contacts,
                                                      const ContactModelOptions& model,
                                                      const WrenchScale& scale,
                                                      ForceClosureWorkspace* workspace);
  void Reserve(int num_wrenches);

  ForceClosureOptions options_;
  WrenchMatrix W_;
  // The 6-row simplex of TestForceClosure().
  ForceClosureLp fast_lp_;
  // The general simplex and its problem data, for TestForceClosureReference().
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
  Eigen::VectorXd c_;
  DenseLpSolver lp_;
};

/// Force-closure test of the primitive wrenches W (6 x N), DESIGN.md §3: solves
/// d* = max d s.t. W λ = 0, 1'λ = 1, λ >= d (substituting λ = μ + d 1 and eliminating d, as
/// min 1'μ s.t. (W - w̄ 1') μ = -w̄, μ >= 0 with w̄ the mean wrench; d* = (1 - 1'μ*)/N) with
/// the workspace's 6-row simplex (ForceClosureLp: DenseLpSolver's pivots and roundings, so
/// the result equals TestForceClosureReference()'s bit for bit), and computes rank(W).
/// Force closure iff rank(W) = 6 and d* > tolerance: the rank check is what rejects two
/// antipodal point contacts (d* > 0, rank 5). N = 0 gives not force closure with status
/// kInfeasible. Allocation-free when N <= workspace->max_wrenches(). Non-finite entries give
/// status kNumericalFailure, not force closure.
ForceClosureResult TestForceClosure(const Eigen::Ref<const WrenchMatrix>& W,
                                    ForceClosureWorkspace* workspace);

/// Builds the primitive wrenches of `contacts` (ComputePrimitiveWrenches()) in the workspace
/// and tests them. The planner's inner-loop entry point: no allocation and no input checks;
/// preconditions: finite points, unit normals, a valid model and scale (call
/// ValidateContacts(), ContactModelOptions::Validate(), WrenchScale::Validate() at API
/// boundaries). Degenerate but valid input has a defined verdict:
/// coincident contacts, mu = 0 (point contacts) and fewer than the needed contacts are
/// never force closure.
ForceClosureResult TestForceClosure(std::span<const PointContact> contacts,
                                    const ContactModelOptions& model, const WrenchScale& scale,
                                    ForceClosureWorkspace* workspace);

/// The smallest friction coefficient at which `contacts` are force closure under `model`
/// (its type, cone edges and phase; its mu is the upper end of the search), to within
/// `tolerance`: bisection on mu with TestForceClosure(), valid because the linearised cones
/// grow with mu (same edge directions about the normal, wider), so the set of
/// force-closure mu is an interval up to model.mu. Returns model.mu's verdict's bound: +inf
/// if the grasp is not force closure at model.mu, 0 if it is at mu = 0 (frictionless
/// closure). For the frictionless model: 0 or +inf.
double CriticalFriction(std::span<const PointContact> contacts, const ContactModelOptions& model,
                        const WrenchScale& scale, ForceClosureWorkspace* workspace,
                        double tolerance = 1e-4);

/// Numerical rank of W (6 x N) with relative tolerance `rank_tolerance` (see
/// ForceClosureOptions::rank_tolerance). Allocation-free.
int WrenchRank(const Eigen::Ref<const WrenchMatrix>& W, double rank_tolerance);

/// The general implementation that TestForceClosure() replaced, kept as its reference for
/// the tests and the benchmarks: the LP solved by DenseLpSolver on A = W - w̄ 1' (copied into
/// the workspace) and the rank from W W^T formed as a coefficient-wise product. Same
/// contract and same results as TestForceClosure(); slower.
ForceClosureResult TestForceClosureReference(const Eigen::Ref<const WrenchMatrix>& W,
                                             ForceClosureWorkspace* workspace);
ForceClosureResult TestForceClosureReference(std::span<const PointContact> contacts,
                                             const ContactModelOptions& model,
                                             const WrenchScale& scale,
                                             ForceClosureWorkspace* workspace);

}  // namespace dexplan
