// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/surface_path.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <utility>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "core/errors.h"

namespace dexplan {

std::string_view ToString(SurfacePathMethod method) {
  switch (method) {
    case SurfacePathMethod::kAuto:
      return "auto";
    case SurfacePathMethod::kRadial:
      return "radial";
    case SurfacePathMethod::kHeatGeodesic:
      return "heat_geodesic";
  }
  return "unknown";
}

SurfacePath::SurfacePath(SurfacePathMethod method, std::vector<SurfacePoint> points)
    : method_(method), points_(std::move(points)) {
  if (points_.size() < 2) {
    throw InputError(
        fmt::format("surface path: expected at least 2 points, got {}", points_.size()));
  }
  cumulative_.resize(points_.size());
  cumulative_[0] = 0.0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!points_[i].p_OS.allFinite() || !points_[i].n_O.allFinite()) {
      throw InputError(fmt::format("surface path: point {}: expected finite coordinates", i));
    }
    if (i > 0) {
      cumulative_[i] = cumulative_[i - 1] + (points_[i].p_OS - points_[i - 1].p_OS).norm();
    }
  }
}

SurfacePoint SurfacePath::Evaluate(double s) const {
  DEXPLAN_DEMAND(points_.size() >= 2);
  if (!(s > 0.0)) return points_.front();  // also NaN
  if (s >= 1.0) return points_.back();
  const double target = s * cumulative_.back();
  // First point beyond the target; the segment before it holds the target.
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), target);
  const std::size_t i = std::min<std::size_t>(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cumulative_.begin() - 1, 0)),
      points_.size() - 2);
  const double segment = cumulative_[i + 1] - cumulative_[i];
  const double lambda = segment > 0.0 ? std::clamp((target - cumulative_[i]) / segment, 0.0, 1.0)
                                      : 0.0;
  SurfacePoint out;
  out.p_OS = (1.0 - lambda) * points_[i].p_OS + lambda * points_[i + 1].p_OS;
  out.face = points_[i].face;
  out.n_O = points_[i].n_O;
  return out;
}

void SurfacePathOptions::Validate() const {
  geodesic.Validate();
  if (!(geodesic_cache_mb >= 0.0) || !std::isfinite(geodesic_cache_mb)) {
    throw InputError(fmt::format(
        "surface path: geodesic_cache_mb: expected a finite number of MiB >= 0, got {}",
        geodesic_cache_mb));
  }
}

SurfacePathFactory::SurfacePathFactory(const ObjectModel& object, const SurfacePathOptions& options)
    : object_(&object), object_size_((object.bbox_max() - object.bbox_min()).norm()) {
  options.Validate();
  switch (options.method) {
    case SurfacePathMethod::kAuto:
      method_ = object.is_star_shaped() ? SurfacePathMethod::kRadial
                                        : SurfacePathMethod::kHeatGeodesic;
      break;
    case SurfacePathMethod::kRadial:
      if (!object.is_star_shaped()) {
        throw InputError(fmt::format(
            "surface path: method: expected heat_geodesic or auto for object '{}', which is "
            "not star-shaped about its reference point (radial paths need a star-shaped object)",
            object.name()));
      }
      method_ = SurfacePathMethod::kRadial;
      break;
    case SurfacePathMethod::kHeatGeodesic:
      method_ = SurfacePathMethod::kHeatGeodesic;
      break;
  }
  if (method_ == SurfacePathMethod::kHeatGeodesic) {
    geodesic_ = std::make_unique<HeatGeodesicSolver>(object, options.geodesic);
    if (options.geodesic_cache_mb > 0.0) {
      const double field_bytes = 8.0 * std::max(1, geodesic_->statistics().num_vertices) +
                                 sizeof(FieldList::value_type);
      field_capacity_ = static_cast<std::size_t>(
          std::max(1.0, std::floor(options.geodesic_cache_mb * 1048576.0 / field_bytes)));
    }
    return;
  }
  // Mesh adjacency for the radial face walk.
  const TriangleMesh& mesh = object.mesh();
  const int num_v = object.num_vertices();
  const int num_f = object.num_triangles();
  std::unordered_map<long, int> directed;
  directed.reserve(3 * static_cast<std::size_t>(num_f));
  for (int f = 0; f < num_f; ++f) {
    for (int k = 0; k < 3; ++k) {
      directed.emplace(static_cast<long>(mesh.triangles[f][k]) * num_v +
                           mesh.triangles[f][(k + 1) % 3],
                       f);
    }
  }
  neighbor_.assign(num_f, {-1, -1, -1});
  for (int f = 0; f < num_f; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[f][(k + 1) % 3];
      const int b = mesh.triangles[f][(k + 2) % 3];
      const auto it = directed.find(static_cast<long>(b) * num_v + a);
      DEXPLAN_DEMAND(it != directed.end());  // ObjectModel guarantees a closed manifold
      neighbor_[f][k] = it->second;
    }
  }
  vertex_face_start_.assign(num_v + 1, 0);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++vertex_face_start_[t[k] + 1];
  }
  for (int v = 0; v < num_v; ++v) vertex_face_start_[v + 1] += vertex_face_start_[v];
  vertex_faces_.assign(vertex_face_start_.back(), -1);
  std::vector<int> fill(vertex_face_start_.begin(), vertex_face_start_.end() - 1);
  for (int f = 0; f < num_f; ++f) {
    for (int k = 0; k < 3; ++k) vertex_faces_[fill[mesh.triangles[f][k]]++] = f;
  }
}

SurfacePathFactory::~SurfacePathFactory() = default;
SurfacePathFactory::SurfacePathFactory(SurfacePathFactory&&) noexcept = default;
SurfacePathFactory& SurfacePathFactory::operator=(SurfacePathFactory&&) noexcept = default;

namespace {

// Largest MaxDistanceFromFaces of a path MakePath returns, relative to the object's size.
constexpr double kOnSurfaceTolerance = 1e-7;

}  // namespace

double MaxDistanceFromFaces(const ObjectModel& object, const SurfacePath& path) {
  DEXPLAN_DEMAND(path.num_points() >= 2);
  const auto& v = object.mesh().vertices;
  auto off_face = [&](int face, const Eigen::Vector3d& p) {
    DEXPLAN_DEMAND(face >= 0 && face < object.num_triangles());
    const Eigen::Vector3i& t = object.mesh().triangles[face];
    const Eigen::Vector3d& n = object.face_normal(face);
    double off = std::abs(n.dot(p - v[t[0]]));
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d edge = v[t[(k + 1) % 3]] - v[t[k]];
      // Distance outside the edge's line, within the face's plane (positive outside).
      off = std::max(off, -n.cross(edge).dot(p - v[t[k]]) / edge.norm());
    }
    return off;
  };
  const std::vector<SurfacePoint>& points = path.points();
  double worst = off_face(points.back().face, points.back().p_OS);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    worst = std::max({worst, off_face(points[i].face, points[i].p_OS),
                      off_face(points[i].face, points[i + 1].p_OS)});
  }
  return worst;
}

SurfacePathResult SurfacePathFactory::MakePath(const SurfacePoint& start, const SurfacePoint& end) {
  SurfacePathResult result;
  if (method_ == SurfacePathMethod::kRadial) {
    result = MakeRadialPath(start, end);
  } else {
    GeodesicPathResult geodesic = MakeGeodesicPath(start, end);
    result.status = geodesic.status;
    result.message = std::move(geodesic.message);
    result.used_edge_fallback = geodesic.used_edge_fallback;
    if (result.status == SolverStatus::kSuccess) {
      result.path = SurfacePath(SurfacePathMethod::kHeatGeodesic, std::move(geodesic.points));
    }
  }
  if (result.status != SolverStatus::kSuccess) return result;
  // A contact moved along the path must stay on the surface: a path that leaves it is a
  // construction failure, never a motion.
  const double tolerance = kOnSurfaceTolerance * object_size_;
  const double off = MaxDistanceFromFaces(*object_, result.path);
  if (!(off <= tolerance)) {
    result.status = SolverStatus::kNumericalFailure;
    result.message = fmt::format(
        "the {} path leaves the object surface by {:.3g} m (tolerance {:.3g} m)",
        ToString(method_), off, tolerance);
    result.path = SurfacePath();
  }
  return result;
}

GeodesicPathResult SurfacePathFactory::MakeGeodesicPath(const SurfacePoint& start,
                                                        const SurfacePoint& end) {
  // A point that is not finite has no order to be kept by: no cache then.
  if (field_capacity_ == 0 || !start.p_OS.allFinite()) {
    ++field_misses_;
    return geodesic_->ComputePath(start, end);
  }
  const SourceKey key{start.face, start.p_OS.x(), start.p_OS.y(), start.p_OS.z()};
  const auto found = field_index_.find(key);
  if (found != field_index_.end()) {
    ++field_hits_;
    fields_.splice(fields_.begin(), fields_, found->second);
  } else {
    ++field_misses_;
    fields_.emplace_front(key, geodesic_->ComputeDistance(start));
    field_index_.emplace(key, fields_.begin());
    if (fields_.size() > field_capacity_) {
      field_index_.erase(fields_.back().first);
      fields_.pop_back();
    }
  }
  // ComputePath is ComputeDistance, then TracePath of that field (or the field's failure).
  const GeodesicDistanceField& field = fields_.front().second;
  if (field.status != SolverStatus::kSuccess) {
    GeodesicPathResult failed;
    failed.status = field.status;
    failed.message = field.message;
    return failed;
  }
  return geodesic_->TracePath(field, end);
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// The cut of one triangle by the plane through c with normal m, as an interval of angles
// about c in the plane (measured from u0 towards w) and the two end points.
struct FaceCut {
  bool ok = false;
  double lo = 0.0;
  double hi = 0.0;
  Eigen::Vector3d p_hi = Eigen::Vector3d::Zero();
};

struct CutPlane {
  Eigen::Vector3d c;
  Eigen::Vector3d m;   // unit normal of the plane
  Eigen::Vector3d e1;  // unit direction of the path's middle
  Eigen::Vector3d e2;  // m x e1: the path turns from -e2 side towards +e2

  // Angle about c from e1, in (-pi, pi]. The path spans [-Theta/2, Theta/2] within
  // [-pi/2, pi/2], far from the wrap at +-pi.
  double Angle(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d r = p - c;
    return std::atan2(e2.dot(r), e1.dot(r));
  }
  Eigen::Vector3d Direction(double angle) const {
    return std::cos(angle) * e1 + std::sin(angle) * e2;
  }
};

FaceCut CutFace(const ObjectModel& object, int face, const CutPlane& plane) {
  const Eigen::Vector3i& t = object.mesh().triangles[face];
  const auto& v = object.mesh().vertices;
  std::array<double, 3> side;
  for (int k = 0; k < 3; ++k) side[k] = plane.m.dot(v[t[k]] - plane.c);
  std::array<Eigen::Vector3d, 4> crossings;
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3;
    if (side[k] == 0.0) crossings[count++] = v[t[k]];
    if ((side[k] < 0.0 && side[k1] > 0.0) || (side[k] > 0.0 && side[k1] < 0.0)) {
      const double s = side[k] / (side[k] - side[k1]);
      crossings[count++] = v[t[k]] + s * (v[t[k1]] - v[t[k]]);
    }
  }
  FaceCut cut;
  if (count == 0) return cut;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d p_lo = crossings[0];
  Eigen::Vector3d p_hi = crossings[0];
  for (int i = 0; i < count; ++i) {
    const double a = plane.Angle(crossings[i]);
    if (a < lo) {
      lo = a;
      p_lo = crossings[i];
    }
    if (a > hi) {
      hi = a;
      p_hi = crossings[i];
    }
  }
  cut.ok = true;
  if (hi - lo <= kPi) {
    cut.lo = lo;
    cut.hi = hi;
    cut.p_hi = p_hi;
    return cut;
  }
  // The face's cut (an arc shorter than pi on a star-shaped mesh) crosses the wrap at +-pi:
  // it runs from `hi` up through pi to `lo` + 2 pi. It can meet the path's range
  // [-pi/2, pi/2] at one end only.
  if (hi <= 0.5 * kPi) {
    cut.lo = hi;
    cut.hi = lo + 2.0 * kPi;
    cut.p_hi = p_lo;
  } else if (lo >= -0.5 * kPi) {
    cut.lo = hi - 2.0 * kPi;
    cut.hi = lo;
    cut.p_hi = p_lo;
  } else {
    cut.ok = false;
  }
  return cut;
}

}  // namespace

SurfacePathResult SurfacePathFactory::MakeRadialPath(const SurfacePoint& start_in,
                                                     const SurfacePoint& end_in) const {
  const ObjectModel& object = *object_;
  const double size = (object.bbox_max() - object.bbox_min()).norm();
  SurfacePathResult result;
  // Keeps a point whose face holds it; otherwise replaces it by its radial ray cast.
  auto on_surface = [&](const SurfacePoint& point, SurfacePoint* out) {
    if (point.face >= 0 && point.face < object.num_triangles()) {
      const Eigen::Vector3i& t = object.mesh().triangles[point.face];
      const auto& v = object.mesh().vertices;
      const Eigen::Vector3d& n = object.face_normal(point.face);
      bool inside = std::abs(n.dot(point.p_OS - v[t[0]])) <= 1e-9 * size;
      for (int k = 0; k < 3 && inside; ++k) {
        const Eigen::Vector3d edge = v[t[(k + 1) % 3]] - v[t[k]];
        inside = n.cross(edge).dot(point.p_OS - v[t[k]]) >= -1e-9 * size * edge.norm();
      }
      if (inside) {
        *out = point;
        out->n_O = n;
        return true;
      }
    }
    const auto cast = object.RadialRayCast(point.p_OS - object.reference_point());
    if (!cast) return false;
    *out = *cast;
    return true;
  };
  SurfacePoint start;
  SurfacePoint end;
  if (!on_surface(start_in, &start) || !on_surface(end_in, &end)) {
    result.message = "a path endpoint is at the reference point";
    result.status = SolverStatus::kInfeasible;
    return result;
  }
  CutPlane plane;
  plane.c = object.reference_point();
  const Eigen::Vector3d u0 = (start.p_OS - plane.c).normalized();
  const Eigen::Vector3d u1 = (end.p_OS - plane.c).normalized();
  const Eigen::Vector3d cross = u0.cross(u1);
  const double sin_theta = cross.norm();
  const double cos_theta = u0.dot(u1);
  constexpr double kParallel = 1e-12;
  if (sin_theta < kParallel && cos_theta > 0.0) {
    // One direction: on a star-shaped object, one surface point.
    result.path = SurfacePath(SurfacePathMethod::kRadial, {start, end});
    result.status = SolverStatus::kSuccess;
    return result;
  }
  if (sin_theta < kParallel) {
    int axis = 0;
    u0.cwiseAbs().minCoeff(&axis);
    plane.m = u0.cross(Eigen::Vector3d::Unit(axis)).normalized();
  } else {
    plane.m = cross / sin_theta;
  }
  const double theta = sin_theta < kParallel ? kPi : std::atan2(sin_theta, cos_theta);
  // Rotate u0 by theta / 2 about m to the middle direction.
  const Eigen::Vector3d w = plane.m.cross(u0);
  plane.e1 = std::cos(0.5 * theta) * u0 + std::sin(0.5 * theta) * w;
  plane.e2 = plane.m.cross(plane.e1);
  const double theta_start = -0.5 * theta;
  const double theta_end = 0.5 * theta;

  constexpr double kAngleTolerance = 1e-10;
  // The face whose cut continues the path beyond angle `angle`, searched among `face`, its
  // edge neighbours and the faces around its vertices; -1 if none.
  auto next_face = [&](int face, double angle) {
    int best = -1;
    double best_hi = angle + kAngleTolerance;
    auto consider = [&](int f) {
      const FaceCut cut = CutFace(object, f, plane);
      if (cut.ok && cut.lo <= angle + kAngleTolerance && cut.hi > best_hi) {
        best = f;
        best_hi = cut.hi;
      }
    };
    consider(face);
    for (int k = 0; k < 3; ++k) consider(neighbor_[face][k]);
    if (best >= 0) return best;
    const Eigen::Vector3i& t = object.mesh().triangles[face];
    for (int k = 0; k < 3; ++k) {
      for (int q = vertex_face_start_[t[k]]; q < vertex_face_start_[t[k] + 1]; ++q) {
        consider(vertex_faces_[q]);
      }
    }
    if (best >= 0) return best;
    // Rare (a cut through a vertex into a face not adjacent to `face`): cast a ray just
    // past the angle.
    const auto cast = object.RadialRayCast(plane.Direction(angle + 1e-9));
    if (cast) consider(cast->face);
    return best;
  };

  std::vector<SurfacePoint> points{start};
  int face = next_face(start.face, theta_start);
  const int max_steps = object.num_triangles() + 8;
  for (int step = 0; face >= 0; ++step) {
    if (step > max_steps) {
      face = -1;
      break;
    }
    const FaceCut cut = CutFace(object, face, plane);
    points.back().face = face;
    points.back().n_O = object.face_normal(face);
    if (cut.hi >= theta_end - kAngleTolerance) break;
    SurfacePoint crossing;
    crossing.p_OS = cut.p_hi;
    points.push_back(crossing);
    face = next_face(face, cut.hi);
  }
  if (face < 0) {
    result.status = SolverStatus::kNumericalFailure;
    result.message = "the radial face walk lost the cut plane (degenerate mesh?)";
    return result;
  }
  points.push_back(end);
  result.path = SurfacePath(SurfacePathMethod::kRadial, std::move(points));
  result.status = SolverStatus::kSuccess;
  return result;
}

}  // namespace dexplan
