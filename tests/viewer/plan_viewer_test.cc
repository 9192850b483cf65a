// SPDX-License-Identifier: BSD-3-Clause
#include "viewer/plan_viewer.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/problem.h"
#include "core/se3.h"
#include "planning/dmp_planner.h"
#include "planning/plan.h"
#include "viewer/web_assets_internal.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

// The sphere task planned once with seed 1 (about 0.1 s), shared by the tests.
class PlanViewerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    problem_ = new Problem(test::SeedProblem("sphere_reorientation"));
    Termination termination;
    termination.time_limit = test::Scaled(60.0);
    const PlanResult result = DmpPlanner(*problem_, DmpPlannerOptions{}, 1).Solve(termination);
    ASSERT_EQ(result.status, PlannerStatus::kSolved);
    plan_ = new Plan(*result.plan);
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete problem_;
  }
  static Problem* problem_;
  static Plan* plan_;
};
Problem* PlanViewerTest::problem_ = nullptr;
Plan* PlanViewerTest::plan_ = nullptr;

int Occurrences(const std::string& text, const std::string& key) {
  int n = 0;
  for (std::size_t pos = 0; (pos = text.find(key, pos)) != std::string::npos; ++pos) ++n;
  return n;
}

double PoseGap(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return (A.translation() - B.translation()).norm() +
         RotationAngle(A.linear().transpose() * B.linear());
}

TEST_F(PlanViewerTest, FirstFrameIsTheStartAndLastTheGoal) {
  const PlanScene scene = BuildPlanScene(*problem_, *plan_);
  ASSERT_GE(scene.frames.size(), 2u);
  EXPECT_LT(PoseGap(scene.frames.front().X_WO, problem_->X_WO_start), 1e-9);
  EXPECT_LT(PoseGap(scene.frames.back().X_WO, problem_->X_WO_goal), 1e-9);
  EXPECT_LT(PoseGap(scene.frames.front().X_WO, plan_->steps.front().waypoints.front().X_WO), 1e-12);
  EXPECT_LT(PoseGap(scene.frames.back().X_WO, plan_->steps.back().waypoints.back().X_WO), 1e-12);
  EXPECT_EQ(scene.frames.front().step, 0);
  EXPECT_EQ(scene.frames.back().step, static_cast<int>(plan_->steps.size()) - 1);
  EXPECT_DOUBLE_EQ(scene.frames.front().time, 0.0);
  EXPECT_DOUBLE_EQ(scene.frames.back().time, scene.duration);
}

TEST_F(PlanViewerTest, FramesAreBoundedAndInTimeOrder) {
  ViewerOptions options;
  options.max_frames = 50;
  const PlanScene scene = BuildPlanScene(*problem_, *plan_, options);
  EXPECT_EQ(scene.frames.size(), 50u);  // the sphere plan lasts far longer than 50 frames
  for (std::size_t i = 1; i < scene.frames.size(); ++i) {
    EXPECT_GT(scene.frames[i].time, scene.frames[i - 1].time);
    EXPECT_GE(scene.frames[i].step, scene.frames[i - 1].step);
  }
  // A plan of thousands of steps still embeds at most max_frames frames.
  Plan long_plan = *plan_;
  while (long_plan.steps.size() < 3000) {
    long_plan.steps.insert(long_plan.steps.end(), plan_->steps.begin(), plan_->steps.end());
  }
  options.max_frames = 2000;
  options.max_quality_steps = 20;
  const PlanScene long_scene = BuildPlanScene(*problem_, long_plan, options);
  EXPECT_EQ(long_scene.frames.size(), 2000u);
  EXPECT_EQ(long_scene.steps.size(), long_plan.steps.size());
  int evaluated = 0;
  for (const ViewerStep& step : long_scene.steps) evaluated += step.eps_l1.has_value();
  EXPECT_EQ(evaluated, 20);
}

TEST_F(PlanViewerTest, LinksComeFromForwardKinematics) {
  const PlanScene scene = BuildPlanScene(*problem_, *plan_);
  const HandModel& hand = problem_->hand;
  // At the first frame the joints are the first waypoint's: the same FK.
  FingerData data;
  for (int f = 0; f < hand.num_fingers(); ++f) {
    UpdateFingerKinematics(hand, f, plan_->steps[0].waypoints[0].q[f], &data);
    ASSERT_EQ(scene.frames[0].X_WL[f].size(), static_cast<std::size_t>(hand.num_joints(f)));
    for (int j = 0; j < hand.num_joints(f); ++j) {
      EXPECT_LT(PoseGap(scene.frames[0].X_WL[f][j], data.X_WL[j]), 1e-12);
    }
    // The fingertip is p_LT in the last link frame.
    const Eigen::Vector3d tip = scene.frames[0].X_WL[f].back() * hand.finger(f).p_LT;
    EXPECT_LT((tip - scene.frames[0].p_WT[f]).norm(), 1e-12);
  }
}

TEST_F(PlanViewerTest, GraspingFingertipsStayOnTheirContactsDuringTransfers) {
  const PlanScene scene = BuildPlanScene(*problem_, *plan_);
  int checked = 0;
  for (const ViewerFrame& frame : scene.frames) {
    const PlanStep& step = plan_->steps[frame.step];
    for (const ViewerContact& c : frame.contacts) {
      ASSERT_TRUE(step.contacts[c.finger].has_value());
      EXPECT_LT((frame.X_WO * step.contacts[c.finger]->p_OS - c.p_WC).norm(), 1e-12);
      EXPECT_NEAR(c.n_W.norm(), 1.0, 1e-12);
      // The inward normal points towards the sphere's centre.
      EXPECT_GT(c.n_W.dot(frame.X_WO.translation() - c.p_WC), 0.0);
      if (step.type != PlanStep::Type::kTransfer) continue;
      // Linearly interpolated joints drift off the contact by a second-order amount; the
      // validator allows 0.5 mm between waypoints (docs/plan-format.md).
      EXPECT_LT((frame.p_WT[c.finger] - c.p_WC).norm(), 5e-4)
          << "frame at t = " << frame.time << ", finger " << c.finger;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST_F(PlanViewerTest, StepsListFramesAndEpsL1) {
  const PlanScene scene = BuildPlanScene(*problem_, *plan_);
  ASSERT_EQ(scene.steps.size(), plan_->steps.size());
  EXPECT_NEAR(scene.friction_half_angle, std::atan(0.8), 1e-15);
  for (std::size_t s = 0; s < scene.steps.size(); ++s) {
    const ViewerStep& step = scene.steps[s];
    EXPECT_EQ(step.type, plan_->steps[s].type);
    EXPECT_EQ(step.finger, plan_->steps[s].finger);
    if (step.type == PlanStep::Type::kRegrasp) {
      // The relocating fingertip starts on `from` and ends on `to` (the validator's 1e-5 m).
      const PlanStep& plan_step = plan_->steps[s];
      const HandModel& hand = problem_->hand;
      EXPECT_LT((FingertipPosition(hand, step.finger, plan_step.waypoints.front().q[step.finger]) -
                 step.p_W_from).norm(), 1e-5);
      EXPECT_LT((FingertipPosition(hand, step.finger, plan_step.waypoints.back().q[step.finger]) -
                 step.p_W_to).norm(), 1e-5);
      EXPECT_GT((step.p_W_to - step.p_W_from).norm(), 1e-4);
    }
    EXPECT_LE(step.time_begin, step.time_end);
    ASSERT_TRUE(step.eps_l1.has_value());
    // Every step of a valid plan holds the object in force closure.
    EXPECT_GT(*step.eps_l1, 1e-6) << "step " << s;
    if (step.first_frame < 0) continue;
    for (int i = step.first_frame; i <= step.last_frame; ++i) {
      EXPECT_EQ(scene.frames[i].step, static_cast<int>(s));
    }
  }
}

TEST_F(PlanViewerTest, JsonEmbedsTheMeshesOnce) {
  const PlanScene scene = BuildPlanScene(*problem_, *plan_);
  const std::string text = PlanSceneToJson(*problem_, scene);
  const json root = json::parse(text);
  EXPECT_EQ(root["format"], "dexplan-viewer");
  EXPECT_EQ(root["object"]["vertices"].size(), 3u * problem_->object.num_vertices());
  EXPECT_EQ(root["object"]["triangles"].size(), 3u * problem_->object.num_triangles());
  ASSERT_EQ(root["frames"].size(), scene.frames.size());
  ASSERT_EQ(root["fingers"].size(), static_cast<std::size_t>(problem_->hand.num_fingers()));
  // Meshes once: one "vertices" and one "capsules" per finger in the whole text, and each
  // frame holds only poses (7 numbers each) and contacts.
  auto count = [&](const std::string& key) { return Occurrences(text, key); };
  EXPECT_EQ(count("\"vertices\""), 1);
  EXPECT_EQ(count("\"triangles\""), 1);
  EXPECT_EQ(count("\"capsules\""), problem_->hand.num_fingers());
  const json& frame = root["frames"][0];
  EXPECT_EQ(frame["X_WO"].size(), 7u);
  for (int f = 0; f < problem_->hand.num_fingers(); ++f) {
    EXPECT_EQ(frame["links"][f].size(), 7u * problem_->hand.num_joints(f));
  }
  EXPECT_EQ(frame.size(), 6u);  // t, step, X_WO, links, tips, contacts
  // The object pose in the JSON is the first frame's, as [x, y, z, qx, qy, qz, qw].
  const Eigen::Quaterniond q(scene.frames[0].X_WO.linear());
  EXPECT_NEAR(frame["X_WO"][2].get<double>(), scene.frames[0].X_WO.translation().z(), 1e-6);
  EXPECT_NEAR(std::abs(frame["X_WO"][6].get<double>()), std::abs(q.w()), 1e-6);
}

TEST_F(PlanViewerTest, HtmlIsSelfContained) {
  const PlanScene scene = BuildPlanScene(*problem_, *plan_);
  const std::string html = PlanSceneToHtml(*problem_, scene);
  EXPECT_THAT(html, HasSubstr("<script type=\"application/json\" id=\"dexplan-scene\">"));
  EXPECT_THAT(html, HasSubstr("from 'three/core'"));
  EXPECT_EQ(html.find("from './three.core.js'"), std::string::npos);
  EXPECT_EQ(html.find("{{DEXPLAN_"), std::string::npos);
  // Every <script> element ends where the template ends it: no embedded file closes one early.
  auto count = [&](const std::string& key) { return Occurrences(html, key); };
  EXPECT_EQ(count("<script"), 6);
  EXPECT_EQ(count("</script>"), 6);
  // Nothing is fetched: no http(s) URL in a src or href attribute, no <link>.
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  // The embedded three.js is the whole pinned file.
  const std::string core = internal::EmbeddedWebFile("three.core.js");
  std::ifstream in(std::string(DEXPLAN_SOURCE_DIR) +
                   "/third_party/web/node_modules/three/build/three.core.js");
  std::stringstream file;
  file << in.rdbuf();
  EXPECT_EQ(core, file.str());
  EXPECT_THAT(html, HasSubstr(core.substr(0, 2000)));
  EXPECT_TRUE(internal::EmbeddedWebFile("no such file").empty());
}

TEST_F(PlanViewerTest, WritesAFileAndNamesAnUnwritableOne) {
  const auto dir = std::filesystem::temp_directory_path() / "dexplan_plan_viewer_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "sphere.html";
  const PlanScene scene = WritePlanHtml(*problem_, *plan_, ViewerOptions{}, file);
  EXPECT_EQ(std::filesystem::file_size(file), PlanSceneToHtml(*problem_, scene).size());
  const auto bad = dir / "no_such_dir" / "x.html";
  try {
    WritePlanHtml(*problem_, *plan_, ViewerOptions{}, bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(bad.string()));
  }
}

TEST_F(PlanViewerTest, RejectsBadOptionsAndPlans) {
  ViewerOptions options;
  options.max_frames = 1;
  EXPECT_THROW(options.Validate(), InputError);
  options = {};
  options.joint_speed = 0.0;
  try {
    options.Validate("viewer");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint_speed"));
  }
  Plan empty = *plan_;
  empty.steps.clear();
  EXPECT_THROW(BuildPlanScene(*problem_, empty), InputError);
  Plan short_joints = *plan_;
  short_joints.steps[1].waypoints[0].q[0].resize(1);
  try {
    BuildPlanScene(*problem_, short_joints);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("steps[1].waypoints[0].q"));
  }
}

}  // namespace
}  // namespace dexplan
