// SPDX-License-Identifier: BSD-3-Clause
#include "bench/problem_generator.h"

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/hand_loader.h"
#include "core/object_model.h"
#include "core/problem.h"
#include "planning/configuration.h"
#include "planning/problem_checks.h"
#include "planning/validity.h"

namespace dexplan {
namespace {

const std::filesystem::path kHandFile =
    std::filesystem::path(DEXPLAN_SOURCE_DIR) / "configs/hands/four_finger_hand.yaml";

std::string ReadText(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path TestDir(const std::string& name) {
  const auto dir = std::filesystem::path(DEXPLAN_BINARY_DIR) / "problem_generator_test" / name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(ProblemGeneratorTest, ClassNamesRoundTrip) {
  for (ObjectClass c : {ObjectClass::kHull, ObjectClass::kExtrusion, ObjectClass::kBoxUnion,
                        ObjectClass::kTorus}) {
    EXPECT_EQ(ParseObjectClass(ToString(c)), c);
  }
  EXPECT_FALSE(ParseObjectClass("sphere").has_value());
}

TEST(ProblemGeneratorTest, RandomObjectsAreClosedSolidsOfTheAdvertisedSize) {
  RandomGenerator rng(7);
  for (ObjectClass c : {ObjectClass::kHull, ObjectClass::kExtrusion, ObjectClass::kBoxUnion,
                        ObjectClass::kTorus}) {
    for (int i = 0; i < 10; ++i) {
      const TriangleMesh mesh = MakeRandomObject(c, &rng);
      SCOPED_TRACE(std::string(ToString(c)) + " " + std::to_string(i));
      const ObjectModel object("test", mesh);  // throws if open, degenerate or non-manifold
      EXPECT_GE(object.num_triangles(), 12);
      EXPECT_LE(object.num_triangles(), 10000);
      const double extent = (object.bbox_max() - object.bbox_min()).maxCoeff();
      EXPECT_GE(extent, 0.03 - 1e-9);
      EXPECT_LE(extent, 0.12 + 1e-9);
      if (c == ObjectClass::kHull) {
        EXPECT_TRUE(object.is_star_shaped());
      }
      if (c == ObjectClass::kTorus) {
        EXPECT_FALSE(object.is_star_shaped());
      }
    }
  }
}

TEST(ProblemGeneratorTest, SubdivisionKeepsTheSolid) {
  const TriangleMesh box = MakeBox(Eigen::Vector3d(0.05, 0.04, 0.03));
  const TriangleMesh fine = SubdivideMidpoints(SubdivideMidpoints(box));
  const ObjectModel coarse_object("box", box);
  const ObjectModel fine_object("box", fine);
  EXPECT_EQ(fine_object.num_triangles(), 12 * 16);
  EXPECT_NEAR(fine_object.volume(), coarse_object.volume(), 1e-12);
  EXPECT_NEAR(fine_object.surface_area(), coarse_object.surface_area(), 1e-12);
}

// Every generated problem loads, and its start and goal pass the planner's validity checks
// and can each release a finger, after the round trip through the files.
TEST(ProblemGeneratorTest, GeneratedProblemsLoadAndTheirStartAndGoalAreValid) {
  const HandModel hand = LoadHandFile(kHandFile);
  const auto dir = TestDir("valid");
  for (ObjectClass c : {ObjectClass::kHull, ObjectClass::kExtrusion, ObjectClass::kBoxUnion,
                        ObjectClass::kTorus}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      SCOPED_TRACE(std::string(ToString(c)) + " seed " + std::to_string(seed));
      ProblemGeneratorOptions options;
      options.seed = seed;
      options.object_class = c;
      const GeneratedProblem generated = GenerateProblem(hand, options);
      const auto yaml = WriteGeneratedProblem(generated, hand, kHandFile, dir);
      const Problem problem = LoadProblem(yaml);
      EXPECT_EQ(problem.name, generated.name);
      EXPECT_EQ(problem.start_grasp.contacts.size(), 4u);
      EXPECT_EQ(problem.goal_grasp.contacts.size(), 4u);
      for (const Contact& contact : problem.start_grasp.contacts) {
        EXPECT_LT(contact.distance_to_surface, 1e-9);
      }
      ValidityChecker checker(problem.hand, problem.object);
      ManipulationConfiguration start =
          MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
      ManipulationConfiguration goal =
          MakeConfiguration(problem.hand, problem.X_WO_goal, problem.goal_grasp);
      EXPECT_TRUE(checker.Check(&start).valid()) << checker.Check(&start).Describe(hand);
      EXPECT_TRUE(checker.Check(&goal).valid()) << checker.Check(&goal).Describe(hand);
      // Some finger can let go in each, so the planner does not reject the problem up front.
      const ReleaseReport start_release =
          CheckReleasable(problem.object, start, checker.options());
      const ReleaseReport goal_release = CheckReleasable(problem.object, goal, checker.options());
      EXPECT_TRUE(start_release.any()) << start_release.Describe(hand);
      EXPECT_TRUE(goal_release.any()) << goal_release.Describe(hand);
    }
  }
}

TEST(ProblemGeneratorTest, SameSeedSameFiles) {
  const HandModel hand = LoadHandFile(kHandFile);
  ProblemGeneratorOptions options;
  options.seed = 11;
  options.object_class = ObjectClass::kBoxUnion;
  const auto a = WriteGeneratedProblem(GenerateProblem(hand, options), hand, kHandFile,
                                       TestDir("same_a"));
  const auto b = WriteGeneratedProblem(GenerateProblem(hand, options), hand, kHandFile,
                                       TestDir("same_b"));
  EXPECT_EQ(ReadText(a), ReadText(b));
  EXPECT_EQ(ReadText(a.parent_path() / "soak_boxes_11.off"),
            ReadText(b.parent_path() / "soak_boxes_11.off"));
  options.seed = 12;
  const auto c = WriteGeneratedProblem(GenerateProblem(hand, options), hand, kHandFile,
                                       TestDir("other"));
  EXPECT_NE(ReadText(c.parent_path() / "soak_boxes_12.off"),
            ReadText(a.parent_path() / "soak_boxes_11.off"));
}

// A given mesh, start orientation and goal turn are used as given: the written problem has
// that mesh, the start's object frame has that orientation, the goal is the start turned
// about the reference point, and both grasps are valid and let some finger go.
TEST(ProblemGeneratorTest, AGivenMeshStartAndTurnAreUsed) {
  const HandModel hand = LoadHandFile(kHandFile);
  ProblemGeneratorOptions options;
  options.seed = 3;
  options.mesh = MakeBox(Eigen::Vector3d(0.05, 0.035, 0.03));
  options.name = "my_box";
  const Eigen::Matrix3d R_start(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  options.start_rotation = R_start;
  options.turn = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ());
  const GeneratedProblem generated = GenerateProblem(hand, options);
  EXPECT_EQ(generated.name, "my_box");
  EXPECT_TRUE(generated.given_mesh);
  EXPECT_EQ(generated.mesh.triangles, options.mesh->triangles);
  EXPECT_EQ(generated.turn_angle, std::numbers::pi / 2);
  EXPECT_EQ(generated.turn_axis, Eigen::Vector3d::UnitZ());

  const auto yaml = WriteGeneratedProblem(generated, hand, kHandFile, TestDir("given"));
  EXPECT_EQ(yaml.filename(), "my_box.yaml");
  EXPECT_NE(ReadText(yaml).find("object: {name: my_box, shape: mesh, file: my_box.off}"),
            std::string::npos);
  const Problem problem = LoadProblem(yaml);
  EXPECT_EQ(problem.object.num_triangles(), 12);
  EXPECT_TRUE(problem.X_WO_start.linear().isApprox(R_start, 1e-12));
  const Eigen::Matrix3d R_turn = problem.X_WO_goal.linear() * problem.X_WO_start.linear().transpose();
  EXPECT_TRUE(R_turn.isApprox(options.turn->toRotationMatrix(), 1e-12));
  const Eigen::Vector3d c = problem.object.reference_point();
  EXPECT_LT((problem.X_WO_goal * c - problem.X_WO_start * c).norm(), 1e-12);
  ValidityChecker checker(problem.hand, problem.object);
  for (const auto& [X_WO, grasp] : {std::pair{problem.X_WO_start, problem.start_grasp},
                                    std::pair{problem.X_WO_goal, problem.goal_grasp}}) {
    ManipulationConfiguration config = MakeConfiguration(problem.hand, X_WO, grasp);
    EXPECT_TRUE(checker.Check(&config).valid()) << checker.Check(&config).Describe(hand);
    EXPECT_TRUE(CheckReleasable(problem.object, config, checker.options()).any());
  }
}

TEST(ProblemGeneratorTest, BadGivenInputsAreInputErrors) {
  const HandModel hand = LoadHandFile(kHandFile);
  ProblemGeneratorOptions options;
  options.mesh = MakeBox(Eigen::Vector3d(0.05, 0.035, 0.03));
  options.name = "";
  EXPECT_THROW(GenerateProblem(hand, options), InputError);
  options.name = "../escape";
  EXPECT_THROW(GenerateProblem(hand, options), InputError);
  options.name = "ok";
  options.mesh->triangles.clear();
  EXPECT_THROW(GenerateProblem(hand, options), InputError);
  options.mesh = MakeBox(Eigen::Vector3d(0.05, 0.035, 0.03));
  options.start_rotation = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(GenerateProblem(hand, options), InputError);
  options.start_rotation.reset();
  options.turn = Eigen::AngleAxisd(1.0, Eigen::Vector3d::Zero());
  EXPECT_THROW(GenerateProblem(hand, options), InputError);
}

TEST(ProblemGeneratorTest, GivesUpWithAClearError) {
  const HandModel hand = LoadHandFile(kHandFile);
  ProblemGeneratorOptions options;
  options.seed = 1;
  options.max_attempts = 1;
  options.nominal_position = Eigen::Vector3d(0, 0, 1.0);  // far out of reach
  try {
    GenerateProblem(hand, options);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no valid start grasp found for class hull seed 1"),
              std::string::npos)
        << e.what();
  }
  options.max_attempts = 0;
  EXPECT_THROW(GenerateProblem(hand, options), InputError);
}

}  // namespace
}  // namespace dexplan
