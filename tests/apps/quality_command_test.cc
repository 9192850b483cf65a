// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/cli.h"
#include "tests/apps/cli_test_utils.h"

namespace dexplan::cli {
namespace {

using test::CliResult;
using test::RunCli;

using ::testing::HasSubstr;
using ::testing::Not;

std::string TempDir() {
  const auto dir = std::filesystem::temp_directory_path() / "dexplan_quality_command_test";
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string file = TempDir() + "/" + name;
  std::ofstream(file) << text;
  return file;
}

std::string ReadFile(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Three contacts 120 degrees apart on the unit sphere's equator.
const char* const kEquatorYaml =
    "points: [[1, 0, 0], [-0.5, 0.8660254037844386, 0], [-0.5, -0.8660254037844386, 0]]\n"
    "normals: [[-1, 0, 0], [0.5, -0.8660254037844386, 0], [0.5, 0.8660254037844386, 0]]\n";

TEST(QualityCommandTest, TextReportOfTheEquatorGrasp) {
  const CliResult r = RunCli({"quality", "--contacts", WriteTemp("eq.yaml", kEquatorYaml)});
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("3 contacts, model pcwf, mu 0.8, 8 edges, 24 wrenches"));
  EXPECT_THAT(r.out, HasSubstr("force_closure  yes\n"));
  EXPECT_THAT(r.out, HasSubstr("rank           6\n"));
  EXPECT_THAT(r.out, HasSubstr("eps_l1         0.435497\n"));
  EXPECT_THAT(r.out, HasSubstr("rho            1 m\n"));
  EXPECT_THAT(r.out, HasSubstr("eps_linf "));
  EXPECT_THAT(r.out, HasSubstr("volume "));
}

TEST(QualityCommandTest, JsonHasExactlyTheDocumentedKeys) {
  const std::string file = WriteTemp(
      "soft.json", R"({"points": [[1,0,0],[-1,0,0]], "normals": [[-1,0,0],[1,0,0]],
                       "model": "sfc", "gamma": 0.1})");
  const CliResult r = RunCli({"quality", "--contacts", file, "--json"});
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  EXPECT_THAT(keys, ::testing::UnorderedElementsAre("force_closure", "rank", "d_star", "eps_l1",
                                                    "eps_linf", "volume", "rho"));
  EXPECT_EQ(j["force_closure"], true);
  EXPECT_EQ(j["rank"], 6);
  EXPECT_NEAR(j["eps_l1"].get<double>(), 0.1, 1e-9);
  EXPECT_EQ(j["rho"].get<double>(), 1.0);  // farthest contact from the default center
  // Two antipodal point contacts: not force closure, everything 0.
  const std::string point = WriteTemp(
      "anti.json", R"({"points": [[1,0,0],[-1,0,0]], "normals": [[-1,0,0],[1,0,0]]})");
  const CliResult p = RunCli({"quality", "--contacts", point, "--json"});
  ASSERT_EQ(p.code, kExitSuccess) << p.err;
  const nlohmann::json q = nlohmann::json::parse(p.out);
  EXPECT_EQ(q["force_closure"], false);
  EXPECT_EQ(q["rank"], 5);
  EXPECT_EQ(q["eps_l1"], 0.0);
  EXPECT_EQ(q["d_star"], 0.0);
}

TEST(QualityCommandTest, ObjectModeTakesNormalsFromTheMesh) {
  const std::string object = WriteTemp("box.yaml", "object: {shape: box, size: [0.05, 0.04, 0.03]}\n");
  const std::string contacts = WriteTemp(
      "box_contacts.yaml",
      "points: [[0.025, 0.0, 0.005], [-0.025, 0.01, 0.0], [0.0, 0.02, -0.005], [0.0, -0.02, 0.0]]\n");
  const CliResult r =
      RunCli({"quality", "--object", object, "--contacts", contacts, "--json", "--no-eps-linf"});
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["force_closure"], true);
  EXPECT_NEAR(j["rho"].get<double>(), std::sqrt(0.025 * 0.025 + 0.02 * 0.02 + 0.015 * 0.015),
              1e-12);
  EXPECT_TRUE(j["eps_linf"].is_null());  // not computed
  EXPECT_GT(j["eps_l1"].get<double>(), 0.0);

  const std::string far = WriteTemp("far.yaml", "points: [[0.025, 0, 0.005], [-0.03, 0.01, 0]]\n");
  const CliResult f = RunCli({"quality", "--object", object, "--contacts", far});
  EXPECT_EQ(f.code, kExitBadInput);
  EXPECT_THAT(f.err, HasSubstr("far.yaml: points[1]: contact 1 is 0.005 m from the surface"));
  const CliResult n =
      RunCli({"quality", "--object", object, "--contacts", WriteTemp("n.yaml", kEquatorYaml)});
  EXPECT_EQ(n.code, kExitBadInput);
  EXPECT_THAT(n.err, HasSubstr("normals: not allowed with an object"));
}

TEST(QualityCommandTest, BadInputExitsTwoNamingTheField) {
  struct Case {
    const char* name;
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"nan.yaml", "points: [[.nan, 0, 0]]\nnormals: [[-1, 0, 0]]\n", "points[0]"},
      {"unit.yaml", "points: [[1, 0, 0]]\nnormals: [[-2, 0, 0]]\n", "normals[0]: expected a unit"},
      {"zero.yaml", "points: [[1, 0, 0]]\nnormals: [[0, 0, 0]]\n", "normals[0]: expected a unit"},
      {"mu.yaml", "points: [[1, 0, 0]]\nnormals: [[-1, 0, 0]]\nmu: -1\n", "mu: expected"},
      {"edges.yaml", "points: [[1, 0, 0]]\nnormals: [[-1, 0, 0]]\nedges: 2\n", "edges: expected"},
      {"count.yaml", "points: [[1, 0, 0]]\nnormals: [[-1, 0, 0], [1, 0, 0]]\n",
       "normals: expected 1 rows"},
  };
  for (const Case& c : cases) {
    const CliResult r = RunCli({"quality", "--contacts", WriteTemp(c.name, c.text)});
    EXPECT_EQ(r.code, kExitBadInput) << c.name;
    EXPECT_THAT(r.err, HasSubstr("dexplan: error: ")) << c.name;
    EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.name;
    EXPECT_EQ(r.out, "") << c.name;
  }
  // Usage errors, each with the message that names it (not some other error on the way).
  const std::vector<std::pair<std::vector<std::string>, std::string>> usage = {
      {{"quality"}, "expected --contacts FILE"},
      {{"quality", "--csv", "x.csv"}, "--csv needs --out OUT.csv"},
      {{"quality", "--object", "o.yaml"}, "expected --contacts FILE"},
      {{"quality", "--contacts", "/nonexistent/c.yaml"}, "/nonexistent/c.yaml"}};
  for (const auto& [args, expected] : usage) {
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.code, kExitBadInput) << ::testing::PrintToString(args);
    EXPECT_THAT(r.err, HasSubstr(expected)) << ::testing::PrintToString(args);
  }
}

TEST(QualityCommandTest, BatchModeGoesOnPastBadRowsAndNamesThem) {
  std::string csv =
      "id,model,mu,edges,gamma,rho,cx,cy,cz,p1x,p1y,p1z,n1x,n1y,n1z,p2x,p2y,p2z,n2x,n2y,n2z,"
      "p3x,p3y,p3z,n3x,n3y,n3z\n";
  csv += "eq,pcwf,0.8,8,,1,0,0,0,1,0,0,-1,0,0,-0.5,0.8660254037844386,0,0.5,-0.8660254037844386,"
         "0,-0.5,-0.8660254037844386,0,0.5,0.8660254037844386,0\n";
  csv += "# a comment line\n";
  csv += "bad,pcwf,0.8,2,,,0,0,0,1,0,0,-1,0,0\n";
  csv += "anti,pcwf,0.8,8,,,0,0,0,1,0,0,-1,0,0,-1,0,0,1,0,0\n";
  csv += "soft,sfc,0.8,8,0.1,,0,0,0,1,0,0,-1,0,0,-1,0,0,1,0,0\n";
  for (int i = 0; i < 20; ++i) csv += "many" + std::to_string(i) + ",pcwf,0.5,4,,,0,0,0,1,0,0,-1,0,0\n";
  const std::string in = WriteTemp("in.csv", csv);
  const std::string out = TempDir() + "/out.csv";
  std::filesystem::remove(out);
  const CliResult r = RunCli({"quality", "--csv", in, "--out", out});
  EXPECT_EQ(r.code, kExitBadInput);  // one bad row
  EXPECT_THAT(r.err, HasSubstr("dexplan: error: " + in + ":4: edges: expected an integer >= 3"));
  EXPECT_THAT(r.err, HasSubstr("1 of 24 rows failed"));
  EXPECT_THAT(r.err, HasSubstr("24/24 rows"));  // plain progress lines (not a terminal)
  EXPECT_THAT(r.err, Not(HasSubstr("\r")));
  const std::string result = ReadFile(out);
  std::vector<std::string> lines;
  std::istringstream s(result);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 25u);
  EXPECT_EQ(lines[0], "row,id,status,force_closure,rank,d_star,eps_l1,eps_linf,volume,rho,message");
  EXPECT_THAT(lines[1], ::testing::StartsWith("2,eq,ok,1,6,"));
  EXPECT_THAT(lines[1], HasSubstr(",0.4354967"));
  EXPECT_THAT(lines[2], ::testing::StartsWith("4,bad,error,,,"));
  EXPECT_THAT(lines[3], ::testing::StartsWith("5,anti,ok,0,5,0,0,0,0,1,"));
  EXPECT_THAT(lines[4], ::testing::StartsWith("6,soft,ok,1,6,0.03125,0.1,"));
  EXPECT_THAT(lines[24], ::testing::StartsWith("26,many19,ok,0,3,"));
}

TEST(QualityCommandTest, BatchModeAllGoodExitsZero) {
  const std::string in = WriteTemp(
      "good.csv", "id,model,mu,edges,gamma,rho,cx,cy,cz,p1x,p1y,p1z,n1x,n1y,n1z\n"
                  "a,frictionless,0,3,,,0,0,0,0,0,1,0,0,-1\n");
  const std::string out = TempDir() + "/good_out.csv";
  const CliResult r = RunCli({"quality", "--csv", in, "--out", out});
  EXPECT_EQ(r.code, kExitSuccess) << r.err;
  EXPECT_THAT(ReadFile(out), HasSubstr("2,a,ok,0,"));
  const CliResult header = RunCli({"quality", "--csv", WriteTemp("h.csv", "id,mu\n"), "--out", out});
  EXPECT_EQ(header.code, kExitBadInput);
  EXPECT_THAT(header.err, HasSubstr("h.csv:1: expected the header"));
}

}  // namespace
}  // namespace dexplan::cli
