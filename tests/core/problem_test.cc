// SPDX-License-Identifier: BSD-3-Clause
#include "core/problem.h"

#include <fstream>
#include <functional>
#include <numbers>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/random.h"
#include "core/se3.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using ::testing::AllOf;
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

std::string Vec(const Eigen::Vector3d& v) {
  return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", v.x(), v.y(), v.z());
}

void ExpectSameGrasp(const Grasp& a, const Grasp& b, double tolerance) {
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    EXPECT_EQ(a.contacts[i].finger, b.contacts[i].finger);
    EXPECT_LE((a.contacts[i].point.p_OS - b.contacts[i].point.p_OS).norm(), tolerance) << i;
  }
}

TEST_F(ProblemFileTest, WorldFrameContactsEqualTheirObjectFrameTwins) {
  // Object-frame directions at a turned start pose, an object-frame point and direction at
  // the goal; then the same contacts in the world frame.
  const std::string object_frame =
      Replace(Replace(Valid(), "  object_pose: {xyz: [0, 0, 0.085]}\n",
                      "  object_pose: {xyz: [0.01, -0.005, 0.085], rpy_deg: [10, 20, 30]}\n"),
              "    east: [0.035, 0, 0]\n",
              "    east: [0.035, 0, 0.0001]\n    north: {direction: [0, 1, 0.3]}\n");
  const Problem a = LoadProblem(Write(object_frame));
  std::string world_frame = object_frame;
  for (const auto& [finger, u_O] : std::vector<std::pair<std::string, Eigen::Vector3d>>{
           {"east", {1, 0, -0.3}}, {"north", {0, 1, -0.3}}, {"west", {-1, 0, -0.3}}}) {
    world_frame = Replace(
        world_frame,
        fmt::format("    {}: {{direction: [{}, {}, {}]}}\n", finger, u_O.x(), u_O.y(), u_O.z()),
        fmt::format("    {}: {{direction: {}, frame: world}}\n", finger,
                    Vec(a.X_WO_start.linear() * u_O)));
  }
  world_frame = Replace(world_frame, "    east: [0.035, 0, 0.0001]\n",
                        fmt::format("    east: {{point: {}, frame: world}}\n",
                                    Vec(a.X_WO_goal * Eigen::Vector3d(0.035, 0, 0.0001))));
  world_frame = Replace(
      world_frame, "    north: {direction: [0, 1, 0.3]}\n",
      fmt::format("    north: {{frame: world, direction: {}}}\n",
                  Vec(a.X_WO_goal.linear() * Eigen::Vector3d(0, 1, 0.3))));
  const Problem b = LoadProblem(Write(world_frame));
  ExpectSameGrasp(a.start_grasp, b.start_grasp, 1e-12);
  ExpectSameGrasp(a.goal_grasp, b.goal_grasp, 1e-12);
  EXPECT_NEAR(a.goal_grasp.contacts[0].distance_to_surface,
              b.goal_grasp.contacts[0].distance_to_surface, 1e-12);
  // `frame: object` is the default.
  const Problem c = LoadProblem(Write(Replace(object_frame, "{direction: [0, 1, 0.3]}",
                                              "{direction: [0, 1, 0.3], frame: object}")));
  ExpectSameGrasp(a.goal_grasp, c.goal_grasp, 0.0);
}

TEST_F(ProblemFileTest, BadContactFrames) {
  EXPECT_THAT(ErrorOf(Replace(Valid(), "{direction: [1, 0, -0.3]}",
                              "{direction: [1, 0, -0.3], frame: palm}")),
              HasSubstr("problem.yaml:7: start.grasp.east.frame: expected one of object, world, "
                        "got 'palm'"));
  EXPECT_THAT(ErrorOf(Replace(Valid(), "{direction: [1, 0, -0.3]}", "{frame: world}")),
              HasSubstr("problem.yaml:7: start.grasp.east: expected one of the keys: point, "
                        "direction"));
  // A world point 1 cm above the goal's east contact: the message gives the closest surface
  // point in the world frame.
  EXPECT_THAT(ErrorOf(Replace(Valid(), "east: [0.035, 0, 0]",
                              "east: {point: [0.035, 0, 0.095], frame: world}")),
              AllOf(HasSubstr("problem.yaml:13: goal.grasp.east.point: expected a point on the "
                              "object surface"),
                    HasSubstr("in the world frame)")));
}

// Start and goal of the sphere task in a file of this test: the start from the lines
// `start` (after its pose, from line 6), the goal from the lines `goal`.
std::string SphereProblem(const std::string& start, const std::string& goal) {
  return fmt::format(
      "name: test\n"                                                 // 1
      "hand: {}\n"                                                   // 2
      "object: {{shape: sphere, radius: 0.035, subdivisions: 3}}\n"  // 3
      "start:\n"                                                     // 4
      "  object_pose: {{xyz: [0, 0, 0.085]}}\n"                      // 5
      "{}"
      "goal:\n"
      "{}",
      (kSourceDir / "configs/hands/four_finger_hand.yaml").string(), start, goal);
}

// About the sphere task's start: abduction 0, proximal -24.65 deg, distal 96.31 deg puts a
// fingertip 20 deg below the equator of the ball, on the side facing its base.
const std::string kJointStart =
    "  q_deg:\n"                       // 6
    "    east: [0, -24.65, 96.31]\n"   // 7
    "    north: [0, -24.65, 96.31]\n"  // 8
    "    west: [0, -24.65, 96.31]\n";  // 9
const std::string kPoseGoal = "  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [180, 0, 0]}\n";

TEST_F(ProblemFileTest, StartFromJointAnglesTouchesAtTheFingertips) {
  const Problem problem = LoadProblem(Write(SphereProblem(kJointStart, kPoseGoal)));
  const HandModel& hand = problem.hand;
  ASSERT_EQ(problem.start_q.size(), 4u);
  ASSERT_EQ(problem.start_grasp.contacts.size(), 3u);
  const int south = hand.FindFinger("south");
  EXPECT_FALSE(problem.start_q[south].has_value());
  EXPECT_EQ(problem.start_grasp.Find(south), nullptr);
  for (const char* name : {"east", "north", "west"}) {
    SCOPED_TRACE(name);
    const int f = hand.FindFinger(name);
    ASSERT_TRUE(problem.start_q[f].has_value());
    const FingerJointVector q = *problem.start_q[f];
    ASSERT_EQ(q.size(), 3);
    EXPECT_NEAR(q[0], 0.0, 0.0);
    EXPECT_NEAR(q[1], -24.65 * std::numbers::pi / 180.0, 1e-15);
    EXPECT_NEAR(q[2], 96.31 * std::numbers::pi / 180.0, 1e-15);
    // The contact is the fingertip's closest surface point, in the object frame.
    const Eigen::Vector3d p_OT = problem.X_WO_start.inverse() * FingertipPosition(hand, f, q);
    const Contact* c = problem.start_grasp.Find(f);
    ASSERT_NE(c, nullptr);
    const ClosestPoint closest = problem.object.FindClosestPoint(p_OT);
    EXPECT_EQ(c->point.p_OS, closest.point.p_OS);
    EXPECT_EQ(c->distance_to_surface, closest.distance);
    EXPECT_NEAR((p_OT - c->point.p_OS).norm(), c->distance_to_surface, 1e-15);
    EXPECT_LE(c->distance_to_surface, problem.contact_tolerance);
    // On the sphere 20 deg below the equator, to the rounding of the angles.
    EXPECT_NEAR(std::asin(-p_OT.z() / p_OT.norm()), 20.0 * std::numbers::pi / 180.0, 1e-3);
  }
  // A goal without a grasp: any grasp at the goal pose, the goal pose exact.
  EXPECT_TRUE(problem.goal_grasp.contacts.empty());
  EXPECT_TRUE(problem.goal_region.exact());
  // The same angles in radians give the same start; a start by contacts has no start_q.
  std::string radians = "  q:\n";
  for (const char* name : {"east", "north", "west"}) {
    radians += fmt::format("    {}: [0, {:.17g}, {:.17g}]\n", name,
                           -24.65 * std::numbers::pi / 180.0, 96.31 * std::numbers::pi / 180.0);
  }
  const Problem in_radians = LoadProblem(Write(SphereProblem(radians, kPoseGoal)));
  ExpectSameGrasp(problem.start_grasp, in_radians.start_grasp, 1e-15);
  EXPECT_TRUE(LoadProblem(Write(Valid())).start_q.empty());
}

TEST_F(ProblemFileTest, BadStartsFromJointAngles) {
  const std::string goal = kPoseGoal;
  // Both or neither of grasp and q.
  EXPECT_EQ(ErrorOf(SphereProblem(kJointStart + "  grasp:\n    east: {direction: [1, 0, 0]}\n",
                                  goal)),
            (dir_ / "problem.yaml").string() +
                ":10: start.grasp: expected the start's contacts (grasp) or its joint angles "
                "(q or q_deg), got both q_deg and grasp");
  EXPECT_THAT(ErrorOf(SphereProblem("  grasp:\n    east: {direction: [1, 0, 0]}\n" + kJointStart,
                                    goal)),
              HasSubstr(":8: start.q_deg: expected the start's contacts (grasp) or its joint "
                        "angles (q or q_deg), got both grasp and q_deg"));
  EXPECT_THAT(ErrorOf(SphereProblem(kJointStart + "  q:\n    east: [0, 0, 0]\n", goal)),
              HasSubstr(":10: start.q: expected the start's contacts (grasp) or its joint "
                        "angles (q or q_deg), got both q_deg and q"));
  EXPECT_THAT(ErrorOf(SphereProblem("", goal)),
              HasSubstr(":4: start: expected the start's contacts (grasp) or its joint angles "
                        "(q or q_deg), got neither"));
  // The wrong number of angles, or not a list.
  EXPECT_THAT(ErrorOf(SphereProblem(Replace(kJointStart, "north: [0, -24.65, 96.31]",
                                            "north: [-24.65, 96.31]"),
                                    goal)),
              HasSubstr(":8: start.q_deg.north: expected 3 joint angles in deg for finger north "
                        "(abduction, proximal, distal), got 2"));
  EXPECT_THAT(ErrorOf(SphereProblem(Replace(kJointStart, "north: [0, -24.65, 96.31]",
                                            "north: 12"),
                                    goal)),
              HasSubstr(":8: start.q_deg.north: expected 3 joint angles in deg for finger north "
                        "(abduction, proximal, distal), got '12'"));
  // An angle outside its joint's limits, in the unit it was given in.
  EXPECT_THAT(ErrorOf(SphereProblem(Replace(kJointStart, "north: [0, -24.65, 96.31]",
                                            "north: [0, -24.65, 140]"),
                                    goal)),
              HasSubstr(":8: start.q_deg.north[2]: expected finger north's joint distal within "
                        "its limits [0, 135] deg, got '140'"));
  EXPECT_THAT(ErrorOf(SphereProblem("  q:\n    west: [0.6, 0, 1]\n", goal)),
              HasSubstr(":7: start.q.west[0]: expected finger west's joint abduction within its "
                        "limits [-0.523599, 0.523599] rad, got '0.6'"));
  // The limits themselves are inside (a wide contact_tolerance lets these tips touch).
  EXPECT_NO_THROW(LoadProblem(Write(Replace(
      SphereProblem(Replace(kJointStart, "east: [0, -24.65, 96.31]", "east: [-30, -45, 135]"),
                    goal),
      "name: test\n", "name: test\ncontact_tolerance: 0.2\n"))));
  // A fingertip off the surface names the finger and its distance.
  const std::string off = ErrorOf(SphereProblem(
      Replace(kJointStart, "north: [0, -24.65, 96.31]", "north: [0, -10, 96.31]"), goal));
  EXPECT_THAT(off, HasSubstr(":8: start.q_deg.north: expected finger north's fingertip on the "
                             "object surface (within contact_tolerance = 0.0005 m), got it "));
  EXPECT_THAT(off, HasSubstr(" m away (fingertip ["));
  // Unknown or no fingers.
  EXPECT_THAT(ErrorOf(SphereProblem(Replace(kJointStart, "west:", "thumb:"), goal)),
              HasSubstr(":9: start.q_deg.thumb: unknown finger 'thumb' (the hand's fingers: "
                        "east, north, west, south)"));
  EXPECT_THAT(ErrorOf(SphereProblem("  q: {}\n", goal)),
              HasSubstr(":6: start.q: expected a map from finger names to joint angles"));
  // A region belongs to the goal only.
  EXPECT_THAT(ErrorOf(SphereProblem(kJointStart + "  region: {position: 0.01}\n", goal)),
              HasSubstr(":10: start.region: unknown key 'region' (allowed here: object_pose, "
                        "grasp, q, q_deg)"));
}

TEST_F(ProblemFileTest, GoalRegions) {
  const std::string start = "  grasp:\n    east: {direction: [1, 0, -0.3]}\n";
  const Problem problem = LoadProblem(Write(SphereProblem(
      start, kPoseGoal + "  region: {position: 0.004, orientation_deg: 10, free_axis: [0, "
                         "0.6000000001, 0.8]}\n")));
  EXPECT_EQ(problem.goal_region.position_tolerance, 0.004);
  EXPECT_NEAR(problem.goal_region.orientation_tolerance, 10.0 * std::numbers::pi / 180.0,
              1e-16);
  EXPECT_NEAR(problem.goal_region.free_axis.norm(), 1.0, 1e-15);
  EXPECT_TRUE(problem.goal_region.free_axis.isApprox(Eigen::Vector3d(0, 0.6, 0.8), 1e-9));
  EXPECT_TRUE(problem.goal_grasp.contacts.empty());
  // Each key is optional; an empty region is exact.
  EXPECT_TRUE(LoadProblem(Write(SphereProblem(start, kPoseGoal + "  region: {}\n")))
                  .goal_region.exact());
  const GoalRegion axis_only =
      LoadProblem(Write(SphereProblem(start, kPoseGoal + "  region: {free_axis: [0, 0, 1]}\n")))
          .goal_region;
  EXPECT_EQ(axis_only.position_tolerance, 0.0);
  EXPECT_EQ(axis_only.orientation_tolerance, 0.0);
  EXPECT_EQ(axis_only.free_axis, Eigen::Vector3d::UnitZ());
}

TEST_F(ProblemFileTest, BadGoalRegions) {
  const std::string start = "  grasp:\n    east: {direction: [1, 0, -0.3]}\n";
  auto error = [&](const std::string& region) {
    return ErrorOf(SphereProblem(start, kPoseGoal + "  region: " + region + "\n"));
  };
  EXPECT_THAT(error("{position: 0}"),
              HasSubstr(":10: goal.region.position: expected a positive number (m), got '0'"));
  EXPECT_THAT(error("{position: -0.01}"),
              HasSubstr("goal.region.position: expected a positive number (m), got '-0.01'"));
  EXPECT_THAT(error("{orientation_deg: 0}"),
              HasSubstr(":10: goal.region.orientation_deg: expected a number in (0, 180] (deg), "
                        "got '0'"));
  EXPECT_THAT(error("{orientation_deg: 181}"),
              HasSubstr("goal.region.orientation_deg: expected a number in (0, 180] (deg), got "
                        "'181'"));
  EXPECT_THAT(error("{free_axis: [0, 0, 2]}"),
              HasSubstr(":10: goal.region.free_axis: expected a unit vector (norm 1 to within "
                        "1e-6), got norm 2"));
  EXPECT_THAT(error("{free_axis: [0, 0, 0]}"), HasSubstr("got norm 0"));
  EXPECT_THAT(error("{free_axis: [0, 1]}"),
              HasSubstr("goal.region.free_axis: expected a list of 3 finite numbers"));
  EXPECT_THAT(error("{position: .nan}"), HasSubstr("expected a finite number, got '.nan'"));
  EXPECT_THAT(error("{angle: 3}"),
              HasSubstr(":10: goal.region.angle: unknown key 'angle' (allowed here: position, "
                        "orientation_deg, free_axis)"));
  EXPECT_THAT(error("0.01"), HasSubstr("goal.region: expected a map"));
  EXPECT_THAT(ErrorOf(SphereProblem(start, kPoseGoal + "  q: {east: [0, 0, 0]}\n")),
              HasSubstr("goal.q: unknown key 'q' (allowed here: object_pose, grasp, region)"));
}

TEST_F(ProblemFileTest, AGoalRegionHoldingTheStartIsNothingToPlan) {
  const std::string start = "  grasp:\n    east: {direction: [1, 0, -0.3]}\n";
  const std::string near_start = "  object_pose: {xyz: [0, 0, 0.09], rpy_deg: [5, 0, 0]}\n";
  // Without a goal grasp the start is a goal once its pose is in the region.
  const std::string region = "  region: {position: 0.01, orientation_deg: 10}\n";
  EXPECT_THAT(ErrorOf(SphereProblem(start, near_start + region)),
              HasSubstr(":8: goal: expected a goal region without the start's object pose (with "
                        "no goal.grasp, any grasp there is a goal), got the start itself: "
                        "nothing to plan"));
  EXPECT_THAT(ErrorOf(SphereProblem(start, "  object_pose: {xyz: [0, 0, 0.085]}\n")),
              HasSubstr("got the start itself: nothing to plan"));
  // Just outside the region, in position or in orientation: something to plan.
  EXPECT_NO_THROW(LoadProblem(Write(SphereProblem(
      start, near_start + "  region: {position: 0.0049, orientation_deg: 10}\n"))));
  EXPECT_NO_THROW(LoadProblem(Write(SphereProblem(
      start, near_start + "  region: {position: 0.01, orientation_deg: 4.9}\n"))));
  // A free axis takes the turn about it out: x here.
  EXPECT_THAT(ErrorOf(SphereProblem(
                  start, near_start + "  region: {position: 0.01, free_axis: [1, 0, 0]}\n")),
              HasSubstr("got the start itself: nothing to plan"));
  // With the start's grasp as the goal grasp, the same; with another grasp, a regrasp to plan.
  const std::string with_grasp = near_start + region + "  grasp:\n";
  EXPECT_THAT(ErrorOf(SphereProblem(start, with_grasp + "    east: {direction: [1, 0, -0.3]}\n")),
              HasSubstr(":8: goal: expected a goal that differs from the start (a goal region "
                        "without the start's object pose, or another grasp), got the start "
                        "itself: nothing to plan"));
  EXPECT_NO_THROW(LoadProblem(
      Write(SphereProblem(start, with_grasp + "    east: {direction: [1, 0, -0.2]}\n"))));
}

// The smallest rotation angle from R to the goal orientations R_goal Rot(a, theta), by
// search over theta: a grid, then a ternary search around its best point.
double SmallestAngleOverTwists(const Eigen::Matrix3d& R_goal, const Eigen::Vector3d& a,
                               const Eigen::Matrix3d& R) {
  auto angle = [&](double theta) {
    return RotationAngle((R_goal * Eigen::AngleAxisd(theta, a).toRotationMatrix()).transpose() *
                         R);
  };
  constexpr int kGrid = 3600;
  double best = 0.0;
  for (int i = 1; i < kGrid; ++i) {
    const double theta = 2.0 * std::numbers::pi * i / kGrid;
    if (angle(theta) < angle(best)) best = theta;
  }
  return test::MinimumOfUnimodal(angle, best - 2.0 * std::numbers::pi / kGrid,
                                 best + 2.0 * std::numbers::pi / kGrid);
}

TEST(GoalOrientationErrorTest, IsTheSmallestAngleOverTurnsAboutTheFreeAxis) {
  RandomGenerator rng(11);
  GoalRegion region;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix3d R_goal = RandomRotation(&rng);
    // Random orientations, and some near the goal's twists (small errors).
    const Eigen::Vector3d a = rng.UnitVector();
    region.free_axis = a;
    Eigen::Matrix3d R = RandomRotation(&rng);
    if (trial % 2 == 1) {
      R = R_goal * Eigen::AngleAxisd(rng.Uniform(-3, 3), a).toRotationMatrix() *
          Eigen::AngleAxisd(rng.Uniform(0, 0.2), rng.UnitVector()).toRotationMatrix();
    }
    const double error = GoalOrientationError(region, R_goal, R);
    EXPECT_NEAR(error, SmallestAngleOverTwists(R_goal, a, R), 1e-7) << trial;
    // The axis' length plays no part.
    region.free_axis = 3.0 * a;
    EXPECT_NEAR(GoalOrientationError(region, R_goal, R), error, 1e-12);
    // Any turn about the axis is a goal orientation.
    EXPECT_NEAR(GoalOrientationError(region, R_goal,
                                     R_goal * Eigen::AngleAxisd(rng.Uniform(-3, 3), a)
                                                  .toRotationMatrix()),
                0.0, 1e-7);
  }
}

TEST(GoalOrientationErrorTest, WithoutAFreeAxisIsTheRotationAngle) {
  RandomGenerator rng(12);
  const GoalRegion region;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Matrix3d R_goal = RandomRotation(&rng);
    const double angle = rng.Uniform(0, std::numbers::pi);
    const Eigen::Matrix3d R =
        R_goal * Eigen::AngleAxisd(angle, rng.UnitVector()).toRotationMatrix();
    EXPECT_NEAR(GoalOrientationError(region, R_goal, R), angle, 1e-9);
    EXPECT_NEAR(GoalOrientationError(region, R_goal, R_goal), 0.0, 1e-12);
  }
  // The tolerances play no part.
  GoalRegion wide;
  wide.orientation_tolerance = 1.0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(GoalOrientationError(wide, Eigen::Matrix3d::Identity(), R), 0.5, 1e-15);
}

TEST(InGoalRegionTest, ToleratesExactlyTheRegion) {
  Problem problem;
  problem.X_WO_goal = MakePose(Eigen::Vector3d(0, 0, 0.085), Eigen::Vector3d(0.1, 0.2, 0.3));
  const Eigen::Isometry3d& X_goal = problem.X_WO_goal;
  auto moved = [&](const Eigen::Vector3d& dp, double angle, const Eigen::Vector3d& axis_O) {
    Eigen::Isometry3d X = X_goal;
    X.translation() += dp;
    X.linear() = X.linear() * Eigen::AngleAxisd(angle, axis_O).toRotationMatrix();
    return X;
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  // Exact: the goal pose to 1e-9 m and 1e-9 rad.
  EXPECT_TRUE(InGoalRegion(problem, X_goal));
  EXPECT_TRUE(InGoalRegion(problem, moved(Eigen::Vector3d(0.9e-9, 0, 0), 0.9e-9, x)));
  EXPECT_FALSE(InGoalRegion(problem, moved(Eigen::Vector3d(1.1e-9, 0, 0), 0, x)));
  EXPECT_FALSE(InGoalRegion(problem, moved(Eigen::Vector3d::Zero(), 1.1e-9, x)));
  // Tolerances: inside up to the boundary, outside past it.
  problem.goal_region.position_tolerance = 0.01;
  problem.goal_region.orientation_tolerance = 0.2;
  const Eigen::Vector3d diagonal = Eigen::Vector3d(1, -2, 2) / 3.0;
  EXPECT_TRUE(InGoalRegion(problem, moved(0.01 * diagonal, 0.2, x)));
  EXPECT_FALSE(InGoalRegion(problem, moved(0.010001 * diagonal, 0.0, x)));
  EXPECT_FALSE(InGoalRegion(problem, moved(Eigen::Vector3d::Zero(), 0.200001, x)));
  // A free axis (object frame): any turn about it, plus the orientation tolerance about others.
  EXPECT_FALSE(InGoalRegion(problem, moved(Eigen::Vector3d::Zero(), 2.0, z)));
  problem.goal_region.free_axis = z;
  EXPECT_TRUE(InGoalRegion(problem, moved(Eigen::Vector3d::Zero(), 2.0, z)));
  Eigen::Isometry3d X = moved(Eigen::Vector3d::Zero(), 2.0, z);
  X.linear() = X.linear() * Eigen::AngleAxisd(0.19, x).toRotationMatrix();
  EXPECT_TRUE(InGoalRegion(problem, X));
  X.linear() = X.linear() * Eigen::AngleAxisd(0.02, x).toRotationMatrix();
  EXPECT_FALSE(InGoalRegion(problem, X));
}

TEST(ProblemDataTest, JointStartAndWorldGoalGiveTheSphereTask) {
  // tests/data/problems/sphere_joint_start_world_goal.yaml: the sphere task's start as the
  // joint angles of its IK solution, its goal contacts in the world frame.
  const Problem seed = test::SeedProblem("sphere_reorientation");
  const Problem problem =
      LoadProblem(kSourceDir / "tests/data/problems/sphere_joint_start_world_goal.yaml");
  EXPECT_TRUE(problem.X_WO_start.isApprox(seed.X_WO_start, 1e-15));
  EXPECT_TRUE(problem.X_WO_goal.isApprox(seed.X_WO_goal, 1e-15));
  ASSERT_EQ(problem.start_q.size(), 4u);
  for (const auto& q : problem.start_q) EXPECT_TRUE(q.has_value());
  // The seed's start contacts are radial points on the mesh; the file's joint angles put the
  // fingertips on the same points of the analytic sphere, 0.15 mm or less outside the mesh
  // there, whose closest mesh points are as close to the seed's contacts.
  ExpectSameGrasp(problem.start_grasp, seed.start_grasp, 2e-4);
  for (const Contact& c : problem.start_grasp.contacts) {
    EXPECT_LE(c.distance_to_surface, 2e-4);
  }
  // World points on the analytic sphere snap to within as much of the seed's radial goal
  // contacts; world directions give exactly the seed's contacts.
  ExpectSameGrasp(problem.goal_grasp, seed.goal_grasp, 2e-4);
  for (const char* name : {"north", "south"}) {
    const int f = problem.hand.FindFinger(name);
    EXPECT_LE((problem.goal_grasp.Find(f)->point.p_OS - seed.goal_grasp.Find(f)->point.p_OS)
                  .norm(),
              1e-12)
        << name;
  }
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
