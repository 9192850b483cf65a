// SPDX-License-Identifier: BSD-3-Clause
#include "core/problem.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

#include <fmt/format.h>

#include "core/config_node.h"
#include "core/errors.h"
#include "core/hand_loader.h"
#include "core/se3.h"

namespace dexplan {

const Contact* Grasp::Find(int finger) const {
  for (const Contact& c : contacts) {
    if (c.finger == finger) return &c;
  }
  return nullptr;
}

std::vector<int> Grasp::Fingers() const {
  std::vector<int> out;
  out.reserve(contacts.size());
  for (const Contact& c : contacts) out.push_back(c.finger);
  return out;
}

double GoalOrientationError(const GoalRegion& region, const Eigen::Matrix3d& R_goal,
                            const Eigen::Matrix3d& R) {
  const Eigen::Matrix3d R_rel = R_goal.transpose() * R;
  if (!region.has_free_axis()) return RotationAngle(R_rel);
  // The twist about a moves no vector's angle to a, and a rotation by alpha turns a by at
  // most alpha: the smallest angle over the twists is that of the swing, a to R_rel a.
  // atan2 is accurate near 0 and pi, and independent of |a|.
  const Eigen::Vector3d& a = region.free_axis;
  const Eigen::Vector3d b = R_rel * a;
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

bool InGoalRegion(const Problem& problem, const Eigen::Isometry3d& X_WO) {
  constexpr double kSlack = 1e-9;  // m and rad: rounding, and what "exact" means
  const GoalRegion& region = problem.goal_region;
  if ((X_WO.translation() - problem.X_WO_goal.translation()).norm() >
      region.position_tolerance + kSlack) {
    return false;
  }
  return GoalOrientationError(region, problem.X_WO_goal.linear(), X_WO.linear()) <=
         region.orientation_tolerance + kSlack;
}

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// `[x, y, z]` for messages, 6 digits, rounding errors (below 1e-12 m) shown as 0.
std::string Vec(const Eigen::Vector3d& v) {
  auto clean = [](double x) { return std::abs(x) < 1e-12 ? 0.0 : x; };
  return fmt::format("[{:.6g}, {:.6g}, {:.6g}]", clean(v.x()), clean(v.y()), clean(v.z()));
}

std::string FingerNames(const HandModel& hand) {
  std::string names;
  for (const FingerModel& f : hand.fingers()) names += (names.empty() ? "" : ", ") + f.name;
  return names;
}

// The index of the finger a map key names; `node` is that key's value, for the message.
int FindFinger(const HandModel& hand, const std::string& name, const ConfigNode& node) {
  const int finger = hand.FindFinger(name);
  if (finger < 0) {
    throw InputError(fmt::format("{}: unknown finger '{}' (the hand's fingers: {})",
                                 node.Where(), name, FingerNames(hand)));
  }
  return finger;
}

void SortByFinger(Grasp* grasp) {
  std::sort(grasp->contacts.begin(), grasp->contacts.end(),
            [](const Contact& a, const Contact& b) { return a.finger < b.finger; });
}

// A contact's `frame`: true for `world`, false for `object` (the default).
bool ReadIsWorldFrame(const ConfigNode& node) {
  const std::string frame = node.AsString();
  if (frame == "world") return true;
  if (frame != "object") node.Fail("one of object, world");
  return false;
}

// A contact is either `[x, y, z]` / `{point: [x, y, z]}` (a point, snapped to the closest
// surface point if within tolerance) or `{direction: [x, y, z]}` (the radial ray cast from
// the reference point; star-shaped objects only), in the object frame or, with `frame:
// world`, in the world frame, taken to the object frame with the state's pose X_WO.
Contact ReadContact(const ConfigNode& node, int finger, const ObjectModel& object,
                    const Eigen::Isometry3d& X_WO, double tolerance) {
  Contact contact;
  contact.finger = finger;
  std::optional<ConfigNode> point_node;
  bool world = false;
  if (node.IsSequence()) {
    point_node = node;
  } else if (node.IsMap()) {
    node.ExpectKeys({"point", "direction", "frame"});
    if (const auto frame = node.Find("frame")) world = ReadIsWorldFrame(*frame);
    const std::string kind = node.ExpectOneOf({"point", "direction"});
    if (kind == "point") {
      point_node = node.Child("point");
    } else {
      const ConfigNode direction = node.Child("direction");
      const Eigen::Vector3d u = direction.AsVector3();
      if (u.norm() < 1e-12) direction.Fail("a nonzero direction");
      if (!object.is_star_shaped()) {
        direction.Fail(
            "a point (a direction needs a star-shaped object, and this one is not)");
      }
      const std::optional<SurfacePoint> hit =
          object.RadialRayCast(world ? Eigen::Vector3d(X_WO.linear().transpose() * u) : u);
      if (!hit) direction.Fail("a direction whose ray from the reference point hits the mesh");
      contact.point = *hit;
      contact.distance_to_surface = 0.0;
      return contact;
    }
  } else {
    node.Fail(
        "a contact point [x, y, z], {point: [x, y, z]} or {direction: [x, y, z]}, each "
        "optionally with frame: object or world");
  }
  const Eigen::Vector3d p_given = point_node->AsVector3();
  const Eigen::Vector3d p_OC = world ? Eigen::Vector3d(X_WO.inverse() * p_given) : p_given;
  const ClosestPoint closest = object.FindClosestPoint(p_OC);
  if (closest.distance > tolerance) {
    // The closest surface point in the frame the point was given in.
    const Eigen::Vector3d p_S = world ? Eigen::Vector3d(X_WO * closest.point.p_OS)
                                      : closest.point.p_OS;
    throw InputError(fmt::format(
        "{}: expected a point on the object surface (within contact_tolerance = {:g} m), "
        "got one {:.3g} m away (closest surface point {}{})",
        point_node->Where(), tolerance, closest.distance, Vec(p_S),
        world ? " in the world frame" : ""));
  }
  contact.point = closest.point;
  contact.distance_to_surface = closest.distance;
  return contact;
}

Grasp ReadGrasp(const ConfigNode& node, const HandModel& hand, const ObjectModel& object,
                const Eigen::Isometry3d& X_WO, double tolerance) {
  Grasp grasp;
  const auto entries = node.Entries();
  if (entries.empty()) node.Fail("a map from finger names to contacts, with at least one finger");
  for (const auto& [finger_name, contact_node] : entries) {
    const int finger = FindFinger(hand, finger_name, contact_node);
    grasp.contacts.push_back(ReadContact(contact_node, finger, object, X_WO, tolerance));
  }
  SortByFinger(&grasp);
  return grasp;
}

// One finger's joint angles of `start.q` (rad) or `start.q_deg` (`unit` = degrees in rad):
// as many as the finger has joints, each within its limits.
FingerJointVector ReadFingerJoints(const ConfigNode& node, const FingerModel& finger,
                                   double unit, const char* unit_name) {
  const int n = finger.num_joints();
  std::string joint_names;
  for (int k : finger.coordinate_joints) {
    joint_names += (joint_names.empty() ? "" : ", ") + finger.joints[k].name;
  }
  const std::string expected = fmt::format("{} joint angles in {} for finger {} ({})", n,
                                           unit_name, finger.name, joint_names);
  if (!node.IsSequence()) node.Fail(expected);
  const std::vector<ConfigNode> elements = node.Elements();
  if (static_cast<int>(elements.size()) != n) {
    throw InputError(fmt::format("{}: expected {}, got {}", node.Where(), expected,
                                 elements.size()));
  }
  constexpr double kLimitSlack = 1e-9;  // rad: a limit written in degrees, rounded
  FingerJointVector q(n);
  for (int k = 0; k < n; ++k) {
    const JointModel& joint = finger.joints[finger.coordinate_joints[k]];
    const double lower = finger.coordinate_lower[k], upper = finger.coordinate_upper[k];
    q[k] = elements[k].AsDouble() * unit;
    if (q[k] < lower - kLimitSlack || q[k] > upper + kLimitSlack) {
      elements[k].Fail(fmt::format("finger {}'s joint {} within its limits [{:g}, {:g}] {}",
                                   finger.name, joint.name, lower / unit, upper / unit,
                                   unit_name));
    }
  }
  return q;
}

// `start.q` / `start.q_deg`: joint angles of some fingers; each listed fingertip must be
// within `tolerance` of the surface, and its contact is the closest surface point.
void ReadStartJoints(const ConfigNode& node, bool degrees, Problem* problem) {
  const HandModel& hand = problem->hand;
  const auto entries = node.Entries();
  if (entries.empty()) {
    node.Fail("a map from finger names to joint angles, with at least one finger");
  }
  problem->start_q.assign(hand.num_fingers(), std::nullopt);
  const Eigen::Isometry3d X_OW = problem->X_WO_start.inverse();
  for (const auto& [finger_name, q_node] : entries) {
    const int finger = FindFinger(hand, finger_name, q_node);
    const FingerJointVector q = ReadFingerJoints(q_node, hand.finger(finger),
                                                 degrees ? kDegToRad : 1.0,
                                                 degrees ? "deg" : "rad");
    // A round tip touches the surface where its centre is tip_radius from it.
    const double radius = hand.finger(finger).tip_radius;
    const Eigen::Vector3d p_OT = X_OW * FingertipPosition(hand, finger, q);
    const ClosestPoint closest = problem->object.FindClosestPoint(p_OT);
    const double gap = std::abs(closest.distance - radius);
    if (gap > problem->contact_tolerance ||
        (radius > 0.0 && problem->object.Contains(p_OT))) {
      throw InputError(fmt::format(
          "{}: expected finger {}'s fingertip on the object surface (within "
          "contact_tolerance = {:g} m), got it {:.3g} m away (fingertip {}{}, closest surface "
          "point {}, object frame)",
          q_node.Where(), finger_name, problem->contact_tolerance, gap, Vec(p_OT),
          radius > 0.0 ? fmt::format(" = the centre of its {:g} m sphere", radius) : "",
          Vec(closest.point.p_OS)));
    }
    problem->start_grasp.contacts.push_back({finger, closest.point, gap});
    problem->start_q[finger] = q;
  }
  SortByFinger(&problem->start_grasp);
}

// `start`: an object pose and either contacts (`grasp`) or joint angles (`q`, `q_deg`).
void ReadStart(const ConfigNode& node, Problem* problem) {
  node.ExpectKeys({"object_pose", "grasp", "q", "q_deg"});
  problem->X_WO_start = ReadPose(node.Child("object_pose"));
  std::vector<std::string> given;  // in file order
  for (const auto& entry : node.Entries()) {
    if (entry.first == "grasp" || entry.first == "q" || entry.first == "q_deg") {
      given.push_back(entry.first);
    }
  }
  constexpr std::string_view kExpected =
      "expected the start's contacts (grasp) or its joint angles (q or q_deg)";
  if (given.empty()) {
    throw InputError(fmt::format("{}: {}, got neither", node.WhereKey(), kExpected));
  }
  if (given.size() > 1) {
    throw InputError(fmt::format("{}: {}, got both {} and {}", node.Child(given[1]).WhereKey(),
                                 kExpected, given[0], given[1]));
  }
  if (given[0] == "grasp") {
    problem->start_grasp = ReadGrasp(node.Child("grasp"), problem->hand, problem->object,
                                     problem->X_WO_start, problem->contact_tolerance);
  } else {
    ReadStartJoints(node.Child(given[0]), given[0] == "q_deg", problem);
  }
}

// `goal.region`: tolerances around the goal pose, each optional.
GoalRegion ReadGoalRegion(const ConfigNode& node) {
  node.ExpectKeys({"position", "orientation_deg", "free_axis"});
  GoalRegion region;
  if (const auto position = node.Find("position")) {
    region.position_tolerance = position->AsDouble();
    if (region.position_tolerance <= 0.0) position->Fail("a positive number (m)");
  }
  if (const auto orientation = node.Find("orientation_deg")) {
    const double degrees = orientation->AsDouble();
    if (degrees <= 0.0 || degrees > 180.0) orientation->Fail("a number in (0, 180] (deg)");
    region.orientation_tolerance = degrees * kDegToRad;
  }
  if (const auto free_axis = node.Find("free_axis")) {
    const Eigen::Vector3d axis = free_axis->AsVector3();
    if (std::abs(axis.norm() - 1.0) > 1e-6) {
      throw InputError(fmt::format("{}: expected a unit vector (norm 1 to within 1e-6), got "
                                   "norm {:.6g}",
                                   free_axis->Where(), axis.norm()));
    }
    region.free_axis = axis.normalized();
  }
  return region;
}

// `goal`: an object pose, optionally contacts (`grasp`) and a region around the pose.
void ReadGoal(const ConfigNode& node, Problem* problem) {
  node.ExpectKeys({"object_pose", "grasp", "region"});
  problem->X_WO_goal = ReadPose(node.Child("object_pose"));
  if (const auto grasp = node.Find("grasp")) {
    problem->goal_grasp = ReadGrasp(*grasp, problem->hand, problem->object, problem->X_WO_goal,
                                    problem->contact_tolerance);
  }
  if (const auto region = node.Find("region")) problem->goal_region = ReadGoalRegion(*region);
}

// Two grasps are the same when the same fingers touch the same surface points to within
// rounding.
constexpr double kSameContactTolerance = 1e-9;  // m

bool SameGrasp(const Grasp& a, const Grasp& b) {
  if (a.contacts.size() != b.contacts.size()) return false;
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    if (a.contacts[i].finger != b.contacts[i].finger) return false;
    if ((a.contacts[i].point.p_OS - b.contacts[i].point.p_OS).norm() > kSameContactTolerance) {
      return false;
    }
  }
  return true;
}

// Throws if the start is already a goal: its pose in the goal region and, when the goal
// gives a grasp, the start's grasp that one.
void ExpectGoalAwayFromStart(const ConfigNode& goal, const Problem& problem) {
  if (!InGoalRegion(problem, problem.X_WO_start)) return;
  std::string expected;
  if (problem.goal_grasp.contacts.empty()) {
    expected = "a goal region without the start's object pose (with no goal.grasp, any grasp "
               "there is a goal)";
  } else if (!SameGrasp(problem.start_grasp, problem.goal_grasp)) {
    return;
  } else if (problem.goal_region.exact()) {
    expected = "a goal that differs from the start (object pose or grasp)";
  } else {
    expected = "a goal that differs from the start (a goal region without the start's object "
               "pose, or another grasp)";
  }
  throw InputError(fmt::format("{}: expected {}, got the start itself: nothing to plan",
                               goal.WhereKey(), expected));
}

}  // namespace

Problem LoadProblem(const std::filesystem::path& file) {
  const ConfigNode root = ConfigNode::LoadFile(file);
  if (!root.IsMap()) root.Fail("a map with keys name, hand, object, start, goal");
  root.ExpectKeys({"name", "description", "hand", "object", "start", "goal",
                   "contact_tolerance"});
  Problem problem;
  problem.source = file;
  problem.name = root.GetString("name", file.stem().string());
  if (const auto description = root.Find("description")) description->AsString();

  problem.contact_tolerance = root.GetDouble("contact_tolerance", kDefaultContactTolerance);
  if (problem.contact_tolerance <= 0.0) {
    root.Child("contact_tolerance").Fail("a positive number (m)");
  }

  const ConfigNode hand = root.Child("hand");
  if (hand.IsScalar()) {
    const std::filesystem::path hand_file = hand.ResolvePath(hand.AsString());
    if (!std::filesystem::is_regular_file(hand_file)) {
      hand.Fail(fmt::format("the path of an existing hand file ({} not found)",
                            hand_file.string()));
    }
    problem.hand = LoadHandFile(hand_file);
  } else if (hand.IsMap()) {
    problem.hand = LoadHand(hand);
  } else {
    hand.Fail("a hand file path or an inline hand map");
  }

  problem.object = LoadObject(root.Child("object"));

  ReadStart(root.Child("start"), &problem);
  const ConfigNode goal = root.Child("goal");
  ReadGoal(goal, &problem);
  ExpectGoalAwayFromStart(goal, problem);
  return problem;
}

}  // namespace dexplan
