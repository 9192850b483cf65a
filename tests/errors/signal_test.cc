// SPDX-License-Identifier: BSD-3-Clause
// SIGINT and SIGTERM stop `dexplan plan` cleanly (docs/errors.md, "Limits and signals"):
// the real executable is started on a task it cannot solve, signalled after 1 s, and must
// exit within about a second with status interrupted, exit code 1, and no --out file.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/test_utils.h"

extern char** environ;

namespace {

using ::testing::HasSubstr;

const std::string kDexplan = DEXPLAN_BINARY_DIR "/dexplan";
// A task with no plan under the method's model (the thumb's contact would have to move on a
// cube it can never let go of; the file says why): a query of it runs until it is stopped.
const std::string kUnsolvable =
    DEXPLAN_SOURCE_DIR "/tests/data/problems/allegro_cube_thumb_moves.yaml";

std::string ReadFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What RunAndSignal() saw: the wait status, the seconds from the signal to the exit, and
// what the process wrote on stdout and stderr.
struct SignalledRun {
  int status = 0;
  double waited = 0.0;
  std::string out;
  std::string err;
};

// A fresh temporary directory for one test's files.
std::filesystem::path TestDirectory(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / fmt::format("{}_{}", name, ::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Starts `dexplan ARGS` with stdout and stderr into files of `dir`, sends it
// `signal_number` after `delay` seconds and waits for it. Polls, so that a planner that does
// not stop fails the test (after 30 s) instead of hanging it.
void RunAndSignal(std::vector<std::string> args, const std::filesystem::path& dir, double delay,
                  int signal_number, SignalledRun* run) {
  const std::filesystem::path out_file = dir / "stdout.txt";
  const std::filesystem::path err_file = dir / "stderr.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  args.insert(args.begin(), kDexplan);
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, kDexplan.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);

  std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  ASSERT_EQ(::kill(pid, signal_number), 0);
  const auto signalled = std::chrono::steady_clock::now();
  const auto since_signal = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  };
  while (::waitpid(pid, &run->status, WNOHANG) == 0) {
    if (since_signal() > 30.0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &run->status, 0);
      FAIL() << "dexplan did not stop within 30 s of the signal";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  run->waited = since_signal();
  run->out = ReadFile(out_file);
  run->err = ReadFile(err_file);
}

class SignalTest : public ::testing::TestWithParam<int> {};

TEST_P(SignalTest, PlanStopsWithinASecondAsInterruptedAndWritesNothing) {
  const int signal_number = GetParam();
  const std::filesystem::path dir = TestDirectory(fmt::format("dexplan_signal_{}", signal_number));
  const std::filesystem::path plan_file = dir / "plan.json";
  // The task has no plan under the method's model (kUnsolvable): the signal, a second in,
  // finds the query at work, whatever its speed.
  SignalledRun run;
  ASSERT_NO_FATAL_FAILURE(RunAndSignal({"plan", kUnsolvable, "--seed", "22", "--time-limit",
                                        "120", "--quiet", "--out", plan_file.string()},
                                       dir, 1.0, signal_number, &run));
  const int status = run.status;
  const double waited = run.waited;
  const std::string& out = run.out;
  const std::string& err = run.err;
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << "\n" << err;
  EXPECT_EQ(WEXITSTATUS(status), 1) << out << err;
  EXPECT_LE(waited, 1.0) << "exit took " << waited << " s after the signal";
  EXPECT_THAT(out, HasSubstr("status      interrupted (stopped)"));
  EXPECT_THAT(err, HasSubstr(fmt::format("dexplan: no plan: interrupted by {}; {} not written",
                                         signal_number == SIGINT ? "SIGINT" : "SIGTERM",
                                         plan_file.string())));
  EXPECT_FALSE(std::filesystem::exists(plan_file));
  std::filesystem::remove_all(dir);
}

// During the anytime improvement a plan has been found: SIGINT ends the improvement, and the
// best plan so far is written (exit code 0), as when the optimisation time runs out.
TEST(SignalDuringOptimisationTest, WritesTheBestPlanFound) {
  const std::filesystem::path dir = TestDirectory("dexplan_signal_opt");
  const std::filesystem::path plan_file = dir / "plan.json";
  // The sphere's first plan takes well under a second in Release; the signal comes when
  // the improvement, 300 s long, has begun.
  SignalledRun run;
  ASSERT_NO_FATAL_FAILURE(RunAndSignal(
      {"plan", dexplan::test::SeedProblemFile("sphere_reorientation"), "--optimise-time", "300",
       "--time-limit", "600", "--quiet", "--out", plan_file.string()},
      dir, dexplan::test::Scaled(3.0), SIGINT, &run));
  const int status = run.status;
  const double waited = run.waited;
  const std::string& out = run.out;
  const std::string& err = run.err;
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << "\n" << err;
  EXPECT_EQ(WEXITSTATUS(status), 0) << out << err;
  EXPECT_LE(waited, dexplan::test::Scaled(1.0)) << "exit took " << waited << " s after the signal";
  EXPECT_THAT(out, HasSubstr("status      solved"));
  EXPECT_THAT(out, HasSubstr("written     " + plan_file.string()));
  EXPECT_THAT(ReadFile(plan_file), HasSubstr("\"steps\""));
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, SignalTest, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGINT ? "Sigint" : "Sigterm");
                         });

}  // namespace
