// SPDX-License-Identifier: BSD-3-Clause
#include "core/object_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "core/errors.h"
#include "core/ray_triangle.h"

namespace dexplan {
namespace {

// A triangle is degenerate when twice its area is below this fraction of its longest
// edge squared, i.e. its height is below 1e-10 of its longest edge.
constexpr double kDegenerateRelativeTolerance = 1e-10;
// c is strictly inside every face plane by more than this fraction of the bbox diagonal.
constexpr double kStarMarginRelativeTolerance = 1e-9;
// A closed mesh must enclose more than this fraction of (bbox diagonal)^3.
constexpr double kMinVolumeRelative = 1e-12;
// Barycentric slack of the ray-triangle test, so that a ray through a shared edge or vertex
// still hits at least one of the triangles despite rounding.
constexpr double kRayBarycentricTolerance = 1e-9;

struct DirectedEdge {
  int lo = 0;       // smaller vertex index
  int hi = 0;       // larger vertex index
  int face = 0;     // triangle that uses it
  bool forward = true;  // true if the triangle traverses it lo -> hi
};

std::string Fmt(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z());
}

// Calls visit(f, a, b, c) for every face of `object` in index order.
template <typename Visitor>
void ForEachFace(const ObjectModel& object, Visitor&& visit) {
  const TriangleMesh& mesh = object.mesh();
  for (int f = 0; f < object.num_triangles(); ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    visit(f, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  }
}

ClosestPoint ToClosestPoint(const ObjectModel& object,
                            const internal::ClosestTriangleSearch& search) {
  ClosestPoint out;
  out.point.p_OS = search.point;
  out.point.face = search.face;
  out.point.n_O = object.face_normal(search.face);
  out.distance = std::sqrt(search.squared_distance);
  return out;
}

// The radial ray cast over the faces that for_each_candidate(origin, u, tolerance, visit)
// passes to visit(f, a, b, c): all faces, or the tree's candidates.
template <typename CandidateEnumerator>
std::optional<SurfacePoint> RadialRayCastOver(const ObjectModel& object,
                                              const Eigen::Vector3d& u_O,
                                              CandidateEnumerator&& for_each_candidate) {
  const double length = u_O.norm();
  if (!(length > 0.0) || !std::isfinite(length)) return std::nullopt;
  const Eigen::Vector3d u = u_O / length;
  const Eigen::Vector3d& origin = object.reference_point();
  const double size = (object.bbox_max() - object.bbox_min()).norm();

  // Möller–Trumbore over the faces, keeping only exits (u·n > 0). Two candidates: the
  // farthest hit strictly inside a triangle and the farthest within the barycentric
  // tolerance. The tolerant hit catches rays through shared edges and vertices; the strict
  // one is preferred when both describe the same exit, because a tolerant hit on a
  // neighbouring face's plane lies slightly off the surface.
  internal::RadialExitSearch search;
  search.t_min = 1e-12 * size;
  for_each_candidate(origin, u, kRayBarycentricTolerance,
                     [&](int f, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
                       if (object.face_normal(f).dot(u) <= 0.0) return;
                       search.Offer(f, IntersectLineTriangle(origin, u, a, b, c,
                                                             kRayBarycentricTolerance));
                     });
  if (search.best_tolerant_face < 0) return std::nullopt;
  double t = search.best_tolerant_t;
  int face = search.best_tolerant_face;
  if (search.best_strict_face >= 0 &&
      search.best_strict_t >= search.best_tolerant_t - 1e-9 * size) {
    t = search.best_strict_t;
    face = search.best_strict_face;
  }
  SurfacePoint out;
  out.p_OS = origin + t * u;
  out.n_O = object.face_normal(face);
  out.face = face;
  return out;
}

// Enumerates all faces, for the brute-force references.
struct AllFaces {
  const ObjectModel& object;
  template <typename Visitor>
  void operator()(const Eigen::Vector3d& /*origin*/, const Eigen::Vector3d& /*direction*/,
                  double /*tolerance*/, Visitor&& visit) const {
    ForEachFace(object, visit);
  }
};

std::optional<MeshLineCrossing> ToLineCrossing(const internal::NearestCrossingSearch& search) {
  if (search.face < 0) return std::nullopt;
  return MeshLineCrossing{search.t, search.face};
}

}  // namespace

ObjectModel::ObjectModel(std::string name, TriangleMesh mesh, const std::string& source,
                         std::optional<Eigen::Vector3d> reference_point,
                         std::optional<double> rho)
    : name_(std::move(name)), mesh_(std::move(mesh)) {
  const int nv = num_vertices();
  const int nt = num_triangles();
  if (nv == 0 || nt == 0) {
    throw InputError(fmt::format("{}: the mesh is empty ({} vertices, {} triangles)", source,
                                 nv, nt));
  }
  for (int i = 0; i < nv; ++i) {
    if (!mesh_.vertices[i].allFinite()) {
      throw InputError(fmt::format("{}: vertex {} has a non-finite coordinate {}", source, i,
                                   Fmt(mesh_.vertices[i])));
    }
  }

  // Bounding box over the vertices that triangles use, so a stray vertex cannot change rho.
  std::vector<bool> used(nv, false);
  for (int f = 0; f < nt; ++f) {
    const Eigen::Vector3i& t = mesh_.triangles[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv) {
        throw InputError(fmt::format(
            "{}: triangle {} has vertex index {} out of range (the mesh has {} vertices)",
            source, f, t[k], nv));
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      throw InputError(fmt::format("{}: triangle {} repeats a vertex ({}, {}, {})", source, f,
                                   t[0], t[1], t[2]));
    }
    for (int k = 0; k < 3; ++k) used[t[k]] = true;
  }
  bbox_min_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  bbox_max_ = -bbox_min_;
  for (int i = 0; i < nv; ++i) {
    if (!used[i]) continue;
    bbox_min_ = bbox_min_.cwiseMin(mesh_.vertices[i]);
    bbox_max_ = bbox_max_.cwiseMax(mesh_.vertices[i]);
  }
  const double diagonal = (bbox_max_ - bbox_min_).norm();

  for (int f = 0; f < nt; ++f) {
    const Eigen::Vector3i& t = mesh_.triangles[f];
    const Eigen::Vector3d& a = mesh_.vertices[t[0]];
    const Eigen::Vector3d& b = mesh_.vertices[t[1]];
    const Eigen::Vector3d& c = mesh_.vertices[t[2]];
    const double longest =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    const double twice_area = (b - a).cross(c - a).norm();
    if (!(twice_area > kDegenerateRelativeTolerance * longest)) {
      throw InputError(fmt::format(
          "{}: triangle {} ({}, {}, {}) is degenerate (zero area, vertices collinear)", source,
          f, t[0], t[1], t[2]));
    }
  }

  // Topology: every undirected edge is used by exactly two triangles, once in each
  // direction.
  std::vector<DirectedEdge> edges;
  edges.reserve(3 * static_cast<std::size_t>(nt));
  for (int f = 0; f < nt; ++f) {
    const Eigen::Vector3i& t = mesh_.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int from = t[k];
      const int to = t[(k + 1) % 3];
      edges.push_back({std::min(from, to), std::max(from, to), f, from < to});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const DirectedEdge& x, const DirectedEdge& y) {
    return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face);
  });
  // Non-manifold edges are reported before open ones: a fin glued to a closed surface is
  // better described by its shared edge than by its free ones.
  std::size_t first_open = edges.size();
  std::size_t first_misoriented = edges.size();
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    const std::size_t count = j - i;
    if (count > 2) {
      throw InputError(fmt::format(
          "{}: the mesh is non-manifold: edge ({}, {}) is shared by {} triangles (faces {}, "
          "{}, {}, ...), expected exactly 2",
          source, edges[i].lo, edges[i].hi, count, edges[i].face, edges[i + 1].face,
          edges[i + 2].face));
    }
    if (count == 1 && first_open == edges.size()) first_open = i;
    if (count == 2 && edges[i].forward == edges[i + 1].forward &&
        first_misoriented == edges.size()) {
      first_misoriented = i;
    }
    i = j;
  }
  if (first_open != edges.size()) {
    const DirectedEdge& e = edges[first_open];
    throw InputError(fmt::format(
        "{}: the mesh is open: edge ({}, {}) is used only by triangle {}, expected a closed "
        "surface (every edge shared by exactly 2 triangles)",
        source, e.lo, e.hi, e.face));
  }
  if (first_misoriented != edges.size()) {
    const DirectedEdge& e = edges[first_misoriented];
    const int from = e.forward ? e.lo : e.hi;
    const int to = e.forward ? e.hi : e.lo;
    throw InputError(fmt::format(
        "{}: inconsistent orientation: triangles {} and {} both traverse edge {} -> {}; "
        "adjacent triangles must list a shared edge in opposite directions",
        source, e.face, edges[first_misoriented + 1].face, from, to));
  }

  // Signed volume and volume centroid by the divergence theorem, about the bbox centre to
  // limit cancellation.
  const Eigen::Vector3d o = 0.5 * (bbox_min_ + bbox_max_);
  double six_volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& t : mesh_.triangles) {
    const Eigen::Vector3d a = mesh_.vertices[t[0]] - o;
    const Eigen::Vector3d b = mesh_.vertices[t[1]] - o;
    const Eigen::Vector3d c = mesh_.vertices[t[2]] - o;
    const double tet = a.dot(b.cross(c));
    six_volume += tet;
    moment += tet * (a + b + c);
  }
  volume_ = six_volume / 6.0;
  if (!(std::abs(volume_) > kMinVolumeRelative * diagonal * diagonal * diagonal)) {
    throw InputError(fmt::format("{}: the mesh encloses no volume (signed volume {} m^3)",
                                 source, volume_));
  }
  const Eigen::Vector3d centroid = o + moment / (4.0 * six_volume);
  if (volume_ < 0.0) {
    for (Eigen::Vector3i& t : mesh_.triangles) std::swap(t[1], t[2]);
    volume_ = -volume_;
  }

  normals_.resize(nt);
  areas_.resize(nt);
  cumulative_area_.resize(nt);
  total_area_ = 0.0;
  for (int f = 0; f < nt; ++f) {
    const Eigen::Vector3i& t = mesh_.triangles[f];
    const Eigen::Vector3d& a = mesh_.vertices[t[0]];
    const Eigen::Vector3d cross = (mesh_.vertices[t[1]] - a).cross(mesh_.vertices[t[2]] - a);
    const double norm = cross.norm();
    normals_[f] = cross / norm;
    areas_[f] = 0.5 * norm;
    total_area_ += areas_[f];
    cumulative_area_[f] = total_area_;
  }

  if (reference_point) {
    if (!reference_point->allFinite()) {
      throw InputError(fmt::format("{}: reference point {} is not finite", source,
                                   Fmt(*reference_point)));
    }
    reference_point_ = *reference_point;
  } else {
    reference_point_ = centroid;
  }

  if (rho) {
    if (!std::isfinite(*rho) || !(*rho > 0.0)) {
      throw InputError(
          fmt::format("{}: rho must be a positive finite number (m), got {}", source, *rho));
    }
    rho_ = *rho;
  } else {
    rho_ = 0.0;
    for (int i = 0; i < nv; ++i) {
      if (used[i]) rho_ = std::max(rho_, (mesh_.vertices[i] - reference_point_).norm());
    }
  }

  star_margin_ = std::numeric_limits<double>::infinity();
  for (int f = 0; f < nt; ++f) {
    const Eigen::Vector3d& a = mesh_.vertices[mesh_.triangles[f][0]];
    star_margin_ = std::min(star_margin_, normals_[f].dot(a - reference_point_));
  }
  star_shaped_ = star_margin_ > kStarMarginRelativeTolerance * diagonal;
  bvh_ = internal::TriangleBvh(mesh_.vertices, mesh_.triangles);
}

SurfacePoint ObjectModel::SampleSurface(RandomGenerator* rng) const {
  DEXPLAN_DEMAND(rng != nullptr);
  DEXPLAN_DEMAND(!cumulative_area_.empty());
  const double r = rng->Uniform01() * total_area_;
  const auto it = std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), r);
  const int face = std::min(static_cast<int>(it - cumulative_area_.begin()),
                            num_triangles() - 1);
  const Eigen::Vector3i& t = mesh_.triangles[face];
  // Uniform in the triangle: s = sqrt(r1) makes the density proportional to area.
  const double s = std::sqrt(rng->Uniform01());
  const double r2 = rng->Uniform01();
  SurfacePoint out;
  out.p_OS = (1.0 - s) * mesh_.vertices[t[0]] + (s * (1.0 - r2)) * mesh_.vertices[t[1]] +
             (s * r2) * mesh_.vertices[t[2]];
  out.n_O = normals_[face];
  out.face = face;
  return out;
}

ClosestPoint ObjectModel::FindClosestPoint(const Eigen::Vector3d& p_OQ) const {
  DEXPLAN_DEMAND(!mesh_.triangles.empty());
  internal::ClosestTriangleSearch search;
  bvh_.FindClosest(p_OQ, &search);
  return ToClosestPoint(*this, search);
}

double ObjectModel::WindingNumber(const Eigen::Vector3d& p_OQ) const {
  // tan(omega / 2) = a . (b x c) / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|) for the
  // triangle's vertices a, b, c relative to the query point; atan2 keeps the quadrant, so
  // omega is the signed solid angle in (-2 pi, 2 pi), positive when the query point is on
  // the inner side of an outward-wound face.
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh_.triangles) {
    const Eigen::Vector3d a = mesh_.vertices[t[0]] - p_OQ;
    const Eigen::Vector3d b = mesh_.vertices[t[1]] - p_OQ;
    const Eigen::Vector3d c = mesh_.vertices[t[2]] - p_OQ;
    const double la = a.norm();
    const double lb = b.norm();
    const double lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * std::numbers::pi);
}

std::optional<SurfacePoint> ObjectModel::RadialRayCast(const Eigen::Vector3d& u_O) const {
  return RadialRayCastOver(*this, u_O,
                           [this](const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                                  double tolerance, auto&& visit) {
                             bvh_.ForEachLineCandidate(origin, u, tolerance, visit);
                           });
}

std::optional<MeshLineCrossing> ObjectModel::NearestLineCrossing(
    const Eigen::Vector3d& origin_O, const Eigen::Vector3d& direction_O,
    double barycentric_tolerance) const {
  internal::NearestCrossingSearch search;
  bvh_.ForEachLineCandidate(
      origin_O, direction_O, barycentric_tolerance,
      [&](int f, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
        search.Offer(f, IntersectLineTriangle(origin_O, direction_O, a, b, c,
                                              barycentric_tolerance));
      });
  return ToLineCrossing(search);
}

namespace internal {

ClosestPoint FindClosestPointBruteForce(const ObjectModel& object, const Eigen::Vector3d& p_OQ) {
  DEXPLAN_DEMAND(object.num_triangles() > 0);
  ClosestTriangleSearch search;
  ForEachFace(object, [&](int f, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) { search.Offer(f, p_OQ, a, b, c); });
  return ToClosestPoint(object, search);
}

std::optional<SurfacePoint> RadialRayCastBruteForce(const ObjectModel& object,
                                                    const Eigen::Vector3d& u_O) {
  return RadialRayCastOver(object, u_O, AllFaces{object});
}

std::optional<MeshLineCrossing> NearestLineCrossingBruteForce(
    const ObjectModel& object, const Eigen::Vector3d& origin_O,
    const Eigen::Vector3d& direction_O, double barycentric_tolerance) {
  NearestCrossingSearch search;
  ForEachFace(object, [&](int f, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
    search.Offer(f, IntersectLineTriangle(origin_O, direction_O, a, b, c,
                                          barycentric_tolerance));
  });
  return ToLineCrossing(search);
}

}  // namespace internal
}  // namespace dexplan
