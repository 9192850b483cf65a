// SPDX-License-Identifier: BSD-3-Clause
// The bounding-box tree must give bit-identical answers to the loops over all faces.
#include "core/triangle_bvh.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/object_model.h"
#include "core/random.h"
#include "core/ray_triangle.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using internal::ClosestTriangleSearch;
using internal::NearestCrossingSearch;
using internal::TriangleBvh;

bool SameBits(double x, double y) {
  return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}

bool SameBits(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  return SameBits(x.x(), y.x()) && SameBits(x.y(), y.y()) && SameBits(x.z(), y.z());
}

std::string Show(const Eigen::Vector3d& v) {
  return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", v.x(), v.y(), v.z());
}

// Counts mismatches between the tree and the reference and keeps the first few messages,
// so that a failure does not print thousands of lines.
class Mismatches {
 public:
  void Add(const std::string& what) {
    if (count_++ < 5) messages_ += what + "\n";
  }
  int count() const { return count_; }
  ~Mismatches() { EXPECT_EQ(count_, 0) << messages_; }

 private:
  int count_ = 0;
  std::string messages_;
};

void CompareClosest(const ObjectModel& object, const Eigen::Vector3d& p, Mismatches* out) {
  const ClosestPoint tree = object.FindClosestPoint(p);
  const ClosestPoint reference = internal::FindClosestPointBruteForce(object, p);
  if (tree.point.face != reference.point.face || !SameBits(tree.point.p_OS, reference.point.p_OS) ||
      !SameBits(tree.distance, reference.distance) ||
      !SameBits(tree.point.n_O, reference.point.n_O)) {
    out->Add(fmt::format("closest to {}: tree face {} {}, reference face {} {}", Show(p),
                         tree.point.face, Show(tree.point.p_OS), reference.point.face,
                         Show(reference.point.p_OS)));
  }
}

void CompareRay(const ObjectModel& object, const Eigen::Vector3d& u, Mismatches* out) {
  const std::optional<SurfacePoint> tree = object.RadialRayCast(u);
  const std::optional<SurfacePoint> reference = internal::RadialRayCastBruteForce(object, u);
  if (tree.has_value() != reference.has_value() ||
      (tree.has_value() && (tree->face != reference->face ||
                            !SameBits(tree->p_OS, reference->p_OS)))) {
    out->Add(fmt::format("ray {}: tree face {}, reference face {}", Show(u),
                         tree ? tree->face : -1, reference ? reference->face : -1));
  }
}

void CompareLine(const ObjectModel& object, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& direction, double tolerance, Mismatches* out) {
  const std::optional<MeshLineCrossing> tree =
      object.NearestLineCrossing(origin, direction, tolerance);
  const std::optional<MeshLineCrossing> reference =
      internal::NearestLineCrossingBruteForce(object, origin, direction, tolerance);
  if (tree.has_value() != reference.has_value() ||
      (tree.has_value() && (tree->face != reference->face || !SameBits(tree->t, reference->t)))) {
    out->Add(fmt::format("line {} + t {} (tol {}): tree face {}, reference face {}",
                         Show(origin), Show(direction), tolerance, tree ? tree->face : -1,
                         reference ? reference->face : -1));
  }
}

// Every face IntersectLineTriangle accepts must be among the tree's candidates.
void ExpectCandidatesCoverAcceptedFaces(const TriangleMesh& mesh, const TriangleBvh& bvh,
                                        const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& direction, double tolerance,
                                        Mismatches* out) {
  std::vector<bool> visited(mesh.triangles.size(), false);
  bvh.ForEachLineCandidate(origin, direction, tolerance,
                           [&](int f, const Eigen::Vector3d&, const Eigen::Vector3d&,
                               const Eigen::Vector3d&) { visited[f] = true; });
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    const bool accepted = IntersectLineTriangle(origin, direction, mesh.vertices[t[0]],
                                                mesh.vertices[t[1]], mesh.vertices[t[2]],
                                                tolerance)
                              .has_value();
    if (accepted && !visited[f]) {
      out->Add(fmt::format("line {} + t {} (tol {}): face {} accepted but not visited",
                           Show(origin), Show(direction), tolerance, f));
    }
  }
}

// Points around and on the object: uniform in a box 1.5 times the bounding box, surface
// samples, vertices and edge midpoints pushed out and in along the face normal.
std::vector<Eigen::Vector3d> QueryPoints(const ObjectModel& object, int n, RandomGenerator* rng) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d centre = 0.5 * (object.bbox_min() + object.bbox_max());
  const Eigen::Vector3d half = 0.75 * (object.bbox_max() - object.bbox_min());
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = rng->Uniform(centre[k] - half[k], centre[k] + half[k]);
    points.push_back(p);
    const SurfacePoint s = object.SampleSurface(rng);
    points.push_back(s.p_OS);
    points.push_back(s.p_OS + rng->Uniform(-0.1, 0.1) * half.norm() * s.n_O);
  }
  const TriangleMesh& mesh = object.mesh();
  for (int f = 0; f < object.num_triangles() && f < 2000; ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const double offset = (f % 3 - 1) * 0.01 * half.norm();
    points.push_back(a);
    points.push_back(0.5 * (a + b));
    points.push_back(a + offset * object.face_normal(f));
    points.push_back(0.5 * (a + b) + offset * object.face_normal(f));
  }
  return points;
}

// Runs all three queries against their references on `object`.
void CompareAllQueries(const ObjectModel& object, int n, std::uint64_t seed) {
  RandomGenerator rng(seed);
  Mismatches closest, rays, lines, coverage;
  const TriangleMesh& mesh = object.mesh();
  const TriangleBvh bvh(mesh.vertices, mesh.triangles);
  for (const Eigen::Vector3d& p : QueryPoints(object, n, &rng)) CompareClosest(object, p, &closest);

  const Eigen::Vector3d& c = object.reference_point();
  for (int i = 0; i < n; ++i) CompareRay(object, rng.UnitVector(), &rays);
  for (int f = 0; f < object.num_triangles() && f < 2000; ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    CompareRay(object, mesh.vertices[t[0]] - c, &rays);  // through vertices
    CompareRay(object, 0.5 * (mesh.vertices[t[0]] + mesh.vertices[t[1]]) - c, &rays);  // edges
  }

  const double size = (object.bbox_max() - object.bbox_min()).norm();
  for (double tolerance : {1e-12, 1e-9, 0.0}) {
    for (int i = 0; i < n / 2; ++i) {
      const Eigen::Vector3d origin = c + rng.Uniform(0.0, size) * rng.UnitVector();
      const Eigen::Vector3d direction = rng.UnitVector();
      CompareLine(object, origin, direction, tolerance, &lines);
      ExpectCandidatesCoverAcceptedFaces(mesh, bvh, origin, direction, tolerance, &coverage);
      // The tangent-plane chart: from a point just off the surface, along the inward normal
      // of its face tilted a little.
      const SurfacePoint s = object.SampleSurface(&rng);
      const Eigen::Vector3d tangent = s.n_O.unitOrthogonal();
      const Eigen::Vector3d chart_origin =
          s.p_OS + rng.Uniform(-0.2, 0.2) * size * tangent +
          rng.Uniform(-0.01, 0.01) * size * s.n_O;
      const Eigen::Vector3d chart_direction =
          (-s.n_O + rng.Uniform(-0.3, 0.3) * s.n_O.cross(tangent)).normalized();
      CompareLine(object, chart_origin, chart_direction, tolerance, &lines);
      // Lines through a vertex and through an edge point, and lines nearly parallel to a
      // face: the hard cases for the padding of the boxes.
      const int f = static_cast<int>(rng.UniformIndex(object.num_triangles()));
      const Eigen::Vector3i& t = mesh.triangles[f];
      const Eigen::Vector3d& a = mesh.vertices[t[0]];
      const Eigen::Vector3d& b = mesh.vertices[t[1]];
      const Eigen::Vector3d through_vertex = a - rng.Uniform(0.0, size) * direction;
      CompareLine(object, through_vertex, direction, tolerance, &lines);
      ExpectCandidatesCoverAcceptedFaces(mesh, bvh, through_vertex, direction, tolerance,
                                         &coverage);
      const Eigen::Vector3d edge_point = a + rng.Uniform01() * (b - a);
      CompareLine(object, edge_point + direction, direction, tolerance, &lines);
      // Near the parallel limit (|det| ~ 1e-14 |e1| |e2|) and from far along the line,
      // rounding lets IntersectLineTriangle accept faces the line passes at a distance of
      // a fair fraction of an edge.
      const Eigen::Vector3d& n = object.face_normal(f);
      const double tilt = std::pow(10.0, -rng.Uniform(12.0, 14.5));
      const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
      const Eigen::Vector3d along = std::cos(angle) * (b - a).normalized() +
                                    std::sin(angle) * n.cross(b - a).normalized();
      const Eigen::Vector3d grazing = (along + tilt * n).normalized();
      const Eigen::Vector3d grazing_origin = edge_point +
                                             rng.Uniform(-1e-13, 1e-13) * size * n -
                                             rng.Uniform(0.0, 100.0) * size * grazing;
      CompareLine(object, grazing_origin, grazing, tolerance, &lines);
      ExpectCandidatesCoverAcceptedFaces(mesh, bvh, grazing_origin, grazing, tolerance,
                                         &coverage);
    }
  }
}

// Distance from the line o + t d (|d| = 1, |t| <= reach) to the box [lo, hi], by ternary
// search on the convex distance along the line.
double LineBoxDistance(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                       const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double reach) {
  const auto distance = [&](double t) {
    const Eigen::Vector3d p = o + t * d;
    return ((lo - p).cwiseMax(0.0) + (p - hi).cwiseMax(0.0)).norm();
  };
  return test::MinimumOfUnimodal(distance, -reach, reach);
}

TEST(TriangleBvhTest, GrazingLinesFromFarAwayVisitEveryAcceptedFace) {
  // Lines within 1e-12 to 3e-15 rad of a face's plane, from up to 100 object sizes away:
  // rounding in IntersectLineTriangle then accepts some faces the line passes at a fair
  // fraction of an edge, and the tree must still visit them.
  const TriangleMesh mesh = MakeIcosphere(1.0, 2);
  const TriangleBvh bvh(mesh.vertices, mesh.triangles);
  RandomGenerator rng(9);
  Mismatches coverage;
  int accepted = 0;
  int accepted_far_from_the_face = 0;
  for (int i = 0; i < 100000; ++i) {
    const int f = static_cast<int>(rng.UniformIndex(mesh.triangles.size()));
    const Eigen::Vector3i& t = mesh.triangles[f];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    const Eigen::Vector3d along =
        std::cos(angle) * (b - a).normalized() + std::sin(angle) * n.cross(b - a).normalized();
    const Eigen::Vector3d d =
        (along + std::pow(10.0, -rng.Uniform(12.0, 14.5)) * n).normalized();
    const Eigen::Vector3d p =
        a + rng.Uniform(-1.0, 2.0) * (b - a) + rng.Uniform(-1.0, 2.0) * (c - a);
    const Eigen::Vector3d o = p + rng.Uniform(-1e-13, 1e-13) * n - rng.Uniform(0.0, 200.0) * d;
    if (!IntersectLineTriangle(o, d, a, b, c, 0.0).has_value()) continue;
    ++accepted;
    const double edge = (b - a).norm();
    if (LineBoxDistance(o, d, a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c), 1e3) >
        1e-3 * edge) {
      ++accepted_far_from_the_face;
    }
    ExpectCandidatesCoverAcceptedFaces(mesh, bvh, o, d, 0.0, &coverage);
  }
  EXPECT_GT(accepted, 100);
  EXPECT_GT(accepted_far_from_the_face, 0);  // the case the padding is for does occur
}

TEST(TriangleBvhTest, FineSphereMatchesBruteForce) {
  CompareAllQueries(ObjectModel("sphere", MakeIcosphere(0.035, 4)), 2000, 1);
}

TEST(TriangleBvhTest, BoxesMatchBruteForce) {
  CompareAllQueries(ObjectModel("box", MakeBox({0.04, 0.06, 0.1})), 2000, 2);
  // Many coplanar faces, a reference point off centre.
  CompareAllQueries(ObjectModel("box", SubdivideMesh(MakeBox({0.04, 0.06, 0.1}), 3), "box",
                                Eigen::Vector3d(0.01, -0.005, 0.02)),
                    2000, 3);
}

TEST(TriangleBvhTest, TorusMatchesBruteForce) {
  // The reference point, the centroid, lies outside the solid: rays cross it several times.
  CompareAllQueries(ObjectModel("torus", MakeTorus(0.05, 0.02, 48, 24)), 2000, 4);
}

TEST(TriangleBvhTest, CoarseMeshAlignedQueriesMatchBruteForce) {
  // A cube of 12 triangles with queries on a lattice: points equidistant from two or three
  // faces, rays through the vertices, edges and face diagonals, lines along the edges and
  // axes in the faces' planes. Ties are everywhere.
  const ObjectModel cube("cube", MakeBox({2, 2, 2}));
  const ObjectModel tilted("tilted", MakeBox({2, 2, 2}), "cube", Eigen::Vector3d(0.5, 0.25, 0));
  Mismatches closest, rays, lines;
  std::vector<Eigen::Vector3d> lattice;
  for (int x = -4; x <= 4; ++x) {
    for (int y = -4; y <= 4; ++y) {
      for (int z = -4; z <= 4; ++z) lattice.emplace_back(0.5 * x, 0.5 * y, 0.5 * z);
    }
  }
  for (const ObjectModel* object : {&cube, &tilted}) {
    for (const Eigen::Vector3d& p : lattice) {
      CompareClosest(*object, p, &closest);
      if (!p.isZero()) CompareRay(*object, p, &rays);
      for (int axis = 0; axis < 3; ++axis) {
        for (double tolerance : {1e-12, 1e-9, 0.0}) {
          CompareLine(*object, p, Eigen::Vector3d::Unit(axis), tolerance, &lines);
          CompareLine(*object, p, Eigen::Vector3d(1, 1, 1) - Eigen::Vector3d::Unit(axis),
                      tolerance, &lines);
          CompareLine(*object, p, Eigen::Vector3d(1, -1, 1), tolerance, &lines);
        }
      }
    }
  }
}

TEST(TriangleBvhTest, FarQueriesMatchBruteForce) {
  const ObjectModel sphere("sphere", MakeIcosphere(0.035, 3));
  Mismatches closest, lines;
  RandomGenerator rng(5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d far = rng.UnitVector() * rng.Uniform(1.0, 1e4);
    CompareClosest(sphere, far, &closest);
    CompareLine(sphere, far, rng.UnitVector(), 1e-12, &lines);
    CompareLine(sphere, far, -far.normalized(), 1e-12, &lines);  // towards the sphere
  }
  const ClosestPoint c = sphere.FindClosestPoint(Eigen::Vector3d(1e3, 0, 0));
  EXPECT_NEAR(c.distance, 1e3 - 0.035, 1e-9);
  ASSERT_TRUE(sphere.NearestLineCrossing(Eigen::Vector3d(1e3, 0, 0), -Eigen::Vector3d::UnitX(), 0)
                  .has_value());
  EXPECT_FALSE(sphere.NearestLineCrossing(Eigen::Vector3d(1e3, 1, 0), Eigen::Vector3d::UnitX(), 0)
                   .has_value());
}

// Brute-force results over raw triangle arrays, for meshes ObjectModel rejects.
void CompareRawMesh(const TriangleMesh& mesh, int n, std::uint64_t seed) {
  const TriangleBvh bvh(mesh.vertices, mesh.triangles);
  RandomGenerator rng(seed);
  Mismatches closest, lines, coverage;
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double size = (hi - lo).norm();
  std::vector<Eigen::Vector3d> points(mesh.vertices);
  for (int i = 0; i < n; ++i) {
    points.push_back(0.5 * (lo + hi) + rng.Uniform(0.0, size) * rng.UnitVector());
  }
  for (const Eigen::Vector3d& p : points) {
    ClosestTriangleSearch tree, reference;
    bvh.FindClosest(p, &tree);
    for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
      const Eigen::Vector3i& t = mesh.triangles[f];
      reference.Offer(f, p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    }
    if (tree.face != reference.face || !SameBits(tree.point, reference.point)) {
      closest.Add(fmt::format("closest to {}: tree face {}, reference face {}", Show(p),
                              tree.face, reference.face));
    }
    for (const Eigen::Vector3d& direction : {rng.UnitVector(), (0.5 * (lo + hi) - p).eval()}) {
      NearestCrossingSearch tree_line, reference_line;
      bvh.ForEachLineCandidate(p, direction, 1e-9,
                               [&](int f, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const Eigen::Vector3d& c) {
                                 tree_line.Offer(
                                     f, IntersectLineTriangle(p, direction, a, b, c, 1e-9));
                               });
      for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
        const Eigen::Vector3i& t = mesh.triangles[f];
        reference_line.Offer(f, IntersectLineTriangle(p, direction, mesh.vertices[t[0]],
                                                      mesh.vertices[t[1]], mesh.vertices[t[2]],
                                                      1e-9));
      }
      if (tree_line.face != reference_line.face || !SameBits(tree_line.t, reference_line.t)) {
        lines.Add(fmt::format("line {} + t {}: tree face {}, reference face {}", Show(p),
                              Show(direction), tree_line.face, reference_line.face));
      }
      ExpectCandidatesCoverAcceptedFaces(mesh, bvh, p, direction, 1e-9, &coverage);
    }
  }
}

TEST(TriangleBvhTest, MeshWithDegenerateTrianglesMatchesBruteForce) {
  TriangleMesh mesh = SubdivideMesh(MakeBox({1, 1, 1}), 2);
  const int n = static_cast<int>(mesh.vertices.size());
  // A zero-area sliver along an edge of the first face, and one with a repeated vertex.
  const Eigen::Vector3i t = mesh.triangles[0];  // a copy: triangles grows below
  mesh.vertices.push_back(0.5 * (mesh.vertices[t[0]] + mesh.vertices[t[1]]));
  mesh.triangles.emplace_back(t[0], t[1], n);
  mesh.triangles.emplace_back(t[2], t[2], t[0]);
  CompareRawMesh(mesh, 3000, 6);
}

TEST(TriangleBvhTest, OneTriangleMeshWorks) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  const TriangleBvh bvh(mesh.vertices, mesh.triangles);
  EXPECT_EQ(bvh.num_nodes(), 1);
  ClosestTriangleSearch search;
  bvh.FindClosest(Eigen::Vector3d(2, 2, 1), &search);
  EXPECT_EQ(search.face, 0);
  EXPECT_EQ(search.point, Eigen::Vector3d(0.5, 0.5, 0));
  CompareRawMesh(mesh, 1000, 7);
  // An empty tree visits nothing.
  const TriangleBvh empty;
  ClosestTriangleSearch none;
  empty.FindClosest(Eigen::Vector3d::Zero(), &none);
  EXPECT_EQ(none.face, -1);
}

TEST(TriangleBvhTest, LineQueriesVisitFewFaces) {
  // The trees must actually prune: a line through a fine sphere (20,480 faces) is offered a
  // few dozen faces at most (about a dozen: the leaves about its two crossings).
  const TriangleMesh mesh = MakeIcosphere(1.0, 5);
  const TriangleBvh bvh(mesh.vertices, mesh.triangles);
  RandomGenerator rng(8);
  long visited = 0;
  const int queries = 100;
  for (int i = 0; i < queries; ++i) {
    bvh.ForEachLineCandidate(0.5 * rng.UnitVector(), rng.UnitVector(), 1e-9,
                             [&](int, const Eigen::Vector3d&, const Eigen::Vector3d&,
                                 const Eigen::Vector3d&) { ++visited; });
  }
  EXPECT_LT(visited / queries, 48);
}

}  // namespace
}  // namespace dexplan
