// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/heat_geodesic.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/object_model.h"
#include "core/random.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

constexpr double kPi = 3.14159265358979323846;

const ObjectModel& Sphere() {
  static const ObjectModel sphere("sphere", MakeIcosphere(1.0, 5));
  return sphere;
}

double GreatCircle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ua = a.normalized();
  const Eigen::Vector3d ub = b.normalized();
  return std::atan2(ua.cross(ub).norm(), ua.dot(ub));
}

// Checks the polyline convention: on the surface, ends at the endpoints, every segment
// inside the face it names.
void ExpectValidPath(const ObjectModel& object, const GeodesicPathResult& path,
                     const Eigen::Vector3d& p_source, const Eigen::Vector3d& p_target) {
  ASSERT_EQ(path.status, SolverStatus::kSuccess) << path.message;
  ASSERT_GE(path.points.size(), 2u);
  EXPECT_LT((path.points.front().p_OS - p_source).norm(), 1e-12);
  EXPECT_LT((path.points.back().p_OS - p_target).norm(), 1e-12);
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const SurfacePoint& point = path.points[i];
    EXPECT_LT(object.FindClosestPoint(point.p_OS).distance, 1e-12) << "point " << i;
    ASSERT_GE(point.face, 0);
    ASSERT_LT(point.face, object.num_triangles());
    EXPECT_LT((point.n_O - object.face_normal(point.face)).norm(), 1e-15);
    if (i + 1 < path.points.size()) {
      // Both ends of segment i lie on face points[i].face (its plane, within the triangle).
      const Eigen::Vector3i& t = object.mesh().triangles[point.face];
      const auto& v = object.mesh().vertices;
      for (const Eigen::Vector3d& q : {point.p_OS, path.points[i + 1].p_OS}) {
        EXPECT_LT(std::abs(object.face_normal(point.face).dot(q - v[t[0]])), 1e-12) << i;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d edge = v[t[(k + 1) % 3]] - v[t[k]];
          EXPECT_GE(object.face_normal(point.face).cross(edge).dot(q - v[t[k]]), -1e-12) << i;
        }
      }
    }
  }
}

TEST(HeatGeodesicOptionsTest, ValidateRejectsNonsense) {
  HeatGeodesicOptions options;
  EXPECT_NO_THROW(options.Validate());
  options.time_factor = 0.0;
  EXPECT_THROW(options.Validate(), InputError);
  options = {};
  options.time_factor = std::nan("");
  EXPECT_THROW(options.Validate(), InputError);
  options = {};
  options.min_vertices = -1;
  EXPECT_THROW(options.Validate(), InputError);
  options = {};
  options.max_trace_steps_per_face = 0.0;
  try {
    options.Validate();
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_trace_steps_per_face"), std::string::npos);
  }
  EXPECT_THROW(HeatGeodesicSolver(Sphere(), options), InputError);
}

TEST(HeatGeodesicTest, FactorisesTheIcosphereUnrefined) {
  HeatGeodesicSolver solver(Sphere());
  ASSERT_EQ(solver.status(), SolverStatus::kSuccess) << solver.message();
  EXPECT_EQ(solver.statistics().subdivisions, 1);
  EXPECT_EQ(solver.statistics().num_vertices, 10242);
  EXPECT_EQ(solver.statistics().num_faces, 20480);
  const double h = solver.statistics().mean_edge_length;
  EXPECT_GT(h, 0.02);
  EXPECT_LT(h, 0.04);
  EXPECT_DOUBLE_EQ(solver.statistics().heat_time, h * h);
}

// Great-circle distances on the unit icosphere (10242 vertices), for pairs whose angle
// is in [0.2, 2.9] rad: closer pairs see the heat method's smoothing near the source (an
// absolute error of about h), pairs near the antipode its smoothing at the cut locus.
TEST(HeatGeodesicTest, IcosphereDistanceWithinOnePercentOfGreatCircle) {
  const ObjectModel& sphere = Sphere();
  HeatGeodesicSolver solver(sphere);
  ASSERT_EQ(solver.status(), SolverStatus::kSuccess);
  RandomGenerator rng(11);
  int checked = 0;
  double worst_heat = 0.0;
  double worst_path = 0.0;
  for (int q = 0; q < 6; ++q) {
    const SurfacePoint source = sphere.SampleSurface(&rng);
    const GeodesicDistanceField field = solver.ComputeDistance(source);
    ASSERT_EQ(field.status, SolverStatus::kSuccess) << field.message;
    EXPECT_NEAR(solver.InterpolateDistance(field, source), 0.0, 1e-12);
    for (int k = 0; k < 8; ++k) {
      const SurfacePoint target = sphere.SampleSurface(&rng);
      const double exact = GreatCircle(source.p_OS, target.p_OS);
      if (exact < 0.2 || exact > 2.9) continue;
      ++checked;
      const double heat = solver.InterpolateDistance(field, target);
      const GeodesicPathResult path = solver.TracePath(field, target);
      ExpectValidPath(sphere, path, source.p_OS, target.p_OS);
      EXPECT_NEAR(path.heat_distance, heat, 1e-12);
      worst_heat = std::max(worst_heat, std::abs(heat - exact) / exact);
      worst_path = std::max(worst_path, std::abs(path.length - exact) / exact);
      EXPECT_NEAR(heat, exact, 0.01 * exact) << "angle " << exact;
      EXPECT_NEAR(path.length, exact, 0.01 * exact) << "angle " << exact;
    }
  }
  EXPECT_GE(checked, 30);
  RecordProperty("worst_heat_relative_error", std::to_string(worst_heat));
  RecordProperty("worst_path_relative_error", std::to_string(worst_path));
  std::printf("icosphere: %d pairs, worst relative error heat %.4f path %.4f\n", checked,
              worst_heat, worst_path);
}

// Points on adjacent faces of a box, away from the other edges so that the shortest path
// crosses the shared edge: the geodesic is the straight line of the unfolded faces.
TEST(HeatGeodesicTest, BoxAdjacentFacesWithinTwoPercentOfUnfolded) {
  const Eigen::Vector3d size(0.08, 0.06, 0.05);
  const ObjectModel box("box", MakeBox(size));
  HeatGeodesicSolver solver(box);
  ASSERT_EQ(solver.status(), SolverStatus::kSuccess) << solver.message();
  EXPECT_GT(solver.statistics().subdivisions, 1);
  EXPECT_GE(solver.statistics().num_vertices, HeatGeodesicOptions{}.min_vertices);
  const Eigen::Vector3d half = 0.5 * size;
  RandomGenerator rng(5);
  double worst = 0.0;
  for (int q = 0; q < 12; ++q) {
    // p on the +x face, r on the +y face; the shared edge is x = hx, y = hy.
    const double py = rng.Uniform(-0.6, 0.6) * half.y();
    const double pz = rng.Uniform(-0.5, 0.5) * half.z();
    const double rx = rng.Uniform(-0.6, 0.6) * half.x();
    const double rz = rng.Uniform(-0.5, 0.5) * half.z();
    SurfacePoint p;
    p.p_OS = Eigen::Vector3d(half.x(), py, pz);
    p.face = box.FindClosestPoint(p.p_OS).point.face;
    SurfacePoint r;
    r.p_OS = Eigen::Vector3d(rx, half.y(), rz);
    r.face = box.FindClosestPoint(r.p_OS).point.face;
    const double unfolded =
        std::hypot((half.y() - py) + (half.x() - rx), pz - rz);
    const GeodesicPathResult path = solver.ComputePath(p, r);
    ExpectValidPath(box, path, p.p_OS, r.p_OS);
    EXPECT_NEAR(path.heat_distance, unfolded, 0.02 * unfolded);
    EXPECT_NEAR(path.length, unfolded, 0.02 * unfolded);
    worst = std::max({worst, std::abs(path.heat_distance - unfolded) / unfolded,
                      std::abs(path.length - unfolded) / unfolded});
  }
  std::printf("box: worst relative error %.4f\n", worst);
}

// On a torus the meridians are shortest paths between their points (the metric is
// (R + r cos v)^2 du^2 + r^2 dv^2 >= r^2 dv^2): distance r |dv|.
TEST(HeatGeodesicTest, TorusMeridianDistance) {
  const double R = 0.05;
  const double r = 0.02;
  const ObjectModel torus("torus", MakeTorus(R, r, 120, 48));
  ASSERT_FALSE(torus.is_star_shaped());
  HeatGeodesicSolver solver(torus);
  ASSERT_EQ(solver.status(), SolverStatus::kSuccess) << solver.message();
  EXPECT_EQ(solver.statistics().subdivisions, 1);
  for (const double dv : {0.8, 1.6, 2.4}) {
    // Source on the outer equator, target on the same meridian (u = 0, v = dv); both are
    // mesh vertices (v on the grid: 48 steps of 2 pi / 48).
    const int steps = static_cast<int>(std::lround(dv / (2.0 * kPi / 48)));
    const double v = 2.0 * kPi * steps / 48;
    SurfacePoint source;
    source.p_OS = Eigen::Vector3d(R + r, 0.0, 0.0);
    source.face = torus.FindClosestPoint(source.p_OS).point.face;
    SurfacePoint target;
    target.p_OS = Eigen::Vector3d(R + r * std::cos(v), 0.0, r * std::sin(v));
    target.face = torus.FindClosestPoint(target.p_OS).point.face;
    // The mesh meridian is a polygon inscribed in the circle: its length is the exact
    // distance on the mesh.
    const double exact = steps * 2.0 * r * std::sin(kPi / 48);
    const GeodesicPathResult path = solver.ComputePath(source, target);
    ExpectValidPath(torus, path, source.p_OS, target.p_OS);
    // This torus mesh is coarse across the tube (48 edges, targets 5 to 19 edges away)
    // and its triangles are anisotropic, so the heat distance is looser than on the
    // icosphere; the traced path is within 3 %.
    EXPECT_NEAR(path.heat_distance, exact, 0.05 * exact) << dv;
    EXPECT_NEAR(path.length, exact, 0.03 * exact) << dv;
  }
}

// Sources on mesh edges (here the torus's outer equator, a ring of edges, where a planner's
// contacts at z = 0 lie): the trace ends by heading for the source along the edge, and
// reaches it by following the field, never cycling at a vertex of the near field until
// the step limit stops it and the edge fallback takes over.
TEST(HeatGeodesicTest, SourcesOnEdgesAreTracedWithoutTheEdgeFallback) {
  const double R = 0.03;
  const double r = 0.012;
  const int n_major = 64;
  const ObjectModel torus("torus", MakeTorus(R, r, n_major, 32));
  HeatGeodesicSolver solver(torus);
  ASSERT_EQ(solver.status(), SolverStatus::kSuccess) << solver.message();
  RandomGenerator rng(11);
  int fallbacks = 0;
  int most_steps = 0;
  for (int i = 0; i < 200; ++i) {
    // A point of the equator's edge from vertex k to vertex k + 1 (both at z = 0).
    const int k = static_cast<int>(rng.Uniform01() * n_major) % n_major;
    const double t = 0.05 + 0.9 * rng.Uniform01();
    auto equator = [&](int j) {
      const double u = 2.0 * kPi * j / n_major;
      return Eigen::Vector3d((R + r) * std::cos(u), (R + r) * std::sin(u), 0.0);
    };
    SurfacePoint source = torus.FindClosestPoint((1 - t) * equator(k) + t * equator(k + 1)).point;
    source.p_OS.z() = 0.0;
    const SurfacePoint target = torus.SampleSurface(&rng);
    for (const auto& [from, to] : {std::pair{source, target}, std::pair{target, source}}) {
      const GeodesicPathResult path = solver.ComputePath(from, to);
      ExpectValidPath(torus, path, from.p_OS, to.p_OS);
      fallbacks += path.used_edge_fallback ? 1 : 0;
      most_steps = std::max(most_steps, path.num_trace_steps);
    }
  }
  EXPECT_EQ(fallbacks, 0);
  EXPECT_LT(most_steps, 2000);
}

TEST(HeatGeodesicTest, SourceAtVertexAndTargetEqualToSource) {
  const ObjectModel box("box", MakeBox(Eigen::Vector3d(0.05, 0.05, 0.05)));
  HeatGeodesicSolver solver(box);
  ASSERT_EQ(solver.status(), SolverStatus::kSuccess);
  // A box corner (a vertex shared by 3 faces and several triangles).
  SurfacePoint corner;
  corner.p_OS = Eigen::Vector3d(0.025, 0.025, 0.025);
  corner.face = box.FindClosestPoint(corner.p_OS).point.face;
  SurfacePoint other;
  other.p_OS = Eigen::Vector3d(-0.025, -0.01, 0.0);
  other.face = box.FindClosestPoint(other.p_OS).point.face;
  const GeodesicPathResult to_corner = solver.ComputePath(other, corner);
  ExpectValidPath(box, to_corner, other.p_OS, corner.p_OS);
  const GeodesicPathResult from_corner = solver.ComputePath(corner, other);
  ExpectValidPath(box, from_corner, corner.p_OS, other.p_OS);
  EXPECT_NEAR(to_corner.length, from_corner.length, 0.02 * from_corner.length);
  const GeodesicPathResult same = solver.ComputePath(other, other);
  ExpectValidPath(box, same, other.p_OS, other.p_OS);
  EXPECT_LT(same.length, 1e-12);
}

TEST(HeatGeodesicTest, OffSurfaceSourceIsProjected) {
  const ObjectModel& sphere = Sphere();
  HeatGeodesicSolver solver(sphere);
  SurfacePoint off;
  off.p_OS = Eigen::Vector3d(0.0, 0.0, 1.3);  // outside, face unknown
  off.face = -1;
  const GeodesicDistanceField field = solver.ComputeDistance(off);
  ASSERT_EQ(field.status, SolverStatus::kSuccess);
  EXPECT_LT(sphere.FindClosestPoint(field.source.p_OS).distance, 1e-12);
  EXPECT_NEAR(field.source.p_OS.z(), 1.0, 1e-3);
}

TEST(HeatGeodesicTest, Deterministic) {
  const ObjectModel& sphere = Sphere();
  RandomGenerator rng(3);
  const SurfacePoint a = sphere.SampleSurface(&rng);
  const SurfacePoint b = sphere.SampleSurface(&rng);
  HeatGeodesicSolver first(sphere);
  HeatGeodesicSolver second(sphere);
  const GeodesicPathResult p1 = first.ComputePath(a, b);
  const GeodesicPathResult p2 = second.ComputePath(a, b);
  const GeodesicPathResult p3 = first.ComputePath(a, b);  // reused workspaces
  ASSERT_EQ(p1.status, SolverStatus::kSuccess);
  ASSERT_EQ(p1.points.size(), p2.points.size());
  ASSERT_EQ(p1.points.size(), p3.points.size());
  for (std::size_t i = 0; i < p1.points.size(); ++i) {
    EXPECT_EQ(p1.points[i].p_OS, p2.points[i].p_OS);
    EXPECT_EQ(p1.points[i].face, p2.points[i].face);
    EXPECT_EQ(p1.points[i].p_OS, p3.points[i].p_OS);
  }
  EXPECT_EQ(p1.heat_distance, p3.heat_distance);
}

}  // namespace
}  // namespace dexplan
