// SPDX-License-Identifier: BSD-3-Clause
#include "planning/local_paths.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <optional>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/option_table.h"
#include "core/se3.h"

namespace dexplan {
namespace {

PlanningCounters Difference(const PlanningCounters& after, const PlanningCounters& before) {
  PlanningCounters d;
  d.ik_solves = after.ik_solves - before.ik_solves;
  d.fc_tests = after.fc_tests - before.fc_tests;
  d.collision_checks = after.collision_checks - before.collision_checks;
  return d;
}

double ContactRadius(const ManipulationConfiguration& config) {
  double r = 0.0;
  for (const auto& c : config.contacts) {
    if (c) r = std::max(r, c->p_OS.norm());
  }
  return r;
}

// Checks configurations 1..n-1 of a path in bisection order (the midpoint first, then the
// quarter points, ...), each warm-started from the interval end it splits. `make(i, warm)`
// builds configuration i from the warm start's joints; `check(config)` validates it.
// Configurations 0 and n are given. Fills `out` (n + 1 entries) on success.
//
// A grasping finger with more than three joints is redundant for a point contact: its IK
// has a continuum of solutions and returns the one nearest its warm start. Its warm start
// at the midpoint is therefore the mean of the joints at both ends of the interval, so that
// neighbouring configurations lie on one stretch of the self-motion manifold. Started from
// the lower end alone, two neighbours could come from warm starts half the path apart and
// land far apart on it; the joints interpolated between them (as the plan validator does)
// then leave the contact (a 0.6-1.1 mm gap on the Allegro-like hand's thumb). Fingers of
// three joints or fewer keep the lower end's joints.
template <typename Make, typename Check>
bool CheckInBisectionOrder(const HandModel& hand, int n, Make make, Check check,
                           std::vector<ManipulationConfiguration>* out, int* failed_index,
                           ValidityReport* reason, const std::function<bool()>& stop) {
  std::deque<std::pair<int, int>> intervals;
  intervals.emplace_back(0, n);
  while (!intervals.empty()) {
    const auto [lo, hi] = intervals.front();
    intervals.pop_front();
    if (hi - lo < 2) continue;
    const int mid = (lo + hi) / 2;
    if (stop && stop()) {  // the caller's deadline: the path counts as not valid
      *failed_index = mid;
      return false;
    }
    (*out)[mid] = make(mid, (*out)[lo]);
    ManipulationConfiguration& c = (*out)[mid];
    for (int f = 0; f < c.num_fingers(); ++f) {
      if (c.grasping(f) && hand.num_joints(f) > 3) {
        c.q[f] = 0.5 * ((*out)[lo].q[f] + (*out)[hi].q[f]);
      }
    }
    const ValidityReport report = check(&(*out)[mid]);
    if (!report.valid()) {
      *failed_index = mid;
      *reason = report;
      return false;
    }
    intervals.emplace_back(lo, mid);
    intervals.emplace_back(mid, hi);
  }
  return true;
}

// Whether a fingertip `distance` (m) from where it should be halfway between two path steps
// exceeds `max_deviation`; if so, `reason` says so (kIk, the finger, the distance as residual).
bool TipDeviates(int finger, double distance, double max_deviation, ValidityReport* reason) {
  if (!(distance > max_deviation)) return false;
  reason->failure = ValidityFailure::kIk;
  reason->finger = finger;
  reason->residual = distance;
  return true;
}

// The first step i of `configs` (from configuration i to i + 1) at whose midpoint, joints
// and object pose halfway, a grasping fingertip is farther than `max_deviation` from the
// mean of its contact's tip points at both ends (object frame); -1 if none. Sets `reason`
// (kIk, the finger, the distance as residual) for that step.
int FirstDeviatingStep(const HandModel& hand,
                       const std::vector<ManipulationConfiguration>& configs,
                       double max_deviation, ValidityReport* reason) {
  for (std::size_t i = 0; i + 1 < configs.size(); ++i) {
    const ManipulationConfiguration& a = configs[i];
    const ManipulationConfiguration& b = configs[i + 1];
    const Eigen::Isometry3d X_OW_mid = InterpolatePose(a.X_WO, b.X_WO, 0.5).inverse();
    for (int f = 0; f < a.num_fingers(); ++f) {
      if (!a.grasping(f) || !b.grasping(f)) continue;
      const FingerModel& finger = hand.finger(f);
      const Eigen::Vector3d c_O =
          0.5 * (finger.TipCentreAt(a.contacts[f]->p_OS, a.contacts[f]->n_O) +
                 finger.TipCentreAt(b.contacts[f]->p_OS, b.contacts[f]->n_O));
      const FingerJointVector q_mid = 0.5 * (a.q[f] + b.q[f]);
      const double d = (X_OW_mid * FingertipPosition(hand, f, q_mid) - c_O).norm();
      if (TipDeviates(f, d, max_deviation, reason)) return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace

bool LocalPlanner::Identical(const ManipulationConfiguration& a,
                             const ManipulationConfiguration& b) {
  if (!(a.X_WO.matrix() == b.X_WO.matrix()) || a.q.size() != b.q.size() ||
      a.contacts.size() != b.contacts.size()) {
    return false;
  }
  for (std::size_t f = 0; f < a.q.size(); ++f) {
    if (a.q[f].size() != b.q[f].size() || !(a.q[f] == b.q[f])) return false;
  }
  for (std::size_t f = 0; f < a.contacts.size(); ++f) {
    const auto& ca = a.contacts[f];
    const auto& cb = b.contacts[f];
    if (ca.has_value() != cb.has_value()) return false;
    if (ca && (ca->p_OS != cb->p_OS || ca->n_O != cb->n_O || ca->face != cb->face)) {
      return false;
    }
  }
  return true;
}

const OptionTable<PathResolution>& PathResolutionTable() {
  using O = PathResolution;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Number("contact_step", &O::contact_step, Positive("a positive number"))
          .Number("translation_step", &O::translation_step, Positive("a positive number"))
          .Number("rotation_step", &O::rotation_step, Positive("a positive number"))
          .Number("fingertip_step", &O::fingertip_step, Positive("a positive number"))
          .Integer("max_steps", &O::max_steps, AtLeast(1));
  return table;
}

void PathResolution::Validate(const std::string& where) const {
  PathResolutionTable().Validate(*this, where);
}

const OptionTable<LocalPlannerOptions>& LocalPlannerOptionsTable() {
  using O = LocalPlannerOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Struct("resolution", &O::resolution, PathResolutionTable())
          .Number("lift_height", &O::lift_height, Positive("a positive distance (m)"))
          .Struct("finger_motion", &O::finger_motion, FingerMotionOptionsTable())
          .Number("max_tip_deviation", &O::max_tip_deviation,
                  Positive("a positive distance (m)"))
          .Choice("transfer_ik", &O::transfer_ik,
                  IkEffortNames());
  return table;
}

void LocalPlannerOptions::Validate(const std::string& where) const {
  LocalPlannerOptionsTable().Validate(*this, where);
}

LocalPlanner::LocalPlanner(ValidityChecker* checker, SurfacePathFactory* paths,
                           const LocalPlannerOptions& options)
    : checker_(checker), paths_(paths), options_(options) {
  DEXPLAN_DEMAND(checker_ != nullptr && paths_ != nullptr);
  options_.Validate("local_planner");
}

int LocalPlanner::NumSteps(double contact_travel, double translation, double rotation,
                           double contact_radius) const {
  const PathResolution& r = options_.resolution;
  const double tip_travel = translation + rotation * contact_radius + contact_travel;
  const double pieces =
      std::max({contact_travel / r.contact_step, translation / r.translation_step,
                rotation / r.rotation_step, tip_travel / r.fingertip_step, 1.0});
  return std::clamp(static_cast<int>(std::ceil(pieces - 1e-9)), 1, r.max_steps);
}

LocalPathResult LocalPlanner::CheckLinearPath(const ManipulationConfiguration& a,
                                              const ManipulationConfiguration& b) {
  DEXPLAN_DEMAND(a.num_fingers() == b.num_fingers());
  const PlanningCounters before = checker_->counters();
  LocalPathResult result;
  const int num_fingers = a.num_fingers();
  std::vector<std::optional<SurfacePath>> contact_paths(num_fingers);
  double contact_travel = 0.0;
  for (int f = 0; f < num_fingers; ++f) {
    DEXPLAN_DEMAND(a.grasping(f) == b.grasping(f));
    if (!a.grasping(f)) continue;
    SurfacePathResult path = paths_->MakePath(*a.contacts[f], *b.contacts[f]);
    if (path.status != SolverStatus::kSuccess) {
      result.invalid_s = 0.0;
      result.reason.failure = ValidityFailure::kIk;
      result.reason.finger = f;
      result.spent = Difference(checker_->counters(), before);
      return result;
    }
    contact_travel = std::max(contact_travel, path.path.length());
    contact_paths[f] = std::move(path.path);
  }
  const double translation = (a.X_WO.translation() - b.X_WO.translation()).norm();
  const double rotation = RotationAngle(a.X_WO.linear().transpose() * b.X_WO.linear());
  const int n = NumSteps(contact_travel, translation, rotation,
                         std::max(ContactRadius(a), ContactRadius(b)));

  std::vector<ManipulationConfiguration>& configs = result.configurations;
  configs.resize(n + 1);
  configs[0] = a;
  configs[n] = b;
  // Free fingers move linearly in joint space between the endpoints.
  auto make = [&](int i, const ManipulationConfiguration& warm) {
    const double s = static_cast<double>(i) / n;
    ManipulationConfiguration c = warm;
    c.X_WO = InterpolatePose(a.X_WO, b.X_WO, s);
    for (int f = 0; f < num_fingers; ++f) {
      if (contact_paths[f]) {
        c.contacts[f] = contact_paths[f]->Evaluate(s);
      } else {
        c.q[f] = a.q[f] + (b.q[f] - a.q[f]) * s;
      }
    }
    return c;
  };
  int failed = -1;
  const bool ok = CheckInBisectionOrder(
      checker_->hand(), n, make, [&](ManipulationConfiguration* c) { return checker_->Check(c); },
      &configs, &failed, &result.reason, stop_);
  result.valid = ok;
  if (ok) {
    failed = FirstDeviatingStep(checker_->hand(), configs, options_.max_tip_deviation,
                                &result.reason);
    result.valid = failed < 0;
  }
  if (!result.valid) {
    result.invalid_s = static_cast<double>(failed) / n;
    result.configurations.clear();
  }
  result.spent = Difference(checker_->counters(), before);
  return result;
}

LocalPathResult LocalPlanner::CheckTransfer(const ManipulationConfiguration& a,
                                            const Eigen::Isometry3d& X_WO_end) {
  const PlanningCounters before = checker_->counters();
  LocalPathResult result;
  // The contacts do not move in the object frame: force closure holds everywhere or nowhere.
  const ValidityReport fc = checker_->CheckForceClosure(a);
  if (!fc.valid()) {
    result.invalid_s = 0.0;
    result.reason = fc;
    result.spent = Difference(checker_->counters(), before);
    return result;
  }
  const double translation = (a.X_WO.translation() - X_WO_end.translation()).norm();
  const double rotation = RotationAngle(a.X_WO.linear().transpose() * X_WO_end.linear());
  const int n = NumSteps(0.0, translation, rotation, ContactRadius(a));
  std::vector<ManipulationConfiguration>& configs = result.configurations;
  configs.resize(n + 1);
  configs[0] = a;
  auto make = [&](int i, const ManipulationConfiguration& warm) {
    ManipulationConfiguration c = warm;
    c.X_WO = InterpolatePose(a.X_WO, X_WO_end, static_cast<double>(i) / n);
    return c;
  };
  auto check = [&](ManipulationConfiguration* c) {
    for (int f : c->GraspingFingers()) {
      const ValidityReport ik = checker_->SolveFinger(c, f, options_.transfer_ik);
      if (!ik.valid()) return ik;
    }
    return checker_->CheckCollision(*c);
  };
  // The end is not a node yet: check it first, then the inside in bisection order.
  configs[n] = make(n, a);
  int failed = -1;
  ValidityReport end_report = check(&configs[n]);
  bool ok = end_report.valid();
  if (!ok) {
    failed = n;
    result.reason = end_report;
  } else {
    ok = CheckInBisectionOrder(checker_->hand(), n, make, check, &configs, &failed,
                               &result.reason, stop_);
  }
  result.valid = ok;
  if (!ok) {
    result.invalid_s = static_cast<double>(failed) / n;
    result.configurations.clear();
  } else {
    // The path starts exactly where the caller is: re-solving IK at s = 0 from another warm
    // start can move the joints near ill-conditioned configurations, a jump between
    // consecutive plan steps.
    configs.front().q = a.q;
    failed = FirstDeviatingStep(checker_->hand(), configs, options_.max_tip_deviation,
                                &result.reason);
    if (failed >= 0) {
      result.valid = false;
      result.invalid_s = static_cast<double>(failed) / n;
      result.configurations.clear();
    }
  }
  result.spent = Difference(checker_->counters(), before);
  return result;
}

bool LocalPlanner::FingertipLine(ManipulationConfiguration* config, int finger,
                                 const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                 std::vector<FingerJointVector>* path, ValidityReport* reason) {
  const int n = std::max(
      1, static_cast<int>(std::ceil((to - from).norm() / options_.resolution.fingertip_step)));
  const std::size_t first = path->size();
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector3d p = from + (to - from) * (static_cast<double>(i) / n);
    // Each step starts IK from the joints of the step before, one fingertip_step away: one
    // descent reaches it or nothing near does (the IK's restarts would land on another
    // posture, a jump that the deviation check below rejects anyway).
    *reason = checker_->SolveFingertip(config, finger, p,
                                       i == 0 ? IkEffort::kFull : IkEffort::kSingleDescent);
    if (!reason->valid()) return false;
    *reason = checker_->CheckFingerCollision(*config, finger, /*exclude_tip=*/true);
    if (!reason->valid()) return false;
    if (path->size() > first) {
      // Halfway in joints between two points of the line, the fingertip must stay near
      // the line (max_tip_deviation): IK of a redundant finger can jump to another
      // stretch of its self-motion manifold at a joint limit, and the joints interpolated
      // across the jump swing the fingertip (and its sphere, into the object).
      const FingerJointVector q_mid = 0.5 * (path->back() + config->q[finger]);
      const Eigen::Vector3d p_prev = from + (to - from) * (static_cast<double>(i - 1) / n);
      const double d =
          (FingertipPosition(checker_->hand(), finger, q_mid) - 0.5 * (p_prev + p)).norm();
      if (TipDeviates(finger, d, options_.max_tip_deviation, reason)) return false;
    }
    path->push_back(config->q[finger]);
  }
  return true;
}

std::vector<FingerJointVector> LocalPlanner::DetourVias(const ManipulationConfiguration& held,
                                                       int finger, const FingerJointVector& q_a,
                                                       const FingerJointVector& q_b) {
  const HandModel& hand = checker_->hand();
  const Eigen::Vector3d c = held.X_WO * checker_->object().reference_point();
  const Eigen::Vector3d p_a = FingertipPosition(hand, finger, q_a);
  const Eigen::Vector3d p_b = FingertipPosition(hand, finger, q_b);
  const Eigen::Vector3d out = 0.5 * (p_a + p_b) - c;
  std::vector<FingerJointVector> vias;
  if (out.norm() < 1e-9) return vias;
  const double radius = std::max((p_a - c).norm(), (p_b - c).norm());
  for (double beyond : {0.0, options_.lift_height}) {
    ManipulationConfiguration moving = held;
    moving.q[finger] = 0.5 * (q_a + q_b);
    if (checker_->SolveFingertip(&moving, finger, c + (radius + beyond) * out.normalized(),
                                 IkEffort::kSingleDescent)
            .valid()) {
      vias.push_back(moving.q[finger]);
    }
  }
  return vias;
}

RegraspResult LocalPlanner::PlanRegrasp(const ManipulationConfiguration& a, int finger,
                                        const SurfacePoint& new_contact, std::uint64_t seed) {
  DEXPLAN_DEMAND(finger >= 0 && finger < a.num_fingers() && a.grasping(finger));
  const PlanningCounters before = checker_->counters();
  RegraspResult result;
  result.finger = finger;
  std::int64_t motion_checks = 0;  // PlanFingerMotion counts its own collision checks
  auto finish = [&](std::string message) {
    result.message = std::move(message);
    result.spent = Difference(checker_->counters(), before);
    result.spent.collision_checks += motion_checks;
    return result;
  };

  // The other fingers hold the object alone while this one moves.
  result.reason = checker_->CheckForceClosure(a, finger);
  if (!result.reason.valid()) return finish("the other fingers are not force closure");
  ManipulationConfiguration held = a;
  held.contacts[finger].reset();

  const SurfacePoint& old_contact = *a.contacts[finger];
  // Fingertip (tip point) positions at the two contacts: the tip sphere's centre.
  const FingerModel& model = checker_->hand().finger(finger);
  const Eigen::Vector3d p_from = a.X_WO * model.TipCentreAt(old_contact.p_OS, old_contact.n_O);
  const Eigen::Vector3d n_from = a.X_WO.linear() * old_contact.n_O;
  const Eigen::Vector3d p_to = a.X_WO * model.TipCentreAt(new_contact.p_OS, new_contact.n_O);
  const Eigen::Vector3d n_to = a.X_WO.linear() * new_contact.n_O;

  // A straight fingertip line off a contact: the lift-off, and, computed backwards from the
  // new contact (so that it ends exactly there) and reversed, the landing. Every step of the
  // line must pass IK and the collision check without the fingertip stretch; the lifted end
  // must also be free with the stretch included (the free motion checks the whole finger),
  // which a link approaching the surface at a slant may only be higher up or in another
  // direction. Tries, in order, until one passes: the surface normal, back along the distal
  // link and halfway between (these two only when the link points out of the surface), all
  // at the lift height; then the normal at twice and at half the lift height. A fingertip
  // drawn straight off along the normal can swing its distal link into a curved body; one
  // drawn back along the link cannot.
  FingerData tip_data;
  auto off_the_surface = [&](const FingerJointVector& q_on, const Eigen::Vector3d& p,
                             const Eigen::Vector3d& n, std::vector<FingerJointVector>* path) {
    UpdateFingerKinematics(checker_->hand(), finger, q_on, &tip_data);
    Eigen::Vector3d back = tip_data.p_WJ[tip_data.num_joints - 1] - tip_data.p_WT;
    std::vector<Eigen::Vector3d> directions = {n};
    if (back.norm() > 1e-9 && back.normalized().dot(n) > 0.0) {
      back.normalize();
      directions.push_back(back);
      directions.push_back((n + back).normalized());
    }
    const double h = options_.lift_height;
    std::vector<std::pair<Eigen::Vector3d, double>> tries;
    for (const Eigen::Vector3d& d : directions) tries.emplace_back(d, h);
    tries.emplace_back(n, 2.0 * h);
    tries.emplace_back(n, 0.5 * h);
    for (const auto& [d, height] : tries) {
      path->clear();
      ManipulationConfiguration moving = held;
      moving.q[finger] = q_on;
      if (!FingertipLine(&moving, finger, p, p + height * d, path, &result.reason)) continue;
      result.reason = checker_->CheckFingerCollision(moving, finger, /*exclude_tip=*/false);
      if (result.reason.valid()) return true;
    }
    return false;
  };
  // The landing side first: the lift-off and the landing are independent, and the landing
  // (at a new, untested contact) fails far more often, so this order reaches the same
  // verdict with less work.
  // Warm-start the landing from the configuration that solves the new contact itself.
  ManipulationConfiguration landing = held;
  landing.q[finger] = a.q[finger];
  result.reason = checker_->SolveFingertip(&landing, finger, p_to);
  if (!result.reason.valid()) {
    return finish("the new contact is out of reach: " + result.reason.Describe(checker_->hand()));
  }
  const FingerJointVector q_at_new = landing.q[finger];
  std::vector<FingerJointVector> lift, land;
  if (!off_the_surface(q_at_new, p_to, n_to, &land)) {
    return finish("the fingertip cannot reach above its new contact: " +
                  result.reason.Describe(checker_->hand()));
  }
  std::reverse(land.begin(), land.end());
  // The lift-off depends only on `a` and the finger: the planner tries one finger of one
  // configuration towards several new contacts in a row, so the last kRecentLiftOffs
  // lift-offs are kept and reused.
  const LiftOff* cached = nullptr;
  for (const LiftOff& entry : recent_lift_offs_) {
    if (entry.finger == finger && Identical(entry.from, a)) cached = &entry;
  }
  if (cached == nullptr) {
    LiftOff entry;
    entry.finger = finger;
    entry.from = a;
    entry.ok = off_the_surface(a.q[finger], p_from, n_from, &entry.path);
    entry.reason = result.reason;
    if (recent_lift_offs_.size() >= kRecentLiftOffs) recent_lift_offs_.pop_front();
    recent_lift_offs_.push_back(std::move(entry));
    cached = &recent_lift_offs_.back();
  }
  result.reason = cached->reason;
  if (!cached->ok) {
    return finish("the fingertip cannot lift off its contact: " +
                  result.reason.Describe(checker_->hand()));
  }
  lift = cached->path;

  // The configuration after the regrasp must be valid as a whole (checked before the free
  // motion, which costs more).
  ManipulationConfiguration end = a;
  end.contacts[finger] = new_contact;
  end.q[finger] = q_at_new;
  result.reason = checker_->Check(&end);
  if (!result.reason.valid()) {
    return finish("the configuration after the regrasp is invalid: " +
                  result.reason.Describe(checker_->hand()));
  }

  // The free motion between the two, with the other fingers and the object in place. The
  // straight joint-space segment mostly fails where the fingertip would cut through the
  // object on its way round it; before RRT-Connect, the motion tries a detour through the
  // fingertip above the midpoint of the two lifted fingertips, pushed out from the object's
  // reference point to the farther one's distance, then lift_height beyond (DetourVias).
  const std::vector<FingerJointVector> vias = DetourVias(held, finger, lift.back(), land.front());
  checker_->PlaceInWorld(held);
  const FingerMotionResult motion =
      PlanFingerMotion(checker_->hand(), finger, lift.back(), land.front(),
                       &checker_->collision_world(), seed, options_.finger_motion, stop_, vias);
  motion_checks = motion.collision_checks;
  if (!motion.solved) {
    result.reason.failure = ValidityFailure::kCollision;
    return finish("no collision-free finger motion: " + motion.message);
  }

  // Exact continuity with the configurations before and after (IK re-solves can move the
  // joints slightly): the path starts at a's joints, and `end` keeps the joints the landing
  // ended with and the other fingers' joints of a.
  lift.front() = a.q[finger];
  end.q = a.q;
  end.q[finger] = land.back();
  result.joint_path = std::move(lift);
  result.lift_end = static_cast<int>(result.joint_path.size()) - 1;
  result.joint_path.insert(result.joint_path.end(), motion.path.begin() + 1,
                           motion.path.end() - 1);
  result.land_start = static_cast<int>(result.joint_path.size());
  result.joint_path.insert(result.joint_path.end(), land.begin(), land.end());
  result.end = std::move(end);
  result.valid = true;
  return finish("");
}

}  // namespace dexplan
