// SPDX-License-Identifier: BSD-3-Clause
#include "core/ray_triangle.h"

#include <optional>

#include <gtest/gtest.h>

namespace dexplan {
namespace {

const Eigen::Vector3d kA(0.0, 0.0, 0.0);
const Eigen::Vector3d kB(1.0, 0.0, 0.0);
const Eigen::Vector3d kC(0.0, 1.0, 0.0);
const Eigen::Vector3d kDown(0.0, 0.0, -1.0);

TEST(IntersectLineTriangleTest, HitGivesTheLineParameterAndBarycentricCoordinates) {
  const std::optional<LineTriangleCrossing> hit =
      IntersectLineTriangle(Eigen::Vector3d(0.25, 0.5, 2.0), kDown, kA, kB, kC, 0.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_DOUBLE_EQ(hit->t, 2.0);
  EXPECT_DOUBLE_EQ(hit->b1, 0.25);
  EXPECT_DOUBLE_EQ(hit->b2, 0.5);
  EXPECT_TRUE(hit->strictly_inside());
  // The crossing is origin + t·direction = a + b1 (b − a) + b2 (c − a).
  const Eigen::Vector3d p = Eigen::Vector3d(0.25, 0.5, 2.0) + hit->t * kDown;
  EXPECT_LT((p - (kA + hit->b1 * (kB - kA) + hit->b2 * (kC - kA))).norm(), 1e-15);
}

TEST(IntersectLineTriangleTest, ALineCrossesBehindItsOriginWithANegativeParameter) {
  const std::optional<LineTriangleCrossing> hit =
      IntersectLineTriangle(Eigen::Vector3d(0.1, 0.1, -3.0), kDown, kA, kB, kC, 0.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_DOUBLE_EQ(hit->t, -3.0);
  // A longer direction scales t down.
  const std::optional<LineTriangleCrossing> scaled =
      IntersectLineTriangle(Eigen::Vector3d(0.1, 0.1, -3.0), 2.0 * kDown, kA, kB, kC, 0.0);
  ASSERT_TRUE(scaled.has_value());
  EXPECT_DOUBLE_EQ(scaled->t, -1.5);
}

TEST(IntersectLineTriangleTest, MissesOutsideEachEdge) {
  for (const Eigen::Vector3d& origin :
       {Eigen::Vector3d(-0.1, 0.5, 1.0), Eigen::Vector3d(0.5, -0.1, 1.0),
        Eigen::Vector3d(0.6, 0.6, 1.0), Eigen::Vector3d(1.5, 0.0, 1.0)}) {
    EXPECT_FALSE(IntersectLineTriangle(origin, kDown, kA, kB, kC, 1e-9).has_value())
        << origin.transpose();
  }
}

TEST(IntersectLineTriangleTest, TheToleranceWidensTheTriangleOnly) {
  // Just outside the hypotenuse b1 + b2 = 1.
  const Eigen::Vector3d origin(0.5 + 1e-12, 0.5, 1.0);
  EXPECT_FALSE(IntersectLineTriangle(origin, kDown, kA, kB, kC, 0.0).has_value());
  const std::optional<LineTriangleCrossing> tolerant =
      IntersectLineTriangle(origin, kDown, kA, kB, kC, 1e-9);
  ASSERT_TRUE(tolerant.has_value());
  EXPECT_FALSE(tolerant->strictly_inside());
  // A vertex and an edge point are inside the closed triangle.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(0.5, 0.0, 1.0),
                                   Eigen::Vector3d(0.0, 1.0, 1.0)}) {
    const std::optional<LineTriangleCrossing> hit =
        IntersectLineTriangle(p, kDown, kA, kB, kC, 0.0);
    ASSERT_TRUE(hit.has_value()) << p.transpose();
    EXPECT_TRUE(hit->strictly_inside()) << p.transpose();
  }
}

TEST(IntersectLineTriangleTest, ALineThroughASharedEdgeCrossesAtLeastOneNeighbour) {
  // Triangles (a, b, c) and (b, d, c) share the edge b–c; sample lines along that edge.
  const Eigen::Vector3d d(1.0, 1.0, 0.0);
  for (int i = 1; i < 100; ++i) {
    const double s = i / 100.0;
    const Eigen::Vector3d origin = (1.0 - s) * kB + s * kC + Eigen::Vector3d(0.0, 0.0, 1.0);
    const bool first = IntersectLineTriangle(origin, kDown, kA, kB, kC, 1e-9).has_value();
    const bool second = IntersectLineTriangle(origin, kDown, kB, d, kC, 1e-9).has_value();
    EXPECT_TRUE(first || second) << s;
  }
}

TEST(IntersectLineTriangleTest, ParallelLinesAndDegenerateTrianglesMiss) {
  // In the plane and parallel to it.
  EXPECT_FALSE(IntersectLineTriangle(Eigen::Vector3d(-1.0, 0.2, 0.0), Eigen::Vector3d::UnitX(),
                                     kA, kB, kC, 1e-9)
                   .has_value());
  EXPECT_FALSE(IntersectLineTriangle(Eigen::Vector3d(-1.0, 0.2, 0.5), Eigen::Vector3d::UnitX(),
                                     kA, kB, kC, 1e-9)
                   .has_value());
  // Nearly parallel: |det| below 1e-14 |b − a| |c − a|.
  EXPECT_FALSE(IntersectLineTriangle(Eigen::Vector3d(0.2, 0.2, 1e-16),
                                     Eigen::Vector3d(1.0, 0.0, -1e-15), kA, kB, kC, 1e-9)
                   .has_value());
  // Collinear vertices and a repeated vertex.
  EXPECT_FALSE(IntersectLineTriangle(Eigen::Vector3d(0.5, 0.0, 1.0), kDown, kA, kB,
                                     Eigen::Vector3d(2.0, 0.0, 0.0), 1e-9)
                   .has_value());
  EXPECT_FALSE(
      IntersectLineTriangle(Eigen::Vector3d(0.0, 0.0, 1.0), kDown, kA, kA, kC, 1e-9).has_value());
}

TEST(IntersectLineTriangleTest, TheDegenerateBoundIsRelativeToTheTriangleSize) {
  // A micrometre triangle is hit like the unit one, and a slightly tilted line still hits.
  const double s = 1e-6;
  const std::optional<LineTriangleCrossing> hit = IntersectLineTriangle(
      Eigen::Vector3d(0.25 * s, 0.25 * s, s), kDown, s * kA, s * kB, s * kC, 0.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, s, 1e-20);
  EXPECT_NEAR(hit->b1, 0.25, 1e-12);
  const std::optional<LineTriangleCrossing> tilted = IntersectLineTriangle(
      Eigen::Vector3d(-1.0, 0.25, 1e-3), Eigen::Vector3d(1.0, 0.0, -1e-3), kA, kB, kC, 0.0);
  ASSERT_TRUE(tilted.has_value());
  EXPECT_NEAR(tilted->t, 1.0, 1e-9);
  EXPECT_NEAR(tilted->b1, 0.0, 1e-9);
}

}  // namespace
}  // namespace dexplan
