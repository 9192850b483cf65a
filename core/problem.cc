// SPDX-License-Identifier: BSD-3-Clause
#include "core/problem.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/config_node.h"
#include "core/errors.h"
#include "core/hand_loader.h"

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

namespace {

// A contact is either `[x, y, z]` / `{point: [x, y, z]}` (a point of the object frame, snapped
// to the closest surface point if within tolerance) or `{direction: [x, y, z]}` (the radial
// ray cast from the reference point; star-shaped objects only).
Contact ReadContact(const ConfigNode& node, int finger, const ObjectModel& object,
                    double tolerance) {
  Contact contact;
  contact.finger = finger;
  std::optional<ConfigNode> point_node;
  if (node.IsSequence()) {
    point_node = node;
  } else if (node.IsMap()) {
    node.ExpectKeys({"point", "direction"});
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
      const std::optional<SurfacePoint> hit = object.RadialRayCast(u);
      if (!hit) direction.Fail("a direction whose ray from the reference point hits the mesh");
      contact.point = *hit;
      contact.distance_to_surface = 0.0;
      return contact;
    }
  } else {
    node.Fail("a contact point [x, y, z], {point: [x, y, z]} or {direction: [x, y, z]}");
  }
  const Eigen::Vector3d p_OC = point_node->AsVector3();
  const ClosestPoint closest = object.FindClosestPoint(p_OC);
  if (closest.distance > tolerance) {
    throw InputError(fmt::format(
        "{}: expected a point on the object surface (within contact_tolerance = {:g} m), "
        "got one {:.3g} m away (closest surface point [{:.6g}, {:.6g}, {:.6g}])",
        point_node->Where(), tolerance, closest.distance, closest.point.p_OS.x(),
        closest.point.p_OS.y(), closest.point.p_OS.z()));
  }
  contact.point = closest.point;
  contact.distance_to_surface = closest.distance;
  return contact;
}

Grasp ReadGrasp(const ConfigNode& node, const HandModel& hand, const ObjectModel& object,
                double tolerance) {
  Grasp grasp;
  const auto entries = node.Entries();
  if (entries.empty()) node.Fail("a map from finger names to contacts, with at least one finger");
  for (const auto& [finger_name, contact_node] : entries) {
    const int finger = hand.FindFinger(finger_name);
    if (finger < 0) {
      std::string names;
      for (const FingerModel& f : hand.fingers()) names += (names.empty() ? "" : ", ") + f.name;
      throw InputError(fmt::format("{}: unknown finger '{}' (the hand's fingers: {})",
                                   contact_node.Where(), finger_name, names));
    }
    grasp.contacts.push_back(ReadContact(contact_node, finger, object, tolerance));
  }
  std::sort(grasp.contacts.begin(), grasp.contacts.end(),
            [](const Contact& a, const Contact& b) { return a.finger < b.finger; });
  return grasp;
}

void ReadState(const ConfigNode& node, const HandModel& hand, const ObjectModel& object,
               double tolerance, Eigen::Isometry3d* X_WO, Grasp* grasp) {
  node.ExpectKeys({"object_pose", "grasp"});
  *X_WO = ReadPose(node.Child("object_pose"));
  *grasp = ReadGrasp(node.Child("grasp"), hand, object, tolerance);
}

// Start and goal are the same state when the object poses and the grasps (the same fingers
// on the same surface points) agree to within rounding: a problem with nothing to plan.
constexpr double kSameStateTolerance = 1e-9;  // m and rad

bool SameState(const Eigen::Isometry3d& X_a, const Grasp& a, const Eigen::Isometry3d& X_b,
               const Grasp& b) {
  if ((X_a.translation() - X_b.translation()).norm() > kSameStateTolerance) return false;
  const Eigen::AngleAxisd turn(X_a.linear().transpose() * X_b.linear());
  if (std::abs(turn.angle()) > kSameStateTolerance) return false;
  if (a.contacts.size() != b.contacts.size()) return false;
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    if (a.contacts[i].finger != b.contacts[i].finger) return false;
    if ((a.contacts[i].point.p_OS - b.contacts[i].point.p_OS).norm() > kSameStateTolerance) {
      return false;
    }
  }
  return true;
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

  ReadState(root.Child("start"), problem.hand, problem.object, problem.contact_tolerance,
            &problem.X_WO_start, &problem.start_grasp);
  const ConfigNode goal = root.Child("goal");
  ReadState(goal, problem.hand, problem.object, problem.contact_tolerance, &problem.X_WO_goal,
            &problem.goal_grasp);
  if (SameState(problem.X_WO_start, problem.start_grasp, problem.X_WO_goal,
                problem.goal_grasp)) {
    throw InputError(fmt::format(
        "{}: expected a goal that differs from the start (object pose or grasp), got the "
        "start itself: nothing to plan",
        goal.WhereKey()));
  }
  return problem;
}

}  // namespace dexplan
