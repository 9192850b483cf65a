// SPDX-License-Identifier: BSD-3-Clause
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "apps/cli.h"
#include "core/problem.h"
#include "planning/local_paths.h"
#include "planning/plan.h"
#include "tests/apps/cli_test_utils.h"
#include "tests/planning/plan_test_utils.h"
#include "tests/test_utils.h"

namespace dexplan::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kSourceDir = DEXPLAN_SOURCE_DIR;
const std::string kSphere = dexplan::test::SeedProblemFile("sphere_reorientation");

using test::CliResult;
using test::RunCli;

std::string TempFile(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "dexplan_validate_command_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string file = TempFile(name);
  std::ofstream(file) << text;
  return file;
}

// A one-step plan: the sphere lifted by 3 mm with the start grasp (the local planner's
// transfer), and a problem file whose goal is that pose and grasp.
class ValidateCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Problem problem = dexplan::test::SeedProblem("sphere_reorientation");
    hand_ = new HandModel(problem.hand);
    ValidityChecker checker(problem.hand, problem.object);
    SurfacePathFactory paths(problem.object);
    LocalPlanner planner(&checker, &paths);
    ManipulationConfiguration start =
        MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
    ASSERT_TRUE(checker.Check(&start).valid());
    Eigen::Isometry3d X_end = start.X_WO;
    X_end.translation().z() += 0.003;
    const LocalPathResult transfer = planner.CheckTransfer(start, X_end);
    ASSERT_TRUE(transfer.valid);
    const PlanStep step = dexplan::test::TransferStep(transfer.configurations);
    plan_ = new Plan();
    plan_->problem = "lift";
    plan_->planner = "test";
    plan_->seed = 5;
    plan_->steps = {step};
    plan_file_ = TempFile("lift_plan.json");
    SavePlan(*plan_, *hand_, plan_file_);
    // The lift problem: the sphere problem with the goal 3 mm up and the start grasp.
    problem_file_ = WriteTemp("lift.yaml", R"(name: lift
hand: )" + kSourceDir + R"(/configs/hands/four_finger_hand.yaml
object: {shape: sphere, radius: 0.035, subdivisions: 3}
start:
  object_pose: {xyz: [0, 0, 0.085]}
  grasp: &grasp
    east:  {direction: [0.9397, 0, -0.3420]}
    north: {direction: [0, 0.9397, -0.3420]}
    west:  {direction: [-0.9397, 0, -0.3420]}
    south: {direction: [0, -0.9397, -0.3420]}
goal:
  object_pose: {xyz: [0, 0, 0.088]}
  grasp: *grasp
)");
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete hand_;
  }

  static HandModel* hand_;
  static Plan* plan_;
  static std::string plan_file_;
  static std::string problem_file_;
};

HandModel* ValidateCommandTest::hand_ = nullptr;
Plan* ValidateCommandTest::plan_ = nullptr;
std::string ValidateCommandTest::plan_file_;
std::string ValidateCommandTest::problem_file_;

TEST_F(ValidateCommandTest, ValidPlanExitsZeroWithASummary) {
  const CliResult r = RunCli({"validate", plan_file_, "--problem", problem_file_});
  ASSERT_EQ(r.code, kExitSuccess) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("1 steps (1 transfers, 0 regrasps)"));
  EXPECT_THAT(r.out, HasSubstr("planner 'test', seed 5"));
  EXPECT_THAT(r.out, HasSubstr("problem   lift"));
  EXPECT_THAT(r.out, HasSubstr("force closure 1 times"));
  EXPECT_THAT(r.out, HasSubstr("result    PASSED"));
}

TEST_F(ValidateCommandTest, ThreadsGiveTheSameReport) {
  const CliResult one = RunCli({"validate", plan_file_, "--problem", kSphere});
  const CliResult two = RunCli({"validate", plan_file_, "--problem", kSphere, "--threads", "2"});
  EXPECT_EQ(one.code, kExitFailure);
  EXPECT_EQ(two.code, one.code);
  EXPECT_EQ(two.out, one.out);
  EXPECT_EQ(two.err, one.err);
  for (const char* bad : {"0", "65"}) {
    const CliResult r = RunCli({"validate", plan_file_, "--problem", kSphere, "--threads", bad});
    EXPECT_EQ(r.code, kExitBadInput) << bad;
    EXPECT_THAT(r.err, HasSubstr("--threads")) << bad;
  }
}

TEST_F(ValidateCommandTest, PlanThatDoesNotReachTheGoalExitsOne) {
  // The sphere problem's goal is the ball turned over: this plan does not get there.
  const CliResult r = RunCli({"validate", plan_file_, "--problem", kSphere});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_THAT(r.out, HasSubstr("result    FAILED"));
  EXPECT_THAT(r.err, HasSubstr("warning: the plan was made for problem 'lift'"));
  EXPECT_THAT(r.err, HasSubstr("the plan fails validation"));
  EXPECT_THAT(r.err,
              HasSubstr("step 0 waypoint " + std::to_string(plan_->steps[0].waypoints.size() - 1) +
                        ": goal: the object pose is"));
  EXPECT_THAT(r.err, HasSubstr("goal: east ends"));
  EXPECT_THAT(r.err, Not(HasSubstr("start:")));
}

// The plan's record of its goal (`goal`, docs/plan-format.md) is compared with the problem's
// goal: another goal is a warning, and the plan is checked against the problem as ever.
TEST_F(ValidateCommandTest, AGoalRecordOfAnotherGoalWarns) {
  Plan plan = *plan_;
  plan.goal = GoalOf(LoadProblem(problem_file_));
  const std::string same = TempFile("lift_plan_with_goal.json");
  SavePlan(plan, *hand_, same);
  CliResult r = RunCli({"validate", same, "--problem", problem_file_});
  ASSERT_EQ(r.code, kExitSuccess) << r.out << r.err;
  EXPECT_EQ(r.err, "");

  // Made for 2 mm higher, within 1 cm, in any grasp.
  plan.goal->X_WO.translation().z() += 0.002;
  plan.goal->region.position_tolerance = 0.01;
  plan.goal->grasp.clear();
  const std::string other = TempFile("lift_plan_other_goal.json");
  SavePlan(plan, *hand_, other);
  r = RunCli({"validate", other, "--problem", problem_file_});
  EXPECT_EQ(r.code, kExitSuccess) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("result    PASSED"));
  EXPECT_EQ(r.err,
            "dexplan: warning: the plan was made for another goal: object pose 0.002 m and 0 rad "
            "from the problem's; region position_tolerance 0.01 m, orientation_tolerance 0 rad, "
            "the problem's exact; any grasp, the problem's a given grasp\n");

  // A plan that fails still gets the warning, before its failures.
  r = RunCli({"validate", same, "--problem", kSphere});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_THAT(r.err, HasSubstr("warning: the plan was made for another goal: object pose 0.003 m "
                               "and 3.14 rad from the problem's; east on ["));
  EXPECT_LT(r.err.find("another goal"), r.err.find("the plan fails validation"));
}

TEST_F(ValidateCommandTest, CorruptedPlanExitsOneAndSaysWhere) {
  Plan bad = *plan_;
  bad.steps[0].waypoints[1].q[hand_->FindFinger("west")][2] += 0.05;
  const std::string file = TempFile("corrupt_plan.json");
  SavePlan(bad, *hand_, file);
  const CliResult r = RunCli({"validate", file, "--problem", problem_file_});
  EXPECT_EQ(r.code, kExitFailure);
  EXPECT_THAT(r.err, HasSubstr("contact: west's fingertip is"));
  EXPECT_THAT(r.err, HasSubstr("step 0 "));
}

TEST_F(ValidateCommandTest, BadInputExitsTwo) {
  // Not JSON.
  const std::string broken = WriteTemp("broken.json", "{\"format\": \"dexplan-plan\",");
  CliResult r = RunCli({"validate", broken, "--problem", problem_file_});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("broken.json: invalid JSON"));
  // A wrong joint count names the JSON path.
  std::ifstream in(plan_file_);
  std::stringstream text;
  text << in.rdbuf();
  std::string json = text.str();
  const std::string key = "\"south\": [";
  const std::size_t at = json.find(key);
  ASSERT_NE(at, std::string::npos);
  json.insert(at + key.size(), "0.5, ");
  const std::string wrong = WriteTemp("wrong_joints.json", json);
  r = RunCli({"validate", wrong, "--problem", problem_file_});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err,
              HasSubstr("wrong_joints.json: steps[0].waypoints[0].q.south: expected 3 numbers"));
  // Missing files and options.
  r = RunCli({"validate", TempFile("nothing.json"), "--problem", problem_file_});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("nothing.json: cannot read"));
  r = RunCli({"validate", plan_file_, "--problem", TempFile("nothing.yaml")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("nothing.yaml"));
  r = RunCli({"validate", plan_file_});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("--problem"));
}

}  // namespace
}  // namespace dexplan::cli
