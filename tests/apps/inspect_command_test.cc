// SPDX-License-Identifier: BSD-3-Clause
// `dexplan inspect --check`: every validity check of the start and goal.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "apps/cli.h"
#include "tests/apps/cli_test_utils.h"
#include "tests/test_utils.h"

namespace dexplan::cli {
namespace {

using test::CliResult;
using test::RunCli;

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kProblems = DEXPLAN_SOURCE_DIR "/tests/data/problems/";

TEST(InspectCommandTest, CheckPassesTheSphereTaskAndListsReleasableFingers) {
  const CliResult r =
      RunCli({"inspect", "--check", dexplan::test::SeedProblemFile("sphere_reorientation")});
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("check     start: PASSED\n"));
  EXPECT_THAT(r.out, HasSubstr("check     goal: PASSED\n"));
  EXPECT_THAT(r.out, HasSubstr("  releasable     east, north, west, south can let go (d* "
                               "without each: "));
  EXPECT_THAT(r.out, HasSubstr("  reach          east 0.000 mm, north 0.000 mm, west 0.000 mm, "
                               "south 0.000 mm"));
  EXPECT_THAT(r.out, HasSubstr("  force closure  yes (d* = "));
  EXPECT_THAT(r.out, HasSubstr("  collisions     none\n"));
  EXPECT_THAT(r.out, HasSubstr("result    PASSED\n"));
  EXPECT_THAT(r.out, Not(HasSubstr("FAIL ")));
}

TEST(InspectCommandTest, WithoutCheckNoChecksRun) {
  const CliResult r =
      RunCli({"inspect", dexplan::test::SeedProblemFile("sphere_reorientation")});
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  EXPECT_THAT(r.out, Not(HasSubstr("check     ")));
}

TEST(InspectCommandTest, CheckListsEveryFailureOfAGoalInThePalm) {
  const std::string file = kProblems + "sphere_goal_in_palm.yaml";
  const CliResult r = RunCli({"inspect", "--check", file});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_THAT(r.out, HasSubstr("check     start: PASSED\n"));
  EXPECT_THAT(r.out, HasSubstr("check     goal: FAILED ("));
  // Not only the first failure (IK), also the palm collision and the other pairs.
  EXPECT_THAT(r.out, HasSubstr("  FAIL  ik: "));
  EXPECT_THAT(r.out, HasSubstr("  FAIL  collision: object / palm\n"));
  EXPECT_THAT(r.out, HasSubstr("result    FAILED: 0 start and "));
  EXPECT_THAT(r.err, HasSubstr("dexplan: " + file + ": the start or goal fails its checks"));
  int failures = 0;
  for (std::size_t at = r.out.find("  FAIL  "); at != std::string::npos;
       at = r.out.find("  FAIL  ", at + 1)) {
    ++failures;
  }
  EXPECT_GE(failures, 3);
}

TEST(InspectCommandTest, CheckNamesAStartNoFingerCanLeave) {
  const CliResult r = RunCli({"inspect", "--check", kProblems + "box_no_finger_can_let_go.yaml"});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_THAT(r.out, HasSubstr("check     start: FAILED (1 failures)\n"));
  EXPECT_THAT(r.out, HasSubstr("  FAIL  release: no finger can let go: no 3 of the 4 contacts "
                               "are force closure\n"));
  EXPECT_THAT(r.out, HasSubstr("check     goal: PASSED\n"));
}

TEST(InspectCommandTest, PrintsAStartByJointAnglesAndWorldFrameGoalContacts) {
  const CliResult r = RunCli({"inspect", kProblems + "sphere_joint_start_world_goal.yaml"});
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  // Every contact in both frames; the start's joint angles (degrees) it came from.
  EXPECT_THAT(r.out, HasSubstr("contact (object frame, m)"));
  EXPECT_THAT(r.out, HasSubstr("contact (world, m)"));
  EXPECT_THAT(r.out, HasSubstr("  joints (deg)  east [0.00, -24.65, 96.31], north [0.00, "
                               "-24.65, 96.31], west [0.00, -24.65, 96.31], south [0.00, "
                               "-24.65, 96.31] (contacts: the fingertips' closest surface "
                               "points)\n"));
  // The goal's east contact, given as the world point [0.03289, 0, 0.07303] on the analytic
  // sphere: the closest mesh point, 0.084 mm away, in the object and the world frame.
  EXPECT_THAT(r.out, HasSubstr("  east     [0.03281, 0, 0.01194]          8.4e-05    [0.9396, "
                               "-0.05, 0.3387]      [0.03281, 0, 0.07306]\n"));
  EXPECT_THAT(r.out, HasSubstr("  region        exact: the goal pose alone\n"));
  EXPECT_THAT(r.out, Not(HasSubstr("free fingers")));
}

TEST(InspectCommandTest, AGoalWithoutAGraspHasNoContactsToCheck) {
  const std::string file = kProblems + "sphere_any_grasp_goal_region.yaml";
  const CliResult printed = RunCli({"inspect", file});
  ASSERT_EQ(printed.code, kExitSuccess) << printed.err;
  EXPECT_THAT(printed.out, HasSubstr("goal      object pose xyz [0, 0, 0.085] m, rpy [180, 0, "
                                     "0] deg\n  grasp         any (none given): every valid "
                                     "grasp at a goal pose is a goal\n"));
  EXPECT_THAT(printed.out, HasSubstr("  region        position 0.005 m, orientation 10 deg, free "
                                     "axis none\n"));
  const CliResult r = RunCli({"inspect", "--check", file});
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  EXPECT_THAT(r.out, HasSubstr("check     start: PASSED\n"));
  EXPECT_THAT(r.out, HasSubstr("check     goal: any grasp (none given): no contacts to check; "
                               "the planner samples valid grasps at the goal pose\n"));
  EXPECT_THAT(r.out, HasSubstr("result    PASSED\n"));
}

TEST(InspectCommandTest, PrintsAFreeAxis) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "dexplan_inspect_test_free_axis.yaml";
  std::ofstream(file) << "hand: " DEXPLAN_SOURCE_DIR "/configs/hands/four_finger_hand.yaml\n"
                         "object: {shape: box, size: [0.05, 0.04, 0.03]}\n"
                         "start:\n"
                         "  object_pose: {xyz: [0, 0, 0.085]}\n"
                         "  grasp: {east: [0.025, 0, -0.005], west: [-0.025, 0, -0.005]}\n"
                         "goal:\n"
                         "  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [90, 0, 0]}\n"
                         "  region: {orientation_deg: 2.5, free_axis: [0, 0, 1]}\n";
  const CliResult r = RunCli({"inspect", file.string()});
  std::filesystem::remove(file);
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  EXPECT_THAT(r.out, HasSubstr("  region        position 0 m, orientation 2.5 deg, free axis "
                               "[0, 0, 1] (object frame)\n"));
  EXPECT_THAT(r.out, HasSubstr("  free fingers: north, south\n"));
}

TEST(InspectCommandTest, CheckOfABadFileExitsTwo) {
  const CliResult r = RunCli({"inspect", "--check", kProblems + "unknown_key.yaml"});
  EXPECT_EQ(r.code, kExitBadInput);
}

}  // namespace
}  // namespace dexplan::cli
