// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/quality.h"

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <Eigen/LU>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/object_model.h"
#include "core/random.h"
#include "grasp/quality_internal.h"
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

// The smallest distance from the origin (strictly inside) to a facet of conv(points),
// computed without qhull: every plane through 6 affinely independent points, n . x = 1, that
// has no point above it is a facet plane at distance 1 / |n|, and every facet's plane is one
// of them. C(N, 6) solves: for small N only.
double MinFacetDistanceByEnumeration(const WrenchMatrix& points) {
  const int n = static_cast<int>(points.cols());
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> subset = {0, 1, 2, 3, 4, 5};
  while (true) {
    Eigen::Matrix<double, 6, 6> A;
    for (int k = 0; k < 6; ++k) A.col(k) = points.col(subset[k]);
    const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(A.transpose());
    if (lu.rank() == 6) {
      const Eigen::Matrix<double, 6, 1> normal = lu.solve(Eigen::Matrix<double, 6, 1>::Ones());
      const double highest = (normal.transpose() * points).maxCoeff();
      if (highest <= 1.0 + 1e-9) best = std::min(best, 1.0 / normal.norm());
    }
    // The next 6-subset of 0..n-1 in lexicographic order.
    int i = 5;
    while (i >= 0 && subset[i] == n - 6 + i) --i;
    if (i < 0) break;
    ++subset[i];
    for (int j = i + 1; j < 6; ++j) subset[j] = subset[j - 1] + 1;
  }
  return best;
}

TEST(QualityTest, HullFacetDistanceMatchesAnEnumerationOfSupportingPlanes) {
  // Wrench sets of force-closure grasps (3 contacts, 4 cone edges: 12 points in three 3-D
  // subspaces), random symmetric sets of 16 points, a cross-polytope with two more points
  // at the centres of opposite facets (exactly coplanar), and one set from a plan.
  std::vector<WrenchMatrix> sets;
  RandomGenerator rng(11);
  const ContactModelOptions model = PointModel(0.8, /*edges=*/4);
  ForceClosureWorkspace workspace;
  while (sets.size() < 20) {
    const std::vector<PointContact> grasp = grasp_cases::RandomSphereGrasp(&rng, 3, 0.4);
    if (TestForceClosure(grasp, model, UnitScale(), &workspace).force_closure) {
      sets.push_back(GraspWrenchMatrix(grasp, model, UnitScale()));
    }
  }
  for (int k = 0; k < 10; ++k) {
    // Centrally symmetric, so that the origin is inside; 8 directions, so that the hull is
    // not a linear image of the cross-polytope (as with 6).
    WrenchMatrix points(6, 16);
    for (int i = 0; i < 8; ++i) {
      for (int r = 0; r < 6; ++r) points(r, i) = rng.Uniform(-1.0, 1.0);
      points.col(8 + i) = -points.col(i);
    }
    sets.push_back(points);
  }
  WrenchMatrix cross(6, 14);
  cross.setZero();
  for (int i = 0; i < 6; ++i) {
    cross(i, 2 * i) = 1.0;
    cross(i, 2 * i + 1) = -1.0;
  }
  cross.col(12) = Eigen::Matrix<double, 6, 1>::Constant(1.0 / 6.0);   // centre of a facet
  cross.col(13) = Eigen::Matrix<double, 6, 1>::Constant(-1.0 / 6.0);  // and of its opposite
  sets.push_back(cross);
  // The holding wrenches of one step of a pencil plan (3 contacts, 8 edges) on which the
  // unmerged run stops with a precision error (QH6115, a point 5e-15 above a facet).
  const double pencil[24][6] = {
      {0.79999999999999993, -1, 0, -0.14204011988802595, -0.11363209591042076, -0.092550698817181989},
      {0.56568542494923801, -1, 0.56568542494923801, -0.10356344441940749, -0.10192326659355044, -0.07661313800305207},
      {5.2442800711928438e-17, -1, 0.80000000000000004, -0.087625883605277566, -0.030509170027546897, -0.038136462534433618},
      {-0.56568542494923801, -0.99999999999999989, 0.56568542494923812, -0.10356344441940746, 0.058776784563846898, 0.00034021293418485393},
      {-0.80000000000000016, -0.99999999999999989, 2.2204460492503131e-16, -0.1420401198880259, 0.11363209591042077, 0.016277773748314794},
      {-0.56568542494923835, -0.99999999999999989, -0.56568542494923779, -0.18051679535664436, 0.10192326659355049, 0.00034021293418487475},
      {-4.8046425110814678e-16, -1, -0.80000000000000004, -0.19645435617077434, 0.03050917002754696, -0.038136462534433577},
      {0.56568542494923757, -1, -0.56568542494923835, -0.18051679535664444, -0.058776784563846822, -0.076613138003052028},
      {0.79999999999999993, -1, 0, -0.024622613658270145, -0.019698090926616115, -0.037929553706308405},
      {0.56568542494923801, -1, 0.56568542494923801, 0.013854061810348307, -0.0046035090022327144, -0.021991992892178482},
      {5.2442800711928438e-17, -1, 0.80000000000000004, 0.029791622624478233, 0.013187746061151974, 0.016484682576439966},
      {-0.56568542494923801, -0.99999999999999989, 0.56568542494923812, 0.013854061810348317, 0.023253798339046203, 0.054961358045058417},
      {-0.80000000000000016, -0.99999999999999989, 2.2204460492503131e-16, -0.024622613658270127, 0.019698090926616122, 0.070898918859188351},
      {-0.56568542494923835, -0.99999999999999989, -0.56568542494923779, -0.063099289126888572, 0.0046035090022327266, 0.054961358045058438},
      {-4.8046425110814678e-16, -1, -0.80000000000000004, -0.079036849941018519, -0.013187746061151964, 0.01648468257644},
      {0.56568542494923757, -1, -0.56568542494923835, -0.063099289126888614, -0.023253798339046197, -0.021991992892178448},
      {-0.79999999999999982, 1.0000000000000002, 0, 0.049555415741971455, 0.039644332593577143, -0.08850975976203064},
      {-0.5656854249492379, 1.0000000000000002, 0.56568542494923801, 0.011078740273352997, 0.047320117100777777, -0.072572198947900721},
      {7.2750082516168033e-17, 1, 0.80000000000000004, -0.0048588205407769439, 0.027276418783425807, -0.034095523479282255},
      {0.56568542494923812, 0.99999999999999989, 0.56568542494923812, 0.011078740273352969, -0.0087454357242887672, 0.00438115198933621},
      {0.80000000000000027, 0.99999999999999978, 2.2204460492503131e-16, 0.049555415741971413, -0.039644332593577157, 0.02031871280346615},
      {0.56568542494923846, 0.99999999999999989, -0.56568542494923779, 0.088032091210589886, -0.047320117100777798, 0.0043811519893362308},
      {6.0565713433624315e-16, 1, -0.80000000000000004, 0.10396965202471983, -0.027276418783425842, -0.034095523479282221},
      {-0.56568542494923746, 1.0000000000000002, -0.56568542494923835, 0.088032091210589941, 0.0087454357242887255, -0.072572198947900679},
  };
  WrenchMatrix stuck(6, 24);
  for (int i = 0; i < 24; ++i) {
    for (int r = 0; r < 6; ++r) stuck(r, i) = pencil[i][r];
  }
  sets.push_back(stuck);

  std::set<std::string> runs;
  for (const WrenchMatrix& points : sets) {
    const double expected = MinFacetDistanceByEnumeration(points);
    ASSERT_GT(expected, 0.0);
    const HullSummary hull = ComputeHull(points, false);
    ASSERT_EQ(hull.status, SolverStatus::kSuccess) << hull.message;
    EXPECT_NEAR(hull.min_facet_distance, expected, 1e-9 * expected) << hull.options;
    const HullSummary merged = ComputeHull(points, false, HullMerging::kMerged);
    ASSERT_EQ(merged.status, SolverStatus::kSuccess) << merged.message;
    EXPECT_EQ(merged.options, "qhull Qx Pp");
    EXPECT_NEAR(merged.min_facet_distance, expected, 1e-9 * expected);
    runs.insert(hull.options);
  }
  // Both runs of kUnmergedFirst were exercised.
  EXPECT_THAT(runs, ::testing::ElementsAre("qhull Q0 Pp", "qhull Qx Pp"));
}

// The check that decides whether ComputeHull keeps an unmerged hull: with the bound
// ComputeHull uses, the cross-polytope's hull (points exactly on facets) passes; with a
// negative bound no hull can pass (some point lies on each facet), and the run reports it
// instead of succeeding; an infinite bound skips the check.
TEST(QualityTest, AnUnmergedHullIsKeptOnlyIfNoPointLiesAboveAFacet) {
  std::vector<double> cross(6 * 14, 0.0);
  for (int i = 0; i < 6; ++i) {
    cross[6 * (2 * i) + i] = 1.0;
    cross[6 * (2 * i + 1) + i] = -1.0;
  }
  for (int r = 0; r < 6; ++r) {
    cross[6 * 12 + r] = 1.0 / 6.0;  // the centre of a facet
    cross[6 * 13 + r] = -1.0 / 6.0;
  }
  const std::vector<double> original = cross;
  const HullSummary kept = internal::RunQhull(14, cross.data(), true, "qhull Q0 Pp",
                                              internal::kUnmergedHullRoundoffs);
  ASSERT_EQ(kept.status, SolverStatus::kSuccess) << kept.message;
  EXPECT_EQ(kept.options, "qhull Q0 Pp");
  EXPECT_NEAR(kept.min_facet_distance, 1.0 / std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(kept.volume, 64.0 / 720.0, 1e-12);  // 2^6 / 6!
  EXPECT_EQ(cross, original);  // qhull read the points without writing to them

  const HullSummary rejected = internal::RunQhull(14, cross.data(), true, "qhull Q0 Pp", -1.0);
  EXPECT_NE(rejected.status, SolverStatus::kSuccess);
  EXPECT_THAT(rejected.message, ::testing::HasSubstr("above a facet"));
  EXPECT_TRUE(rejected.options.empty());

  const HullSummary unchecked = internal::RunQhull(
      14, cross.data(), false, "qhull Q0 Pp", std::numeric_limits<double>::infinity());
  ASSERT_EQ(unchecked.status, SolverStatus::kSuccess) << unchecked.message;
  EXPECT_EQ(unchecked.min_facet_distance, kept.min_facet_distance);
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
