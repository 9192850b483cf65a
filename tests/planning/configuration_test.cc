// SPDX-License-Identifier: BSD-3-Clause
// The start and goal configurations of a problem (MakeStartConfiguration,
// MakeGoalConfiguration), and a start given by joint angles (docs/problem-format.md).
#include "planning/configuration.h"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/problem.h"
#include "planning/validity.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::SeedProblem;

// The sphere task with its start given as joint angles `q` (rad) of every finger.
std::filesystem::path WriteJointStartSphereProblem(const Problem& seed,
                                                   const std::vector<FingerJointVector>& q) {
  std::string angles;
  for (int f = 0; f < seed.hand.num_fingers(); ++f) {
    angles += fmt::format("    {}: [{:.17g}, {:.17g}, {:.17g}]\n", seed.hand.finger(f).name,
                          q[f][0], q[f][1], q[f][2]);
  }
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "dexplan_configuration_test_joint_start.yaml";
  std::ofstream(file) << fmt::format(
      "hand: {}/configs/hands/four_finger_hand.yaml\n"
      "object: {{shape: sphere, radius: 0.035, subdivisions: 3}}\n"
      "start:\n"
      "  object_pose: {{xyz: [0, 0, 0.085]}}\n"
      "  q:\n{}"
      "goal:\n"
      "  object_pose: {{xyz: [0, 0, 0.085], rpy_deg: [180, 0, 0]}}\n",
      DEXPLAN_SOURCE_DIR, angles);
  return file;
}

TEST(ConfigurationTest, AStartByTheSphereTasksIkJointsHasItsContacts) {
  const Problem seed = SeedProblem("sphere_reorientation");
  ASSERT_TRUE(seed.start_q.empty());
  ValidityChecker checker(seed.hand, seed.object);
  ManipulationConfiguration ik = MakeStartConfiguration(seed);
  ASSERT_TRUE(checker.Check(&ik).valid());
  const std::filesystem::path file = WriteJointStartSphereProblem(seed, ik.q);
  const Problem problem = LoadProblem(file);
  std::filesystem::remove(file);

  // The fingertips at the IK joints are on the seed's contacts (to the IK tolerance, 1e-6 m),
  // so their closest surface points are those contacts.
  ASSERT_EQ(problem.start_grasp.contacts.size(), seed.start_grasp.contacts.size());
  for (const Contact& c : seed.start_grasp.contacts) {
    const Contact* from_q = problem.start_grasp.Find(c.finger);
    ASSERT_NE(from_q, nullptr);
    EXPECT_LE((from_q->point.p_OS - c.point.p_OS).norm(), checker.options().ik_tolerance);
    EXPECT_LE(from_q->distance_to_surface, checker.options().ik_tolerance);
  }

  // The start configuration keeps the given joints, and IK from them keeps them too.
  ManipulationConfiguration start = MakeStartConfiguration(problem);
  ASSERT_EQ(start.num_grasping(), 4);
  for (int f = 0; f < 4; ++f) {
    ASSERT_TRUE(problem.start_q[f].has_value());
    EXPECT_EQ(start.q[f], *problem.start_q[f]);
    EXPECT_EQ(start.q[f], ik.q[f]);
  }
  ASSERT_TRUE(checker.Check(&start).valid());
  for (int f = 0; f < 4; ++f) EXPECT_LE((start.q[f] - ik.q[f]).norm(), 1e-6) << f;

  // Without a goal grasp every finger of the goal configuration is free, at mid-range.
  const ManipulationConfiguration goal = MakeGoalConfiguration(problem);
  EXPECT_TRUE(goal.X_WO.isApprox(seed.X_WO_goal, 0.0));
  EXPECT_EQ(goal.num_grasping(), 0);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(goal.q[f], problem.hand.MidConfiguration(f));
}

TEST(ConfigurationTest, StartAndGoalOfAProblemByContacts) {
  const Problem seed = SeedProblem("sphere_reorientation");
  const ManipulationConfiguration start = MakeStartConfiguration(seed);
  const ManipulationConfiguration goal = MakeGoalConfiguration(seed);
  const ManipulationConfiguration start_by_grasp =
      MakeConfiguration(seed.hand, seed.X_WO_start, seed.start_grasp);
  const ManipulationConfiguration goal_by_grasp =
      MakeConfiguration(seed.hand, seed.X_WO_goal, seed.goal_grasp);
  for (const auto& [a, b] :
       {std::pair{&start, &start_by_grasp}, std::pair{&goal, &goal_by_grasp}}) {
    EXPECT_TRUE(a->X_WO.isApprox(b->X_WO, 0.0));
    ASSERT_EQ(a->num_fingers(), 4);
    for (int f = 0; f < 4; ++f) {
      ASSERT_TRUE(a->grasping(f));
      EXPECT_EQ(a->contacts[f]->p_OS, b->contacts[f]->p_OS);
      EXPECT_EQ(a->q[f], b->q[f]);
    }
  }
}

}  // namespace
}  // namespace dexplan
