// SPDX-License-Identifier: BSD-3-Clause
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "apps/cli.h"
#include "core/option_table.h"
#include "planning/planner_options_io.h"
#include "tests/apps/cli_test_utils.h"

namespace dexplan::cli {
namespace {

using ::testing::HasSubstr;
using test::CliResult;
using test::RunCli;

const std::string kSphere = DEXPLAN_SOURCE_DIR "/configs/problems/sphere_reorientation.yaml";

TEST(PlanCommandTest, PlansTheSphereWritesThePlanAndItValidates) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "dexplan_plan_command_test.json";
  std::filesystem::remove(out);
  const CliResult plan = RunCli({"plan", kSphere, "--seed", "3", "--time-limit", "60",
                                 "--out", out.string(), "--quiet"});
  ASSERT_EQ(plan.code, kExitSuccess) << plan.out << plan.err;
  EXPECT_THAT(plan.out, HasSubstr("status      solved"));
  EXPECT_THAT(plan.out, HasSubstr("regrasps"));
  EXPECT_EQ(plan.err, "");  // --quiet: no progress lines
  ASSERT_TRUE(std::filesystem::exists(out));
  const CliResult validate = RunCli({"validate", out.string(), "--problem", kSphere});
  EXPECT_EQ(validate.code, kExitSuccess) << validate.out << validate.err;
  EXPECT_THAT(validate.out, HasSubstr("PASSED"));
  std::filesystem::remove(out);
}

// A query the planner cannot solve (options: no GS_n edge is ever short enough and
// connect_components() is practically never chosen) ends in timeout: exit code 1, and
// --out is not written.
TEST(PlanCommandTest, NotSolvedInTimeExitsOne) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::filesystem::path options = dir / "dexplan_plan_command_unsolvable.yaml";
  const std::filesystem::path out = dir / "dexplan_plan_command_unsolved.json";
  std::filesystem::remove(out);
  {
    std::ofstream file(options);
    file << "max_connection_distance: 1.0e-12\nalpha_start: 0.999999999999\n"
            "alpha_end: 0.999999999999\n";
  }
  const CliResult r = RunCli({"plan", kSphere, "--time-limit", "0.3", "--quiet", "--options",
                              options.string(), "--out", out.string()});
  EXPECT_EQ(r.code, kExitFailure) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("status      timeout"));
  EXPECT_THAT(r.err, HasSubstr("no plan: timeout; " + out.string() + " not written"));
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(options);
}

// A plan that fails the final re-check (options that check motions far more coarsely than
// the validator) is not returned: status invalid_plan, exit code 1, --out not written.
TEST(PlanCommandTest, AnInvalidPlanExitsOneAndWritesNothing) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::filesystem::path options = dir / "dexplan_plan_command_coarse.yaml";
  const std::filesystem::path out = dir / "dexplan_plan_command_invalid.json";
  std::filesystem::remove(out);
  {
    std::ofstream file(options);
    file << "local: {resolution: {translation_step: 0.03, rotation_step: 0.5, "
            "contact_step: 0.03, fingertip_step: 0.03}, max_tip_deviation: 1.0}\n";
  }
  const CliResult r =
      RunCli({"plan", DEXPLAN_SOURCE_DIR "/configs/problems/box_reorientation.yaml", "--seed",
              "1", "--quiet", "--options", options.string(), "--out", out.string()});
  EXPECT_EQ(r.code, kExitFailure) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("status      invalid_plan (the plan failed validation"));
  EXPECT_THAT(r.err, HasSubstr("no plan: invalid_plan; " + out.string() + " not written"));
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(options);
}

// An unknown planner is bad input, and the message lists the planners.
TEST(PlanCommandTest, UnknownPlannerExitsTwo) {
  const CliResult r = RunCli({"plan", kSphere, "--planner", "rrt"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("rrt"));
}

TEST(PlanCommandTest, BadInputExitsTwo) {
  EXPECT_EQ(RunCli({"plan", kSphere, "--time-limit", "0"}).code, kExitBadInput);
  EXPECT_EQ(RunCli({"plan", kSphere, "--time-limit", "abc"}).code, kExitBadInput);
  EXPECT_EQ(RunCli({"plan", "/nonexistent.yaml"}).code, kExitBadInput);
  EXPECT_EQ(RunCli({"plan"}).code, kExitBadInput);
}

// --print-options writes every option with its default, or with the values of --options,
// as YAML that reads back to the same values; it needs no problem.
TEST(PlanCommandTest, PrintOptionsWritesReadableYamlAndExitsZero) {
  const CliResult defaults = RunCli({"plan", "--print-options"});
  ASSERT_EQ(defaults.code, kExitSuccess) << defaults.err;
  EXPECT_EQ(defaults.err, "");
  EXPECT_THAT(defaults.out, HasSubstr("    quick_out_of_reach: true\n"));
  EXPECT_THAT(defaults.out, HasSubstr("smoothing_time: .inf\n"));
  const DmpPlannerOptions read =
      ReadDmpPlannerOptions(ConfigNode::LoadString(defaults.out, "printed"));
  EXPECT_EQ(DmpPlannerOptionsTable().FirstDifference(read, DmpPlannerOptions{}), "");

  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "dexplan_print_options_test.yaml";
  std::ofstream(file) << "neighbors: 5\nvalidity: {ik: {quick_out_of_reach: false}}\n";
  const CliResult changed = RunCli({"plan", "--print-options", "--options", file.string()});
  std::filesystem::remove(file);
  ASSERT_EQ(changed.code, kExitSuccess) << changed.err;
  DmpPlannerOptions expected;
  expected.neighbors = 5;
  expected.validity.ik.quick_out_of_reach = false;
  EXPECT_EQ(DmpPlannerOptionsTable().FirstDifference(
                ReadDmpPlannerOptions(ConfigNode::LoadString(changed.out, "printed")), expected),
            "");
  EXPECT_THAT(changed.out, HasSubstr("neighbors: 5\n"));
}

}  // namespace
}  // namespace dexplan::cli
