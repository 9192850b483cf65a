// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/force_closure.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include "core/errors.h"
#include "core/option_table.h"

namespace dexplan {
namespace {

constexpr double kMinusInfinity = -std::numeric_limits<double>::infinity();

// The LP's outcome in `result` (whose rank is set): d* = (1 - 1'μ*)/N when it was solved, and
// force closure iff rank(W) = 6 and d* > margin_tolerance.
void SetVerdict(const DenseLpResult& lp, int n, double margin_tolerance,
                ForceClosureResult* result) {
  result->status = lp.status;
  result->lp_iterations = lp.iterations;
  if (lp.status != SolverStatus::kSuccess) return;
  result->d_star = (1.0 - lp.objective) / n;
  result->force_closure = result->rank == 6 && result->d_star > margin_tolerance;
}

}  // namespace

const OptionTable<ForceClosureOptions>& ForceClosureOptionsTable() {
  static const OptionTable<ForceClosureOptions> table =
      OptionTable<ForceClosureOptions>()
          .Number("margin_tolerance", &ForceClosureOptions::margin_tolerance, OpenUnitInterval())
          .Number("rank_tolerance", &ForceClosureOptions::rank_tolerance, OpenUnitInterval())
          .Struct("lp", &ForceClosureOptions::lp, DenseLpOptionsTable());
  return table;
}

void ForceClosureOptions::Validate(const std::string& where) const {
  ForceClosureOptionsTable().Validate(*this, where);
}

ForceClosureWorkspace::ForceClosureWorkspace(int max_wrenches, ForceClosureOptions options)
    : options_(options),
      fast_lp_(std::max(max_wrenches, 1), options.lp),
      lp_(6, std::max(max_wrenches, 1), options.lp) {
  if (max_wrenches < 1) {
    throw InputError(
        fmt::format("ForceClosureWorkspace: max_wrenches: expected >= 1, got {}", max_wrenches));
  }
  options_.Validate();
  W_.setZero(6, max_wrenches);
  A_.setZero(6, max_wrenches);
  b_.setZero(6);
  c_.setOnes(max_wrenches);
}

void ForceClosureWorkspace::Reserve(int num_wrenches) {
  if (num_wrenches <= lp_.max_cols()) return;
  // Growing allocates; it happens once per larger size, never in a steady loop.
  W_.conservativeResize(6, num_wrenches);
  A_.resize(6, num_wrenches);
  c_.setOnes(num_wrenches);
  fast_lp_ = ForceClosureLp(num_wrenches, options_.lp);
  lp_ = DenseLpSolver(6, num_wrenches, options_.lp);
}

double CriticalFriction(std::span<const PointContact> contacts, const ContactModelOptions& model,
                        const WrenchScale& scale, ForceClosureWorkspace* workspace,
                        double tolerance) {
  if (!TestForceClosure(contacts, model, scale, workspace).force_closure) {
    return std::numeric_limits<double>::infinity();
  }
  if (model.type == ContactType::kFrictionless) return 0.0;
  ContactModelOptions m = model;
  m.mu = 0.0;
  if (TestForceClosure(contacts, m, scale, workspace).force_closure) return 0.0;
  double lo = 0.0;       // not force closure
  double hi = model.mu;  // force closure
  while (hi - lo > tolerance) {
    m.mu = 0.5 * (lo + hi);
    (TestForceClosure(contacts, m, scale, workspace).force_closure ? hi : lo) = m.mu;
  }
  return hi;
}

namespace {

// The rank from the pivots of the diagonally pivoted LDL^T of the Gram matrix W W^T: they
// reveal the rank of a positive semidefinite matrix at a fraction of the cost of an
// eigen-decomposition (BM_WrenchRank_4x8; docs/BENCHMARKS.md).
int GramRank(const Eigen::Matrix<double, 6, 6>& gram, double rank_tolerance) {
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(gram);
  const Eigen::Matrix<double, 6, 1> pivots = ldlt.vectorD().cwiseAbs();
  const double largest = pivots.maxCoeff();
  if (!(largest > 0.0)) return 0;
  const double threshold = rank_tolerance * rank_tolerance * largest;
  int rank = 0;
  for (int i = 0; i < 6; ++i) rank += pivots(i) > threshold ? 1 : 0;
  return rank;
}

// WrenchRank() as it was: W W^T as a coefficient-wise (lazy) product, whose entries are
// dot products of the strided rows of W. For TestForceClosureReference().
int WrenchRankReference(const Eigen::Ref<const WrenchMatrix>& W, double rank_tolerance) {
  if (W.cols() == 0) return 0;
  Eigen::Matrix<double, 6, 6> gram;
  gram.noalias() = W.lazyProduct(W.transpose());
  return GramRank(gram, rank_tolerance);
}

}  // namespace

int WrenchRank(const Eigen::Ref<const WrenchMatrix>& W, double rank_tolerance) {
  if (W.cols() == 0) return 0;
  // W W^T as a sum of the outer products of W's (contiguous, 6-entry) columns, in column
  // order: each entry is accumulated in the same order as the row-by-row dot products of
  // the lazy product (WrenchRankReference), so the Gram matrix, and the rank, are the same.
  // Only what the LDL^T reads is formed: its lower triangle (Eigen's LDLT<., Lower> never
  // reads above the diagonal), in whole 2-row packets, 24 of the 36 entries; the rest stays
  // 0. Every step is a fixed-size update that vectorises.
  Eigen::Matrix<double, 6, 6> gram = Eigen::Matrix<double, 6, 6>::Zero();
  for (Eigen::Index k = 0; k < W.cols(); ++k) {
    const Eigen::Matrix<double, 6, 1> w = W.col(k);
    gram.col(0) += w * w(0);
    gram.col(1) += w * w(1);
    gram.col(2).tail<4>() += w.tail<4>() * w(2);
    gram.col(3).tail<4>() += w.tail<4>() * w(3);
    gram.col(4).tail<2>() += w.tail<2>() * w(4);
    gram.col(5).tail<2>() += w.tail<2>() * w(5);
  }
  return GramRank(gram, rank_tolerance);
}

ForceClosureResult TestForceClosure(const Eigen::Ref<const WrenchMatrix>& W,
                                    ForceClosureWorkspace* workspace) {
  ForceClosureResult result;
  const int n = static_cast<int>(W.cols());
  result.num_wrenches = n;
  result.d_star = kMinusInfinity;
  if (n == 0) {
    result.status = SolverStatus::kInfeasible;
    return result;
  }
  // A non-finite entry makes its row's mean non-finite, so a finite mean clears W; only
  // otherwise (a non-finite entry, or finite entries whose sum overflows) is W checked.
  const Eigen::Matrix<double, 6, 1> mean = W.rowwise().mean();
  if (!mean.allFinite() && !W.allFinite()) {
    result.status = SolverStatus::kNumericalFailure;
    return result;
  }
  workspace->Reserve(n);
  const ForceClosureOptions& options = workspace->options_;
  result.rank = WrenchRank(W, options.rank_tolerance);

  // λ = μ + d 1 with μ >= 0; 1'λ = 1 gives d = (1 - 1'μ)/N, and W λ = 0 becomes
  // (W - w̄ 1') μ = -w̄. Maximising d is minimising 1'μ. ForceClosureLp builds that LP's
  // tableau from W and w̄ directly.
  const DenseLpResult lp = workspace->fast_lp_.Solve(W, mean);
  SetVerdict(lp, n, options.margin_tolerance, &result);
  return result;
}

ForceClosureResult TestForceClosure(std::span<const PointContact> contacts,
                                    const ContactModelOptions& model, const WrenchScale& scale,
                                    ForceClosureWorkspace* workspace) {
  const int n = static_cast<int>(contacts.size()) * PrimitiveWrenchesPerContact(model);
  workspace->Reserve(n);
  ComputePrimitiveWrenches(contacts, model, scale, &workspace->W_);
  return TestForceClosure(workspace->W_.leftCols(n), workspace);
}

ForceClosureResult TestForceClosureReference(const Eigen::Ref<const WrenchMatrix>& W,
                                             ForceClosureWorkspace* workspace) {
  ForceClosureResult result;
  const int n = static_cast<int>(W.cols());
  result.num_wrenches = n;
  result.d_star = kMinusInfinity;
  if (n == 0) {
    result.status = SolverStatus::kInfeasible;
    return result;
  }
  if (!W.allFinite()) {
    result.status = SolverStatus::kNumericalFailure;
    return result;
  }
  workspace->Reserve(n);
  const ForceClosureOptions& options = workspace->options_;
  result.rank = WrenchRankReference(W, options.rank_tolerance);

  // λ = μ + d 1 with μ >= 0; 1'λ = 1 gives d = (1 - 1'μ)/N, and W λ = 0 becomes
  // (W - w̄ 1') μ = -w̄. Maximising d is minimising 1'μ.
  const Eigen::Matrix<double, 6, 1> mean = W.rowwise().mean();
  auto A = workspace->A_.leftCols(n);
  A = W.colwise() - mean;
  workspace->b_ = -mean;
  const DenseLpResult lp = workspace->lp_.Solve(A, workspace->b_, workspace->c_.head(n));
  SetVerdict(lp, n, options.margin_tolerance, &result);
  return result;
}

ForceClosureResult TestForceClosureReference(std::span<const PointContact> contacts,
                                             const ContactModelOptions& model,
                                             const WrenchScale& scale,
                                             ForceClosureWorkspace* workspace) {
  const int n = static_cast<int>(contacts.size()) * PrimitiveWrenchesPerContact(model);
  workspace->Reserve(n);
  ComputePrimitiveWrenches(contacts, model, scale, &workspace->W_);
  return TestForceClosureReference(workspace->W_.leftCols(n), workspace);
}

}  // namespace dexplan
