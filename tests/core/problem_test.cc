// SPDX-License-Identifier: BSD-3-Clause
#include "core/problem.h"

#include <fstream>
#include <functional>
#include <numbers>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/se3.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kSourceDir = DEXPLAN_SOURCE_DIR;

// Writes `text` to a fresh file in a temporary folder next to a copy-free reference to the
// repository's hand, and returns its path.
class ProblemFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           fmt::format("dexplan_problem_test_{}", ::testing::UnitTest::GetInstance()
                                                      ->current_test_info()
                                                      ->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path Write(const std::string& text) {
    const std::filesystem::path file = dir_ / "problem.yaml";
    std::ofstream(file) << text;
    return file;
  }

  // A valid problem with a sphere; `replace` substitutes one line.
  std::string Valid() const {
    return fmt::format(
        "name: test\n"                                                        // 1
        "hand: {}\n"                                                          // 2
        "object: {{shape: sphere, radius: 0.035, subdivisions: 2}}\n"         // 3
        "start:\n"                                                            // 4
        "  object_pose: {{xyz: [0, 0, 0.085]}}\n"                             // 5
        "  grasp:\n"                                                          // 6
        "    east: {{direction: [1, 0, -0.3]}}\n"                             // 7
        "    north: {{direction: [0, 1, -0.3]}}\n"                            // 8
        "    west: {{direction: [-1, 0, -0.3]}}\n"                            // 9
        "goal:\n"                                                             // 10
        "  object_pose: {{xyz: [0, 0, 0.085], rpy_deg: [180, 0, 0]}}\n"       // 11
        "  grasp:\n"                                                          // 12
        "    east: [0.035, 0, 0]\n",                                          // 13
        (kSourceDir / "configs/hands/four_finger_hand.yaml").string());
  }

  std::string ErrorOf(const std::string& text) {
    const std::filesystem::path file = Write(text);
    try {
      LoadProblem(file);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }

  static std::string Replace(std::string text, const std::string& from, const std::string& to) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
    return text;
  }

  std::filesystem::path dir_;
};

TEST_F(ProblemFileTest, LoadsAValidProblem) {
  const Problem problem = LoadProblem(Write(Valid()));
  EXPECT_EQ(problem.name, "test");
  EXPECT_EQ(problem.hand.num_fingers(), 4);
  EXPECT_EQ(problem.object.num_triangles(), 320);
  EXPECT_TRUE(problem.X_WO_start.translation().isApprox(Eigen::Vector3d(0, 0, 0.085)));
  EXPECT_NEAR(RotationAngle(problem.X_WO_goal.linear()), std::numbers::pi, 1e-12);
  ASSERT_EQ(problem.start_grasp.contacts.size(), 3u);
  // Sorted by finger index, whatever the file order.
  const std::vector<int> fingers = problem.start_grasp.Fingers();
  EXPECT_TRUE(std::is_sorted(fingers.begin(), fingers.end()));
  const int north = problem.hand.FindFinger("north");
  const Contact* c = problem.start_grasp.Find(north);
  ASSERT_NE(c, nullptr);
  // A radial contact lies on the ray from the centre and on the mesh.
  EXPECT_LT(c->point.p_OS.normalized().cross(Eigen::Vector3d(0, 1, -0.3).normalized()).norm(),
            1e-9);
  EXPECT_LT(problem.object.FindClosestPoint(c->point.p_OS).distance, 1e-12);
  EXPECT_EQ(problem.start_grasp.Find(problem.hand.FindFinger("south")), nullptr);
  // A point contact on the analytic sphere is snapped to the mesh (within the chord error).
  const Contact& goal = problem.goal_grasp.contacts.at(0);
  EXPECT_LE(goal.distance_to_surface, problem.contact_tolerance);
  EXPECT_EQ(problem.contact_tolerance, kDefaultContactTolerance);
}

TEST_F(ProblemFileTest, UnknownKeyNamesFileLineAndKey) {
  const std::string msg = ErrorOf(Replace(Valid(), "  grasp:\n    east: [0.035",
                                          "  grasps:\n    east: [0.035"));
  EXPECT_THAT(msg, HasSubstr("problem.yaml:12: goal.grasps: unknown key 'grasps'"));
}

TEST_F(ProblemFileTest, MissingKeyNamesTheKey) {
  const std::string msg =
      ErrorOf(Replace(Valid(), "  object_pose: {xyz: [0, 0, 0.085]}\n", ""));
  EXPECT_THAT(msg, HasSubstr("problem.yaml:"));
  EXPECT_THAT(msg, HasSubstr("start.object_pose: missing required key 'object_pose'"));
}

TEST_F(ProblemFileTest, WrongTypeNamesTheKey) {
  const std::string msg = ErrorOf(Replace(Valid(), "[0, 0, 0.085]}\n  grasp:\n    east: {",
                                          "[0, zero, 0.085]}\n  grasp:\n    east: {"));
  EXPECT_THAT(msg, HasSubstr("problem.yaml:5: start.object_pose.xyz[1]: expected a finite "
                             "number, got 'zero'"));
}

TEST_F(ProblemFileTest, NonFiniteNumberIsRejected) {
  const std::string msg = ErrorOf(Replace(Valid(), "radius: 0.035", "radius: .nan"));
  EXPECT_THAT(msg, HasSubstr("problem.yaml:3: object.radius"));
  EXPECT_THAT(msg, HasSubstr("finite"));
}

TEST_F(ProblemFileTest, ContactOffTheSurfaceIsRejected) {
  const std::string msg = ErrorOf(Replace(Valid(), "east: [0.035, 0, 0]", "east: [0.04, 0, 0]"));
  EXPECT_THAT(msg, HasSubstr("problem.yaml:13: goal.grasp.east: expected a point on the "
                             "object surface"));
  EXPECT_THAT(msg, HasSubstr("m away"));
  // A looser tolerance accepts it.
  EXPECT_NO_THROW(LoadProblem(Write(
      Replace(Replace(Valid(), "east: [0.035, 0, 0]", "east: [0.04, 0, 0]"), "name: test\n",
              "name: test\ncontact_tolerance: 0.01\n"))));
}

TEST_F(ProblemFileTest, UnknownFingerIsRejected) {
  const std::string msg = ErrorOf(Replace(Valid(), "    east: [0.035", "    thumb: [0.035"));
  EXPECT_THAT(msg, HasSubstr("problem.yaml:13: goal.grasp.thumb: unknown finger 'thumb'"));
  EXPECT_THAT(msg, HasSubstr("east, north, west, south"));
}

TEST_F(ProblemFileTest, BadContactForms) {
  EXPECT_THAT(ErrorOf(Replace(Valid(), "{direction: [1, 0, -0.3]}", "{direction: [0, 0, 0]}")),
              HasSubstr("start.grasp.east.direction: expected a nonzero direction"));
  EXPECT_THAT(ErrorOf(Replace(Valid(), "{direction: [1, 0, -0.3]}",
                              "{direction: [1, 0, 0], point: [0.035, 0, 0]}")),
              HasSubstr("exclude each other"));
  EXPECT_THAT(ErrorOf(Replace(Valid(), "{direction: [1, 0, -0.3]}", "near_the_top")),
              HasSubstr("start.grasp.east: expected a contact point"));
  EXPECT_THAT(ErrorOf(Replace(Valid(), "  grasp:\n    east: [0.035, 0, 0]\n", "  grasp: {}\n")),
              HasSubstr("goal.grasp: expected a map from finger names to contacts"));
}

TEST_F(ProblemFileTest, MissingHandFileNamesTheKey) {
  const std::string msg =
      ErrorOf(Replace(Valid(), "hand: " + (kSourceDir / "configs/hands/").string(), "hand: nowhere/"));
  EXPECT_THAT(msg, HasSubstr("problem.yaml:2: hand: expected the path of an existing hand file"));
}

TEST_F(ProblemFileTest, BadToleranceAndTopLevelKeys) {
  EXPECT_THAT(ErrorOf("name: x\ncontact_tolerance: -1\n"),
              HasSubstr("problem.yaml:2: contact_tolerance: expected a positive number"));
  EXPECT_THAT(ErrorOf("- just\n- a list\n"), HasSubstr("expected a map"));
  EXPECT_THAT(ErrorOf("name: x\n"), HasSubstr("hand: missing required key 'hand'"));
  EXPECT_THAT(ErrorOf("name: x\nhands: y\n"), HasSubstr("unknown key 'hands'"));
}

TEST(SeedProblemsTest, AllThreeLoadWithFourFingerGrasps) {
  // How far each fingertip's world point moves between start and goal, as the files'
  // comments say: not at all on the sphere (up to the mesh's chord error) and the pencil;
  // north and south move 5 mm inwards on the box, which is thinner after its turn.
  const std::vector<std::pair<std::string, double>> problems = {
      {"sphere_reorientation", 2e-4}, {"box_reorientation", 5e-3 + 1e-12},
      {"pencil_inverting", 1e-12}};
  for (const auto& [name, max_tip_motion] : problems) {
    SCOPED_TRACE(name);
    const Problem problem = test::SeedProblem(name);
    EXPECT_EQ(problem.name, name);
    EXPECT_EQ(problem.start_grasp.contacts.size(), 4u);
    EXPECT_EQ(problem.goal_grasp.contacts.size(), 4u);
    EXPECT_TRUE(problem.object.is_star_shaped());
    for (const Grasp* grasp : {&problem.start_grasp, &problem.goal_grasp}) {
      for (const Contact& c : grasp->contacts) {
        EXPECT_LT(problem.object.FindClosestPoint(c.point.p_OS).distance, 1e-9);
      }
    }
    for (const Contact& c : problem.start_grasp.contacts) {
      const Contact* g = problem.goal_grasp.Find(c.finger);
      ASSERT_NE(g, nullptr);
      EXPECT_LE((problem.X_WO_start * c.point.p_OS - problem.X_WO_goal * g->point.p_OS).norm(),
                max_tip_motion);
    }
  }
}

}  // namespace
}  // namespace dexplan
