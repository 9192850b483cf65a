// SPDX-License-Identifier: BSD-3-Clause
// `dexplan inspect PROBLEM.yaml [--check]`: a summary of a problem that a user can check by
// eye, and with --check every validity check of its start and goal.
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/cli.h"
#include "apps/commands.h"
#include "core/problem.h"
#include "core/se3.h"
#include "planning/configuration.h"
#include "planning/problem_checks.h"
#include "planning/validity.h"

namespace dexplan::cli {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string Vec(const Eigen::Vector3d& v) {
  // +0.0 avoids printing "-0" for tiny negative values.
  auto clean = [](double x) { return std::abs(x) < 5e-13 ? 0.0 : x; };
  return fmt::format("[{:.4g}, {:.4g}, {:.4g}]", clean(v.x()), clean(v.y()), clean(v.z()));
}

std::string Pose(const Eigen::Isometry3d& X) {
  return fmt::format("xyz {} m, rpy {} deg", Vec(X.translation()),
                     Vec(RpyFromRotation(X.linear()) * kRadToDeg));
}

void PrintHand(const HandModel& hand, std::ostream& out) {
  out << fmt::format("hand      {}: {} fingers, {} joints\n", hand.name(), hand.num_fingers(),
                     hand.total_joints());
  out << fmt::format("  palm frame    {}\n", Pose(hand.X_WH()));
  const PalmModel& palm = hand.palm();
  if (palm.size.minCoeff() > 0.0) {
    out << fmt::format("  palm box      size {} m, centre {} m (palm frame)\n", Vec(palm.size),
                       Vec(palm.X_HBox.translation()));
  } else {
    out << "  palm box      none\n";
  }
  for (const FingerModel& finger : hand.fingers()) {
    const int coupled = finger.num_links() - finger.num_joints();
    out << fmt::format("  finger {}: {} joints{}, base {} (palm frame)\n", finger.name,
                       finger.num_links(),
                       coupled > 0 ? fmt::format(" ({} coupled: {} in the joint vector)", coupled,
                                                 finger.num_joints())
                                   : "",
                       Pose(finger.X_HB));
    out << fmt::format("    {:<3} {:<16} {:<22} {:<22} {}\n", "#", "joint", "axis",
                       "limits (deg)", "link length (m)");
    for (int k = 0; k < finger.num_links(); ++k) {
      const JointModel& joint = finger.joints[k];
      const double link_length = k + 1 < finger.num_links()
                                     ? finger.joints[k + 1].X_PJ.translation().norm()
                                     : finger.p_LT.norm();
      out << fmt::format("    {:<3} {:<16} {:<22} {:<22} {:.4g}{}\n", k, joint.name,
                         Vec(joint.axis_J),
                         fmt::format("[{:.1f}, {:.1f}]", joint.lower * kRadToDeg,
                                     joint.upper * kRadToDeg),
                         link_length,
                         joint.coupled()
                             ? fmt::format("  = {:g} x {} + {:g} deg", joint.mimic_multiplier,
                                           finger.joints[joint.mimic].name,
                                           joint.mimic_offset * kRadToDeg)
                             : "");
    }
    if (finger.tip_radius > 0.0) {
      out << fmt::format("    fingertip sphere of radius {:.4g} m centred at {} in the last link "
                         "frame, tip length {:.4g} m, {} collision capsules (the last is the "
                         "fingertip sphere)\n",
                         finger.tip_radius, Vec(finger.p_LT), finger.tip_length,
                         finger.capsules.size());
    } else {
      out << fmt::format("    fingertip {} in the last link frame, tip length {:.4g} m, "
                         "{} collision capsules\n",
                         Vec(finger.p_LT), finger.tip_length, finger.capsules.size());
    }
  }
}

void PrintObject(const ObjectModel& object, std::ostream& out) {
  out << fmt::format("object    {}: {} triangles, {} vertices\n", object.name(),
                     object.num_triangles(), object.num_vertices());
  out << fmt::format("  extent        {} m (bounding box {} to {})\n",
                     Vec(object.bbox_max() - object.bbox_min()), Vec(object.bbox_min()),
                     Vec(object.bbox_max()));
  out << fmt::format("  area, volume  {:.6g} m^2, {:.6g} m^3\n", object.surface_area(),
                     object.volume());
  out << fmt::format("  reference     {} m (torques and radial directions are about it)\n",
                     Vec(object.reference_point()));
  out << fmt::format("  star-shaped   {} (margin {:.4g} m)\n",
                     object.is_star_shaped() ? "yes" : "no", object.star_margin());
  out << fmt::format("  torque scale  rho = {:.6g} m\n", object.rho());
}

void PrintFreeFingers(const HandModel& hand, const Grasp& grasp, std::ostream& out) {
  if (static_cast<int>(grasp.contacts.size()) == hand.num_fingers()) return;
  std::string free;
  for (int f = 0; f < hand.num_fingers(); ++f) {
    if (grasp.Find(f) == nullptr) free += (free.empty() ? "" : ", ") + hand.finger(f).name;
  }
  out << fmt::format("  free fingers: {}\n", free);
}

// The object pose and every contact, in the object and the world frame.
void PrintState(const char* label, const Problem& problem, const Eigen::Isometry3d& X_WO,
                const Grasp& grasp, std::ostream& out) {
  out << fmt::format("{:<9} object pose {}\n", label, Pose(X_WO));
  out << fmt::format("  {:<8} {:<30} {:<10} {:<28} {}\n", "finger", "contact (object frame, m)",
                     "off (m)", "normal (object frame)", "contact (world, m)");
  for (const Contact& c : grasp.contacts) {
    out << fmt::format("  {:<8} {:<30} {:<10.2g} {:<28} {}\n",
                       problem.hand.finger(c.finger).name, Vec(c.point.p_OS),
                       c.distance_to_surface < 1e-12 ? 0.0 : c.distance_to_surface,
                       Vec(c.point.n_O), Vec(X_WO * c.point.p_OS));
  }
  PrintFreeFingers(problem.hand, grasp, out);
}

void PrintStart(const Problem& problem, std::ostream& out) {
  PrintState("start", problem, problem.X_WO_start, problem.start_grasp, out);
  if (problem.start_q.empty()) return;
  // A start given by joint angles: its contacts are the fingertips' closest surface points.
  std::string joints;
  for (int f = 0; f < problem.hand.num_fingers(); ++f) {
    if (!problem.start_q[f]) continue;
    const FingerJointVector& q = *problem.start_q[f];
    std::string angles;
    for (int k = 0; k < q.size(); ++k) {
      angles += fmt::format("{}{:.2f}", k == 0 ? "" : ", ", q[k] * kRadToDeg);
    }
    joints += fmt::format("{}{} [{}]", joints.empty() ? "" : ", ", problem.hand.finger(f).name,
                          angles);
  }
  out << fmt::format("  joints (deg)  {} (contacts: the fingertips' closest surface points)\n",
                     joints);
}

void PrintGoal(const Problem& problem, std::ostream& out) {
  if (problem.goal_grasp.contacts.empty()) {
    out << fmt::format("{:<9} object pose {}\n", "goal", Pose(problem.X_WO_goal));
    out << "  grasp         any (none given): every valid grasp at a goal pose is a goal\n";
  } else {
    PrintState("goal", problem, problem.X_WO_goal, problem.goal_grasp, out);
  }
  const GoalRegion& region = problem.goal_region;
  if (region.exact()) {
    out << "  region        exact: the goal pose alone\n";
    return;
  }
  out << fmt::format("  region        position {:g} m, orientation {:g} deg, free axis {}\n",
                     region.position_tolerance, region.orientation_tolerance * kRadToDeg,
                     region.has_free_axis() ? Vec(region.free_axis) + " (object frame)"
                                            : std::string("none"));
}

// Runs every check on one of the problem's configurations and prints them; returns the
// number of failures (a grasp without every finger counts as one, as the planners need all).
int PrintChecks(const char* label, const Problem& problem, ManipulationConfiguration config,
                ValidityChecker* checker, std::ostream& out) {
  const HandModel& hand = problem.hand;
  const ConfigurationCheckReport report = CheckAll(checker, &config);
  std::vector<std::string> failures;
  if (config.num_grasping() != hand.num_fingers()) {
    failures.push_back(fmt::format("grasp: {} of the {} fingers grasp (the planners explore "
                                   "GS_n: every finger must grasp)",
                                   config.num_grasping(), hand.num_fingers()));
  }
  for (const ValidityReport& failure : report.failures) failures.push_back(failure.Describe(hand));
  if (!report.release.any()) failures.push_back("release: " + report.release.Describe(hand));

  out << fmt::format("check     {}: {}\n", label,
                     failures.empty() ? std::string("PASSED")
                                      : fmt::format("FAILED ({} failures)", failures.size()));
  std::string reach;
  for (int f = 0; f < hand.num_fingers(); ++f) {
    reach += fmt::format("{}{} {}", reach.empty() ? "" : ", ", hand.finger(f).name,
                         config.grasping(f) ? fmt::format("{:.3f} mm", report.reach[f] * 1e3)
                                            : std::string("free"));
  }
  out << fmt::format("  reach          {} (fingertip to contact after IK)\n", reach);
  out << fmt::format("  force closure  {} (d* = {:.4g})\n", report.force_closure ? "yes" : "no",
                     report.d_star);
  out << fmt::format("  releasable     {}\n", report.release.Describe(hand));
  int collisions = 0;
  for (const ValidityReport& failure : report.failures) {
    collisions += failure.failure == ValidityFailure::kCollision ? 1 : 0;
  }
  out << fmt::format("  collisions     {}\n", collisions == 0 ? std::string("none")
                                                            : fmt::format("{} pairs", collisions));
  for (const std::string& failure : failures) out << "  FAIL  " << failure << "\n";
  return static_cast<int>(failures.size());
}

}  // namespace

void AddInspectCommand(CLI::App* app, std::ostream& out) {
  CLI::App* cmd = app->add_subcommand(
      "inspect",
      "Load a problem and print a summary: hand, object, start and goal; with --check, "
      "also every validity check of the start and goal.");
  auto path = std::make_shared<std::string>();
  cmd->add_option("problem", *path, "Problem YAML file (docs/problem-format.md)")->required();
  auto check = std::make_shared<bool>(false);
  cmd->add_flag("--check", *check,
                "Also run every validity check on the start and the goal (reach, limits, "
                "approach, force closure, releasable fingers, collisions) and list every "
                "failure. Exit 0 if both pass, 1 if a check fails, 2 on bad input.");
  cmd->callback([path, check, &out] {
    const Problem problem = LoadProblem(*path);
    out << fmt::format("problem   {} ({})\n", problem.name, problem.source.string());
    PrintHand(problem.hand, out);
    PrintObject(problem.object, out);
    out << fmt::format("contacts  tolerance {:g} m to the surface\n",
                       problem.contact_tolerance);
    PrintStart(problem, out);
    PrintGoal(problem, out);
    if (!*check) return;
    ValidityChecker checker(problem.hand, problem.object);
    const int start_failures =
        PrintChecks("start", problem, MakeStartConfiguration(problem), &checker, out);
    int goal_failures = 0;
    if (problem.goal_grasp.contacts.empty()) {
      out << "check     goal: any grasp (none given): no contacts to check; the planner "
             "samples valid grasps at the goal pose\n";
    } else {
      goal_failures = PrintChecks("goal", problem, MakeGoalConfiguration(problem), &checker, out);
    }
    if (start_failures + goal_failures == 0) {
      out << "result    PASSED\n";
      return;
    }
    out << fmt::format("result    FAILED: {} start and {} goal failures\n", start_failures,
                       goal_failures);
    throw CommandFailure(fmt::format("{}: the start or goal fails its checks ({} start and {} "
                                     "goal failures)",
                                     *path, start_failures, goal_failures));
  });
}

}  // namespace dexplan::cli
