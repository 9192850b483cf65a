// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/wrench.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/object_model.h"
#include "core/random.h"
#include "tests/grasp/grasp_test_cases.h"

namespace dexplan {
namespace {

TEST(WrenchTest, ContactFrameIsRightHandedOrthonormalAndHorizontalOnTheEquator) {
  RandomGenerator rng(5);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d n = rng.UnitVector();
    const ContactFrame f = MakeContactFrame(n);
    EXPECT_NEAR(f.t1.norm(), 1.0, 1e-12);
    EXPECT_NEAR(f.t2.norm(), 1.0, 1e-12);
    EXPECT_NEAR(f.t1.dot(n), 0.0, 1e-12);
    EXPECT_NEAR(f.t2.dot(n), 0.0, 1e-12);
    EXPECT_NEAR(f.t1.cross(f.t2).dot(n), 1.0, 1e-12);
  }
  const ContactFrame equator = MakeContactFrame(Eigen::Vector3d(-0.6, -0.8, 0.0));
  EXPECT_NEAR(equator.t1.z(), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(equator.t2.z()), 1.0, 1e-15);
}

TEST(WrenchTest, PointContactEdgesLieOnTheConeWithUnitNormalComponent) {
  RandomGenerator rng(6);
  ContactModelOptions model;
  model.mu = 0.7;
  model.cone_edges = 7;
  WrenchScale scale;
  scale.p_OR = Eigen::Vector3d(0.1, -0.2, 0.3);
  scale.rho = 0.5;
  const std::vector<PointContact> contacts = grasp_cases::RandomSphereGrasp(&rng, 3, 0.4);
  // The first edge at cone_phase from t1 (0 by default; -0.3 and 2 turn the cone).
  for (double phase : {0.0, -0.3, 2.0}) {
    SCOPED_TRACE(phase);
    model.cone_phase = phase;
    const WrenchMatrix W = GraspWrenchMatrix(contacts, model, scale);
    ASSERT_EQ(W.cols(), 21);
    for (int i = 0; i < 3; ++i) {
      const ContactFrame frame = MakeContactFrame(contacts[i].n_O);
      for (int j = 0; j < 7; ++j) {
        const Eigen::Vector3d f = W.col(7 * i + j).head<3>();
        const Eigen::Vector3d tau = W.col(7 * i + j).tail<3>();
        EXPECT_NEAR(f.dot(contacts[i].n_O), 1.0, 1e-12);
        const Eigen::Vector3d tangential = f - contacts[i].n_O;
        EXPECT_NEAR(tangential.norm(), 0.7, 1e-12);  // on the true cone
        const double theta = std::atan2(tangential.dot(frame.t2), tangential.dot(frame.t1));
        const double expected = phase + 2.0 * std::numbers::pi * j / 7.0;
        EXPECT_NEAR(std::remainder(theta - expected, 2.0 * std::numbers::pi), 0.0, 1e-12);
        EXPECT_LT((tau - (contacts[i].p_OC - scale.p_OR).cross(f) / 0.5).norm(), 1e-12);
      }
    }
  }
}

TEST(WrenchTest, SoftFingerAddsPlusAndMinusTorsionAndFrictionlessIsTheNormal) {
  const std::vector<PointContact> contacts = grasp_cases::Antipodal();
  ContactModelOptions soft;
  soft.type = ContactType::kSoftFinger;
  soft.torsional_friction = 0.1;
  WrenchScale scale;
  scale.rho = 2.0;
  const WrenchMatrix W = GraspWrenchMatrix(contacts, soft, scale);
  ASSERT_EQ(W.cols(), 2 * 2 * 8);
  for (int c = 0; c < 2; ++c) {
    for (int j = 0; j < 8; ++j) {
      const auto plus = W.col(c * 16 + 2 * j);
      const auto minus = W.col(c * 16 + 2 * j + 1);
      EXPECT_EQ(plus.head<3>(), minus.head<3>());
      const Eigen::Vector3d diff = plus.tail<3>() - minus.tail<3>();
      EXPECT_LT((diff - 2.0 * 0.1 / 2.0 * contacts[c].n_O).norm(), 1e-15);
    }
  }
  ContactModelOptions frictionless;
  frictionless.type = ContactType::kFrictionless;
  const WrenchMatrix F = GraspWrenchMatrix(contacts, frictionless, scale);
  ASSERT_EQ(F.cols(), 2);
  EXPECT_EQ(F.col(0).head<3>(), contacts[0].n_O);
  EXPECT_LT(F.col(0).tail<3>().norm(), 1e-15);  // through the centre
  EXPECT_EQ(PrimitiveWrenchesPerContact(soft), 16);
  EXPECT_EQ(PrimitiveWrenchesPerContact(frictionless), 1);
}

TEST(WrenchTest, ComputeIntoAReusedMatrixOnlyGrows) {
  const std::vector<PointContact> contacts = grasp_cases::Tetrahedron();
  ContactModelOptions model;
  WrenchMatrix W(6, 100);
  const double* data = W.data();
  EXPECT_EQ(ComputePrimitiveWrenches(contacts, model, WrenchScale{}, &W), 32);
  EXPECT_EQ(W.cols(), 100);
  EXPECT_EQ(W.data(), data);
  EXPECT_EQ(W.leftCols(32), GraspWrenchMatrix(contacts, model, WrenchScale{}));
  WrenchMatrix small(6, 1);
  EXPECT_EQ(ComputePrimitiveWrenches(contacts, model, WrenchScale{}, &small), 32);
  EXPECT_EQ(small.cols(), 32);
}

TEST(WrenchTest, ScaleFromObjectIsItsReferencePointAndRho) {
  const ObjectModel box("box", MakeBox(Eigen::Vector3d(0.2, 0.4, 0.4)));
  const WrenchScale scale = WrenchScale::FromObject(box);
  EXPECT_NEAR(scale.rho, 0.3, 1e-12);  // half the diagonal
  EXPECT_LT(scale.p_OR.norm(), 1e-12);
  WrenchScale bad;
  bad.rho = -1.0;
  EXPECT_THROW(bad.Validate("x"), InputError);
  bad.rho = 1.0;
  bad.p_OR.x() = std::nan("");
  EXPECT_THROW(bad.Validate("x"), InputError);
}

}  // namespace
}  // namespace dexplan
