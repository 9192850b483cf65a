// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/quality.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "core/errors.h"
#include "grasp/quality_internal.h"

namespace dexplan {
namespace {

// qhull writes its messages to a FILE*; an in-memory stream keeps them off the terminal
// and lets the caller see them.
class MemoryFile {
 public:
  MemoryFile() : file_(open_memstream(&buffer_, &size_)) {}
  ~MemoryFile() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(buffer_);
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  FILE* get() const { return file_; }
  std::string Text() {
    if (file_ == nullptr) return "";
    std::fflush(file_);
    return buffer_ == nullptr ? std::string() : std::string(buffer_, size_);
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_ = nullptr;
};

std::string FirstLines(const std::string& text) {
  // qhull's error report is long; its first line (QHnnnn ...) says what went wrong.
  std::string out;
  for (char ch : text) {
    if (ch == '\n') {
      if (!out.empty()) break;
      continue;
    }
    out += ch;
  }
  return out.empty() ? "qhull failed" : out;
}

}  // namespace

namespace internal {

HullSummary RunQhull(int n, double* coordinates, bool compute_volume, const char* flag_text,
                     double max_excess_roundoffs) {
  const bool verify = !std::isinf(max_excess_roundoffs);
  HullSummary summary;
  MemoryFile errors;
  // Frees qhull's memory on every way out, exceptions included (the formatting below may
  // throw before the end).
  struct Session {
    qhT storage;
    ~Session() {
      qh_freeqhull(&storage, !qh_ALL);
      int current_long = 0;
      int total_long = 0;
      qh_memfreeshort(&storage, &current_long, &total_long);
    }
  } session;
  qhT* qh = &session.storage;
  qh_zero(qh, errors.get());
  std::string flag_copy(flag_text);  // qh_new_qhull takes a mutable string
  const int exit_code = qh_new_qhull(qh, 6, n, coordinates, False, flag_copy.data(), nullptr,
                                     errors.get());
  if (exit_code == 0) {
    double min_distance = std::numeric_limits<double>::infinity();
    double worst_excess = 0.0;
    int count = 0;
    facetT* facet;
    FORALLfacets {
      min_distance = std::min(min_distance, -facet->offset);
      ++count;
      if (verify) {
        for (int i = 0; i < n; ++i) {
          const coordT* p = coordinates + 6 * static_cast<std::size_t>(i);
          double d = facet->offset;
          for (int k = 0; k < 6; ++k) d += facet->normal[k] * p[k];
          worst_excess = std::max(worst_excess, d);
        }
      }
    }
    summary.min_facet_distance = min_distance;
    summary.num_facets = count;
    if (verify && !(worst_excess <= max_excess_roundoffs * qh->DISTround)) {
      summary.message = fmt::format("{}: a point lies {:.3g} above a facet (roundoff bound {:.3g})",
                                    flag_text, worst_excess, qh->DISTround);
    } else {
      if (compute_volume) {
        qh_getarea(qh, qh->facet_list);
        summary.volume = qh->totvol;
      }
      summary.status = SolverStatus::kSuccess;
      summary.options = flag_text;
    }
  } else {
    summary.message = FirstLines(errors.Text());
  }
  return summary;
}

}  // namespace internal

HullSummary ComputeHull(const Eigen::Ref<const WrenchMatrix>& points, bool compute_volume,
                        HullMerging merging) {
  HullSummary summary;
  const int n = static_cast<int>(points.cols());
  if (n < 7) {
    summary.message = fmt::format("qhull: {} points cannot span a 6-dimensional hull", n);
    return summary;
  }
  if (!points.allFinite()) {
    summary.message = "qhull: non-finite input";
    return summary;
  }
  // qhull wants a mutable row-per-point array; a 6 x N column-major matrix is exactly that.
  // qhull does not write to it, so both runs below read the same copy.
  std::vector<coordT> coordinates(points.data(), points.data() + 6 * static_cast<std::size_t>(n));
  if (points.outerStride() != 6) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 6; ++k) coordinates[6 * i + k] = points(k, i);
    }
  }
  // `Q0` (no facet merging) first: merging is most of Qx's work, and on grasp wrench sets
  // the unmerged hull has the same facet distances (docs/BENCHMARKS.md, "the validator's
  // hull"). qhull stops with a precision error on some nearly degenerate sets; those, and
  // any run whose facets fail the check against the points, are computed again with `Qx`.
  if (merging == HullMerging::kUnmergedFirst) {
    summary = internal::RunQhull(n, coordinates.data(), compute_volume, "qhull Q0 Pp",
                                 internal::kUnmergedHullRoundoffs);
  }
  if (summary.status != SolverStatus::kSuccess) {
    summary = internal::RunQhull(n, coordinates.data(), compute_volume, "qhull Qx Pp",
                                 std::numeric_limits<double>::infinity());
  }
  if (summary.status == SolverStatus::kSuccess &&
      (!std::isfinite(summary.min_facet_distance) || !std::isfinite(summary.volume))) {
    summary.status = SolverStatus::kNumericalFailure;
    summary.message = "qhull: non-finite facet data";
  }
  return summary;
}

void QualityOptions::Validate(const std::string& where) const {
  force_closure.Validate(where + ".force_closure");
  if (max_minkowski_points < 1) {
    throw InputError(fmt::format("{}: max_minkowski_points: expected >= 1, got {}", where,
                                 max_minkowski_points));
  }
}

QualityResult EvaluateGraspQuality(std::span<const PointContact> contacts,
                                   const ContactModelOptions& model, const WrenchScale& scale,
                                   const QualityOptions& options, const std::string& where) {
  ValidateContacts(contacts, where);
  model.Validate(where);
  scale.Validate(where);
  options.Validate(where + ": options");

  QualityResult result;
  result.rho = scale.rho;
  const WrenchMatrix W = GraspWrenchMatrix(contacts, model, scale, where);
  result.num_wrenches = static_cast<int>(W.cols());
  ForceClosureWorkspace workspace(std::max<int>(1, static_cast<int>(W.cols())),
                                  options.force_closure);
  result.test = TestForceClosure(W, &workspace);
  result.rank = result.test.rank;
  if (result.test.status != SolverStatus::kSuccess &&
      result.test.status != SolverStatus::kInfeasible) {
    result.status = result.test.status;
    result.message = fmt::format("force-closure LP: {}", ToString(result.test.status));
    return result;
  }
  if (!result.test.force_closure) return result;

  const HullSummary hull = ComputeHull(W, /*compute_volume=*/true);
  if (hull.status != SolverStatus::kSuccess) {
    result.status = hull.status;
    result.message = hull.message;
    return result;
  }
  result.force_closure = true;
  result.d_star = result.test.d_star;
  result.eps_l1 = std::max(0.0, hull.min_facet_distance);
  result.volume = hull.volume;
  result.num_facets = hull.num_facets;

  if (!options.compute_eps_linf) {
    result.message = "eps_linf not requested";
    return result;
  }
  // Ferrari–Canny's L-infinity wrench space: each contact applies at most a unit normal
  // force, so its set is conv({0} ∪ {w_ij}), and the space is the Minkowski sum of those
  // sets: the hull of every sum that takes, from each contact, either nothing or one of its
  // primitive wrenches, (N_i + 1)^k points, enumerated with an odometer over the choices.
  const int k = static_cast<int>(contacts.size());
  const int per_contact = PrimitiveWrenchesPerContact(model);
  const int choices = per_contact + 1;
  std::int64_t num_points = 1;
  for (int i = 0; i < k && num_points <= options.max_minkowski_points; ++i) {
    num_points *= choices;
  }
  if (num_points > options.max_minkowski_points) {
    result.message = fmt::format(
        "eps_linf not computed: {}^{} Minkowski points exceed max_minkowski_points = {}",
        choices, k, options.max_minkowski_points);
    return result;
  }
  WrenchMatrix sums(6, num_points);
  std::vector<int> index(k, 0);
  for (std::int64_t p = 0; p < num_points; ++p) {
    Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i = 0; i < k; ++i) {
      if (index[i] > 0) sum += W.col(i * per_contact + index[i] - 1);
    }
    sums.col(p) = sum;
    for (int i = 0; i < k; ++i) {
      if (++index[i] < choices) break;
      index[i] = 0;
    }
  }
  // Without merging, qhull stops with a precision error on Minkowski-sum hulls (too
  // degenerate): straight to Qx.
  const HullSummary minkowski = ComputeHull(sums, /*compute_volume=*/false, HullMerging::kMerged);
  if (minkowski.status != SolverStatus::kSuccess) {
    result.status = minkowski.status;
    result.message = "eps_linf: " + minkowski.message;
    return result;
  }
  result.eps_linf = std::max(0.0, minkowski.min_facet_distance);
  result.eps_linf_computed = true;
  return result;
}

}  // namespace dexplan
