// SPDX-License-Identifier: BSD-3-Clause
// Every bad-input case of tests/errors/cases.yaml, run through the command line in-process
// (dexplan::cli::Run): the exit code and the exact message. The same list is the table of
// docs/errors.md; ErrorsDoc.TableMatchesTheCases checks the two agree (set
// DEXPLAN_UPDATE_ERRORS_DOC=1 to rewrite the table from the list).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "apps/cli.h"
#include "tests/apps/cli_test_utils.h"

namespace dexplan::cli {
namespace {

using test::CliResult;
using test::RunCli;

const std::filesystem::path kSourceDir = DEXPLAN_SOURCE_DIR;
const std::filesystem::path kCasesFile = kSourceDir / "tests/errors/cases.yaml";
const std::filesystem::path kDocFile = kSourceDir / "docs/errors.md";
constexpr const char* kTableBegin = "<!-- cases:begin (generated from tests/errors/cases.yaml) -->";
constexpr const char* kTableEnd = "<!-- cases:end -->";

/// One case of tests/errors/cases.yaml.
struct ErrorCase {
  std::string id;
  std::string input;               // what is wrong, for the table
  std::vector<std::string> args;   // relative to the source tree; {tmp}: a scratch folder
  int exit_code = 0;
  std::string stderr_text;         // exact, without the final newline
  std::string stdout_contains;     // optional
};

// gtest prints a failing case by its id.
void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.id; }

std::vector<ErrorCase> LoadCases() {
  std::vector<ErrorCase> cases;
  YAML::Node root;
  try {
    root = YAML::LoadFile(kCasesFile.string());
  } catch (const YAML::Exception& e) {
    // No cases: ErrorsDoc.EveryCaseHasAUniqueIdAndFails fails and says so.
    std::fprintf(stderr, "%s: %s\n", kCasesFile.c_str(), e.what());
    return cases;
  }
  for (const YAML::Node& node : root) {
    ErrorCase c;
    c.id = node["id"].as<std::string>();
    c.input = node["input"].as<std::string>();
    for (const YAML::Node& arg : node["args"]) c.args.push_back(arg.as<std::string>());
    c.exit_code = node["exit"].as<int>();
    c.stderr_text = node["stderr"].as<std::string>();
    if (node["stdout_contains"]) c.stdout_contains = node["stdout_contains"].as<std::string>();
    cases.push_back(c);
  }
  return cases;
}

const std::vector<ErrorCase>& Cases() {
  static const std::vector<ErrorCase> cases = LoadCases();
  return cases;
}

std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

class ErrorCaseTest : public ::testing::TestWithParam<ErrorCase> {
 protected:
  void SetUp() override {
    // Arguments and messages use paths relative to the source tree.
    std::filesystem::current_path(kSourceDir);
    tmp_ = std::filesystem::temp_directory_path() /
           fmt::format("dexplan_errors_{}_{}", GetParam().id, ::testing::UnitTest::GetInstance()->random_seed());
    std::filesystem::create_directories(tmp_);
  }
  void TearDown() override { std::filesystem::remove_all(tmp_); }

  std::filesystem::path tmp_;
};

TEST_P(ErrorCaseTest, ExitCodeAndMessage) {
  const ErrorCase& c = GetParam();
  std::vector<std::string> args;
  for (const std::string& arg : c.args) args.push_back(ReplaceAll(arg, "{tmp}", tmp_.string()));
  const CliResult r = RunCli(args);
  EXPECT_EQ(r.code, c.exit_code) << r.out << r.err;
  // Messages naming the scratch folder are written with {tmp}.
  EXPECT_EQ(ReplaceAll(r.err, tmp_.string(), "{tmp}"), c.stderr_text + "\n");
  if (!c.stdout_contains.empty()) {
    EXPECT_THAT(r.out, ::testing::HasSubstr(c.stdout_contains));
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ErrorCaseTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<ErrorCase>& info) {
                           return info.param.id;
                         });

std::string MarkdownCell(const std::string& text) {
  return ReplaceAll(ReplaceAll(text, "|", "\\|"), "\n", "<br>");
}

std::string RenderTable() {
  std::string out = "| case | input | command | exit | message (stderr) |\n|---|---|---|---|---|\n";
  for (const ErrorCase& c : Cases()) {
    std::string command = "dexplan";
    for (const std::string& arg : c.args) command += " " + arg;
    std::string message = fmt::format("`{}`", MarkdownCell(c.stderr_text));
    if (!c.stdout_contains.empty()) {
      message = fmt::format("stdout: `{}`; stderr: {}", MarkdownCell(c.stdout_contains), message);
    }
    out += fmt::format("| `{}` | {} | `{}` | {} | {} |\n", c.id, MarkdownCell(c.input),
                       MarkdownCell(command), c.exit_code, message);
  }
  return out;
}

TEST(ErrorsDoc, TableMatchesTheCases) {
  std::ifstream in(kDocFile);
  ASSERT_TRUE(in) << kDocFile;
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::size_t begin = doc.find(kTableBegin);
  const std::size_t end = doc.find(kTableEnd);
  ASSERT_NE(begin, std::string::npos) << "docs/errors.md has no " << kTableBegin;
  ASSERT_NE(end, std::string::npos) << "docs/errors.md has no " << kTableEnd;
  ASSERT_LT(begin, end);
  const std::size_t body = begin + std::string(kTableBegin).size() + 1;
  const std::string table = RenderTable();
  if (std::getenv("DEXPLAN_UPDATE_ERRORS_DOC") != nullptr) {
    std::ofstream(kDocFile) << doc.substr(0, body) << table << doc.substr(end);
    GTEST_SKIP() << "rewrote the table of " << kDocFile;
  }
  EXPECT_EQ(doc.substr(body, end - body), table)
      << "docs/errors.md's table differs from tests/errors/cases.yaml; rerun this test with "
         "DEXPLAN_UPDATE_ERRORS_DOC=1 to regenerate it";
}

TEST(ErrorsDoc, EveryCaseHasAUniqueIdAndFails) {
  std::set<std::string> ids;
  for (const ErrorCase& c : Cases()) {
    EXPECT_TRUE(ids.insert(c.id).second) << "duplicate id " << c.id;
    EXPECT_NE(c.exit_code, 0) << c.id;
  }
  EXPECT_GE(Cases().size(), 50u);
}

}  // namespace
}  // namespace dexplan::cli
