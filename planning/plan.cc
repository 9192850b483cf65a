// SPDX-License-Identifier: BSD-3-Clause
// Plan JSON export and import (schema: docs/plan-format.md), with nlohmann-json.
#include "planning/plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/se3.h"

namespace dexplan {

std::string_view ToString(PlanStep::Type type) {
  switch (type) {
    case PlanStep::Type::kTransfer:
      return "transfer";
    case PlanStep::Type::kRegrasp:
      return "regrasp";
  }
  return "unknown";
}

int Plan::num_regrasps() const { return CountRegrasps(steps); }

std::vector<std::optional<SurfacePoint>> GraspBefore(const PlanStep& step) {
  std::vector<std::optional<SurfacePoint>> grasp = step.contacts;
  if (step.type == PlanStep::Type::kRegrasp) grasp[step.finger] = step.from;
  return grasp;
}

std::vector<std::optional<SurfacePoint>> GraspAfter(const PlanStep& step) {
  std::vector<std::optional<SurfacePoint>> grasp = step.contacts;
  if (step.type == PlanStep::Type::kRegrasp) grasp[step.finger] = step.to;
  return grasp;
}

ManipulationConfiguration StartOf(const PlanStep& step) {
  ManipulationConfiguration c;
  c.X_WO = step.waypoints.front().X_WO;
  c.q = step.waypoints.front().q;
  c.contacts = GraspBefore(step);
  return c;
}

ManipulationConfiguration EndOf(const PlanStep& step) {
  ManipulationConfiguration c;
  c.X_WO = step.waypoints.back().X_WO;
  c.q = step.waypoints.back().q;
  c.contacts = GraspAfter(step);
  return c;
}

PlanWaypoint WaypointOf(const ManipulationConfiguration& c) { return {c.X_WO, c.q}; }

std::vector<PlanStep> Reversed(const std::vector<PlanStep>& steps) {
  std::vector<PlanStep> reversed(steps.rbegin(), steps.rend());
  for (PlanStep& step : reversed) {
    std::reverse(step.waypoints.begin(), step.waypoints.end());
    if (step.type == PlanStep::Type::kRegrasp) std::swap(step.from, step.to);
  }
  return reversed;
}

int CountRegrasps(const std::vector<PlanStep>& steps) {
  int count = 0;
  for (const PlanStep& step : steps) count += step.type == PlanStep::Type::kRegrasp ? 1 : 0;
  return count;
}

double PlanCost(const std::vector<PlanStep>& steps, double regrasp_weight, double length_scale) {
  return CountRegrasps(steps) * regrasp_weight + ObjectPathLength(steps, length_scale);
}

double ObjectPathLength(const std::vector<PlanStep>& steps, double length_scale) {
  double length = 0.0;
  for (const PlanStep& step : steps) {
    if (step.type != PlanStep::Type::kTransfer) continue;
    for (std::size_t k = 1; k < step.waypoints.size(); ++k) {
      length += PoseDistance(step.waypoints[k - 1].X_WO, step.waypoints[k].X_WO, length_scale);
    }
  }
  return length;
}

double ObjectRotationTravelled(const std::vector<PlanStep>& steps) {
  double angle = 0.0;
  for (const PlanStep& step : steps) {
    if (step.type != PlanStep::Type::kTransfer) continue;
    for (std::size_t k = 1; k < step.waypoints.size(); ++k) {
      angle += RotationAngle(step.waypoints[k - 1].X_WO.linear().transpose() *
                             step.waypoints[k].X_WO.linear());
    }
  }
  return angle;
}

int CountShortTransfers(const std::vector<PlanStep>& steps, double max_translation,
                        double max_rotation) {
  int count = 0;
  for (const PlanStep& step : steps) {
    if (step.type != PlanStep::Type::kTransfer) continue;
    const Eigen::Isometry3d& first = step.waypoints.front().X_WO;
    const bool short_motion =
        std::all_of(step.waypoints.begin(), step.waypoints.end(), [&](const PlanWaypoint& w) {
          return (w.X_WO.translation() - first.translation()).norm() <= max_translation &&
                 RotationAngle(first.linear().transpose() * w.X_WO.linear()) <= max_rotation;
        });
    count += short_motion ? 1 : 0;
  }
  return count;
}

int RegraspLowerBound(const ManipulationConfiguration& start,
                      const ManipulationConfiguration& goal) {
  int count = 0;
  for (int f = 0; f < start.num_fingers(); ++f) {
    if (start.contacts[f] && goal.contacts[f] &&
        !SameContact(*start.contacts[f], *goal.contacts[f])) {
      ++count;
    }
  }
  return count;
}

bool SameContact(const SurfacePoint& a, const SurfacePoint& b) {
  return (a.p_OS - b.p_OS).norm() < 1e-12;
}

bool SameContacts(const ManipulationConfiguration& a, const ManipulationConfiguration& b) {
  for (int f = 0; f < a.num_fingers(); ++f) {
    if (a.contacts[f].has_value() != b.contacts[f].has_value()) return false;
    if (a.contacts[f] && !SameContact(*a.contacts[f], *b.contacts[f])) return false;
  }
  return true;
}

bool SameJoints(const PlanWaypoint& a, const PlanWaypoint& b, double tolerance) {
  for (std::size_t f = 0; f < a.q.size(); ++f) {
    if ((a.q[f] - b.q[f]).lpNorm<Eigen::Infinity>() > tolerance) return false;
  }
  return true;
}

PlanGoal GoalOf(const Problem& problem) {
  PlanGoal goal;
  goal.X_WO = problem.X_WO_goal;
  goal.region = problem.goal_region;
  if (!problem.goal_grasp.contacts.empty()) goal.grasp = MakeGoalConfiguration(problem).contacts;
  return goal;
}

namespace {

// Goals closer than this (m, rad) are the same goal (GoalDifferences).
constexpr double kSameGoalTolerance = 1e-9;

std::string PointText(const Eigen::Vector3d& p) {
  return fmt::format("[{:.6g}, {:.6g}, {:.6g}]", p.x(), p.y(), p.z());
}

std::string RegionText(const GoalRegion& region) {
  if (region.exact()) return "exact";
  std::string text = fmt::format("position_tolerance {:.6g} m, orientation_tolerance {:.6g} rad",
                                 region.position_tolerance, region.orientation_tolerance);
  if (region.has_free_axis()) text += ", free_axis " + PointText(region.free_axis);
  return text;
}

bool SameRegion(const GoalRegion& a, const GoalRegion& b) {
  return std::abs(a.position_tolerance - b.position_tolerance) <= kSameGoalTolerance &&
         std::abs(a.orientation_tolerance - b.orientation_tolerance) <= kSameGoalTolerance &&
         (a.free_axis - b.free_axis).lpNorm<Eigen::Infinity>() <= kSameGoalTolerance;
}

}  // namespace

std::vector<std::string> GoalDifferences(const PlanGoal& plan_goal, const PlanGoal& problem_goal,
                                         const HandModel& hand) {
  std::vector<std::string> differences;
  const double distance =
      (plan_goal.X_WO.translation() - problem_goal.X_WO.translation()).norm();
  const double angle =
      RotationAngle(plan_goal.X_WO.linear().transpose() * problem_goal.X_WO.linear());
  if (distance > kSameGoalTolerance || angle > kSameGoalTolerance) {
    differences.push_back(fmt::format("object pose {:.3g} m and {:.3g} rad from the problem's",
                                      distance, angle));
  }
  if (!SameRegion(plan_goal.region, problem_goal.region)) {
    differences.push_back(fmt::format("region {}, the problem's {}", RegionText(plan_goal.region),
                                      RegionText(problem_goal.region)));
  }
  if (plan_goal.grasp.empty() != problem_goal.grasp.empty()) {
    differences.push_back(plan_goal.grasp.empty() ? "any grasp, the problem's a given grasp"
                                                  : "a given grasp, the problem's any grasp");
    return differences;
  }
  DEXPLAN_DEMAND(plan_goal.grasp.size() == problem_goal.grasp.size());
  DEXPLAN_DEMAND(plan_goal.grasp.empty() ||
                 static_cast<int>(plan_goal.grasp.size()) == hand.num_fingers());
  for (std::size_t f = 0; f < plan_goal.grasp.size(); ++f) {
    const std::optional<SurfacePoint>& a = plan_goal.grasp[f];
    const std::optional<SurfacePoint>& b = problem_goal.grasp[f];
    const auto contact_text = [](const std::optional<SurfacePoint>& c) {
      return c ? "on " + PointText(c->p_OS) : std::string("free");
    };
    if (a.has_value() != b.has_value() ||
        (a && (a->p_OS - b->p_OS).norm() > kSameGoalTolerance)) {
      differences.push_back(fmt::format("{} {}, the problem's {}", hand.finger(f).name,
                                        contact_text(a), contact_text(b)));
    }
  }
  return differences;
}

namespace {

// ordered_json keeps insertion order, so the keys come out in the documented order.
using Json = nlohmann::ordered_json;

/// Format identification written to and demanded from every plan file.
constexpr const char* kFormatName = "dexplan-plan";
constexpr int kFormatVersion = 1;

// ---------------------------------------------------------------- export

Json VectorJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Json array = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) array.push_back(v[i]);
  return array;
}

Json PoseJson(const Eigen::Isometry3d& X) {
  Json rotation = Json::array();
  for (int r = 0; r < 3; ++r) {
    rotation.push_back(Json::array({X.linear()(r, 0), X.linear()(r, 1), X.linear()(r, 2)}));
  }
  Json pose = Json::object();
  pose["translation"] = VectorJson(X.translation());
  pose["rotation"] = std::move(rotation);
  return pose;
}

Json SurfacePointJson(const SurfacePoint& point) {
  Json json = Json::object();
  json["p_O"] = VectorJson(point.p_OS);
  json["n_O"] = VectorJson(point.n_O);
  json["face"] = point.face;
  return json;
}

Json ContactsJson(const std::vector<std::optional<SurfacePoint>>& contacts, const HandModel& hand) {
  DEXPLAN_DEMAND(static_cast<int>(contacts.size()) == hand.num_fingers());
  Json json = Json::object();
  for (int f = 0; f < hand.num_fingers(); ++f) {
    json[hand.finger(f).name] = contacts[f] ? SurfacePointJson(*contacts[f]) : Json(nullptr);
  }
  return json;
}

Json WaypointJson(const PlanWaypoint& waypoint, const HandModel& hand) {
  DEXPLAN_DEMAND(static_cast<int>(waypoint.q.size()) == hand.num_fingers());
  Json q = Json::object();
  for (int f = 0; f < hand.num_fingers(); ++f) q[hand.finger(f).name] = VectorJson(waypoint.q[f]);
  Json json = Json::object();
  json["X_WO"] = PoseJson(waypoint.X_WO);
  json["q"] = std::move(q);
  return json;
}

Json GoalJson(const PlanGoal& goal, const HandModel& hand) {
  // A given grasp holds with some finger; no grasp at all is written `null` (any grasp).
  DEXPLAN_DEMAND(goal.grasp.empty() ||
                 std::any_of(goal.grasp.begin(), goal.grasp.end(),
                             [](const std::optional<SurfacePoint>& c) { return c.has_value(); }));
  Json region = Json::object();
  region["position_tolerance"] = goal.region.position_tolerance;
  region["orientation_tolerance"] = goal.region.orientation_tolerance;
  region["free_axis"] = VectorJson(goal.region.free_axis);
  Json json = Json::object();
  json["object_pose"] = PoseJson(goal.X_WO);
  json["grasp"] = goal.grasp.empty() ? Json(nullptr) : ContactsJson(goal.grasp, hand);
  json["region"] = std::move(region);
  return json;
}

// The wall-clock keys of `statistics`, all written or none (PlanJsonOptions::timings).
constexpr std::array<const char*, 7> kTimeKeys = {"time_total",     "time_graph",
                                                  "time_sampling",  "time_search",
                                                  "time_decompose", "time_minimise",
                                                  "time_smooth"};

std::array<double*, 7> TimeFields(PlanStatistics& s) {
  return {&s.time_total,     &s.time_graph,    &s.time_sampling, &s.time_search,
          &s.time_decompose, &s.time_minimise, &s.time_smooth};
}

Json StatisticsJson(const PlanStatistics& stats, bool timings) {
  Json json = Json::object();
  if (timings) {
    PlanStatistics copy = stats;
    const std::array<double*, 7> times = TimeFields(copy);
    for (std::size_t i = 0; i < kTimeKeys.size(); ++i) json[kTimeKeys[i]] = *times[i];
    json["time_validate"] = stats.time_validate;
  }
  json["nodes"] = stats.nodes;
  json["edges"] = stats.edges;
  json["components"] = stats.components;
  json["samples"] = stats.samples;
  json["ik_solves"] = stats.counters.ik_solves;
  json["fc_tests"] = stats.counters.fc_tests;
  json["collision_checks"] = stats.counters.collision_checks;
  json["regrasps"] = stats.regrasps;
  json["regrasps_before_minimisation"] = stats.regrasps_before_minimisation;
  json["path_length"] = stats.path_length;
  json["path_length_before_smoothing"] = stats.path_length_before_smoothing;
  json["rotation_travelled"] = stats.rotation_travelled;
  json["start_goal_angle"] = stats.start_goal_angle;
  json["short_transfers"] = stats.short_transfers;
  json["regrasps_lower_bound"] = stats.regrasps_lower_bound;
  json["min_eps_l1"] = stats.min_eps_l1;
  json["min_friction"] = stats.min_friction;
  json["max_approach_angle"] = stats.max_approach_angle;
  // Round fingertips only, so that plans with sharp tips read and write as before.
  if (stats.max_tip_slide > 0.0) json["max_tip_slide"] = stats.max_tip_slide;
  // The anytime improvement; its clock readings only with the other times.
  json["first_cost"] = stats.first_cost;
  if (timings) json["first_cost_time"] = stats.first_cost_time;
  json["final_cost"] = stats.final_cost;
  if (timings) json["final_cost_time"] = stats.final_cost_time;
  json["optimise_rounds"] = stats.optimise_rounds;
  Json history = Json::array();
  for (const CostPoint& point : stats.cost_history) {
    Json p = Json::object();
    if (timings) p["time"] = point.time;
    p["cost"] = point.cost;
    history.push_back(std::move(p));
  }
  json["cost_history"] = std::move(history);
  return json;
}

// ---------------------------------------------------------------- import

// A JSON value with its path from the document root, for error messages.
class Node {
 public:
  Node(const Json& value, std::string path, const std::string* source)
      : value_(&value), path_(std::move(path)), source_(source) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", *source_, path_.empty() ? "(root)" : path_, what));
  }
  const Json& value() const { return *value_; }
  const std::string& path() const { return path_; }
  bool is_null() const { return value_->is_null(); }

  // A key of an object (InputError naming it if missing).
  Node Key(const char* key) const {
    RequireObject();
    const auto it = value_->find(key);
    if (it == value_->end()) Child(key).Fail("missing key");
    return Child(key, *it);
  }
  bool Has(const char* key) const { return value_->is_object() && value_->contains(key); }
  void CheckKeys(std::initializer_list<const char*> keys) const {
    RequireObject();
    for (auto it = value_->begin(); it != value_->end(); ++it) {
      bool known = false;
      for (const char* key : keys) known = known || it.key() == key;
      if (!known) Child(it.key()).Fail("unknown key");
    }
  }
  Node Element(std::size_t i) const {
    return Node((*value_)[i], fmt::format("{}[{}]", path_, i), source_);
  }
  void RequireObject() const {
    if (!value_->is_object()) Fail("expected an object");
  }
  std::size_t RequireArray() const {
    if (!value_->is_array()) Fail("expected a list");
    return value_->size();
  }

  double Number() const {
    if (!value_->is_number()) Fail("expected a finite number");
    const double x = value_->get<double>();
    if (!std::isfinite(x)) Fail("expected a finite number");
    return x;
  }
  std::int64_t Integer(std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                       std::int64_t hi = std::numeric_limits<std::int64_t>::max()) const {
    if (value_->is_number_unsigned()) {
      const std::uint64_t u = value_->get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(hi)) Fail(fmt::format("expected an integer <= {}", hi));
      return static_cast<std::int64_t>(u);
    }
    if (!value_->is_number_integer()) Fail("expected an integer");
    const std::int64_t i = value_->get<std::int64_t>();
    if (i < lo || i > hi) Fail(fmt::format("expected an integer in [{}, {}]", lo, hi));
    return i;
  }
  std::uint64_t Unsigned() const {
    if (!value_->is_number_unsigned()) Fail("expected an integer >= 0");
    return value_->get<std::uint64_t>();
  }
  std::string String() const {
    if (!value_->is_string()) Fail("expected a string");
    return value_->get<std::string>();
  }
  // Exactly n finite numbers.
  Eigen::VectorXd Numbers(int n) const {
    const std::string expected = fmt::format("expected {} number{}", n, n == 1 ? "" : "s");
    if (!value_->is_array() || static_cast<int>(value_->size()) != n) Fail(expected);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) {
      const Json& x = (*value_)[i];
      if (!x.is_number() || !std::isfinite(x.get<double>())) Fail(expected);
      v[i] = x.get<double>();
    }
    return v;
  }

 private:
  Node Child(const std::string& key) const { return Node(*value_, Join(key), source_); }
  Node Child(const std::string& key, const Json& value) const {
    return Node(value, Join(key), source_);
  }
  std::string Join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const Json* value_;
  std::string path_;
  const std::string* source_;
};

Eigen::Isometry3d ParsePose(const Node& node) {
  node.CheckKeys({"translation", "rotation"});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = node.Key("translation").Numbers(3);
  const Node rotation = node.Key("rotation");
  if (rotation.RequireArray() != 3) rotation.Fail("expected 3 rows of 3 numbers");
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) R.row(r) = rotation.Element(r).Numbers(3).transpose();
  // A written rotation is orthonormal to rounding; 1e-9 leaves room for hand-edited files
  // with 10 or more digits.
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
      std::abs(R.determinant() - 1.0) > 1e-9) {
    rotation.Fail("expected a rotation matrix (orthonormal rows, determinant +1, to 1e-9)");
  }
  X.linear() = R;
  return X;
}

SurfacePoint ParseSurfacePoint(const Node& node) {
  node.CheckKeys({"p_O", "n_O", "face"});
  SurfacePoint point;
  point.p_OS = node.Key("p_O").Numbers(3);
  const Node normal = node.Key("n_O");
  point.n_O = normal.Numbers(3);
  if (std::abs(point.n_O.norm() - 1.0) > 1e-6) normal.Fail("expected a unit vector (to 1e-6)");
  point.face = static_cast<int>(node.Key("face").Integer(-1, std::numeric_limits<int>::max()));
  return point;
}

// Every key must be a finger of the hand, and every finger must be present.
template <typename Parse>
void ForEachFinger(const Node& node, const HandModel& hand, Parse parse) {
  node.RequireObject();
  for (auto it = node.value().begin(); it != node.value().end(); ++it) {
    if (hand.FindFinger(it.key()) < 0) {
      std::string names;
      for (const FingerModel& finger : hand.fingers()) {
        names += (names.empty() ? "" : ", ") + finger.name;
      }
      node.Key(it.key().c_str())
          .Fail(fmt::format("unknown finger (the hand '{}' has: {})", hand.name(), names));
    }
  }
  for (int f = 0; f < hand.num_fingers(); ++f) parse(f, node.Key(hand.finger(f).name.c_str()));
}

std::vector<std::optional<SurfacePoint>> ParseContacts(const Node& node, const HandModel& hand) {
  std::vector<std::optional<SurfacePoint>> contacts(hand.num_fingers());
  ForEachFinger(node, hand, [&](int f, const Node& contact) {
    if (!contact.is_null()) contacts[f] = ParseSurfacePoint(contact);
  });
  return contacts;
}

PlanWaypoint ParseWaypoint(const Node& node, const HandModel& hand) {
  node.CheckKeys({"X_WO", "q"});
  PlanWaypoint waypoint;
  waypoint.X_WO = ParsePose(node.Key("X_WO"));
  waypoint.q.resize(hand.num_fingers());
  ForEachFinger(node.Key("q"), hand,
                [&](int f, const Node& q) { waypoint.q[f] = q.Numbers(hand.num_joints(f)); });
  return waypoint;
}

PlanStep ParseStep(const Node& node, const HandModel& hand) {
  PlanStep step;
  const Node type = node.Key("type");
  const std::string name = type.String();
  if (name == "transfer") {
    step.type = PlanStep::Type::kTransfer;
    node.CheckKeys({"type", "contacts", "waypoints"});
  } else if (name == "regrasp") {
    step.type = PlanStep::Type::kRegrasp;
    node.CheckKeys({"type", "finger", "from", "to", "contacts", "waypoints"});
    const Node finger = node.Key("finger");
    step.finger = hand.FindFinger(finger.String());
    if (step.finger < 0) finger.Fail(fmt::format("unknown finger '{}'", finger.String()));
    step.from = ParseSurfacePoint(node.Key("from"));
    step.to = ParseSurfacePoint(node.Key("to"));
  } else {
    type.Fail(fmt::format("expected `transfer` or `regrasp`, got '{}'", name));
  }
  step.contacts = ParseContacts(node.Key("contacts"), hand);
  if (step.type == PlanStep::Type::kRegrasp && step.contacts[step.finger]) {
    node.Key("contacts")
        .Key(hand.finger(step.finger).name.c_str())
        .Fail("expected null: the regrasping finger holds nothing during its regrasp");
  }
  const Node waypoints = node.Key("waypoints");
  const std::size_t n = waypoints.RequireArray();
  if (n < 2) waypoints.Fail(fmt::format("expected at least 2 waypoints, got {}", n));
  for (std::size_t i = 0; i < n; ++i)
    step.waypoints.push_back(ParseWaypoint(waypoints.Element(i), hand));
  return step;
}

GoalRegion ParseGoalRegion(const Node& node) {
  node.CheckKeys({"position_tolerance", "orientation_tolerance", "free_axis"});
  GoalRegion region;
  const Node position = node.Key("position_tolerance");
  region.position_tolerance = position.Number();
  if (region.position_tolerance < 0.0) position.Fail("expected a number >= 0 (m)");
  const Node orientation = node.Key("orientation_tolerance");
  region.orientation_tolerance = orientation.Number();
  if (region.orientation_tolerance < 0.0 || region.orientation_tolerance > std::numbers::pi) {
    orientation.Fail("expected a number in [0, pi] (rad)");
  }
  const Node free_axis = node.Key("free_axis");
  region.free_axis = free_axis.Numbers(3);
  if (region.has_free_axis() && std::abs(region.free_axis.norm() - 1.0) > 1e-6) {
    free_axis.Fail("expected [0, 0, 0] (no free axis) or a unit vector (to 1e-6)");
  }
  return region;
}

PlanGoal ParseGoal(const Node& node, const HandModel& hand) {
  node.CheckKeys({"object_pose", "grasp", "region"});
  PlanGoal goal;
  goal.X_WO = ParsePose(node.Key("object_pose"));
  const Node grasp = node.Key("grasp");
  if (!grasp.is_null()) {
    goal.grasp = ParseContacts(grasp, hand);
    if (std::none_of(goal.grasp.begin(), goal.grasp.end(),
                     [](const std::optional<SurfacePoint>& c) { return c.has_value(); })) {
      grasp.Fail("expected a contact for at least one finger (null instead of the map for any "
                 "grasp)");
    }
  }
  goal.region = ParseGoalRegion(node.Key("region"));
  return goal;
}

// The anytime improvement's statistics. They came later (plans of older versions lack them):
// first_cost, final_cost, optimise_rounds and cost_history all or none. Their clock readings
// (first_cost_time, final_cost_time and each point's time) go with the other times: both or
// neither, never in a plan without times, and the points have a time exactly when they are
// there.
void ParseCosts(const Node& node, bool times_given, PlanStatistics* stats) {
  constexpr std::array<const char*, 4> kCostKeys = {"first_cost", "final_cost", "optimise_rounds",
                                                    "cost_history"};
  const bool costs_given =
      std::any_of(kCostKeys.begin(), kCostKeys.end(), [&](const char* k) { return node.Has(k); });
  const bool cost_times = node.Has("first_cost_time") || node.Has("final_cost_time");
  if (cost_times && !times_given) {
    node.Key(node.Has("first_cost_time") ? "first_cost_time" : "final_cost_time")
        .Fail("unexpected: a plan without the other times (time_total, ...) has none");
  }
  if (!costs_given && !cost_times) return;
  stats->first_cost = node.Key("first_cost").Number();
  stats->final_cost = node.Key("final_cost").Number();
  stats->optimise_rounds =
      static_cast<int>(node.Key("optimise_rounds").Integer(0, std::numeric_limits<int>::max()));
  if (cost_times) {
    stats->first_cost_time = node.Key("first_cost_time").Number();
    stats->final_cost_time = node.Key("final_cost_time").Number();
  }
  const Node history = node.Key("cost_history");
  const std::size_t n = history.RequireArray();
  for (std::size_t i = 0; i < n; ++i) {
    const Node point = history.Element(i);
    if (cost_times) {
      point.CheckKeys({"time", "cost"});
    } else {
      point.CheckKeys({"cost"});  // no clock readings in a plan without them
    }
    CostPoint p;
    if (cost_times) p.time = point.Key("time").Number();
    p.cost = point.Key("cost").Number();
    stats->cost_history.push_back(p);
  }
}

PlanStatistics ParseStatistics(const Node& node) {
  node.CheckKeys({"time_total", "time_graph", "time_sampling", "time_search", "time_decompose",
                  "time_minimise", "time_smooth", "time_validate", "nodes", "edges",
                  "components", "samples",
                  "ik_solves", "fc_tests", "collision_checks", "regrasps",
                  "regrasps_before_minimisation", "path_length",
                  "path_length_before_smoothing", "rotation_travelled", "start_goal_angle",
                  "short_transfers", "regrasps_lower_bound", "min_eps_l1", "min_friction",
                  "max_approach_angle", "max_tip_slide", "first_cost", "first_cost_time", "final_cost",
                  "final_cost_time", "optimise_rounds", "cost_history"});
  PlanStatistics stats;
  // The times are all there or all left out (a plan written without timings).
  int times_given = 0;
  for (const char* key : kTimeKeys) times_given += node.Has(key) ? 1 : 0;
  if (times_given != 0 && times_given != static_cast<int>(kTimeKeys.size())) {
    for (const char* key : kTimeKeys) {
      if (!node.Has(key)) {
        node.Key(key);  // throws: missing key (the others are there)
      }
    }
  }
  if (times_given != 0) {
    const std::array<double*, 7> times = TimeFields(stats);
    for (std::size_t i = 0; i < kTimeKeys.size(); ++i) {
      *times[i] = node.Key(kTimeKeys[i]).Number();
    }
  }
  // time_validate came later: optional beside the others (plans of older versions lack it),
  // never alone.
  if (node.Has("time_validate")) {
    if (times_given == 0) node.Key(kTimeKeys[0]);  // throws: missing key
    stats.time_validate = node.Key("time_validate").Number();
  }
  constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
  stats.nodes = static_cast<int>(node.Key("nodes").Integer(0, kIntMax));
  stats.edges = static_cast<int>(node.Key("edges").Integer(0, kIntMax));
  stats.components = static_cast<int>(node.Key("components").Integer(0, kIntMax));
  stats.samples = static_cast<int>(node.Key("samples").Integer(0, kIntMax));
  stats.counters.ik_solves = node.Key("ik_solves").Integer(0);
  stats.counters.fc_tests = node.Key("fc_tests").Integer(0);
  stats.counters.collision_checks = node.Key("collision_checks").Integer(0);
  stats.regrasps = static_cast<int>(node.Key("regrasps").Integer(0, kIntMax));
  stats.regrasps_before_minimisation =
      static_cast<int>(node.Key("regrasps_before_minimisation").Integer(0, kIntMax));
  stats.path_length = node.Key("path_length").Number();
  stats.path_length_before_smoothing = node.Key("path_length_before_smoothing").Number();
  // The plan's shape and margins came later (plans of older versions lack them): all seven
  // keys or none.
  constexpr std::array<const char*, 7> kShapeKeys = {
      "rotation_travelled", "start_goal_angle", "short_transfers",   "regrasps_lower_bound",
      "min_eps_l1",         "min_friction",     "max_approach_angle"};
  if (std::any_of(kShapeKeys.begin(), kShapeKeys.end(), [&](const char* k) { return node.Has(k); })) {
    stats.rotation_travelled = node.Key("rotation_travelled").Number();
    stats.start_goal_angle = node.Key("start_goal_angle").Number();
    stats.short_transfers = static_cast<int>(node.Key("short_transfers").Integer(0, kIntMax));
    stats.regrasps_lower_bound =
        static_cast<int>(node.Key("regrasps_lower_bound").Integer(0, kIntMax));
    stats.min_eps_l1 = node.Key("min_eps_l1").Number();
    // A grasp that is not force closure at all has no such coefficient: infinity, which
    // JSON writes as null.
    const Node min_friction = node.Key("min_friction");
    stats.min_friction = min_friction.is_null() ? std::numeric_limits<double>::infinity()
                                                : min_friction.Number();
    stats.max_approach_angle = node.Key("max_approach_angle").Number();
  }
  if (node.Has("max_tip_slide")) stats.max_tip_slide = node.Key("max_tip_slide").Number();
  ParseCosts(node, times_given != 0, &stats);
  return stats;
}

}  // namespace

std::string PlanToJson(const Plan& plan, const HandModel& hand, const PlanJsonOptions& options) {
  Json json = Json::object();
  json["format"] = kFormatName;
  json["version"] = kFormatVersion;
  json["problem"] = plan.problem;
  json["planner"] = plan.planner;
  json["seed"] = plan.seed;
  json["hand"] = hand.name();
  if (plan.goal) json["goal"] = GoalJson(*plan.goal, hand);
  json["regrasps"] = plan.num_regrasps();
  json["statistics"] = StatisticsJson(plan.stats, options.timings);
  Json steps = Json::array();
  for (const PlanStep& step : plan.steps) {
    Json s = Json::object();
    s["type"] = std::string(ToString(step.type));
    if (step.type == PlanStep::Type::kRegrasp) {
      DEXPLAN_DEMAND(step.finger >= 0 && step.finger < hand.num_fingers());
      s["finger"] = hand.finger(step.finger).name;
      s["from"] = SurfacePointJson(step.from);
      s["to"] = SurfacePointJson(step.to);
    }
    s["contacts"] = ContactsJson(step.contacts, hand);
    Json waypoints = Json::array();
    for (const PlanWaypoint& waypoint : step.waypoints)
      waypoints.push_back(WaypointJson(waypoint, hand));
    s["waypoints"] = std::move(waypoints);
    steps.push_back(std::move(s));
  }
  json["steps"] = std::move(steps);
  // nlohmann writes every double in the shortest form that reads back to the same bits
  // (at most 17 significant digits), so the round trip is exact and the bytes deterministic.
  return json.dump(1) + "\n";
}

Plan PlanFromJson(const std::string& text, const HandModel& hand, const std::string& source) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond double range (1e999).
    throw InputError(fmt::format("{}: invalid JSON: {}", source, e.what()));
  }
  const Node root(json, "", &source);
  root.CheckKeys({"format", "version", "problem", "planner", "seed", "hand", "goal",
                  "regrasps", "statistics", "steps"});
  const Node format = root.Key("format");
  if (format.String() != kFormatName) {
    format.Fail(fmt::format("expected '{}', got '{}'", kFormatName, format.String()));
  }
  const Node version = root.Key("version");
  if (version.Integer() != kFormatVersion) {
    version.Fail(fmt::format("expected {} (this dexplan reads plan format version {})",
                             kFormatVersion, kFormatVersion));
  }
  const Node hand_name = root.Key("hand");
  if (hand_name.String() != hand.name()) {
    hand_name.Fail(fmt::format("expected '{}' (the problem's hand), got '{}'", hand.name(),
                               hand_name.String()));
  }
  Plan plan;
  plan.problem = root.Key("problem").String();
  plan.planner = root.Key("planner").String();
  plan.seed = root.Key("seed").Unsigned();
  // The goal record came later: plans of older versions lack it.
  if (root.Has("goal")) plan.goal = ParseGoal(root.Key("goal"), hand);
  plan.stats = ParseStatistics(root.Key("statistics"));
  const Node steps = root.Key("steps");
  const std::size_t n = steps.RequireArray();
  for (std::size_t i = 0; i < n; ++i) plan.steps.push_back(ParseStep(steps.Element(i), hand));
  const Node regrasps = root.Key("regrasps");
  if (regrasps.Integer() != plan.num_regrasps()) {
    regrasps.Fail(fmt::format("expected {} (the number of regrasp steps), got {}",
                              plan.num_regrasps(), regrasps.Integer()));
  }
  return plan;
}

std::string PlanStatisticsToJson(const PlanStatistics& stats, const PlanJsonOptions& options) {
  return StatisticsJson(stats, options.timings).dump();
}

PlanStatistics PlanStatisticsFromJson(const std::string& text, const std::string& source) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: invalid JSON: {}", source, e.what()));
  }
  return ParseStatistics(Node(json, "", &source));
}

void SavePlan(const Plan& plan, const HandModel& hand, const std::filesystem::path& file,
              const PlanJsonOptions& options) {
  const std::string text = PlanToJson(plan, hand, options);
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw InputError(fmt::format("{}: cannot write the plan file", file.string()));
}

Plan LoadPlan(const std::filesystem::path& file, const HandModel& hand) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read the plan file", file.string()));
  std::stringstream text;
  text << in.rdbuf();
  return PlanFromJson(text.str(), hand, file.string());
}

}  // namespace dexplan
