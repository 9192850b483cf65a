// SPDX-License-Identifier: BSD-3-Clause
#include "planning/node_sampler.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/se3.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

struct Sampled {
  int valid = 0;
  std::vector<ManipulationConfiguration> nodes;
};

// The seed paper's sampler: contacts facing each finger's base, projected with the pose free.
NodeSamplerOptions SeedSampler() {
  NodeSamplerOptions options;
  options.contact_sampling = ContactSampling::kFacingBases;
  options.node_projection = NodeProjection::kFreePose;
  return options;
}

Sampled SampleMany(const Problem& problem, std::uint64_t seed, int count,
                   const NodeSamplerOptions& options = {}) {
  ValidityChecker checker(problem.hand, problem.object, ValidityOptions{});
  GsProjector projector(problem.hand, problem.object, GsProjectionOptions{});
  GsNodeSampler sampler(problem, options, &projector, &checker);
  RandomGenerator rng(seed);
  Sampled out;
  for (int k = 0; k < count; ++k) {
    if (std::optional<ManipulationConfiguration> node = sampler.Sample(&rng)) {
      ++out.valid;
      out.nodes.push_back(std::move(*node));
    }
  }
  return out;
}

// Informed rotations lie in the set (start to goal through R turns at most `slack` more):
// for a quarter turn (the box task's goal), a half turn, no turn at all; with a slack that
// makes the set the whole group, the draw is RandomRotation()'s; an (almost) empty set still
// gives a rotation of the ball around the start that holds the set.
TEST(InformedRotationTest, DrawsInsideTheSet) {
  const Eigen::Matrix3d R_start = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).matrix();
  RandomGenerator rng(7);
  for (double turn : {0.0, M_PI / 2.0, M_PI}) {
    const Eigen::Matrix3d R_goal =
        R_start * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitX()).matrix();
    double spread = 0.0;
    for (int k = 0; k < 300; ++k) {
      const Eigen::Matrix3d R = InformedRotation(R_start, R_goal, 0.5, &rng);
      EXPECT_TRUE(R.isUnitary(1e-12));
      EXPECT_LE(RotationAngle(R_start.transpose() * R) + RotationAngle(R.transpose() * R_goal),
                turn + 0.5 + 1e-12)
          << "turn " << turn << " draw " << k;
      spread = std::max(spread, RotationAngle(R_start.transpose() * R));
    }
    EXPECT_GT(spread, 0.2 + turn / 2.0);  // not stuck at one point of the set
  }
  RandomGenerator a(11), b(11);
  EXPECT_EQ(InformedRotation(R_start, R_start, 7.0, &a), RandomRotation(&b));
  const Eigen::Matrix3d R_goal =
      R_start * Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitY()).matrix();
  const Eigen::Matrix3d R = InformedRotation(R_start, R_goal, 1e-9, &rng);
  EXPECT_LE(RotationAngle(R_start.transpose() * R), M_PI / 2.0 + 1e-9);
}

// With the default sampler and with the seed paper's.
TEST(GsNodeSamplerTest, SamplesAreValidGraspsOnTheSurface) {
  for (const char* name : {"sphere_reorientation", "box_reorientation"}) {
    for (const NodeSamplerOptions& options : {NodeSamplerOptions{}, SeedSampler()}) {
      SCOPED_TRACE(name);
      const Problem problem = test::SeedProblem(name);
      const Sampled s = SampleMany(problem, 5, 30, options);
      EXPECT_GE(s.valid, 3);  // the projection and checks accept a fair share
      ValidityChecker checker(problem.hand, problem.object, ValidityOptions{});
      for (ManipulationConfiguration node : s.nodes) {
        EXPECT_EQ(node.num_grasping(), problem.hand.num_fingers());
        for (int f = 0; f < node.num_fingers(); ++f) {
          EXPECT_LT(problem.object.FindClosestPoint(node.contacts[f]->p_OS).distance, 1e-6);
        }
        const ValidityReport report = checker.Check(&node);
        EXPECT_TRUE(report.valid()) << report.Describe(problem.hand);
      }
    }
  }
}

TEST(GsNodeSamplerTest, TheSameSeedGivesTheSameSamples) {
  const Problem problem = test::SeedProblem("sphere_reorientation");
  const Sampled a = SampleMany(problem, 11, 10);
  const Sampled b = SampleMany(problem, 11, 10);
  ASSERT_EQ(a.valid, b.valid);
  for (std::size_t k = 0; k < a.nodes.size(); ++k) {
    EXPECT_TRUE(a.nodes[k].X_WO.isApprox(b.nodes[k].X_WO, 0.0));
    EXPECT_EQ(a.nodes[k].q, b.nodes[k].q);
  }
  const Sampled c = SampleMany(problem, 12, 10);
  ASSERT_FALSE(a.nodes.empty());
  ASSERT_FALSE(c.nodes.empty());
  EXPECT_FALSE(a.nodes[0].X_WO.isApprox(c.nodes[0].X_WO, 1e-6));
}

TEST(GsNodeSamplerTest, AnEmptyContactConeFindsNoContact) {
  // A cone of 1e-9 rad: no random direction falls inside, so every sample is rejected
  // before any projection.
  const Problem problem = test::SeedProblem("sphere_reorientation");
  ValidityChecker checker(problem.hand, problem.object, ValidityOptions{});
  GsProjector projector(problem.hand, problem.object, GsProjectionOptions{});
  NodeSamplerOptions options = SeedSampler();
  options.contact_cone_angle = 1e-9;
  GsNodeSampler sampler(problem, options, &projector, &checker);
  RandomGenerator rng(1);
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(sampler.Sample(&rng).has_value());
  EXPECT_EQ(checker.counters().ik_solves, 0);
}

// Contacts where the fingers reach: on the Allegro-like hand (three fingers in a row and an
// opposed thumb, fingertips curling back over the palm) the seed's cones towards the finger
// bases point at sides the fingers cannot touch, and hardly a sample projects to a valid
// grasp; the reachable sampler's samples are valid grasps on the surface, and more of them.
TEST(GsNodeSamplerTest, ReachableContactsSuitAHandWithAnOpposedThumb) {
  const Problem problem =
      LoadProblem(DEXPLAN_SOURCE_DIR "/configs/problems/allegro_ball_horizontal.yaml");
  NodeSamplerOptions reachable = SeedSampler();
  reachable.contact_sampling = ContactSampling::kReachable;
  const Sampled facing = SampleMany(problem, 5, 60, SeedSampler());
  const Sampled reached = SampleMany(problem, 5, 60, reachable);
  EXPECT_GT(reached.valid, facing.valid) << reached.valid << " vs " << facing.valid;
  ValidityChecker checker(problem.hand, problem.object, ValidityOptions{});
  for (ManipulationConfiguration node : reached.nodes) {
    for (int f = 0; f < node.num_fingers(); ++f) {
      EXPECT_LT(problem.object.FindClosestPoint(node.contacts[f]->p_OS).distance, 1e-6);
    }
    const ValidityReport report = checker.Check(&node);
    EXPECT_TRUE(report.valid()) << report.Describe(problem.hand);
  }
}

// On objects that are not star-shaped the reachable sampler takes the surface point closest
// to a fingertip, which lies on an edge or a vertex when the fingertip is in its Voronoi
// region. Every contact of a sampled node keeps the normal that the validator's
// closest-point query gives it.
TEST(GsNodeSamplerTest, ContactsOfSamplesOnMeshesHaveTheValidatorsNormal) {
  for (const char* name : {"l_block_quarter_turn", "torus_ring_tilt"}) {
    const Problem problem = test::SeedProblem(name);
    ASSERT_FALSE(problem.object.is_star_shaped()) << name;
    const Sampled sampled = SampleMany(problem, 3, 150);
    EXPECT_GT(sampled.valid, 10) << name;
    for (const ManipulationConfiguration& node : sampled.nodes) {
      for (int f = 0; f < node.num_fingers(); ++f) {
        const SurfacePoint& c = *node.contacts[f];
        const SurfacePoint closest = problem.object.FindClosestPoint(c.p_OS).point;
        EXPECT_GT(closest.n_O.dot(c.n_O), 1.0 - 1e-12) << name << " finger " << f;
      }
    }
  }
}

// The fixed-pose projection on the same hand: each finger is projected alone at the drawn
// pose and drawn again when it fails, so far more samples become valid grasps than with
// the free-pose projection, and each is a valid grasp of GS_n at a pose inside the
// sampling box. The same seed gives the same samples.
TEST(GsNodeSamplerTest, FixedPoseProjectionDrawsFailingFingersAgain) {
  const Problem problem =
      LoadProblem(DEXPLAN_SOURCE_DIR "/configs/problems/allegro_ball_horizontal.yaml");
  NodeSamplerOptions free_pose, fixed_pose;
  free_pose.contact_sampling = ContactSampling::kReachable;
  free_pose.node_projection = NodeProjection::kFreePose;
  fixed_pose.contact_sampling = ContactSampling::kReachable;
  fixed_pose.node_projection = NodeProjection::kFixedPose;
  const Sampled a = SampleMany(problem, 5, 40, free_pose);
  const Sampled b = SampleMany(problem, 5, 40, fixed_pose);
  EXPECT_GE(b.valid, 20);
  EXPECT_GT(b.valid, 2 * a.valid) << b.valid << " vs " << a.valid;
  ValidityChecker checker(problem.hand, problem.object, ValidityOptions{});
  const Eigen::Vector3d centre = problem.X_WO_start.translation();
  for (ManipulationConfiguration node : b.nodes) {
    EXPECT_EQ(node.num_grasping(), problem.hand.num_fingers());
    EXPECT_LE((node.X_WO.translation() - centre).cwiseAbs().maxCoeff(),
              fixed_pose.position_margin + 1e-12);
    for (int f = 0; f < node.num_fingers(); ++f) {
      EXPECT_LT(problem.object.FindClosestPoint(node.contacts[f]->p_OS).distance, 1e-6);
    }
    const ValidityReport report = checker.Check(&node);
    EXPECT_TRUE(report.valid()) << report.Describe(problem.hand);
  }
  const Sampled c = SampleMany(problem, 5, 40, fixed_pose);
  ASSERT_EQ(c.valid, b.valid);
  for (std::size_t k = 0; k < b.nodes.size(); ++k) {
    EXPECT_TRUE(b.nodes[k].X_WO.isApprox(c.nodes[k].X_WO, 0.0));
    EXPECT_EQ(b.nodes[k].q, c.nodes[k].q);
  }
}


// A contact on an edge or a vertex of a box face moves kFaceInset into the face, stays on
// the face's plane, and the closest-point query then returns that face's normal (on the edge
// it could return the neighbour's, 90 degrees off); a point well inside is unchanged.
TEST(InsetIntoFaceTest, MovesEdgeContactsIntoTheirFace) {
  const Problem problem = test::SeedProblem("box_reorientation");
  const ObjectModel& object = problem.object;
  int corners = 0;
  for (int face = 0; face < static_cast<int>(object.mesh().triangles.size()); ++face) {
    const Eigen::Vector3i& t = object.mesh().triangles[face];
    const Eigen::Vector3d a = object.mesh().vertices[t[0]], b = object.mesh().vertices[t[1]],
                          c = object.mesh().vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    for (const Eigen::Vector3d& p : {a, Eigen::Vector3d(0.5 * (a + b))}) {
      SurfacePoint point{p, n, face};
      const SurfacePoint inset = InsetIntoFace(object, point);
      EXPECT_EQ(inset.face, face);
      EXPECT_NEAR(n.dot(inset.p_OS - a), 0.0, 1e-15);
      for (const auto& [u, w] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
        EXPECT_GE((w - u).cross(inset.p_OS - u).norm() / (w - u).norm(), kFaceInset - 1e-15);
      }
      const ClosestPoint closest = object.FindClosestPoint(inset.p_OS);
      EXPECT_LT(closest.distance, 1e-12);
      EXPECT_GT(closest.point.n_O.dot(n), 1.0 - 1e-12);
      ++corners;
    }
    const SurfacePoint inside{(a + b + c) / 3.0, n, face};
    EXPECT_EQ(InsetIntoFace(object, inside).p_OS, inside.p_OS);
  }
  EXPECT_GT(corners, 0);
}

// On the box's faces' diagonals (the two triangles of a face are coplanar) a contact keeps
// its place; on a box edge (90 degrees between the faces) it moves into its face, whichever
// face it names, and the closest-point query then gives that face's normal.
TEST(DisambiguateContactTest, MovesOnlyContactsWhoseNormalTheClosestPointQueryWouldChange) {
  const Problem problem = test::SeedProblem("box_reorientation");
  const ObjectModel& object = problem.object;
  int moved = 0;
  int kept = 0;
  for (int face = 0; face < static_cast<int>(object.mesh().triangles.size()); ++face) {
    const Eigen::Vector3i& t = object.mesh().triangles[face];
    const Eigen::Vector3d& n = object.face_normal(face);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p =
          0.5 * (object.mesh().vertices[t[k]] + object.mesh().vertices[t[(k + 1) % 3]]);
      const SurfacePoint point{p, n, face};
      const SurfacePoint result = DisambiguateContact(object, point);
      const SurfacePoint closest = object.FindClosestPoint(result.p_OS).point;
      EXPECT_EQ(result.face, face);
      EXPECT_GT(closest.n_O.dot(n), 1.0 - 1e-12) << face << " " << k;
      if (result.p_OS == p) {
        ++kept;
      } else {
        ++moved;
        EXPECT_EQ(result.p_OS, InsetIntoFace(object, point).p_OS);
      }
    }
    const Eigen::Vector3d centroid = (object.mesh().vertices[t[0]] + object.mesh().vertices[t[1]] +
                                      object.mesh().vertices[t[2]]) /
                                     3.0;
    const SurfacePoint inside{centroid, n, face};
    EXPECT_EQ(DisambiguateContact(object, inside).p_OS, inside.p_OS);
  }
  // Of the 36 edge midpoints of the 12 triangles, 12 are on face diagonals: the query finds
  // one of the two coplanar triangles, which has the same normal (kept); the other 24 are on
  // box edges, where the query gives the neighbouring face for one of each pair (12 moved
  // today; which one depends on the tree's order).
  EXPECT_EQ(moved + kept, 36);
  EXPECT_GE(moved, 1);
  EXPECT_GE(kept, 12);
}

}  // namespace
}  // namespace dexplan
