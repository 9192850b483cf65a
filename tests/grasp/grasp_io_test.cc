// SPDX-License-Identifier: BSD-3-Clause
#include "grasp/grasp_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/object_model.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dexplan_grasp_io";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

std::string ErrorOf(const std::filesystem::path& file, NormalSource source = NormalSource::kFile) {
  try {
    LoadContactsFile(file, source);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(GraspIoTest, ReadsYamlAndJsonAlike) {
  const auto yaml = WriteTemp("a.yaml",
                              "points: [[1, 0, 0], [-1, 0, 0]]\n"
                              "normals: [[-1, 0, 0], [1, 0, 0]]\n"
                              "model: sfc\ngamma: 0.1\nmu: 0.5\nedges: 6\nrho: 2\n"
                              "center: [0, 0, 0.5]\n");
  const auto json = WriteTemp("a.json",
                              R"({"points": [[1, 0, 0], [-1, 0, 0]],
                                  "normals": [[-1, 0, 0], [1, 0, 0]],
                                  "model": "sfc", "gamma": 0.1, "mu": 0.5, "edges": 6,
                                  "rho": 2, "center": [0, 0, 0.5]})");
  for (const auto& file : {yaml, json}) {
    SCOPED_TRACE(file.string());
    const GraspSpec spec = LoadContactsFile(file, NormalSource::kFile);
    ASSERT_EQ(spec.contacts.size(), 2u);
    EXPECT_EQ(spec.contacts[1].p_OC, Eigen::Vector3d(-1, 0, 0));
    EXPECT_EQ(spec.contacts[1].n_O, Eigen::Vector3d(1, 0, 0));
    EXPECT_EQ(spec.model.type, ContactType::kSoftFinger);
    EXPECT_EQ(spec.model.torsional_friction, 0.1);
    EXPECT_EQ(spec.model.mu, 0.5);
    EXPECT_EQ(spec.model.cone_edges, 6);
    EXPECT_EQ(spec.rho, 2.0);
    EXPECT_EQ(*spec.center, Eigen::Vector3d(0, 0, 0.5));
  }
}

TEST(GraspIoTest, DefaultsAndScale) {
  const auto file = WriteTemp("d.yaml", "points: [[0, 0, 2], [0, 0, -2]]\n"
                                        "normals: [[0, 0, -1], [0, 0, 1]]\n");
  const GraspSpec spec = LoadContactsFile(file, NormalSource::kFile);
  EXPECT_EQ(spec.model.type, ContactType::kPointWithFriction);
  EXPECT_EQ(spec.model.mu, 0.8);
  EXPECT_EQ(spec.model.cone_edges, 8);
  EXPECT_FALSE(spec.rho.has_value());
  const WrenchScale scale = ResolveWrenchScale(spec, nullptr, "d.yaml");
  EXPECT_EQ(scale.rho, 2.0);  // farthest contact from the origin
  EXPECT_EQ(scale.p_OR, Eigen::Vector3d::Zero());
}

TEST(GraspIoTest, BadFieldsAreNamed) {
  struct Case {
    const char* name;
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"nan.yaml", "points: [[.nan, 0, 0]]\nnormals: [[1, 0, 0]]\n", "nan.yaml:1: points[0]"},
      {"zero.yaml", "points: [[1, 0, 0]]\nnormals: [[0, 0, 0]]\n",
       "normals[0]: expected a unit vector, got a zero vector"},
      {"long.yaml", "points: [[1, 0, 0]]\nnormals: [[0, 0, 2]]\n",
       "normals[0]: expected a unit vector (length 1 to within 0.001), got length 2"},
      {"mu.yaml", "points: [[1, 0, 0]]\nnormals: [[-1, 0, 0]]\nmu: -0.1\n",
       "mu.yaml:3: mu: expected a number >= 0"},
      {"edges.yaml", "points: [[1, 0, 0]]\nnormals: [[-1, 0, 0]]\nedges: 2\n",
       "edges.yaml:3: edges: expected an integer >= 3, got 2"},
      {"count.yaml", "points: [[1, 0, 0], [2, 0, 0]]\nnormals: [[-1, 0, 0]]\n",
       "count.yaml:2: normals: expected 2 rows (one per point), got 1"},
      {"model.yaml", "points: [[1, 0, 0]]\nnormals: [[-1, 0, 0]]\nmodel: sticky\n",
       "model: expected pcwf, sfc or frictionless, got 'sticky'"},
      {"gamma.yaml", "points: [[1, 0, 0]]\nnormals: [[-1, 0, 0]]\ngamma: 0.1\n",
       "gamma: only used with model: sfc"},
      {"key.yaml", "points: [[1, 0, 0]]\nnormals: [[-1, 0, 0]]\nfriction: 1\n",
       "unknown key 'friction'"},
      {"missing.yaml", "points: [[1, 0, 0]]\n", "missing.yaml: normals: missing"},
      {"empty.yaml", "points: []\nnormals: []\n", "points: expected at least one contact"},
      {"nan.json", R"({"points": [[1, 0]], "normals": [[1, 0, 0]]})",
       "nan.json: points[0]: expected a list of 3 finite numbers"},
      {"edges.json", R"({"points": [[1, 0, 0]], "normals": [[-1, 0, 0]], "edges": 2.5})",
       "edges.json: edges: expected an integer"},
      {"mu.json", R"({"points": [[1, 0, 0]], "normals": [[-1, 0, 0]], "mu": -1})",
       "mu.json: mu: expected a number >= 0"},
      {"key.json", R"({"points": [[1, 0, 0]], "normals": [[-1, 0, 0]], "x": 1})",
       "key.json: x: unknown key 'x'"},
      {"syntax.json", R"({"points": )", "syntax.json: invalid JSON"},
      {"count.json", R"({"points": [[1, 0, 0]], "normals": []})",
       "count.json: normals: expected 1 rows (one per point), got 0"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(ErrorOf(WriteTemp(c.name, c.text)), HasSubstr(c.expected)) << c.name;
  }
  const auto with_normals = WriteTemp("n.yaml", "points: [[1, 0, 0]]\nnormals: [[-1, 0, 0]]\n");
  EXPECT_THAT(ErrorOf(with_normals, NormalSource::kObject), HasSubstr("normals: not allowed"));
}

TEST(GraspIoTest, AttachToObjectTakesNormalsFromTheMeshAndNamesFarContacts) {
  const ObjectModel box("box", MakeBox(Eigen::Vector3d(0.04, 0.04, 0.04)));
  GraspSpec spec;
  auto at = [](const Eigen::Vector3d& p) {
    PointContact c;
    c.p_OC = p;
    return c;
  };
  spec.contacts = {at({0.0201, 0.005, 0.0}), at({0, 0, -0.02})};
  AttachToObject(box, 5e-4, "c.yaml", &spec);
  EXPECT_LT((spec.contacts[0].p_OC - Eigen::Vector3d(0.02, 0.005, 0.0)).norm(), 1e-12);
  EXPECT_LT((spec.contacts[0].n_O - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);  // inward
  EXPECT_LT((spec.contacts[1].n_O - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_NEAR(ResolveWrenchScale(spec, &box, "c.yaml").rho, std::sqrt(3.0) * 0.02, 1e-12);
  spec.contacts.push_back(at({0, 0.03, 0}));
  try {
    AttachToObject(box, 5e-4, "c.yaml", &spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.yaml: points[2]: contact 2 is 0.01 m from the surface "
                                    "of box (tolerance 0.0005 m)"));
  }
}

TEST(GraspIoTest, CsvRowsRoundTripAndBadRowsNameLineAndColumn) {
  EXPECT_EQ(ParseGraspCsvHeader(GraspCsvHeader(3), "in.csv"), 3);
  EXPECT_EQ(GraspCsvHeader(1), "id,model,mu,edges,gamma,rho,cx,cy,cz,p1x,p1y,p1z,n1x,n1y,n1z");
  EXPECT_THROW(ParseGraspCsvHeader("id,model,mu", "in.csv"), InputError);
  try {
    ParseGraspCsvHeader("id,model,mu,edges,gamma,rho,cx,cy,cz,p1x,p1y,p1z,n1x,n1y,nz", "in.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("in.csv:1: column 15: expected header 'n1z', got 'nz'"));
  }
  const GraspCsvRow row = ParseGraspCsvRow(
      "g7, sfc, 0.5, 6, 0.1, , 0, 0, 1, 1,0,0, -1,0,0, -1,0,0, 1,0,0,,,,,,", 9, 3, "in.csv");
  EXPECT_EQ(row.line, 9);
  EXPECT_EQ(row.id, "g7");
  ASSERT_EQ(row.spec.contacts.size(), 2u);
  EXPECT_EQ(row.spec.model.type, ContactType::kSoftFinger);
  EXPECT_EQ(row.spec.model.torsional_friction, 0.1);
  EXPECT_FALSE(row.spec.rho.has_value());
  EXPECT_EQ(*row.spec.center, Eigen::Vector3d(0, 0, 1));

  struct Case {
    const char* line;
    const char* expected;
  };
  const Case cases[] = {
      {"a,pcwf,x,8,,,0,0,0,1,0,0,-1,0,0", "in.csv:4: mu: expected a finite number, got 'x'"},
      {"a,pcwf,0.8,8,,,0,0,0,1,0,0,-1,0,nan", "in.csv:4: n1z: expected a finite number"},
      {"a,pcwf,0.8,8.5,,,0,0,0,1,0,0,-1,0,0", "in.csv:4: edges: expected an integer"},
      {"a,pcwf,0.8,2,,,0,0,0,1,0,0,-1,0,0", "in.csv:4: edges: expected an integer >= 3"},
      {"a,pcwf,-1,8,,,0,0,0,1,0,0,-1,0,0", "in.csv:4: mu: expected a number >= 0"},
      {"a,pcwf,0.8,8,,,0,0,0,1,0,0,-1,0", "in.csv:4: expected 9 fixed fields"},
      {"a,pcwf,0.8,8,,,0,0,0,1,0,0,0,0,0", "in.csv:4: n1x..n1z: expected a unit vector"},
      {"a,sticky,0.8,8,,,0,0,0,1,0,0,-1,0,0", "in.csv:4: model: expected pcwf"},
      {"a,pcwf,0.8,8,0.2,,0,0,0,1,0,0,-1,0,0", "in.csv:4: gamma: only used with model: sfc"},
      {"a,pcwf,0.8,8,,0,0,0,0,1,0,0,-1,0,0", "in.csv:4: rho: expected a number > 0"},
  };
  for (const Case& c : cases) {
    try {
      ParseGraspCsvRow(c.line, 4, 1, "in.csv");
      ADD_FAILURE() << "no error for " << c.line;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.expected)) << c.line;
    }
  }
  EXPECT_EQ(GraspCsvRowId(" g12 ,pcwf,garbage"), "g12");
}

TEST(GraspIoTest, QualityCsvLines) {
  QualityResult q;
  q.force_closure = true;
  q.rank = 6;
  q.d_star = 0.125;
  q.eps_l1 = 0.5;
  q.rho = 2.0;
  q.message = R"(say "hi", twice)";
  EXPECT_EQ(QualityCsvLine(3, "g", q), R"(3,g,ok,1,6,0.125,0.5,,0,2,"say ""hi"", twice")");
  EXPECT_EQ(QualityCsvErrorLine(4, "h", "bad"), R"(4,h,error,,,,,,,,"bad")");
  EXPECT_EQ(QualityCsvHeader(),
            "row,id,status,force_closure,rank,d_star,eps_l1,eps_linf,volume,rho,message");
}

}  // namespace
}  // namespace dexplan
