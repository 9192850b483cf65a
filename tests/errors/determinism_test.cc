// SPDX-License-Identifier: BSD-3-Clause
// Determinism (docs/errors.md): the same problem, options and seed give a byte-identical plan
// JSON without timings (PlanJsonOptions::timings = false, `dexplan plan --no-timings`): two
// queries in one process, and two `dexplan plan` processes.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/problem.h"
#include "planning/dmp_planner.h"
#include "planning/plan.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

const std::string kDexplan = DEXPLAN_BINARY_DIR "/dexplan";

std::string PlanJson(const Problem& problem, std::uint64_t seed) {
  DmpPlanner planner(problem, DmpPlannerOptions{}, seed);
  Termination termination;
  termination.time_limit = 300.0;  // never reached: the result must not depend on the clock
  const PlanResult result = planner.Solve(termination);
  EXPECT_EQ(result.status, PlannerStatus::kSolved) << result.message;
  PlanJsonOptions options;
  options.timings = false;
  return PlanToJson(*result.plan, problem.hand, options);
}

std::string ReadFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct DeterminismCase {
  const char* problem;
  std::uint64_t seed;
};

class DeterminismTest : public ::testing::TestWithParam<DeterminismCase> {};

TEST_P(DeterminismTest, SameSeedSameBytesInOneProcess) {
  const Problem problem = test::SeedProblem(GetParam().problem);
  const std::string first = PlanJson(problem, GetParam().seed);
  const std::string second = PlanJson(problem, GetParam().seed);
  EXPECT_THAT(first, ::testing::Not(::testing::HasSubstr("time_")));
  EXPECT_GT(first.size(), 1000u);
  // A plan without timings reads back with every time 0 and writes the same bytes.
  const Plan back = PlanFromJson(first, problem.hand, "first");
  EXPECT_EQ(back.stats.time_total, 0.0);
  EXPECT_EQ(back.stats.time_smooth, 0.0);
  PlanJsonOptions no_timings;
  no_timings.timings = false;
  EXPECT_EQ(PlanToJson(back, problem.hand, no_timings), first);
  EXPECT_THAT(PlanToJson(back, problem.hand), ::testing::HasSubstr("\"time_total\": 0.0"));
  EXPECT_TRUE(first == second) << "the two plans differ; first difference at byte "
                               << std::mismatch(first.begin(), first.end(), second.begin(),
                                                second.end()).first - first.begin();
}

TEST_P(DeterminismTest, SameSeedSameBytesInTwoProcesses) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      fmt::format("dexplan_determinism_{}_{}", GetParam().problem, ::getpid());
  std::filesystem::create_directories(dir);
  std::string files[2];
  for (int run = 0; run < 2; ++run) {
    const std::filesystem::path out = dir / fmt::format("plan{}.json", run);
    const std::string command =
        fmt::format("'{}' plan '{}' --seed {} --time-limit 300 --quiet --no-timings "
                    "--out '{}' > /dev/null",
                    kDexplan, test::SeedProblemFile(GetParam().problem), GetParam().seed,
                    out.string());
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
    files[run] = ReadFile(out);
  }
  std::filesystem::remove_all(dir);
  EXPECT_GT(files[0].size(), 1000u);
  EXPECT_TRUE(files[0] == files[1]) << "the two plan files differ";
}

INSTANTIATE_TEST_SUITE_P(Problems, DeterminismTest,
                         ::testing::Values(DeterminismCase{"sphere_reorientation", 1},
                                           DeterminismCase{"box_reorientation", 1}),
                         [](const ::testing::TestParamInfo<DeterminismCase>& info) {
                           return std::string(info.param.problem);
                         });

}  // namespace
}  // namespace dexplan
