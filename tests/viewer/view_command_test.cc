// SPDX-License-Identifier: BSD-3-Clause
// `dexplan view`, in-process through cli::Run.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "apps/cli.h"
#include "core/problem.h"
#include "planning/dmp_planner.h"
#include "planning/plan.h"
#include "tests/apps/cli_test_utils.h"
#include "tests/test_utils.h"

namespace dexplan::cli {
namespace {

using ::testing::HasSubstr;
using test::CliResult;
using test::RunCli;

const std::string kSphere = dexplan::test::SeedProblemFile("sphere_reorientation");

std::filesystem::path TempDir() {
  const auto dir = std::filesystem::temp_directory_path() / "dexplan_view_command_test";
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(ViewCommandTest, MissingPlanFileIsBadInputNamingTheFile) {
  const std::string plan = (TempDir() / "no_such_plan.json").string();
  const CliResult r =
      RunCli({"view", plan, "--problem", kSphere, "-o", (TempDir() / "x.html").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr(plan));
  EXPECT_FALSE(std::filesystem::exists(TempDir() / "x.html"));
}

TEST(ViewCommandTest, MalformedPlanIsBadInputNamingTheFile) {
  const std::string plan = (TempDir() / "broken.json").string();
  std::ofstream(plan) << "{\"format\": \"dexplan-plan\",";
  const CliResult r =
      RunCli({"view", plan, "--problem", kSphere, "-o", (TempDir() / "y.html").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr(plan));
}

TEST(ViewCommandTest, MissingOptionsAndBadMaxFramesAreBadInput) {
  // No -o: the usage error, not the missing plan.json.
  const CliResult no_out = RunCli({"view", "plan.json", "--problem", kSphere});
  EXPECT_EQ(no_out.code, kExitBadInput);
  EXPECT_THAT(no_out.err, HasSubstr("--out"));
  EXPECT_THAT(no_out.err, ::testing::Not(HasSubstr("plan.json")));
  const CliResult r = RunCli({"view", "plan.json", "--problem", kSphere, "-o", "z.html",
                              "--max-frames", "1"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("max_frames"));
}

TEST(ViewCommandTest, WritesThePageOfAPlan) {
  const Problem problem = dexplan::test::SeedProblem("sphere_reorientation");
  Termination termination;
  termination.time_limit = dexplan::test::Scaled(60.0);
  const PlanResult result = DmpPlanner(problem, DmpPlannerOptions{}, 1).Solve(termination);
  ASSERT_EQ(result.status, PlannerStatus::kSolved);
  const std::string plan = (TempDir() / "sphere.json").string();
  SavePlan(*result.plan, problem.hand, plan);
  const std::string html = (TempDir() / "sphere.html").string();
  const CliResult r = RunCli({"view", plan, "--problem", kSphere, "-o", html, "--max-frames",
                              "100"});
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  EXPECT_THAT(r.out, HasSubstr("100 frames"));
  EXPECT_GT(std::filesystem::file_size(html), 1000000u);  // three.js is inline
}

}  // namespace
}  // namespace dexplan::cli
