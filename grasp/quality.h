// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include <Eigen/Core>

#include "grasp/contact_model.h"
#include "grasp/force_closure.h"
#include "grasp/wrench.h"
#include "solvers/solver_status.h"

namespace dexplan {

/// Facet data of the convex hull of a point set in R^6, from reentrant qhull.
struct HullSummary {
  /// kSuccess, or kNumericalFailure when qhull failed (e.g. a flat point set: rank < 6).
  SolverStatus status = SolverStatus::kNumericalFailure;
  /// min over facets of the signed distance from the origin to the facet plane, positive
  /// when the origin is strictly inside (qhull's -offset; outward unit facet normals).
  double min_facet_distance = 0.0;
  /// 6-volume of the hull (0 unless requested and qhull succeeded).
  double volume = 0.0;
  /// Facets of the hull qhull built: simplicial ones from a `Q0` run, merged ones (fewer)
  /// from a `Qx` run, so counts are comparable only between runs with the same `options`.
  int num_facets = 0;
  /// qhull's message when it failed, empty otherwise.
  std::string message;
  /// The qhull options of the run that succeeded ("qhull Q0 Pp" or "qhull Qx Pp"); empty
  /// when none did.
  std::string options;
};

/// How ComputeHull() runs qhull.
enum class HullMerging {
  /// `Q0 Pp` (no facet merging) first, checked by testing every point against every facet
  /// plane; if qhull reports a precision error or the check fails, `Qx Pp`. For the wrench
  /// sets of grasps, which the unmerged run usually builds in well under half the time.
  kUnmergedFirst,
  /// `Qx Pp` (exact pre-merge of coplanar facets, as GraspIt! does) only: for point sets so
  /// degenerate that the unmerged run fails on them (Minkowski sums of contact hulls).
  kMerged,
};

/// Convex hull of the columns of `points` (6 x N) with reentrant qhull, no joggle (so facets
/// are those of the exact input), run as `merging` says; HullSummary::options names the run
/// that gave the result. qhull's messages are captured into HullSummary::message, never
/// printed. Thread-safe (one qhull instance per call). Allocates.
HullSummary ComputeHull(const Eigen::Ref<const WrenchMatrix>& points, bool compute_volume,
                        HullMerging merging = HullMerging::kUnmergedFirst);

/// Options of EvaluateGraspQuality().
struct QualityOptions {
  /// The force-closure test that decides whether the hull measures are computed.
  ForceClosureOptions force_closure;
  /// Compute eps_Linf (the hull of the Minkowski sum of the per-contact hulls).
  bool compute_eps_linf = true;
  /// eps_Linf needs the hull of prod_i (N_i + 1) points (N_i wrenches of contact i, plus
  /// "this contact pushes not at all"), e.g. 9^4 = 6561 for 4 contacts × 8 edges. These
  /// hulls are highly degenerate (qhull builds far more simplicial facets than it keeps), so
  /// the cost grows steeply with the point count. Above this many points eps_Linf is not
  /// computed (eps_linf_computed is false, eps_linf is 0, `message` says so). Default
  /// 10000: up to 4 contacts with 8 edges.
  std::int64_t max_minkowski_points = 10000;

  /// Throws InputError naming `where` if a field is out of range.
  void Validate(const std::string& where = "quality") const;
};

/// Quality of one grasp. Every measure is 0 for a grasp that is not force closure.
struct QualityResult {
  /// kSuccess, or the LP's failure status, or kNumericalFailure when qhull failed on a
  /// force-closure grasp (then `message` says why and the hull measures are 0).
  SolverStatus status = SolverStatus::kSuccess;
  std::string message;
  bool force_closure = false;
  /// rank(W), 0..6.
  int rank = 0;
  /// The LP margin d* (dimensionless, <= 1/N) of a force-closure grasp, else 0 (the raw LP
  /// value is in `test.d_star`).
  double d_star = 0.0;
  /// Ferrari–Canny eps_L1: distance from the origin to the boundary of conv{w_ij}, in units of
  /// the summed normal force (scaled torques: torque / rho).
  double eps_l1 = 0.0;
  /// Ferrari–Canny eps_Linf: the same for the Minkowski sum of the per-contact sets
  /// conv({0} ∪ {w_ij}) (each contact's normal force at most 1).
  double eps_linf = 0.0;
  /// False when eps_Linf was not requested or had too many Minkowski points.
  bool eps_linf_computed = false;
  /// 6-volume of conv{w_ij}.
  double volume = 0.0;
  /// The torque scale used (m).
  double rho = 0.0;
  /// N, the primitive wrenches; facets of conv{w_ij}.
  int num_wrenches = 0;
  int num_facets = 0;
  /// The force-closure test as run.
  ForceClosureResult test;
};

/// Force closure and quality measures of a grasp (DESIGN.md §3, docs/quality.md): the
/// force-closure LP and rank test, then for a force-closure grasp the Ferrari–Canny eps_L1
/// and hull volume of conv{w_ij} and eps_Linf of the Minkowski sum of the per-contact sets,
/// all via qhull. Throws InputError naming `where` for bad contacts (non-finite, non-unit
/// normals), a bad model or scale or options. Allocates; meant for tools, not inner loops.
QualityResult EvaluateGraspQuality(std::span<const PointContact> contacts,
                                   const ContactModelOptions& model, const WrenchScale& scale,
                                   const QualityOptions& options = {},
                                   const std::string& where = "grasp");

}  // namespace dexplan
