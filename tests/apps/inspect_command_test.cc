// SPDX-License-Identifier: BSD-3-Clause
// `dexplan inspect --check`: every validity check of the start and goal.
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

TEST(InspectCommandTest, CheckOfABadFileExitsTwo) {
  const CliResult r = RunCli({"inspect", "--check", kProblems + "unknown_key.yaml"});
  EXPECT_EQ(r.code, kExitBadInput);
}

}  // namespace
}  // namespace dexplan::cli
