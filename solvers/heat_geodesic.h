// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/object_model.h"
#include "solvers/solver_status.h"

namespace dexplan {

/// Options of HeatGeodesicSolver.
struct HeatGeodesicOptions {
  /// Heat-flow time t = time_factor * h^2, with h the mean edge length of the (refined)
  /// mesh. Crane, Weischedel and Wardetzky (2013), §3.2, recommend t = h^2 (factor 1): a
  /// smaller t sharpens the distance near the source but amplifies mesh noise. Default 1.
  double time_factor = 1.0;
  /// Each triangle of the object is split into n^2 congruent triangles (n points per edge,
  /// shared by the neighbouring face), with the smallest n >= 1 for which the refined mesh
  /// has at least this many vertices. The refinement lies exactly on the object's surface
  /// (flat triangles split into flat triangles), so paths and distances refer to the
  /// object's own faces; it only gives the heat method enough vertices on coarse meshes
  /// such as a 12-triangle box. Default 4000; 0 disables refinement.
  int min_vertices = 4000;
  /// Largest number of faces, edges and vertices a traced path may visit, as a multiple
  /// of the number of refined faces (a safeguard against cycling). Default 4.
  double max_trace_steps_per_face = 4.0;

  /// Throws InputError if time_factor is not finite and positive, min_vertices is negative
  /// or max_trace_steps_per_face is not finite and positive.
  void Validate() const;
};

/// Size and parameters of a factorised mesh.
struct HeatGeodesicStatistics {
  int subdivisions = 1;           ///< n: each object triangle is split into n^2 triangles
  int num_vertices = 0;           ///< vertices of the refined mesh
  int num_faces = 0;              ///< triangles of the refined mesh
  double mean_edge_length = 0.0;  ///< h (m)
  double heat_time = 0.0;         ///< t = time_factor * h^2 (m^2)
};

/// Geodesic distance from one source to every vertex of the refined mesh.
struct GeodesicDistanceField {
  SolverStatus status = SolverStatus::kNumericalFailure;
  std::string message;             ///< empty on success, else what went wrong
  SurfacePoint source;             ///< the source, on the object surface
  std::vector<double> distance;    ///< per refined vertex (m)
};

/// A geodesic path as a polyline of surface points, from the source to the target.
struct GeodesicPathResult {
  SolverStatus status = SolverStatus::kNumericalFailure;
  std::string message;  ///< empty on success, else what went wrong
  /// Polyline vertices in O, points[0] = source, points.back() = target; consecutive
  /// points lie on one object face, `points[i].face` (for i < size − 1) is the face that
  /// holds the segment from points[i] to points[i + 1]; the last point's face is the
  /// target's. Normals are the faces' outward normals.
  std::vector<SurfacePoint> points;
  double length = 0.0;           ///< polyline length (m)
  double heat_distance = 0.0;    ///< the heat-method distance at the target (m)
  int num_trace_steps = 0;       ///< faces, edges and vertices visited by the trace
  bool used_edge_fallback = false;  ///< true if part of the path follows mesh edges
                                     ///< (shortest edge path) because the gradient trace
                                     ///< stalled at a spurious local minimum
};

/// Geodesic distances and paths on a closed triangle mesh by the heat method
/// (K. Crane, C. Weischedel, M. Wardetzky, "Geodesics in Heat", ACM TOG 32(5), 2013).
///
/// Construction builds the cotangent Laplacian L (positive semidefinite) and the lumped
/// mass matrix M (one third of the incident triangle areas per vertex) of the refined mesh
/// (HeatGeodesicOptions::min_vertices) and factorises, once, M + tL and L with one vertex
/// pinned (L is singular: its kernel is the constants) by sparse Cholesky (SuiteSparse
/// CHOLMOD). A distance query then costs two triangular solve pairs:
///   1. heat flow (M + tL) u = δ, δ the source's barycentric weights on its triangle;
///   2. X = −∇u / |∇u| per face;
///   3. Poisson L φ = −∇·X, shifted so that φ at the source triangle's vertices matches
///      their straight distances to the source (our refinement: shifting by the
///      interpolated φ(source) = 0, as the paper does, biases every distance by about
///      h / 2 because a linear interpolant cannot represent the distance cone's apex;
///      docs/architecture.md gives the measurements).
/// Paths are traced from the target down the piecewise-linear distance gradient, face by
/// face across edges, sliding along edges in valleys and choosing the steepest face or
/// edge at vertices, and end with a straight segment to the source inside the source's
/// face.
///
/// Not thread-safe: queries reuse CHOLMOD workspaces. Use one solver per thread.
class HeatGeodesicSolver {
 public:
  /// Factorises the operators of `object`'s mesh. `object` must outlive the solver.
  /// Throws InputError if `options` is invalid. A failed factorisation is reported by
  /// status(), and every later query then fails with that status.
  explicit HeatGeodesicSolver(const ObjectModel& object, const HeatGeodesicOptions& options = {});
  ~HeatGeodesicSolver();
  HeatGeodesicSolver(HeatGeodesicSolver&&) noexcept;
  HeatGeodesicSolver& operator=(HeatGeodesicSolver&&) noexcept;
  HeatGeodesicSolver(const HeatGeodesicSolver&) = delete;
  HeatGeodesicSolver& operator=(const HeatGeodesicSolver&) = delete;

  /// kSuccess if both factorisations succeeded.
  SolverStatus status() const;
  /// Empty on success, else what failed.
  const std::string& message() const;
  const HeatGeodesicStatistics& statistics() const;
  const ObjectModel& object() const;

  /// Distance field from `source`, a point of the object surface (its `face` must hold it;
  /// if `face` is out of range or the point is farther than 1e-9 of the object's size from
  /// that face, the closest surface point is used instead).
  GeodesicDistanceField ComputeDistance(const SurfacePoint& source);

  /// The field's distance at surface point `p` (m): linear inside the refined triangles,
  /// and the straight distance to the source inside the source's refined triangle (so 0
  /// at the source). `p` is located as in ComputeDistance. Precondition: `field` came from
  /// this solver (checked: aborts if its size does not match).
  double InterpolateDistance(const GeodesicDistanceField& field, const SurfacePoint& p) const;

  /// The geodesic path from `source` to `target` (both surface points, located as in
  /// ComputeDistance): one distance solve from the source, then the gradient trace.
  GeodesicPathResult ComputePath(const SurfacePoint& source, const SurfacePoint& target);

  /// The gradient trace alone, on a field from ComputeDistance (its source is the path's).
  GeodesicPathResult TracePath(const GeodesicDistanceField& field,
                               const SurfacePoint& target) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dexplan
