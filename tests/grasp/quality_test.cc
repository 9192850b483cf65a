// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/quality.h"

#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/object_model.h"
#include "core/random.h"
#include "tests/grasp/grasp_test_cases.h"

namespace dexplan {
namespace {

using grasp_cases::Antipodal;
using grasp_cases::PointModel;
using grasp_cases::SoftModel;
using grasp_cases::Tetrahedron;
using grasp_cases::ThreeOnEquator;
using grasp_cases::UnitScale;

TEST(QualityTest, ThreeContactsOnTheEquator) {
  const QualityResult q = EvaluateGraspQuality(ThreeOnEquator(), PointModel(0.8), UnitScale());
  ASSERT_EQ(q.status, SolverStatus::kSuccess) << q.message;
  EXPECT_TRUE(q.force_closure);
  EXPECT_EQ(q.rank, 6);
  EXPECT_NEAR(q.eps_l1, 0.4355, 5e-4);
  EXPECT_EQ(q.rho, 1.0);
  EXPECT_GT(q.volume, 0.0);
  EXPECT_TRUE(q.eps_linf_computed);
  // The L1 hull is inside the Minkowski sum (a convex combination is a sum with weights
  // <= 1), so eps_Linf >= eps_L1; with k contacts the sum is inside k times the L1 hull.
  EXPECT_GE(q.eps_linf, q.eps_l1 - 1e-12);
  EXPECT_LE(q.eps_linf, 3.0 * q.eps_l1 + 1e-12);
  EXPECT_GT(q.d_star, 0.0);
  EXPECT_EQ(q.d_star, q.test.d_star);
}

TEST(QualityTest, TwoAntipodalPointContactsReportZero) {
  const QualityResult q = EvaluateGraspQuality(Antipodal(), PointModel(0.8), UnitScale());
  EXPECT_EQ(q.status, SolverStatus::kSuccess);
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.rank, 5);
  EXPECT_GT(q.test.d_star, 0.0);  // the LP alone would say yes
  EXPECT_EQ(q.d_star, 0.0);
  EXPECT_EQ(q.eps_l1, 0.0);
  EXPECT_EQ(q.eps_linf, 0.0);
  EXPECT_EQ(q.volume, 0.0);
}

TEST(QualityTest, TwoAntipodalSoftFingers) {
  const QualityResult q = EvaluateGraspQuality(Antipodal(), SoftModel(0.8, 0.1), UnitScale());
  ASSERT_EQ(q.status, SolverStatus::kSuccess) << q.message;
  EXPECT_TRUE(q.force_closure);
  // The pure torsion about the contact axis: each unit of normal force resists gamma / rho.
  EXPECT_NEAR(q.eps_l1, 0.1, 1e-9);
  EXPECT_GE(q.eps_linf, q.eps_l1 - 1e-12);
}

TEST(QualityTest, RegularTetrahedronMuHalf) {
  const QualityResult q = EvaluateGraspQuality(Tetrahedron(), PointModel(0.5), UnitScale());
  ASSERT_EQ(q.status, SolverStatus::kSuccess) << q.message;
  EXPECT_TRUE(q.force_closure);
  EXPECT_NEAR(q.eps_l1, 0.3430, 5e-4);
  EXPECT_GE(q.eps_linf, q.eps_l1);
  EXPECT_LE(q.eps_linf, 4.0 * q.eps_l1);
}

TEST(QualityTest, WithoutFrictionEveryTextbookCaseIsZero) {
  for (const auto& contacts : {ThreeOnEquator(), Antipodal(), Tetrahedron()}) {
    const QualityResult q = EvaluateGraspQuality(contacts, PointModel(0.0), UnitScale());
    EXPECT_FALSE(q.force_closure);
    EXPECT_EQ(q.eps_l1, 0.0);
    EXPECT_EQ(q.volume, 0.0);
  }
}

TEST(QualityTest, EpsScalesWithRhoOnlyThroughTheTorques) {
  // Doubling rho halves every scaled torque: the hull is mapped by D = diag(1,1,1,.5,.5,.5),
  // so its volume is divided by exactly 2^3, and D(ball r) contains the ball r/2.
  WrenchScale scale = UnitScale();
  QualityOptions options;
  options.compute_eps_linf = false;  // seconds for 4 contacts; not what this test is about
  const QualityResult q1 = EvaluateGraspQuality(Tetrahedron(), PointModel(0.5), scale, options);
  scale.rho = 2.0;
  const QualityResult q2 = EvaluateGraspQuality(Tetrahedron(), PointModel(0.5), scale, options);
  EXPECT_FALSE(q2.eps_linf_computed);
  EXPECT_EQ(q2.rho, 2.0);
  EXPECT_GE(q2.eps_l1, 0.5 * q1.eps_l1 - 1e-12);
  EXPECT_NE(q2.eps_l1, q1.eps_l1);
  EXPECT_NEAR(q2.volume, q1.volume / 8.0, 1e-9 * q1.volume);
}

TEST(QualityTest, HullOfAUnitCrossPolytope) {
  // conv{±e_i} in R^6: facets at distance 1/sqrt(6), volume 2^6/6!.
  WrenchMatrix points(6, 12);
  points.setZero();
  for (int i = 0; i < 6; ++i) {
    points(i, 2 * i) = 1.0;
    points(i, 2 * i + 1) = -1.0;
  }
  const HullSummary hull = ComputeHull(points, true);
  ASSERT_EQ(hull.status, SolverStatus::kSuccess) << hull.message;
  EXPECT_NEAR(hull.min_facet_distance, 1.0 / std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(hull.volume, 64.0 / 720.0, 1e-12);
  EXPECT_EQ(hull.num_facets, 64);
}

TEST(QualityTest, FlatHullIsAStatusWithQhullsMessageNotOutput) {
  WrenchMatrix points(6, 10);
  RandomGenerator rng(3);
  for (int i = 0; i < 10; ++i) {
    for (int k = 0; k < 5; ++k) points(k, i) = rng.Uniform(-1, 1);
    points(5, i) = 0.0;  // all in a hyperplane
  }
  const HullSummary hull = ComputeHull(points, true);
  EXPECT_EQ(hull.status, SolverStatus::kNumericalFailure);
  EXPECT_THAT(hull.message, ::testing::HasSubstr("QH"));
  const HullSummary few = ComputeHull(points.leftCols(3), false);
  EXPECT_EQ(few.status, SolverStatus::kNumericalFailure);
}

TEST(QualityTest, MinkowskiLimitIsReported) {
  QualityOptions options;
  options.max_minkowski_points = 100;  // 9^3 = 729 needed
  const QualityResult q =
      EvaluateGraspQuality(ThreeOnEquator(), PointModel(0.8), UnitScale(), options);
  EXPECT_TRUE(q.force_closure);
  EXPECT_FALSE(q.eps_linf_computed);
  EXPECT_EQ(q.eps_linf, 0.0);
  EXPECT_GT(q.eps_l1, 0.4);
  EXPECT_THAT(q.message, ::testing::HasSubstr("9^3 Minkowski points exceed"));
  // Five contacts exceed the default limit.
  std::vector<PointContact> five = Tetrahedron();
  five.push_back(grasp_cases::SphereContact({0, 0, 1}));
  const QualityResult q5 = EvaluateGraspQuality(five, PointModel(0.5), UnitScale());
  EXPECT_TRUE(q5.force_closure);
  EXPECT_FALSE(q5.eps_linf_computed);
}

TEST(QualityTest, BadInputThrowsNamingTheField) {
  std::vector<PointContact> contacts = ThreeOnEquator();
  ContactModelOptions model = PointModel(0.8, 2);
  EXPECT_THROW(EvaluateGraspQuality(contacts, model, UnitScale()), InputError);
  model = PointModel(-1.0);
  EXPECT_THROW(EvaluateGraspQuality(contacts, model, UnitScale()), InputError);
  WrenchScale scale;
  scale.rho = 0.0;
  try {
    EvaluateGraspQuality(contacts, PointModel(0.8), scale, {}, "f.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("f.yaml: rho: expected"));
  }
}

TEST(QualityTest, SeedSphereGraspMatchesItsConfigComment) {
  // configs/problems/sphere_reorientation.yaml: four contacts 20 deg below the equator of a
  // 3.5 cm sphere, mu = 0.8, 8 edges, rho = radius: eps_L1 0.222 per the file's comment.
  const ObjectModel sphere("sphere", MakeIcosphere(0.035, 3));
  std::vector<PointContact> contacts;
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(0.9397, 0, -0.3420), Eigen::Vector3d(0, 0.9397, -0.3420),
        Eigen::Vector3d(-0.9397, 0, -0.3420), Eigen::Vector3d(0, -0.9397, -0.3420)}) {
    const SurfacePoint s = *sphere.RadialRayCast(d);
    contacts.push_back({s.p_OS, -s.n_O});
  }
  QualityOptions options;
  options.compute_eps_linf = false;
  const QualityResult q =
      EvaluateGraspQuality(contacts, PointModel(0.8), WrenchScale::FromObject(sphere), options);
  ASSERT_EQ(q.status, SolverStatus::kSuccess) << q.message;
  EXPECT_TRUE(q.force_closure);
  EXPECT_NEAR(q.rho, 0.035, 1e-9);
  EXPECT_NEAR(q.eps_l1, 0.222, 5e-3);
}

}  // namespace
}  // namespace dexplan
