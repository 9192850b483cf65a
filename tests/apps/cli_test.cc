// SPDX-License-Identifier: BSD-3-Clause
#include "apps/cli.h"
#include "tests/apps/cli_test_utils.h"

#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/version.h"
#include "tests/test_utils.h"

namespace dexplan::cli {
namespace {

using test::CliResult;
using test::RunCli;

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kSourceDir = DEXPLAN_SOURCE_DIR;

TEST(CliTest, VersionAndHelp) {
  const CliResult version = RunCli({"--version"});
  EXPECT_EQ(version.code, kExitSuccess);
  EXPECT_THAT(version.out, HasSubstr(std::string("dexplan ") + kVersion));
  const CliResult help = RunCli({"--help"});
  EXPECT_EQ(help.code, kExitSuccess);
  EXPECT_THAT(help.out, HasSubstr("inspect"));
  EXPECT_THAT(help.out, HasSubstr("Exit codes"));
  const CliResult inspect_help = RunCli({"inspect", "--help"});
  EXPECT_EQ(inspect_help.code, kExitSuccess);
  EXPECT_THAT(inspect_help.out, HasSubstr("problem"));
}

TEST(CliTest, UsageErrorsExitTwo) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {}, {"frobnicate"}, {"inspect"}, {"inspect", "a.yaml", "b.yaml"}, {"--bogus"}}) {
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.code, kExitBadInput) << ::testing::PrintToString(args);
    EXPECT_THAT(r.err, HasSubstr("dexplan: error:"));
  }
}

TEST(CliTest, InspectPrintsTheSeedProblems) {
  for (const char* name : {"sphere_reorientation", "box_reorientation", "pencil_inverting"}) {
    SCOPED_TRACE(name);
    const CliResult r = RunCli({"inspect", dexplan::test::SeedProblemFile(name)});
    ASSERT_EQ(r.code, kExitSuccess) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_THAT(r.out, HasSubstr(std::string("problem   ") + name));
    EXPECT_THAT(r.out, HasSubstr("4 fingers, 12 joints"));
    for (const char* finger : {"east", "north", "west", "south"}) {
      EXPECT_THAT(r.out, HasSubstr(std::string("finger ") + finger));
    }
    EXPECT_THAT(r.out, HasSubstr("[-45.0, 90.0]"));  // proximal limits in degrees
    EXPECT_THAT(r.out, HasSubstr("star-shaped   yes"));
    EXPECT_THAT(r.out, HasSubstr("rho = "));
    EXPECT_THAT(r.out, HasSubstr("start     object pose"));
    EXPECT_THAT(r.out, HasSubstr("goal      object pose"));
    EXPECT_THAT(r.out, Not(HasSubstr("nan")));
  }
}

TEST(CliTest, BadProblemExitsTwoWithOneLineNamingFileLineAndKey) {
  const std::string file = kSourceDir + "/tests/data/problems/unknown_key.yaml";
  const CliResult r = RunCli({"inspect", file});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "dexplan: error: " + file +
                       ":7: start.grasps: unknown key 'grasps' (allowed here: object_pose, "
                       "grasp, q, q_deg)\n");
}

TEST(CliTest, MissingFileExitsTwo) {
  const CliResult r = RunCli({"inspect", "/nonexistent/problem.yaml"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr("/nonexistent/problem.yaml: cannot open file"));
}

}  // namespace
}  // namespace dexplan::cli
