// SPDX-License-Identifier: BSD-3-Clause
// SIGINT and SIGTERM stop `dexplan plan` cleanly (docs/errors.md, "Limits and signals"):
// the real executable is started on the pencil, signalled after 1 s, and must exit within
// about a second with status interrupted, exit code 1, and no --out file.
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
const std::string kPencil = dexplan::test::SeedProblemFile("pencil_inverting");

std::string ReadFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class SignalTest : public ::testing::TestWithParam<int> {};

TEST_P(SignalTest, PlanStopsWithinASecondAsInterruptedAndWritesNothing) {
  const int signal_number = GetParam();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      fmt::format("dexplan_signal_{}_{}", signal_number, ::getpid());
  std::filesystem::create_directories(dir);
  const std::filesystem::path plan_file = dir / "plan.json";
  const std::filesystem::path out_file = dir / "stdout.txt";
  const std::filesystem::path err_file = dir / "stderr.txt";

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // Seed 22 needs about 10 s in Release: the signal, a second in, finds it building the
  // graph.
  std::vector<std::string> args = {kDexplan, "plan", kPencil, "--seed", "22",
                                   "--time-limit", "120", "--quiet", "--out",
                                   plan_file.string()};
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, kDexplan.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);

  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(::kill(pid, signal_number), 0);
  const auto signalled = std::chrono::steady_clock::now();
  int status = 0;
  double waited = 0.0;
  // Poll, so that a planner that does not stop fails the test instead of hanging it.
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    if (waited > 30.0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      FAIL() << "dexplan plan did not stop within 30 s of the signal";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  const std::string out = ReadFile(out_file);
  const std::string err = ReadFile(err_file);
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

INSTANTIATE_TEST_SUITE_P(Signals, SignalTest, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGINT ? "Sigint" : "Sigterm");
                         });

}  // namespace
