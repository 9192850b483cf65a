// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/surface_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/object_model.h"
#include "core/random.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

SurfacePoint OnSurface(const ObjectModel& object, const Eigen::Vector3d& p) {
  return object.FindClosestPoint(p).point;
}

// An L-shaped prism, 6 x 4 x 3 cm with a 3 x 3 cm notch through its height (not
// star-shaped about its centroid, so paths are geodesics): 20 triangles, each split into 4
// by its edge midpoints `levels` times (20 * 4^levels flat triangles on the same surface).
TriangleMesh MakeLBlock(int levels) {
  const std::vector<Eigen::Vector2d> outline = {{-0.03, -0.02}, {0.03, -0.02}, {0.03, -0.01},
                                                {0.0, -0.01},   {0.0, 0.02},   {-0.03, 0.02}};
  TriangleMesh mesh;
  for (double z : {-0.015, 0.015}) {
    for (const Eigen::Vector2d& p : outline) mesh.vertices.emplace_back(p.x(), p.y(), z);
  }
  for (const Eigen::Vector3i& t : std::vector<Eigen::Vector3i>{{3, 4, 5}, {3, 5, 0}, {3, 0, 1},
                                                               {3, 1, 2}}) {
    mesh.triangles.emplace_back(t[2], t[1], t[0]);              // bottom, normal -z
    mesh.triangles.push_back(t + Eigen::Vector3i::Constant(6));  // top, normal +z
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    mesh.triangles.emplace_back(i, j, j + 6);
    mesh.triangles.emplace_back(i, j + 6, i + 6);
  }
  return SubdivideMesh(std::move(mesh), levels);
}

// Every polyline vertex and evaluated point is on the surface, each segment in the face it
// names, and the ends are the requested points.
void ExpectValidPath(const ObjectModel& object, const SurfacePath& path,
                     const SurfacePoint& start, const SurfacePoint& end) {
  ASSERT_GE(path.num_points(), 2);
  EXPECT_LT((path.Evaluate(0.0).p_OS - start.p_OS).norm(), 1e-12);
  EXPECT_LT((path.Evaluate(1.0).p_OS - end.p_OS).norm(), 1e-12);
  const auto& v = object.mesh().vertices;
  for (int i = 0; i + 1 < path.num_points(); ++i) {
    const SurfacePoint& point = path.points()[i];
    ASSERT_GE(point.face, 0);
    const Eigen::Vector3i& t = object.mesh().triangles[point.face];
    const Eigen::Vector3d& n = object.face_normal(point.face);
    EXPECT_EQ(point.n_O, n);
    for (const Eigen::Vector3d& q : {point.p_OS, path.points()[i + 1].p_OS}) {
      EXPECT_LT(std::abs(n.dot(q - v[t[0]])), 1e-12) << "segment " << i;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d edge = v[t[(k + 1) % 3]] - v[t[k]];
        EXPECT_GE(n.cross(edge).dot(q - v[t[k]]), -1e-12) << "segment " << i;
      }
    }
  }
  for (int k = 0; k <= 40; ++k) {
    const SurfacePoint p = path.Evaluate(k / 40.0);
    EXPECT_LT(object.FindClosestPoint(p.p_OS).distance, 1e-12) << "s = " << k / 40.0;
    EXPECT_EQ(p.n_O, object.face_normal(p.face));
  }
}

TEST(SurfacePathTest, PolylineIsParameterisedByArcLength) {
  std::vector<SurfacePoint> points(3);
  points[0].p_OS = Eigen::Vector3d(0, 0, 0);
  points[0].face = 4;
  points[1].p_OS = Eigen::Vector3d(1, 0, 0);
  points[1].face = 7;
  points[2].p_OS = Eigen::Vector3d(1, 3, 0);
  points[2].face = 9;
  const SurfacePath path(SurfacePathMethod::kRadial, points);
  EXPECT_DOUBLE_EQ(path.length(), 4.0);
  EXPECT_EQ(path.Evaluate(0.125).p_OS, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(path.Evaluate(0.125).face, 4);
  EXPECT_EQ(path.Evaluate(0.25).p_OS, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(path.Evaluate(0.5).p_OS, Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(path.Evaluate(0.5).face, 7);
  EXPECT_EQ(path.Evaluate(1.0).face, 9);
  EXPECT_EQ(path.Evaluate(2.0).p_OS, points[2].p_OS);
  EXPECT_EQ(path.Evaluate(-1.0).p_OS, points[0].p_OS);
  EXPECT_EQ(path.method(), SurfacePathMethod::kRadial);
  EXPECT_THROW(SurfacePath(SurfacePathMethod::kRadial, {points[0]}), InputError);
  points[1].p_OS.x() = std::nan("");
  EXPECT_THROW(SurfacePath(SurfacePathMethod::kRadial, points), InputError);
}

TEST(SurfacePathTest, FactoryPicksTheMethod) {
  const ObjectModel sphere("sphere", MakeIcosphere(0.035, 3));
  const ObjectModel torus("torus", MakeTorus(0.05, 0.02, 40, 16));
  EXPECT_EQ(SurfacePathFactory(sphere).method(), SurfacePathMethod::kRadial);
  EXPECT_EQ(SurfacePathFactory(sphere).geodesic_solver(), nullptr);
  EXPECT_EQ(SurfacePathFactory(torus).method(), SurfacePathMethod::kHeatGeodesic);
  EXPECT_NE(SurfacePathFactory(torus).geodesic_solver(), nullptr);
  SurfacePathOptions options;
  options.method = SurfacePathMethod::kHeatGeodesic;
  EXPECT_EQ(SurfacePathFactory(sphere, options).method(), SurfacePathMethod::kHeatGeodesic);
  options.method = SurfacePathMethod::kRadial;
  try {
    SurfacePathFactory factory(torus, options);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not star-shaped"), std::string::npos) << e.what();
  }
  options = {};
  options.geodesic.time_factor = -1.0;
  EXPECT_THROW(SurfacePathFactory(torus, options), InputError);
  EXPECT_EQ(ToString(SurfacePathMethod::kHeatGeodesic), "heat_geodesic");
}

// The radial path on a sphere is the central projection of the great circle: it lies in
// the plane through the centre and both points, with the great-circle length (the mesh is
// inscribed, so slightly shorter), and uniform in arc length.
TEST(SurfacePathTest, RadialPathOnSphereIsTheGreatCircle) {
  const double radius = 0.035;
  const ObjectModel sphere("sphere", MakeIcosphere(radius, 4));
  SurfacePathFactory factory(sphere);
  RandomGenerator rng(21);
  for (int q = 0; q < 10; ++q) {
    const SurfacePoint a = sphere.SampleSurface(&rng);
    const SurfacePoint b = sphere.SampleSurface(&rng);
    const SurfacePathResult result = factory.MakePath(a, b);
    ASSERT_EQ(result.status, SolverStatus::kSuccess) << result.message;
    const SurfacePath& path = result.path;
    EXPECT_EQ(path.method(), SurfacePathMethod::kRadial);
    ExpectValidPath(sphere, path, a, b);
    const Eigen::Vector3d m = a.p_OS.cross(b.p_OS).normalized();
    for (const SurfacePoint& p : path.points()) EXPECT_LT(std::abs(m.dot(p.p_OS)), 1e-12);
    const double angle = std::atan2(a.p_OS.cross(b.p_OS).norm(), a.p_OS.dot(b.p_OS));
    EXPECT_NEAR(path.length(), radius * angle, 0.005 * radius * angle);
    EXPECT_LE(path.length(), radius * angle);
    // Uniform parameterisation: chords of short steps have length L ds (up to the tiny
    // bend at edge crossings).
    for (int k = 0; k < 50; ++k) {
      const double s1 = k / 50.0;
      const double s2 = s1 + 1e-3;
      const double chord = (path.Evaluate(s2).p_OS - path.Evaluate(s1).p_OS).norm();
      EXPECT_NEAR(chord, path.length() * 1e-3, 1e-3 * path.length() * 1e-3);
    }
    // Monotone in angle: the direction turns from a to b without going back.
    double previous = -1.0;
    for (int k = 0; k <= 20; ++k) {
      const Eigen::Vector3d p = path.Evaluate(k / 20.0).p_OS;
      const double turned = std::atan2(a.p_OS.cross(p).norm(), a.p_OS.dot(p));
      EXPECT_GE(turned, previous - 1e-12);
      previous = turned;
    }
  }
}

TEST(SurfacePathTest, RadialPathOnBoxAndPencil) {
  const ObjectModel box("box", MakeBox(Eigen::Vector3d(0.08, 0.05, 0.03)));
  const ObjectModel pencil("pencil", MakePencil(0.15, 0.01, 0.02));
  for (const ObjectModel* object : {&box, &pencil}) {
    ASSERT_TRUE(object->is_star_shaped());
    SurfacePathFactory factory(*object);
    RandomGenerator rng(8);
    for (int q = 0; q < 20; ++q) {
      const SurfacePoint a = object->SampleSurface(&rng);
      const SurfacePoint b = object->SampleSurface(&rng);
      const SurfacePathResult result = factory.MakePath(a, b);
      ASSERT_EQ(result.status, SolverStatus::kSuccess) << result.message;
      ExpectValidPath(*object, result.path, a, b);
      // The path lies in the plane of c, a and b.
      const Eigen::Vector3d c = object->reference_point();
      const Eigen::Vector3d m = (a.p_OS - c).cross(b.p_OS - c).normalized();
      for (const SurfacePoint& p : result.path.points()) {
        EXPECT_LT(std::abs(m.dot(p.p_OS - c)), 1e-12);
      }
      EXPECT_GE(result.path.length(), (b.p_OS - a.p_OS).norm() - 1e-15);
    }
  }
}

TEST(SurfacePathTest, RadialPathThroughCornersAndAntipodes) {
  const ObjectModel box("box", MakeBox(Eigen::Vector3d(0.04, 0.04, 0.04)));
  SurfacePathFactory factory(box);
  // Corner to opposite corner: antipodal directions, and the cut goes through vertices.
  const SurfacePoint corner = OnSurface(box, Eigen::Vector3d(0.02, 0.02, 0.02));
  const SurfacePoint opposite = OnSurface(box, Eigen::Vector3d(-0.02, -0.02, -0.02));
  const SurfacePathResult result = factory.MakePath(corner, opposite);
  ASSERT_EQ(result.status, SolverStatus::kSuccess) << result.message;
  ExpectValidPath(box, result.path, corner, opposite);
  EXPECT_GT(result.path.length(), 0.04 * std::sqrt(3.0));
  // Centre of +x face to centre of -x face: antipodal, the plane is chosen by the factory.
  const SurfacePoint px = OnSurface(box, Eigen::Vector3d(0.02, 0.0, 0.0));
  const SurfacePoint nx = OnSurface(box, Eigen::Vector3d(-0.02, 0.0, 0.0));
  const SurfacePathResult across = factory.MakePath(px, nx);
  ASSERT_EQ(across.status, SolverStatus::kSuccess) << across.message;
  ExpectValidPath(box, across.path, px, nx);
  EXPECT_NEAR(across.path.length(), 0.08, 1e-12);  // half-width + side + half-width
  // Same point: a zero-length path.
  const SurfacePathResult same = factory.MakePath(px, px);
  ASSERT_EQ(same.status, SolverStatus::kSuccess);
  EXPECT_EQ(same.path.length(), 0.0);
  EXPECT_EQ(same.path.Evaluate(0.5).p_OS, px.p_OS);
  // Along an edge of the box: both endpoints on the edge x = y = 0.02.
  const SurfacePoint e1 = OnSurface(box, Eigen::Vector3d(0.02, 0.02, -0.01));
  const SurfacePoint e2 = OnSurface(box, Eigen::Vector3d(0.02, 0.02, 0.015));
  const SurfacePathResult edge = factory.MakePath(e1, e2);
  ASSERT_EQ(edge.status, SolverStatus::kSuccess) << edge.message;
  ExpectValidPath(box, edge.path, e1, e2);
  EXPECT_NEAR(edge.path.length(), 0.025, 1e-12);
}

// Two implementations of one quantity: on a sphere the radial path is the great circle,
// which is also the geodesic.
TEST(SurfacePathTest, RadialAndGeodesicAgreeOnSphere) {
  const ObjectModel sphere("sphere", MakeIcosphere(1.0, 5));
  SurfacePathFactory radial(sphere);
  SurfacePathOptions options;
  options.method = SurfacePathMethod::kHeatGeodesic;
  SurfacePathFactory geodesic(sphere, options);
  RandomGenerator rng(4);
  int compared = 0;
  while (compared < 6) {
    const SurfacePoint a = sphere.SampleSurface(&rng);
    const SurfacePoint b = sphere.SampleSurface(&rng);
    const double angle = std::atan2(a.p_OS.cross(b.p_OS).norm(), a.p_OS.dot(b.p_OS));
    // Near-antipodal pairs are left out: there the shortest path is ill-conditioned (at
    // the antipode every great circle is one), so small distance errors move it sideways.
    if (angle < 0.3 || angle > 2.4) continue;
    ++compared;
    const SurfacePathResult r = radial.MakePath(a, b);
    const SurfacePathResult g = geodesic.MakePath(a, b);
    ASSERT_EQ(r.status, SolverStatus::kSuccess);
    ASSERT_EQ(g.status, SolverStatus::kSuccess) << g.message;
    EXPECT_FALSE(g.used_edge_fallback);
    EXPECT_EQ(g.path.method(), SurfacePathMethod::kHeatGeodesic);
    ExpectValidPath(sphere, g.path, a, b);
    EXPECT_NEAR(g.path.length(), r.path.length(), 0.01 * r.path.length());
    double worst = 0.0;
    for (int k = 0; k <= 50; ++k) {
      worst = std::max(worst, (r.path.Evaluate(k / 50.0).p_OS - g.path.Evaluate(k / 50.0).p_OS).norm());
    }
    EXPECT_LT(worst, 0.02) << "angle " << angle;  // radius 1
    std::printf("radial vs geodesic: angle %.3f length %.5f vs %.5f, max distance %.4f\n", angle,
                r.path.length(), g.path.length(), worst);
  }
}

TEST(SurfacePathTest, Deterministic) {
  const ObjectModel pencil("pencil", MakePencil(0.15, 0.01, 0.02));
  RandomGenerator rng(9);
  const SurfacePoint a = pencil.SampleSurface(&rng);
  const SurfacePoint b = pencil.SampleSurface(&rng);
  SurfacePathFactory f1(pencil);
  SurfacePathFactory f2(pencil);
  const SurfacePath p1 = f1.MakePath(a, b).path;
  const SurfacePath p2 = f2.MakePath(a, b).path;
  ASSERT_EQ(p1.num_points(), p2.num_points());
  for (int i = 0; i < p1.num_points(); ++i) {
    EXPECT_EQ(p1.points()[i].p_OS, p2.points()[i].p_OS);
    EXPECT_EQ(p1.points()[i].face, p2.points()[i].face);
  }
}

// The cache of source fields changes no geodesic path: with it (large, or holding a single
// field, so that sources are dropped and computed again) and without it, a sequence of paths
// that reuses sources gives the same points bit for bit; the counters say which paths
// reused a field.
TEST(SurfacePathTest, GeodesicSourceCacheKeepsEveryPathBitForBit) {
  const ObjectModel torus("torus", MakeTorus(0.03, 0.012, 32, 16));
  RandomGenerator rng(5);
  std::vector<SurfacePoint> points;
  for (int i = 0; i < 4; ++i) points.push_back(torus.SampleSurface(&rng));
  // Each source starts paths to the other three, then again in another order.
  std::vector<std::pair<int, int>> pairs;
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        if (i != j) pairs.emplace_back(round == 0 ? i : 3 - i, j);
      }
    }
  }
  SurfacePathOptions none;
  none.geodesic_cache_mb = 0.0;
  SurfacePathOptions one;
  one.geodesic_cache_mb = 1e-9;  // room for one field only
  SurfacePathFactory uncached(torus, none);
  SurfacePathFactory single(torus, one);
  SurfacePathFactory cached(torus);
  for (const auto& [i, j] : pairs) {
    const SurfacePathResult expected = uncached.MakePath(points[i], points[j]);
    ASSERT_EQ(expected.status, SolverStatus::kSuccess) << expected.message;
    for (SurfacePathFactory* factory : {&single, &cached}) {
      const SurfacePathResult got = factory->MakePath(points[i], points[j]);
      ASSERT_EQ(got.status, SolverStatus::kSuccess) << got.message;
      ASSERT_EQ(got.path.num_points(), expected.path.num_points());
      for (int k = 0; k < got.path.num_points(); ++k) {
        EXPECT_EQ(got.path.points()[k].p_OS, expected.path.points()[k].p_OS);
        EXPECT_EQ(got.path.points()[k].face, expected.path.points()[k].face);
      }
    }
  }
  EXPECT_EQ(uncached.geodesic_cache_hits(), 0);
  EXPECT_EQ(uncached.geodesic_cache_misses(), 24);
  // The three paths from a source run in a row, so one field serves two of them; the second
  // round starts with the source the first ended with (3): 7 fields computed. The large
  // cache computes each of the four sources once.
  EXPECT_EQ(single.geodesic_cache_misses(), 7);
  EXPECT_EQ(single.geodesic_cache_hits(), 17);
  EXPECT_EQ(cached.geodesic_cache_misses(), 4);
  EXPECT_EQ(cached.geodesic_cache_hits(), 20);
  none.geodesic_cache_mb = -1.0;
  EXPECT_THROW(SurfacePathFactory(torus, none), InputError);
}

// A segment that cuts under an edge is measured by its depth; a path through the edge is 0.
TEST(SurfacePathTest, MaxDistanceFromFacesMeasuresAChordUnderAnEdge) {
  const ObjectModel box("box", MakeBox(Eigen::Vector3d(0.04, 0.04, 0.04)));
  const SurfacePoint top = OnSurface(box, Eigen::Vector3d(0.0, 0.019, 0.02));
  const SurfacePoint side = OnSurface(box, Eigen::Vector3d(0.0, 0.02, 0.019));
  const SurfacePoint edge = OnSurface(box, Eigen::Vector3d(0.0, 0.02, 0.02));
  ASSERT_EQ(top.n_O, Eigen::Vector3d::UnitZ());
  ASSERT_EQ(side.n_O, Eigen::Vector3d::UnitY());
  SurfacePoint edge_on_side = edge;
  edge_on_side.face = side.face;
  EXPECT_LT(MaxDistanceFromFaces(box, SurfacePath(SurfacePathMethod::kHeatGeodesic,
                                                  {top, edge_on_side, side})),
            1e-15);
  // The chord from the top to the side face, labelled with the top face: its far end is
  // 1 mm below the top face's plane.
  EXPECT_NEAR(MaxDistanceFromFaces(box, SurfacePath(SurfacePathMethod::kHeatGeodesic, {top, side})),
              0.001, 1e-15);
}

// Regression: the geodesic trace ended with a straight segment to the source from any face
// around the source onto whose plane the source projected, including faces across a convex
// edge, so paths starting next to an edge cut under it (a contact 0.09 mm inside an L block
// of 5120 triangles in a plan). Every segment now stays in its face, on both meshes.
TEST(SurfacePathTest, GeodesicPathStaysOnTheSurfaceNextToConvexEdges) {
  for (int levels : {0, 4}) {
    const ObjectModel block("l_block", MakeLBlock(levels));
    ASSERT_EQ(block.num_triangles(), 20 << (2 * levels));
    SurfacePathFactory factory(block);
    ASSERT_EQ(factory.method(), SurfacePathMethod::kHeatGeodesic);
    // From the top face 0.3 mm from its edge with the -y side face, down that side face.
    std::vector<std::pair<SurfacePoint, SurfacePoint>> pairs = {
        {OnSurface(block, Eigen::Vector3d(-0.015, -0.0197, 0.015)),
         OnSurface(block, Eigen::Vector3d(-0.015, -0.02, 0.0))}};
    RandomGenerator rng(1);
    for (int q = 0; q < 60; ++q) {
      const SurfacePoint a = block.SampleSurface(&rng);
      pairs.emplace_back(a, block.SampleSurface(&rng));
    }
    for (const auto& [a, b] : pairs) {
      const SurfacePathResult result = factory.MakePath(a, b);
      ASSERT_EQ(result.status, SolverStatus::kSuccess) << result.message;
      EXPECT_LT(MaxDistanceFromFaces(block, result.path), 1e-12);
      ExpectValidPath(block, result.path, a, b);
    }
  }
}

}  // namespace
}  // namespace dexplan
