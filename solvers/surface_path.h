// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <list>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "core/object_model.h"
#include "solvers/heat_geodesic.h"
#include "solvers/solver_status.h"

namespace dexplan {

/// How a SurfacePath between two contact points is constructed (DESIGN.md §1, §3: a contact
/// slides along a geodesic, or along the radial interpolation for star-shaped objects).
enum class SurfacePathMethod {
  kAuto,          ///< radial if the object is star-shaped, else heat-method geodesic
  kRadial,        ///< slerp of the directions from the reference point, radial ray cast
  kHeatGeodesic,  ///< heat-method geodesic (HeatGeodesicSolver)
};

/// Stable lower-case name: `auto`, `radial`, `heat_geodesic`.
std::string_view ToString(SurfacePathMethod method);

/// A path on the object surface between two surface points, parameterised by arc length:
/// Evaluate(s) is the point at the fraction s ∈ [0, 1] of the path's length.
///
/// Both constructions (radial and geodesic) produce an exact polyline on the mesh: each
/// segment lies inside one triangle, so every evaluated point is on the surface, and the
/// normal returned is that triangle's. Evaluation is a binary search over the cumulative
/// segment lengths (O(log n)) and allocates nothing. A plain value: it does not refer to
/// the object it was built on.
class SurfacePath {
 public:
  /// An empty path (num_points() == 0); Evaluate must not be called on it.
  SurfacePath() = default;
  /// A polyline path. `points[i].face` (i < size − 1) is the face holding the segment from
  /// points[i] to points[i + 1], and `points[i].n_O` its normal; the last point's face and
  /// normal are its own. Throws InputError if fewer than two points are given or a point
  /// is not finite.
  SurfacePath(SurfacePathMethod method, std::vector<SurfacePoint> points);

  /// The point at arc-length fraction `s` (clamped to [0, 1]), with the face and normal of
  /// the segment holding it: Evaluate(0) is points().front() and Evaluate(1) is
  /// points().back(). Precondition: the path is not empty.
  SurfacePoint Evaluate(double s) const;
  /// Total arc length (m).
  double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  const SurfacePoint& start() const { return points_.front(); }
  const SurfacePoint& end() const { return points_.back(); }
  /// The polyline's vertices, start to end (see the constructor for the face convention).
  const std::vector<SurfacePoint>& points() const { return points_; }
  int num_points() const { return static_cast<int>(points_.size()); }
  /// kRadial or kHeatGeodesic: the construction that produced the path.
  SurfacePathMethod method() const { return method_; }

 private:
  SurfacePathMethod method_ = SurfacePathMethod::kAuto;
  std::vector<SurfacePoint> points_;
  std::vector<double> cumulative_;  // arc length at each point, cumulative_[0] = 0
};

/// The largest distance (m) by which a polyline vertex of `path` lies off the face that
/// holds its segment: off the face's plane or outside one of its edges (each segment's two
/// ends are measured against the segment's face, the last point against its own face).
/// 0 up to rounding for a path on the surface of `object`; a segment that cuts under a
/// convex edge is off by about the chord's depth. Precondition: the path is not empty and
/// its faces index `object`'s triangles.
double MaxDistanceFromFaces(const ObjectModel& object, const SurfacePath& path);

/// Options of SurfacePathFactory.
struct SurfacePathOptions {
  /// Construction to use. Default kAuto (radial for star-shaped objects).
  SurfacePathMethod method = SurfacePathMethod::kAuto;
  /// Options of the heat-method solver, used when the method resolves to kHeatGeodesic.
  HeatGeodesicOptions geodesic;
  /// Memory (MiB) for the distance fields of recent geodesic path sources, which MakePath
  /// reuses (least recently used dropped first; at least one field is kept when > 0). In a
  /// planning query the same contacts start path after path, and the field is most of a
  /// path's cost. 0: none kept. Default 64.
  double geodesic_cache_mb = 64.0;
  /// Throws InputError if `geodesic` is invalid or geodesic_cache_mb is not finite and >= 0.
  void Validate() const;
};

/// Outcome of SurfacePathFactory::MakePath.
struct SurfacePathResult {
  SolverStatus status = SolverStatus::kNumericalFailure;
  std::string message;  ///< empty on success, else what went wrong
  SurfacePath path;     ///< valid iff status == kSuccess
  bool used_edge_fallback = false;  ///< geodesic only: see GeodesicPathResult
};

/// Builds SurfacePaths between surface points of one object, with the construction chosen
/// once per object: built once per object (mesh adjacency, and for geodesics the CHOLMOD
/// factorisation of HeatGeodesicSolver), then queried per pair of points.
///
/// Radial paths (star-shaped objects): the contact direction from the reference point c is
/// slerped from u0 = p0 − c to u1 = p1 − c and cast radially onto the mesh
/// (ObjectModel::RadialRayCast). All those directions lie in the plane through c spanned
/// by u0 and u1, so the path is that plane's cut through the mesh between the two points:
/// the factory computes it exactly, face by face across edges, and the SurfacePath's arc
/// length table is the cut's polyline. For antipodal points (u0 = −u1) the plane is not
/// defined by the points; the one containing u0 and the coordinate axis least aligned with
/// u0 is used. On a sphere the radial path is the great circle.
///
/// Geodesic paths: HeatGeodesicSolver::ComputePath (Crane et al. 2013).
class SurfacePathFactory {
 public:
  /// `object` must outlive the factory. Throws InputError if `options` is invalid or
  /// kRadial is forced on an object that is not star-shaped. If a geodesic solver is
  /// needed and its factorisation fails, every MakePath returns that status.
  explicit SurfacePathFactory(const ObjectModel& object, const SurfacePathOptions& options = {});
  ~SurfacePathFactory();
  SurfacePathFactory(SurfacePathFactory&&) noexcept;
  SurfacePathFactory& operator=(SurfacePathFactory&&) noexcept;

  /// The resolved construction: kRadial or kHeatGeodesic.
  SurfacePathMethod method() const { return method_; }
  /// The geodesic solver, or nullptr when the method is kRadial.
  const HeatGeodesicSolver* geodesic_solver() const { return geodesic_.get(); }

  /// The path from `start` to `end`, two points on the object surface (each `face` must
  /// hold its point; otherwise the point is replaced by its radial ray cast (radial) or
  /// closest surface point (geodesic)). A constructed path whose MaxDistanceFromFaces
  /// exceeds 1e-7 of the object's bounding-box diagonal is not returned: the status is
  /// then kNumericalFailure. A geodesic path is the trace of the distance field from
  /// `start` (HeatGeodesicSolver::ComputePath), that field reused from the cache
  /// (SurfacePathOptions::geodesic_cache_mb) when `start` (face and point, exactly) began a
  /// recent path: the same path, bit for bit, either way. Not thread-safe for geodesics
  /// (CHOLMOD workspaces and the cache).
  SurfacePathResult MakePath(const SurfacePoint& start, const SurfacePoint& end);

  /// Geodesic paths whose source field came from the cache, and those that computed it.
  long geodesic_cache_hits() const { return field_hits_; }
  long geodesic_cache_misses() const { return field_misses_; }

 private:
  SurfacePathResult MakeRadialPath(const SurfacePoint& start, const SurfacePoint& end) const;
  GeodesicPathResult MakeGeodesicPath(const SurfacePoint& start, const SurfacePoint& end);

  // A path source: its face and its point, exactly.
  using SourceKey = std::tuple<int, double, double, double>;
  using FieldList = std::list<std::pair<SourceKey, GeodesicDistanceField>>;

  const ObjectModel* object_ = nullptr;
  double object_size_ = 0.0;  // bounding-box diagonal (m)
  SurfacePathMethod method_ = SurfacePathMethod::kRadial;
  std::vector<std::array<int, 3>> neighbor_;  // face across the edge opposite corner k
  std::vector<int> vertex_face_start_;        // CSR: faces around each vertex
  std::vector<int> vertex_faces_;
  std::unique_ptr<HeatGeodesicSolver> geodesic_;
  // The distance fields of recent sources, most recently used first, and their index.
  FieldList fields_;
  std::map<SourceKey, FieldList::iterator> field_index_;
  std::size_t field_capacity_ = 0;
  long field_hits_ = 0;
  long field_misses_ = 0;
};

}  // namespace dexplan
