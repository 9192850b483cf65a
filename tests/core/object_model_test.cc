// SPDX-License-Identifier: BSD-3-Clause
#include "core/object_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_node.h"
#include "core/errors.h"
#include "core/random.h"
#include "core/ray_triangle.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = std::numbers::pi;

// Runs `statement`, expects an InputError, and returns its message ("" if none was thrown).
template <typename F>
std::string InputErrorMessage(F&& statement) {
  try {
    statement();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

// Barycentric coordinates of p (assumed in the plane of abc) with respect to abc.
Eigen::Vector3d Barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double inv = 1.0 / n.squaredNorm();
  const double wa = (c - b).cross(p - b).dot(n) * inv;
  const double wb = (a - c).cross(p - c).dot(n) * inv;
  return {wa, wb, 1.0 - wa - wb};
}

// Expects `p` to lie on face `face` of `object`: on its plane and inside the triangle.
void ExpectOnFace(const ObjectModel& object, int face, const Eigen::Vector3d& p,
                  double tol) {
  ASSERT_GE(face, 0);
  ASSERT_LT(face, object.num_triangles());
  const Eigen::Vector3i& t = object.mesh().triangles[face];
  const Eigen::Vector3d& a = object.mesh().vertices[t[0]];
  const Eigen::Vector3d& b = object.mesh().vertices[t[1]];
  const Eigen::Vector3d& c = object.mesh().vertices[t[2]];
  EXPECT_NEAR(object.face_normal(face).dot(p - a), 0.0, tol);
  const Eigen::Vector3d w = Barycentric(p, a, b, c);
  EXPECT_GE(w.minCoeff(), -tol) << "barycentric " << w.transpose();
}

ObjectModel MakeUnitIcosphere(int subdivisions) {
  return ObjectModel("sphere", MakeIcosphere(1.0, subdivisions));
}

// ---------------------------------------------------------------- generators and derived

TEST(ObjectModelTest, UnitIcosphereQuantities) {
  const ObjectModel sphere = MakeUnitIcosphere(4);
  EXPECT_EQ(sphere.num_triangles(), 20 * 256);
  EXPECT_EQ(sphere.num_vertices(), 10 * 256 + 2);  // Euler: V = T/2 + 2, shared vertices
  EXPECT_LT(sphere.surface_area(), 4.0 * kPi);
  EXPECT_GT(sphere.surface_area(), 0.995 * 4.0 * kPi);
  EXPECT_LT(sphere.volume(), 4.0 * kPi / 3.0);
  EXPECT_GT(sphere.volume(), 0.997 * 4.0 * kPi / 3.0);
  EXPECT_LT(sphere.reference_point().norm(), 1e-12);
  EXPECT_NEAR(sphere.rho(), 1.0, 1e-12);
  EXPECT_TRUE(sphere.is_star_shaped());
  EXPECT_GT(sphere.star_margin(), 0.99);
  EXPECT_LT(sphere.star_margin(), 1.0);
  EXPECT_TRUE(sphere.bbox_max().isApprox(Eigen::Vector3d::Ones(), 1e-12));
  EXPECT_TRUE(sphere.bbox_min().isApprox(-Eigen::Vector3d::Ones(), 1e-12));
  for (const Eigen::Vector3d& v : sphere.mesh().vertices) EXPECT_NEAR(v.norm(), 1.0, 1e-15);
  // Outward: each normal points away from the centre.
  for (int f = 0; f < sphere.num_triangles(); ++f) {
    const Eigen::Vector3d& a = sphere.mesh().vertices[sphere.mesh().triangles[f][0]];
    EXPECT_GT(sphere.face_normal(f).dot(a), 0.9);
  }
}

TEST(ObjectModelTest, IcosphereCountsAndRadius) {
  for (int s = 0; s <= 3; ++s) {
    const TriangleMesh mesh = MakeIcosphere(0.05, s);
    const int expected_triangles = 20 * (1 << (2 * s));
    EXPECT_EQ(static_cast<int>(mesh.triangles.size()), expected_triangles);
    EXPECT_EQ(static_cast<int>(mesh.vertices.size()), expected_triangles / 2 + 2);
    for (const Eigen::Vector3d& v : mesh.vertices) EXPECT_NEAR(v.norm(), 0.05, 1e-15);
    const ObjectModel sphere("sphere", mesh);
    EXPECT_NEAR(sphere.rho(), 0.05, 1e-15);
  }
  // The icosahedron's volume, analytically: 5/12 (3 + sqrt 5) a^3, edge a = 4 / sqrt(10 +
  // 2 sqrt 5) for circumradius 1.
  const double a = 4.0 / std::sqrt(10.0 + 2.0 * std::sqrt(5.0));
  EXPECT_NEAR(MakeUnitIcosphere(0).volume(), 5.0 / 12.0 * (3.0 + std::sqrt(5.0)) * a * a * a,
              1e-12);
}

TEST(ObjectModelTest, IcosphereRejectsBadArguments) {
  EXPECT_THAT(InputErrorMessage([] { MakeIcosphere(1.0, 8); }), HasSubstr("subdivisions"));
  EXPECT_THAT(InputErrorMessage([] { MakeIcosphere(1.0, -1); }), HasSubstr("subdivisions"));
  EXPECT_THAT(InputErrorMessage([] { MakeIcosphere(0.0, 2); }), HasSubstr("radius"));
  EXPECT_THAT(InputErrorMessage([] { MakeIcosphere(-1.0, 2); }), HasSubstr("radius"));
  EXPECT_THAT(InputErrorMessage([] { MakeIcosphere(std::nan(""), 2); }), HasSubstr("radius"));
}

TEST(ObjectModelTest, BoxQuantities) {
  const Eigen::Vector3d size(0.04, 0.06, 0.1);
  const TriangleMesh mesh = MakeBox(size);
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  const ObjectModel box("box", mesh);
  EXPECT_NEAR(box.surface_area(), 2.0 * (0.04 * 0.06 + 0.06 * 0.1 + 0.1 * 0.04), 1e-15);
  EXPECT_NEAR(box.volume(), 0.04 * 0.06 * 0.1, 1e-16);
  EXPECT_LT(box.reference_point().norm(), 1e-15);
  EXPECT_NEAR(box.rho(), 0.5 * size.norm(), 1e-15);
  EXPECT_TRUE(box.is_star_shaped());
  EXPECT_NEAR(box.star_margin(), 0.02, 1e-15);
  EXPECT_TRUE(box.bbox_max().isApprox(0.5 * size, 1e-15));
  EXPECT_TRUE(box.bbox_min().isApprox(-0.5 * size, 1e-15));
  // Every normal is a signed axis, and each of the six appears on exactly two triangles.
  std::vector<int> count(6, 0);
  for (int f = 0; f < box.num_triangles(); ++f) {
    const Eigen::Vector3d& n = box.face_normal(f);
    int axis = -1;
    n.cwiseAbs().maxCoeff(&axis);
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    expected[axis] = n[axis] > 0 ? 1.0 : -1.0;
    EXPECT_LT((n - expected).norm(), 1e-15) << "face " << f;
    ++count[2 * axis + (n[axis] > 0 ? 1 : 0)];
  }
  EXPECT_THAT(count, ::testing::Each(2));
}

TEST(ObjectModelTest, BoxRejectsBadSizes) {
  EXPECT_THAT(InputErrorMessage([] { MakeBox({1.0, 0.0, 1.0}); }), HasSubstr("size.y"));
  EXPECT_THAT(InputErrorMessage([] { MakeBox({1.0, 1.0, -2.0}); }), HasSubstr("size.z"));
  EXPECT_THAT(InputErrorMessage([] { MakeBox({std::nan(""), 1.0, 1.0}); }),
              HasSubstr("size.x"));
}

TEST(ObjectModelTest, PencilVolumeAndShape) {
  const double length = 0.16;
  const double width = 0.008;
  const double hexagon_area = std::sqrt(3.0) / 2.0 * width * width;
  for (double tip : {0.0, 0.02}) {
    const TriangleMesh mesh = MakePencil(length, width, tip);
    EXPECT_EQ(mesh.triangles.size(), tip > 0 ? 22u : 20u);
    const ObjectModel pencil("pencil", mesh);
    const double expected = hexagon_area * (length - tip) + hexagon_area * tip / 3.0;
    EXPECT_NEAR(pencil.volume(), expected, 1e-15 * 1e3 * expected);
    EXPECT_TRUE(pencil.is_star_shaped()) << "tip " << tip;
    EXPECT_NEAR(pencil.bbox_min().z(), -0.5 * length, 1e-15);
    EXPECT_NEAR(pencil.bbox_max().z(), 0.5 * length, 1e-15);
    // Across flats along y, across corners along x.
    EXPECT_NEAR(pencil.bbox_max().y() - pencil.bbox_min().y(), width, 1e-15);
    EXPECT_NEAR(pencil.bbox_max().x() - pencil.bbox_min().x(), 2.0 * width / std::sqrt(3.0),
                1e-15);
    // Two flats face +y and -y; side normals are at 30°, 90°, ... in the xy plane.
    int facing_y = 0;
    for (int f = 0; f < pencil.num_triangles(); ++f) {
      const Eigen::Vector3d& n = pencil.face_normal(f);
      if (std::abs(std::abs(n.y()) - 1.0) < 1e-15) ++facing_y;
      if (std::abs(n.z()) < 1e-15) {
        const double angle = std::atan2(n.y(), n.x()) * 180.0 / kPi;
        const double offset = std::fmod(angle - 30.0 + 360.0, 60.0);
        EXPECT_TRUE(offset < 1e-9 || offset > 60.0 - 1e-9) << angle;
      }
    }
    EXPECT_EQ(facing_y, 4);  // two triangles per flat
  }
  const ObjectModel sharp("pencil", MakePencil(length, width, 0.02));
  EXPECT_NEAR(sharp.rho(), (Eigen::Vector3d(0, 0, 0.5 * length) - sharp.reference_point())
                               .norm(),
              1e-15);
}

TEST(ObjectModelTest, PencilRejectsBadSizes) {
  EXPECT_THAT(InputErrorMessage([] { MakePencil(0.0, 0.01, 0.0); }), HasSubstr("length"));
  EXPECT_THAT(InputErrorMessage([] { MakePencil(0.1, -0.01, 0.0); }), HasSubstr("width"));
  EXPECT_THAT(InputErrorMessage([] { MakePencil(0.1, 0.01, 0.1); }), HasSubstr("tip_length"));
  EXPECT_THAT(InputErrorMessage([] { MakePencil(0.1, 0.01, -0.01); }),
              HasSubstr("tip_length"));
}

TEST(ObjectModelTest, GivenReferencePointAndRho) {
  const ObjectModel box("box", MakeBox({1, 1, 1}), "object", Eigen::Vector3d(0.1, 0, 0),
                        0.25);
  EXPECT_EQ(box.reference_point(), Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(box.rho(), 0.25);
  EXPECT_NEAR(box.star_margin(), 0.4, 1e-15);
  const ObjectModel default_rho("box", MakeBox({1, 1, 1}), "object",
                                Eigen::Vector3d(0.1, 0, 0));
  EXPECT_NEAR(default_rho.rho(), Eigen::Vector3d(0.6, 0.5, 0.5).norm(), 1e-15);
}

// ---------------------------------------------------------------- ray casts

// Exit point of the ray c + t u from the box [-h, h] (c inside).
Eigen::Vector3d BoxExit(const Eigen::Vector3d& h, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& u) {
  double t = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (u[k] > 0) t = std::min(t, (h[k] - c[k]) / u[k]);
    if (u[k] < 0) t = std::min(t, (-h[k] - c[k]) / u[k]);
  }
  return c + t * u;
}

TEST(ObjectModelTest, RadialRayCastOnBoxIsExact) {
  const Eigen::Vector3d size(0.04, 0.06, 0.1);
  const Eigen::Vector3d h = 0.5 * size;
  RandomGenerator rng(12345);
  for (const Eigen::Vector3d& c :
       {Eigen::Vector3d::Zero().eval(), Eigen::Vector3d(0.01, -0.02, 0.03)}) {
    const ObjectModel box("box", MakeBox(size), "object", c);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d u = rng.UnitVector();
      const std::optional<SurfacePoint> hit = box.RadialRayCast(3.7 * u);
      ASSERT_TRUE(hit.has_value());
      const Eigen::Vector3d expected = BoxExit(h, c, u);
      EXPECT_LT((hit->p_OS - expected).norm(), 1e-12) << u.transpose();
      // The hit face's normal is the axis of the coordinate that reached the wall.
      int axis = -1;
      hit->n_O.cwiseAbs().maxCoeff(&axis);
      EXPECT_NEAR(std::abs(expected[axis]), h[axis], 1e-15);
      ExpectOnFace(box, hit->face, hit->p_OS, 1e-12);
    }
  }
}

TEST(ObjectModelTest, RadialRayCastThroughEdgesAndCorners) {
  const ObjectModel cube("cube", MakeBox({2, 2, 2}));
  // Diagonals of faces (through the shared edge of a face's two triangles), edges and
  // corners: rounding must not let the ray slip between triangles.
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        const Eigen::Vector3d u(x, y, z);
        if (u.isZero()) continue;
        const std::optional<SurfacePoint> hit = cube.RadialRayCast(u);
        ASSERT_TRUE(hit.has_value()) << u.transpose();
        const Eigen::Vector3d expected = u / u.cwiseAbs().maxCoeff();
        EXPECT_LT((hit->p_OS - expected).norm(), 1e-14) << u.transpose();
      }
    }
  }
  for (const Eigen::Vector3d& u : {Eigen::Vector3d(1, 0.5, 0.5), Eigen::Vector3d(0.3, 1, 0.3),
                                   Eigen::Vector3d(1, -1, 0.25)}) {
    const std::optional<SurfacePoint> hit = cube.RadialRayCast(u);
    ASSERT_TRUE(hit.has_value()) << u.transpose();
    EXPECT_LT((hit->p_OS - u / u.cwiseAbs().maxCoeff()).norm(), 1e-14) << u.transpose();
  }
  // Rays passing just inside an edge: the neighbouring face's plane is hit a hair later
  // within the barycentric tolerance, but the exit is the face the ray really crosses.
  for (double gap : {1e-11, 1e-10, 1e-9, 1e-8}) {
    const Eigen::Vector3d u(1.0, 1.0 - gap, 0.3);
    const std::optional<SurfacePoint> hit = cube.RadialRayCast(u);
    ASSERT_TRUE(hit.has_value());
    EXPECT_LT((hit->p_OS - u).norm(), 1e-14) << gap;
    EXPECT_EQ(hit->n_O, Eigen::Vector3d::UnitX()) << gap;
  }
  EXPECT_FALSE(cube.RadialRayCast(Eigen::Vector3d::Zero()).has_value());
}

TEST(ObjectModelTest, RadialRayCastOnIcosphere) {
  const ObjectModel sphere = MakeUnitIcosphere(3);
  for (const Eigen::Vector3d& v : sphere.mesh().vertices) {
    const std::optional<SurfacePoint> hit = sphere.RadialRayCast(v);
    ASSERT_TRUE(hit.has_value());
    EXPECT_LT((hit->p_OS - v).norm(), 1e-12);
  }
  const double inscribed = sphere.star_margin();
  RandomGenerator rng(7);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d u = rng.UnitVector();
    const std::optional<SurfacePoint> hit = sphere.RadialRayCast(u);
    ASSERT_TRUE(hit.has_value());
    ExpectOnFace(sphere, hit->face, hit->p_OS, 1e-12);
    EXPECT_LT(hit->p_OS.normalized().cross(u).norm(), 1e-12);  // on the ray
    EXPECT_GT(hit->p_OS.dot(u), 0.0);
    EXPECT_GE(hit->p_OS.norm(), inscribed - 1e-12);
    EXPECT_LE(hit->p_OS.norm(), 1.0 + 1e-12);
    // Cross-check with the closest-point query: the hit is on the surface.
    EXPECT_LT(sphere.FindClosestPoint(hit->p_OS).distance, 1e-12);
  }
}

TEST(ObjectModelTest, RadialRayCastFromOutsideReturnsFarthestExit) {
  // The reference point outside the cube: not star-shaped, and a ray through the cube
  // enters and leaves it; the cast returns where it leaves.
  const ObjectModel cube("cube", MakeBox({1, 1, 1}), "object", Eigen::Vector3d(-2, 0.1, 0));
  EXPECT_FALSE(cube.is_star_shaped());
  EXPECT_LT(cube.star_margin(), 0.0);
  const std::optional<SurfacePoint> hit = cube.RadialRayCast(Eigen::Vector3d(1, 0, 0));
  ASSERT_TRUE(hit.has_value());
  EXPECT_LT((hit->p_OS - Eigen::Vector3d(0.5, 0.1, 0)).norm(), 1e-14);
  EXPECT_EQ(hit->n_O, Eigen::Vector3d::UnitX());
  EXPECT_FALSE(cube.RadialRayCast(Eigen::Vector3d(-1, 0, 0)).has_value());
  EXPECT_FALSE(cube.RadialRayCast(Eigen::Vector3d(0, 0, 1)).has_value());
}

TEST(ObjectModelTest, RadialRayCastOnNonConvexMesh) {
  // An icosphere with one vertex pushed through the centre: a conical dent. Seen from a
  // point beside the dent, the far wall of the dent is seen from behind, so the object is
  // not star-shaped about it and some rays cross the surface three times.
  TriangleMesh mesh = MakeIcosphere(1.0, 1);
  const Eigen::Vector3d v0 = mesh.vertices[0];
  mesh.vertices[0] = -0.2 * v0;
  const Eigen::Vector3d w = v0.unitOrthogonal();
  const Eigen::Vector3d c = 0.6 * w;
  const ObjectModel dented("dented", mesh, "object", c);
  EXPECT_FALSE(dented.is_star_shaped());
  EXPECT_LT(dented.star_margin(), 0.0);

  // Reference: every crossing of the ray with a face plane inside the triangle.
  auto crossings = [&](const Eigen::Vector3d& u) {
    std::vector<double> ts;
    for (int f = 0; f < dented.num_triangles(); ++f) {
      const Eigen::Vector3i& t = dented.mesh().triangles[f];
      const Eigen::Vector3d& a = dented.mesh().vertices[t[0]];
      const Eigen::Vector3d& n = dented.face_normal(f);
      if (std::abs(n.dot(u)) < 1e-12) continue;
      const double s = n.dot(a - c) / n.dot(u);
      const Eigen::Vector3d p = c + s * u;
      if (s > 0 && Barycentric(p, a, dented.mesh().vertices[t[1]],
                               dented.mesh().vertices[t[2]]).minCoeff() >= -1e-12) {
        ts.push_back(s);
      }
    }
    return ts;
  };
  RandomGenerator rng(99);
  int multiple = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d u = rng.UnitVector();
    const std::optional<SurfacePoint> hit = dented.RadialRayCast(u);
    ASSERT_TRUE(hit.has_value());  // c is inside, every ray leaves
    const std::vector<double> ts = crossings(u);
    ASSERT_FALSE(ts.empty());
    if (ts.size() >= 3) ++multiple;
    const double farthest = *std::max_element(ts.begin(), ts.end());
    EXPECT_LT((hit->p_OS - (c + farthest * u)).norm(), 1e-12);
    EXPECT_GT(hit->n_O.dot(u), 0.0);  // an exit
    EXPECT_LT(dented.FindClosestPoint(hit->p_OS).distance, 1e-12);
  }
  EXPECT_GT(multiple, 5);  // the dent was actually crossed
}

// ---------------------------------------------------------------- inside test

TEST(ObjectModelTest, WindingNumberAgreesWithTheRadialTestOnStarShapedObjects) {
  // Two inside tests on objects where both apply: the winding number, and "nearer to c
  // than the surface along the ray from c".
  const ObjectModel sphere = MakeUnitIcosphere(2);
  const ObjectModel box("box", MakeBox({0.06, 0.03, 0.02}));
  RandomGenerator rng(11);
  for (const ObjectModel* object : {&sphere, &box}) {
    const Eigen::Vector3d lo = object->bbox_min() * 1.5;
    const Eigen::Vector3d hi = object->bbox_max() * 1.5;
    int inside = 0;
    for (int i = 0; i < 400; ++i) {
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) p[k] = rng.Uniform(lo[k], hi[k]);
      const Eigen::Vector3d u = p - object->reference_point();
      const std::optional<SurfacePoint> hit = object->RadialRayCast(u);
      ASSERT_TRUE(hit.has_value());
      const bool radial = u.norm() < (hit->p_OS - object->reference_point()).norm();
      const double w = object->WindingNumber(p);
      EXPECT_EQ(object->Contains(p), radial) << object->name() << " at " << p.transpose();
      EXPECT_NEAR(w, radial ? 1.0 : 0.0, 1e-9) << object->name() << " at " << p.transpose();
      inside += radial;
    }
    EXPECT_GT(inside, 40) << object->name();  // both sides were sampled
    EXPECT_LT(inside, 360) << object->name();
  }
}

TEST(ObjectModelTest, CylinderMatchesTheAnalyticCan) {
  // Volume and area of the inscribed prism (exact for the mesh), closed and outward wound,
  // star-shaped about its centre, and every vertex on the analytic can.
  const double r = 0.02;
  const double h = 0.07;
  const int n = 40;
  const ObjectModel can("can", MakeCylinder(r, h, n));
  const double polygon_area = 0.5 * n * r * r * std::sin(2 * kPi / n);
  const double polygon_perimeter = 2 * n * r * std::sin(kPi / n);
  EXPECT_NEAR(can.volume(), polygon_area * h, 1e-12);
  EXPECT_NEAR(can.surface_area(), 2 * polygon_area + polygon_perimeter * h, 1e-12);
  EXPECT_TRUE(can.is_star_shaped());
  for (const Eigen::Vector3d& v : can.mesh().vertices) {
    const double radial = std::hypot(v.x(), v.y());
    EXPECT_TRUE(std::abs(radial - r) < 1e-12 || radial < 1e-12) << v.transpose();
    EXPECT_LE(std::abs(v.z()), 0.5 * h + 1e-12);
  }
  // The side's triangles are not slivers: bands about as tall as a segment is wide.
  const double width = 2 * r * std::sin(kPi / n);
  const int bands = static_cast<int>(std::lround(h / width));
  EXPECT_EQ(can.mesh().triangles.size(), static_cast<std::size_t>(2 * n * (bands + 1)));
  EXPECT_TRUE(can.Contains(Eigen::Vector3d(0.0, 0.0, 0.0)));
  EXPECT_FALSE(can.Contains(Eigen::Vector3d(0.0, 0.0, 0.6 * h)));
  EXPECT_THROW(MakeCylinder(r, h, 2), InputError);
  EXPECT_THROW(MakeCylinder(0.0, h, 8), InputError);
}

TEST(ObjectModelTest, TorusInsideTestMatchesTheAnalyticTorus) {
  // A fine torus: away from the surface by more than the mesh's sagitta, the mesh and the
  // analytic torus agree on inside and outside, the hole included.
  const double major = 0.04;
  const double minor = 0.012;
  const ObjectModel torus("torus", MakeTorus(major, minor, 64, 32));
  EXPECT_FALSE(torus.is_star_shaped());
  const double sagitta = (major + minor) * (1.0 - std::cos(kPi / 64)) +
                         minor * (1.0 - std::cos(kPi / 32));
  RandomGenerator rng(5);
  int inside = 0;
  int checked = 0;
  for (int i = 0; i < 600; ++i) {
    const Eigen::Vector3d p(rng.Uniform(-0.06, 0.06), rng.Uniform(-0.06, 0.06),
                            rng.Uniform(-0.02, 0.02));
    const double analytic = std::hypot(std::hypot(p.x(), p.y()) - major, p.z()) - minor;
    if (std::abs(analytic) < 2.0 * sagitta) continue;
    ++checked;
    EXPECT_EQ(torus.Contains(p), analytic < 0.0) << p.transpose();
    inside += analytic < 0.0;
  }
  EXPECT_GT(inside, 20);
  EXPECT_GT(checked - inside, 200);
  EXPECT_FALSE(torus.Contains(Eigen::Vector3d::Zero()));  // the centre is in the hole
  EXPECT_NEAR(torus.WindingNumber(Eigen::Vector3d(major, 0, 0)), 1.0, 1e-9);
}

TEST(ObjectModelTest, PointsOffACoarseTorusRimAreOutside) {
  // The regression behind the validator's inside test: off a coarse torus (4 x 3 segments,
  // a ring of triangular cross-section), many outside points lie behind the plane of the
  // face the closest-point query picks at a vertex or an edge, so the side of that plane
  // calls them inside. Reference: the parity of the crossings of a ray from the point
  // (three random directions, which must agree; a ray through an edge is skipped).
  const ObjectModel torus("torus", MakeTorus(0.03, 0.0137, 4, 3));
  ASSERT_FALSE(torus.is_star_shaped());
  RandomGenerator rng(3);
  auto parity = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& u) -> std::optional<bool> {
    int crossings = 0;
    for (const Eigen::Vector3i& t : torus.mesh().triangles) {
      const std::optional<LineTriangleCrossing> x =
          IntersectLineTriangle(p, u, torus.mesh().vertices[t[0]], torus.mesh().vertices[t[1]],
                                torus.mesh().vertices[t[2]], 1e-6);
      if (!x || x->t <= 0.0) continue;
      const double b0 = 1.0 - x->b1 - x->b2;
      if (std::min({x->b1, x->b2, b0}) < 1e-6) return std::nullopt;  // near an edge
      ++crossings;
    }
    return crossings % 2 == 1;
  };
  int checked = 0;
  int plane_wrong = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d v = torus.mesh().vertices[rng.UniformIndex(torus.num_vertices())];
    const Eigen::Vector3d p = v + rng.Uniform(0.002, 0.08) * rng.UnitVector();
    std::optional<bool> reference;
    bool agreed = true;
    for (int k = 0; k < 3 && agreed; ++k) {
      const std::optional<bool> r = parity(p, rng.UnitVector());
      if (!r || (reference && *reference != *r)) agreed = false;
      reference = r;
    }
    if (!agreed) continue;
    ++checked;
    const double w = torus.WindingNumber(p);
    EXPECT_TRUE(std::abs(w) < 1e-9 || std::abs(w - 1.0) < 1e-9) << w;
    EXPECT_EQ(torus.Contains(p), *reference) << p.transpose();
    const ClosestPoint closest = torus.FindClosestPoint(p);
    plane_wrong += ((p - closest.point.p_OS).dot(closest.point.n_O) < 0.0) != *reference;
  }
  EXPECT_GT(checked, 1500);
  EXPECT_GT(plane_wrong, 0);  // the closest face's plane was wrong for some of them
}

// ---------------------------------------------------------------- closest point

TEST(ObjectModelTest, ClosestPointOnBoxIsAnalytic) {
  const Eigen::Vector3d h(0.5, 1.0, 1.5);
  const ObjectModel box("box", MakeBox(2.0 * h));
  RandomGenerator rng(2024);
  int outside = 0;
  int inside = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d q(rng.Uniform(-2, 2), rng.Uniform(-3, 3), rng.Uniform(-4, 4));
    const ClosestPoint closest = box.FindClosestPoint(q);
    ExpectOnFace(box, closest.point.face, closest.point.p_OS, 1e-12);
    EXPECT_NEAR(closest.distance, (closest.point.p_OS - q).norm(), 1e-15);
    if ((q.cwiseAbs() - h).maxCoeff() > 0.0) {
      ++outside;
      const Eigen::Vector3d expected = q.cwiseMax(-h).cwiseMin(h);
      EXPECT_LT((closest.point.p_OS - expected).norm(), 1e-12);
      EXPECT_NEAR(closest.distance, (q - expected).norm(), 1e-12);
    } else {
      ++inside;
      const Eigen::Vector3d gaps = h - q.cwiseAbs();
      int axis = -1;
      const double gap = gaps.minCoeff(&axis);
      EXPECT_NEAR(closest.distance, gap, 1e-12);
      Eigen::Vector3d sorted = gaps;
      std::sort(sorted.data(), sorted.data() + 3);
      if (sorted[1] - sorted[0] > 1e-9) {  // unique nearest face
        Eigen::Vector3d expected = q;
        expected[axis] = q[axis] > 0 ? h[axis] : -h[axis];
        EXPECT_LT((closest.point.p_OS - expected).norm(), 1e-12);
        EXPECT_NEAR(std::abs(closest.point.n_O[axis]), 1.0, 1e-15);
      }
    }
  }
  EXPECT_GT(outside, 1000);
  EXPECT_GT(inside, 50);
}

TEST(ObjectModelTest, ClosestPointOfSurfacePointsIsThemselves) {
  const ObjectModel pencil("pencil", MakePencil(0.16, 0.008, 0.02));
  RandomGenerator rng(5);
  for (int i = 0; i < 500; ++i) {
    const SurfacePoint s = pencil.SampleSurface(&rng);
    const ClosestPoint closest = pencil.FindClosestPoint(s.p_OS);
    EXPECT_LT(closest.distance, 1e-14);
    EXPECT_LT((closest.point.p_OS - s.p_OS).norm(), 1e-14);
  }
  for (const Eigen::Vector3d& v : pencil.mesh().vertices) {
    EXPECT_EQ(pencil.FindClosestPoint(v).distance, 0.0);
  }
}

TEST(ObjectModelTest, ClosestPointMatchesDenseSampling) {
  const ObjectModel sphere = MakeUnitIcosphere(2);
  RandomGenerator rng(31);
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i < 20000; ++i) samples.push_back(sphere.SampleSurface(&rng).p_OS);
  for (const Eigen::Vector3d& v : sphere.mesh().vertices) samples.push_back(v);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d q = rng.InBall(2.0);
    const ClosestPoint closest = sphere.FindClosestPoint(q);
    ExpectOnFace(sphere, closest.point.face, closest.point.p_OS, 1e-12);
    double best_sample = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& s : samples) best_sample = std::min(best_sample, (s - q).norm());
    // Exact distance never exceeds a sample's, and dense samples come close to it.
    EXPECT_LE(closest.distance, best_sample + 1e-15);
    EXPECT_GT(closest.distance, best_sample - 0.02);
    // For a convex mesh and a point outside, the distance is at least the sphere's.
    if (q.norm() > 1.0) {
      EXPECT_GE(closest.distance, q.norm() - 1.0 - 1e-15);
    }
  }
}

// ---------------------------------------------------------------- sampling

TEST(ObjectModelTest, SamplingIsAreaWeightedAndUniform) {
  const Eigen::Vector3d size(0.02, 0.05, 0.1);
  const ObjectModel box("box", MakeBox(size));
  RandomGenerator rng(42);
  constexpr int kSamples = 120000;
  std::vector<int> per_face(box.num_triangles(), 0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < kSamples; ++i) {
    const SurfacePoint s = box.SampleSurface(&rng);
    ASSERT_GE(s.face, 0);
    ASSERT_LT(s.face, box.num_triangles());
    ++per_face[s.face];
    sum += s.p_OS;
    EXPECT_EQ(s.n_O, box.face_normal(s.face));
    if (i < 2000) ExpectOnFace(box, s.face, s.p_OS, 1e-15);
  }
  const Eigen::Vector3d mean = sum / kSamples;
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(mean[k]), 5.0 * 0.5 * size[k] / std::sqrt(kSamples)) << k;
  }
  // Pearson chi^2 with 11 degrees of freedom: P(chi^2 > 35) < 3e-4.
  double chi2 = 0.0;
  for (int f = 0; f < box.num_triangles(); ++f) {
    const double expected = kSamples * box.face_area(f) / box.surface_area();
    chi2 += (per_face[f] - expected) * (per_face[f] - expected) / expected;
  }
  EXPECT_LT(chi2, 35.0);
}

TEST(ObjectModelTest, SamplingIsUniformWithinATriangle) {
  // A single-face check of the sqrt trick: on the +z face of a unit cube, the fraction of
  // samples in the central square [-0.25, 0.25]^2 is its area fraction, 1/4.
  const ObjectModel cube("cube", MakeBox({1, 1, 1}));
  RandomGenerator rng(3);
  int on_top = 0;
  int central = 0;
  for (int i = 0; i < 200000; ++i) {
    const SurfacePoint s = cube.SampleSurface(&rng);
    if (s.n_O.z() < 0.5) continue;
    ++on_top;
    if (std::abs(s.p_OS.x()) < 0.25 && std::abs(s.p_OS.y()) < 0.25) ++central;
  }
  const double fraction = static_cast<double>(central) / on_top;
  const double sigma = std::sqrt(0.25 * 0.75 / on_top);
  EXPECT_NEAR(fraction, 0.25, 5.0 * sigma);
}

TEST(ObjectModelTest, SamplingIsReproducible) {
  const ObjectModel sphere = MakeUnitIcosphere(2);
  RandomGenerator a(11);
  RandomGenerator b(11);
  RandomGenerator c(12);
  bool any_different = false;
  for (int i = 0; i < 100; ++i) {
    const SurfacePoint sa = sphere.SampleSurface(&a);
    const SurfacePoint sb = sphere.SampleSurface(&b);
    const SurfacePoint sc = sphere.SampleSurface(&c);
    EXPECT_EQ(sa.p_OS, sb.p_OS);
    EXPECT_EQ(sa.face, sb.face);
    any_different = any_different || sa.p_OS != sc.p_OS;
  }
  EXPECT_TRUE(any_different);
}

// ---------------------------------------------------------------- mesh checks

TEST(ObjectModelTest, RejectsEmptyMesh) {
  EXPECT_THAT(InputErrorMessage([] { ObjectModel("x", TriangleMesh{}, "my.stl"); }),
              ::testing::AllOf(StartsWith("my.stl: "), HasSubstr("empty")));
  TriangleMesh no_triangles;
  no_triangles.vertices = {{0, 0, 0}};
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", no_triangles, "my.stl"); }),
              HasSubstr("empty"));
}

TEST(ObjectModelTest, RejectsOpenMesh) {
  TriangleMesh mesh = MakeBox({1, 1, 1});
  mesh.triangles.pop_back();
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              ::testing::AllOf(StartsWith("src: "), HasSubstr("open")));
}

TEST(ObjectModelTest, RejectsNonManifoldMesh) {
  // Two tetrahedra sharing the edge (0, 1): it is used by four triangles.
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}, {0, 0, -1}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                    {0, 4, 1}, {0, 1, 5}, {0, 5, 4}, {1, 4, 5}};
  // Each tetrahedron alone is valid (whatever its winding).
  TriangleMesh first = mesh;
  first.triangles.resize(4);
  EXPECT_NO_THROW(ObjectModel("x", first));
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              ::testing::AllOf(HasSubstr("non-manifold"), HasSubstr("(0, 1)"),
                               HasSubstr("4 triangles")));
}

TEST(ObjectModelTest, RejectsInconsistentOrientation) {
  TriangleMesh mesh = MakeBox({1, 1, 1});
  std::swap(mesh.triangles[5][1], mesh.triangles[5][2]);
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              HasSubstr("inconsistent orientation"));
}

TEST(ObjectModelTest, RejectsDegenerateTriangle) {
  TriangleMesh mesh = MakeBox({1, 1, 1});
  // A third vertex on the line through vertices 0 and 1.
  mesh.vertices.push_back(0.5 * (mesh.vertices[0] + mesh.vertices[1]));
  mesh.triangles.emplace_back(0, 1, 8);
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              ::testing::AllOf(HasSubstr("triangle 12"), HasSubstr("degenerate")));
  // A sliver of relative height 1e-12 is degenerate too, whatever the mesh's scale.
  TriangleMesh tiny = MakeBox({1e-3, 1e-3, 1e-3});
  tiny.vertices.push_back(0.5 * (tiny.vertices[0] + tiny.vertices[1]) +
                          Eigen::Vector3d(0, 1e-15, 0));
  tiny.triangles.emplace_back(0, 1, 8);
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", tiny, "src"); }),
              HasSubstr("degenerate"));
  // A small but well-shaped mesh is fine.
  EXPECT_NO_THROW(ObjectModel("x", MakeBox({1e-6, 1e-6, 1e-6})));
}

TEST(ObjectModelTest, RejectsNonFiniteVertex) {
  TriangleMesh mesh = MakeBox({1, 1, 1});
  mesh.vertices[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              ::testing::AllOf(HasSubstr("vertex 3"), HasSubstr("non-finite")));
  mesh.vertices[3].x() = std::numeric_limits<double>::infinity();
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              HasSubstr("non-finite"));
}

TEST(ObjectModelTest, RejectsBadIndices) {
  TriangleMesh mesh = MakeBox({1, 1, 1});
  mesh.triangles[2][1] = 8;
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              ::testing::AllOf(HasSubstr("triangle 2"), HasSubstr("out of range")));
  mesh.triangles[2][1] = -1;
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              HasSubstr("out of range"));
  mesh = MakeBox({1, 1, 1});
  mesh.triangles[4][2] = mesh.triangles[4][0];
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              ::testing::AllOf(HasSubstr("triangle 4"), HasSubstr("repeats")));
}

TEST(ObjectModelTest, RejectsZeroVolume) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 1}};  // closed and consistent, but flat
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src"); }),
              HasSubstr("encloses no volume"));
}

TEST(ObjectModelTest, RejectsBadRhoAndReferencePoint) {
  const TriangleMesh mesh = MakeBox({1, 1, 1});
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src", std::nullopt, 0.0); }),
              ::testing::AllOf(StartsWith("src: "), HasSubstr("rho")));
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("x", mesh, "src", std::nullopt, -1.0); }),
              HasSubstr("rho"));
  EXPECT_THAT(InputErrorMessage([&] {
                ObjectModel("x", mesh, "src", std::nullopt, std::nan(""));
              }),
              HasSubstr("rho"));
  EXPECT_THAT(InputErrorMessage([&] {
                ObjectModel("x", mesh, "src", Eigen::Vector3d(0, std::nan(""), 0));
              }),
              HasSubstr("reference point"));
}

TEST(ObjectModelTest, InwardWoundMeshIsFlipped) {
  const TriangleMesh outward = MakeBox({0.1, 0.2, 0.3});
  TriangleMesh inward = outward;
  for (Eigen::Vector3i& t : inward.triangles) std::swap(t[0], t[1]);
  const ObjectModel reference("box", outward);
  const ObjectModel flipped("box", inward);
  EXPECT_NEAR(flipped.volume(), 0.1 * 0.2 * 0.3, 1e-15);
  EXPECT_NEAR(flipped.surface_area(), reference.surface_area(), 1e-15);
  for (int f = 0; f < flipped.num_triangles(); ++f) {
    EXPECT_LT((flipped.face_normal(f) - reference.face_normal(f)).norm(), 1e-15);
    const Eigen::Vector3i& t = flipped.mesh().triangles[f];
    const Eigen::Vector3d face_centre = (flipped.mesh().vertices[t[0]] +
                                         flipped.mesh().vertices[t[1]] +
                                         flipped.mesh().vertices[t[2]]) / 3.0;
    EXPECT_GT(flipped.face_normal(f).dot(face_centre), 0.0);
  }
  EXPECT_TRUE(flipped.is_star_shaped());
}

// ---------------------------------------------------------------- mesh files

class MeshFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("dexplan_object_model_test_" + std::string(info->name()) + "_" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  std::filesystem::path Write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = dir_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

  std::filesystem::path dir_;
};

std::string AsciiStl(const TriangleMesh& mesh) {
  std::string out = "solid cube\n";
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                  .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                                  .normalized();
    out += "  facet normal " + std::to_string(n.x()) + " " + std::to_string(n.y()) + " " +
           std::to_string(n.z()) + "\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& v = mesh.vertices[t[k]];
      out += "      vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " +
             std::to_string(v.z()) + "\n";
    }
    out += "    endloop\n  endfacet\n";
  }
  return out + "endsolid cube\n";
}

std::string BinaryStl(const TriangleMesh& mesh) {
  std::string out(80, '\0');
  auto put_u32 = [&out](std::uint32_t x) {
    char bytes[4];
    std::memcpy(bytes, &x, 4);  // STL is little-endian, as are our machines
    out.append(bytes, 4);
  };
  auto put_float = [&out](double x) {
    const float f = static_cast<float>(x);
    char bytes[4];
    std::memcpy(bytes, &f, 4);
    out.append(bytes, 4);
  };
  put_u32(static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) put_float(0.0);  // normal: readers recompute it
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) put_float(mesh.vertices[t[k]][j]);
    }
    out.append(2, '\0');
  }
  return out;
}

constexpr const char* kTetrahedronObj =
    "# unit right tetrahedron\n"
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 0 1 0\n"
    "v 0 0 1\n"
    "f 1 3 2\n"
    "f 1 2 4\n"
    "f 1 4 3\n"
    "f 2 3 4\n";

// Expects `mesh` to have exactly the vertices of `reference` (as a set) and as many triangles.
void ExpectSameVertexSet(const TriangleMesh& mesh, const TriangleMesh& reference,
                         double tol) {
  ASSERT_EQ(mesh.vertices.size(), reference.vertices.size());
  ASSERT_EQ(mesh.triangles.size(), reference.triangles.size());
  for (const Eigen::Vector3d& v : mesh.vertices) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& r : reference.vertices) best = std::min(best, (v - r).norm());
    EXPECT_LT(best, tol) << v.transpose();
  }
}

TEST_F(MeshFileTest, LoadsAsciiStlCube) {
  const TriangleMesh box = MakeBox({2.0, 1.0, 0.5});
  const TriangleMesh loaded = LoadMeshFile(Write("cube.stl", AsciiStl(box)));
  ExpectSameVertexSet(loaded, box, 1e-12);  // 8 shared vertices, not 36
  const ObjectModel object("cube", loaded, "cube.stl");
  EXPECT_NEAR(object.volume(), 1.0, 1e-12);
  EXPECT_NEAR(object.surface_area(), 2.0 * (2.0 + 1.0 + 0.5), 1e-12);
  EXPECT_TRUE(object.is_star_shaped());
}

TEST_F(MeshFileTest, LoadsBinaryStlCubeWithScale) {
  const TriangleMesh box = MakeBox({2.0, 1.0, 0.5});
  const std::filesystem::path file = Write("cube_binary.stl", BinaryStl(box));
  const TriangleMesh loaded = LoadMeshFile(file, 0.001);
  ExpectSameVertexSet(loaded, MakeBox({2e-3, 1e-3, 0.5e-3}), 1e-15);
  EXPECT_NEAR(ObjectModel("cube", loaded).volume(), 1e-9, 1e-21);
}

TEST_F(MeshFileTest, LoadsObjTetrahedron) {
  const std::filesystem::path file = Write("tet.obj", kTetrahedronObj);
  const TriangleMesh loaded = LoadMeshFile(file);
  EXPECT_EQ(loaded.vertices.size(), 4u);
  EXPECT_EQ(loaded.triangles.size(), 4u);
  const ObjectModel tet("tet", loaded);
  EXPECT_NEAR(tet.volume(), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(tet.surface_area(), 1.5 + std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_LT((tet.reference_point() - Eigen::Vector3d::Constant(0.25)).norm(), 1e-15);
  const ObjectModel scaled("tet", LoadMeshFile(file, 2.0));
  EXPECT_NEAR(scaled.volume(), 8.0 / 6.0, 1e-14);
}

TEST_F(MeshFileTest, ObjQuadsAreTriangulated) {
  const std::filesystem::path file =
      Write("cube.obj",
            "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\n"
            "v -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
            "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
  const TriangleMesh loaded = LoadMeshFile(file);
  ExpectSameVertexSet(loaded, MakeBox({2, 2, 2}), 1e-15);
  EXPECT_NEAR(ObjectModel("cube", loaded).volume(), 8.0, 1e-14);
}

TEST_F(MeshFileTest, MissingFileNamesIt) {
  const std::filesystem::path file = dir_ / "no_such_mesh.stl";
  EXPECT_THAT(InputErrorMessage([&] { LoadMeshFile(file); }),
              ::testing::AllOf(HasSubstr(file.string()), HasSubstr("cannot open")));
}

TEST_F(MeshFileTest, UnreadableFileNamesIt) {
  const std::filesystem::path file = Write("garbage.stl", "this is not a mesh\n\x01\x02");
  EXPECT_THAT(InputErrorMessage([&] { LoadMeshFile(file); }), HasSubstr(file.string()));
  const std::filesystem::path points = Write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_THAT(InputErrorMessage([&] { LoadMeshFile(points); }), HasSubstr(points.string()));
}

TEST_F(MeshFileTest, RejectsBadScale) {
  const std::filesystem::path file = Write("tet.obj", kTetrahedronObj);
  EXPECT_THAT(InputErrorMessage([&] { LoadMeshFile(file, 0.0); }), HasSubstr("scale"));
  EXPECT_THAT(InputErrorMessage([&] { LoadMeshFile(file, -1.0); }), HasSubstr("scale"));
}

TEST_F(MeshFileTest, OpenMeshFileIsRejectedByTheModel) {
  TriangleMesh box = MakeBox({1, 1, 1});
  box.triangles.pop_back();
  const std::filesystem::path file = Write("open.stl", AsciiStl(box));
  const TriangleMesh loaded = LoadMeshFile(file);
  EXPECT_THAT(InputErrorMessage([&] { ObjectModel("open", loaded, file.string()); }),
              ::testing::AllOf(StartsWith(file.string()), HasSubstr("open")));
}

// ---------------------------------------------------------------- OFF files

// The mesh as an OFF file: `N i0 ... i(N-1)` faces, with comments and blank lines between.
std::string OffText(const TriangleMesh& mesh) {
  std::string out = "OFF\n# written by the test\n";
  out += fmt::format("{} {} 0\n\n", mesh.vertices.size(), mesh.triangles.size());
  for (const Eigen::Vector3d& v : mesh.vertices) {
    out += fmt::format("{} {} {}\n", v.x(), v.y(), v.z());
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    out += fmt::format("3 {} {} {}  # a triangle\n", t[0], t[1], t[2]);
  }
  return out;
}

// Each triangle as its 3 corner positions, started at its smallest corner (the orientation
// kept), sorted: equal for two meshes with the same oriented triangles, whatever the vertex
// numbering.
std::vector<std::vector<double>> OrientedTriangles(const TriangleMesh& mesh) {
  std::vector<std::vector<double>> out;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    std::vector<std::vector<double>> corners;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = mesh.vertices[t[k]];
      corners.push_back({p.x(), p.y(), p.z()});
    }
    const auto first = std::min_element(corners.begin(), corners.end()) - corners.begin();
    std::vector<double> row;
    for (int k = 0; k < 3; ++k) {
      const std::vector<double>& c = corners[(first + k) % 3];
      row.insert(row.end(), c.begin(), c.end());
    }
    out.push_back(row);
  }
  std::sort(out.begin(), out.end());
  return out;
}

constexpr const char* kCubeCorners =
    "-1 -1 -1\n1 -1 -1\n-1 1 -1\n1 1 -1\n-1 -1 1\n1 -1 1\n-1 1 1\n1 1 1\n";

TEST_F(MeshFileTest, OffCubeEqualsTheSameCubeReadByAssimp) {
  // The same quads as ObjQuadsAreTriangulated, OBJ (assimp, 1-based) and OFF (0-based).
  const TriangleMesh from_obj = LoadMeshFile(Write(
      "cube.obj", "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\n"
                  "v -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
                  "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n"));
  const TriangleMesh from_off =
      LoadMeshFile(Write("cube.off", std::string("OFF\n8 6 12\n") + kCubeCorners +
                                         "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n"
                                         "4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n"));
  EXPECT_EQ(from_off.vertices, from_obj.vertices);
  EXPECT_EQ(from_off.triangles, from_obj.triangles);
  EXPECT_NEAR(ObjectModel("cube", from_off).volume(), 8.0, 1e-14);
}

TEST_F(MeshFileTest, OffRoundTripsAMesh) {
  const TriangleMesh box = MakeBox({0.3, 0.2, 0.1});
  const std::filesystem::path file = Write("box.off", OffText(box));
  const TriangleMesh loaded = LoadMeshFile(file);
  EXPECT_EQ(OrientedTriangles(loaded), OrientedTriangles(box));
  const TriangleMesh scaled = LoadMeshFile(file, 2.0);
  EXPECT_EQ(OrientedTriangles(scaled), OrientedTriangles(MakeBox({0.6, 0.4, 0.2})));
  // CRLF line ends, tabs, '+' signs, exponents and a header comment are fine too.
  const TriangleMesh crlf = LoadMeshFile(Write(
      "tet.off", "# a tetrahedron\r\nOFF\r\n4\t4 6\r\n0 0 0\r\n+1e0 0 0\r\n0 1 0\r\n"
                 "0 0 0.1e1\r\n3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3"));
  EXPECT_NEAR(ObjectModel("tet", crlf).volume(), 1.0 / 6.0, 1e-15);
}

TEST_F(MeshFileTest, MalformedOffFilesGiveTheLineAndWhatWasExpected) {
  const std::string tet_vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string tet_faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const struct {
    std::string text;
    std::string message;  // after "FILE"
  } cases[] = {
      {"", ":1: expected the header 'OFF', got the end of the file"},
      {"# only a comment\n\n", ":3: expected the header 'OFF', got the end of the file"},
      {"COFF\n", ":1: expected the header 'OFF', got 'COFF'"},
      {"OFF 4 4 0\n", ":1: expected the header 'OFF', got 'OFF 4 4 0'"},
      {"OFF\x01\n", ":1: expected the header 'OFF', got 'OFF\\x01'"},
      {"OFF\n4 4\n", ":2: expected the counts 'VERTICES FACES EDGES' (3 integers), got '4 4'"},
      {"OFF\n4 -4 0\n",
       ":2: expected the counts 'VERTICES FACES EDGES' (integers in [0, 2^31)), got '-4'"},
      {"OFF\n4 99999999999 0\n",
       ":2: expected the counts 'VERTICES FACES EDGES' (integers in [0, 2^31)), got "
       "'99999999999'"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0\n", ":5: expected vertex 2 of 4: 'x y z', got the end of the file"},
      {"OFF\n4 4 0\n0 0 0\n1 0 0 1\n", ":4: expected vertex 1 of 4: 'x y z', got '1 0 0 1'"},
      {"OFF\n4 4 0\n0 0 0\n1 nan 0\n",
       ":4: expected vertex 1 of 4: 'x y z' (finite numbers), got 'nan'"},
      {"OFF\n4 4 0\n0 0 0\n1 1e999 0\n",
       ":4: expected vertex 1 of 4: 'x y z' (finite numbers), got '1e999'"},
      {"OFF\n4 4 0\n" + tet_vertices + "3 0 2\n",
       ":7: expected face 0 of 4: 'N I0 ... I(N-1)' with N >= 3 followed by exactly N vertex "
       "indices, got '3 0 2'"},
      {"OFF\n4 4 0\n" + tet_vertices + "2 0 2\n",
       ":7: expected face 0 of 4: 'N I0 ... I(N-1)' with N >= 3 followed by exactly N vertex "
       "indices, got '2 0 2'"},
      {"OFF\n4 4 0\n" + tet_vertices + "3 0 2 1 0.5 0.5 0.5\n",
       ":7: expected face 0 of 4: 'N I0 ... I(N-1)' with N >= 3 followed by exactly N vertex "
       "indices, got '3 0 2 1 0.5 0.5 0.5'"},
      {"OFF\n4 4 0\n" + tet_vertices + "3 0 2 4\n",
       ":7: expected face 0: vertex indices in [0, 4) (the file has 4 vertices), got '4'"},
      {"OFF\n4 4 0\n" + tet_vertices + "3 0 -2 1\n",
       ":7: expected face 0 of 4: 'N I0 ... I(N-1)' (integers in [0, 2^31)), got '-2'"},
      {"OFF\n4 4 0\n" + tet_vertices + "3 0 2 1\n",
       ":8: expected face 1 of 4: 'N I0 ... I(N-1)', got the end of the file"},
      {"OFF\n4 4 0\n" + tet_vertices + tet_faces + "\n3 0 1 2\n",
       ":12: expected the end of the file after 4 faces, got '3 0 1 2'"},
      {"OFF\n0 0 0\n", ": the mesh file holds no triangles"},
  };
  for (const auto& c : cases) {
    const std::filesystem::path file = Write("bad.off", c.text);
    EXPECT_EQ(InputErrorMessage([&] { LoadMeshFile(file); }), file.string() + c.message)
        << c.text;
  }
}

TEST_F(MeshFileTest, OffFileThatCrashedAssimpIsBadInput) {
  // fuzz/regressions/mesh/off_reader_segv without its first byte (the fuzzer's choice of
  // extension): assimp 5.2's OFF reader crashed on it (SEGV).
  std::ifstream in(std::filesystem::path(DEXPLAN_SOURCE_DIR) /
                       "fuzz/regressions/mesh/off_reader_segv",
                   std::ios::binary);
  ASSERT_TRUE(in);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  const std::filesystem::path file = Write("segv.off", text.substr(1));
  EXPECT_EQ(InputErrorMessage([&] { LoadMeshFile(file); }),
            file.string() + ":3: expected vertex 0 of 8: 'x y z', got '0 0 0 1'");
}

// ---------------------------------------------------------------- LoadObject

ObjectModel LoadObjectFromYaml(const std::string& yaml,
                               const std::string& source = "test.yaml") {
  const ConfigNode root = ConfigNode::LoadString(yaml, source);
  return LoadObject(root.Child("object"));
}

std::string LoadObjectError(const std::string& yaml) {
  return InputErrorMessage([&] { LoadObjectFromYaml(yaml); });
}

TEST(LoadObjectTest, Sphere) {
  const ObjectModel sphere = LoadObjectFromYaml(
      "object:\n  shape: sphere\n  radius: 0.05\n  subdivisions: 2\n");
  EXPECT_EQ(sphere.name(), "sphere");
  EXPECT_EQ(sphere.num_triangles(), 320);
  EXPECT_NEAR(sphere.rho(), 0.05, 1e-15);
  const ObjectModel default_subdivisions =
      LoadObjectFromYaml("object:\n  shape: sphere\n  radius: 0.05\n  name: ball\n");
  EXPECT_EQ(default_subdivisions.num_triangles(), 20 * 64);
  EXPECT_EQ(default_subdivisions.name(), "ball");
}

TEST(LoadObjectTest, Box) {
  const ObjectModel box = LoadObjectFromYaml(
      "object:\n  shape: box\n  size: [0.04, 0.06, 0.1]\n  reference_point: [0.001, 0, 0]\n"
      "  rho: 0.07\n");
  EXPECT_NEAR(box.volume(), 0.04 * 0.06 * 0.1, 1e-16);
  EXPECT_EQ(box.reference_point(), Eigen::Vector3d(0.001, 0, 0));
  EXPECT_EQ(box.rho(), 0.07);
  EXPECT_EQ(box.name(), "box");
}

TEST(LoadObjectTest, Pencil) {
  const ObjectModel pencil = LoadObjectFromYaml(
      "object:\n  shape: pencil\n  length: 0.16\n  width: 0.008\n  tip_length: 0.02\n");
  const double hexagon_area = std::sqrt(3.0) / 2.0 * 0.008 * 0.008;
  EXPECT_NEAR(pencil.volume(), hexagon_area * (0.14 + 0.02 / 3.0), 1e-15);
  const ObjectModel blunt =
      LoadObjectFromYaml("object:\n  shape: pencil\n  length: 0.16\n  width: 0.008\n");
  EXPECT_NEAR(blunt.volume(), hexagon_area * 0.16, 1e-15);
}

TEST_F(MeshFileTest, LoadObjectMeshRelativeToYaml) {
  Write("tet.obj", kTetrahedronObj);
  const std::string yaml_file = (dir_ / "test.yaml").string();
  const ObjectModel tet = LoadObjectFromYaml(
      "object:\n  shape: mesh\n  file: tet.obj\n  scale: 0.1\n  name: tet\n", yaml_file);
  EXPECT_EQ(tet.name(), "tet");
  EXPECT_NEAR(tet.volume(), 1e-3 / 6.0, 1e-17);

  const std::string missing = InputErrorMessage([&] {
    LoadObjectFromYaml("object:\n  shape: mesh\n  file: nothing.stl\n", yaml_file);
  });
  EXPECT_THAT(missing, ::testing::AllOf(StartsWith(yaml_file + ":3: object.file: "),
                                        HasSubstr((dir_ / "nothing.stl").string())));

  TriangleMesh box = MakeBox({1, 1, 1});
  box.triangles.pop_back();
  Write("open.stl", AsciiStl(box));
  const std::string open = InputErrorMessage([&] {
    LoadObjectFromYaml("object:\n  shape: mesh\n  file: open.stl\n", yaml_file);
  });
  EXPECT_THAT(open, ::testing::AllOf(StartsWith(yaml_file + ":3: object.file"),
                                     HasSubstr("open.stl"), HasSubstr("is open")));
}

TEST(LoadObjectTest, UnknownKeyIsNamed) {
  EXPECT_THAT(LoadObjectError("object:\n  shape: sphere\n  radius: 0.05\n  colour: red\n"),
              ::testing::AllOf(HasSubstr("test.yaml:"), HasSubstr("colour")));
  // Keys of another shape are unknown too.
  EXPECT_THAT(LoadObjectError("object:\n  shape: box\n  size: [1, 1, 1]\n  radius: 0.05\n"),
              ::testing::AllOf(HasSubstr("test.yaml:4:"), HasSubstr("'radius'")));
}

TEST(LoadObjectTest, MissingKeysAreNamed) {
  EXPECT_THAT(LoadObjectError("object:\n  shape: sphere\n"), HasSubstr("radius"));
  EXPECT_THAT(LoadObjectError("object:\n  radius: 1\n"), HasSubstr("shape"));
  EXPECT_THAT(LoadObjectError("object:\n  shape: pencil\n  length: 0.1\n"), HasSubstr("width"));
  EXPECT_THAT(LoadObjectError("object:\n  shape: mesh\n"), HasSubstr("file"));
  EXPECT_THAT(LoadObjectError("object:\n  shape: box\n"), HasSubstr("size"));
}

TEST(LoadObjectTest, BadValuesAreNamed) {
  EXPECT_THAT(LoadObjectError("object:\n  shape: sphere\n  radius: -0.05\n"),
              ::testing::AllOf(HasSubstr("test.yaml:3: object.radius"), HasSubstr("positive"),
                               HasSubstr("-0.05")));
  EXPECT_THAT(LoadObjectError("object:\n  shape: sphere\n  radius: .nan\n"),
              HasSubstr("object.radius"));
  EXPECT_THAT(LoadObjectError("object:\n  shape: sphere\n  radius: 1\n  subdivisions: 9\n"),
              HasSubstr("object.subdivisions"));
  EXPECT_THAT(LoadObjectError("object:\n  shape: box\n  size: [1, 0, 1]\n"),
              ::testing::AllOf(HasSubstr("object.size"), HasSubstr("positive")));
  EXPECT_THAT(LoadObjectError("object:\n  shape: box\n  size: [1, 1]\n"),
              HasSubstr("object.size"));
  EXPECT_THAT(LoadObjectError(
                  "object:\n  shape: pencil\n  length: 0.1\n  width: 0.01\n  tip_length: 0.2\n"),
              HasSubstr("object.tip_length"));
  EXPECT_THAT(LoadObjectError("object:\n  shape: pencil\n  length: 0\n  width: 0.01\n"),
              HasSubstr("object.length"));
  EXPECT_THAT(LoadObjectError("object:\n  shape: sphere\n  radius: 1\n  rho: -1\n"),
              HasSubstr("object.rho"));
  EXPECT_THAT(LoadObjectError("object:\n  shape: sphere\n  radius: 1\n  rho: .inf\n"),
              HasSubstr("object.rho"));
  EXPECT_THAT(
      LoadObjectError("object:\n  shape: sphere\n  radius: 1\n  reference_point: [0, .nan, 0]\n"),
      HasSubstr("object.reference_point"));
  EXPECT_THAT(LoadObjectError("object:\n  shape: cone\n  radius: 1\n"),
              ::testing::AllOf(HasSubstr("object.shape"), HasSubstr("cone"),
                               HasSubstr("sphere, box, pencil, cylinder, mesh")));
  EXPECT_THAT(LoadObjectError("object:\n  shape: cylinder\n  radius: 1\n"),
              HasSubstr("height"));
  EXPECT_THAT(
      LoadObjectError("object:\n  shape: cylinder\n  radius: 1\n  height: 1\n  segments: 2\n"),
      HasSubstr("object.segments: expected an integer in [3, 1024]"));
  EXPECT_THAT(LoadObjectError("object: [1, 2]\n"), HasSubstr("object"));
}

}  // namespace
}  // namespace dexplan
