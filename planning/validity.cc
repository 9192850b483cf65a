// SPDX-License-Identifier: BSD-3-Clause
#include "planning/validity.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/option_table.h"

namespace dexplan {

std::vector<std::pair<std::string, IkEffort>> IkEffortNames() {
  return {{"single_descent", IkEffort::kSingleDescent}, {"full", IkEffort::kFull}};
}

const OptionTable<ValidityOptions>& ValidityOptionsTable() {
  using O = ValidityOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Struct("contact", &O::contact, ContactModelOptionsTable())
          .Struct("force_closure", &O::force_closure, ForceClosureOptionsTable())
          .Struct("ik", &O::ik, FingerIkOptionsTable())
          .Number("ik_tolerance", &O::ik_tolerance, Positive("a positive distance (m)"))
          .Choice("ik_fallback", &O::ik_fallback,
                  {{"never", O::IkFallback::kNever},
                   {"redundant_fingers", O::IkFallback::kRedundantFingers},
                   {"always", O::IkFallback::kAlways}})
          .Number("max_approach_angle", &O::max_approach_angle,
                  Interval(0.0, false, std::numbers::pi + 1e-12, true,
                           "an angle in (0, pi] (rad)"))
          .Number("force_closure_margin", &O::force_closure_margin,
                  Interval(0.0, true, 1.0, false, "a fraction in [0, 1)"));
  return table;
}

namespace {

// A grasping finger's distal link (from its last joint to the fingertip, world frame) and
// its dot product with the inward normal of its contact: the approach check's and
// ApproachAngle()'s one computation.
struct Approach {
  double link_length = 0.0;
  double dot = 0.0;  // link . inward normal
};

Approach DistalApproach(const FingerData& data, const Eigen::Isometry3d& X_WO,
                        const SurfacePoint& contact) {
  const Eigen::Vector3d link = data.p_WT - data.p_WJ[data.num_joints - 1];
  const Eigen::Vector3d n_W_inward = -(X_WO.linear() * contact.n_O);
  return {link.norm(), link.dot(n_W_inward)};
}

}  // namespace

double ApproachAngle(const HandModel& hand, int finger, const FingerJointVector& q,
                     const Eigen::Isometry3d& X_WO, const SurfacePoint& contact) {
  FingerData data;
  UpdateFingerKinematics(hand, finger, q, &data);
  const Approach a = DistalApproach(data, X_WO, contact);
  if (a.link_length <= 1e-12) return 0.0;
  return std::acos(std::clamp(a.dot / a.link_length, -1.0, 1.0));
}

double PlanMaxTipSlide(const std::vector<PlanStep>& steps, const HandModel& hand) {
  double worst = 0.0;
  FingerData data;
  for (const PlanStep& step : steps) {
    if (step.type != PlanStep::Type::kTransfer) continue;
    for (int f = 0; f < hand.num_fingers(); ++f) {
      const double r = hand.finger(f).tip_radius;
      if (!step.contacts[f] || r <= 0.0) continue;
      double slide = 0.0;
      Eigen::Vector3d previous = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < step.waypoints.size(); ++i) {
        const PlanWaypoint& w = step.waypoints[i];
        UpdateFingerKinematics(hand, f, w.q[f], &data);
        const Eigen::Isometry3d& X_WL = data.X_WL[data.num_joints - 1];
        // The contact's direction from the sphere's centre, in the distal link's frame.
        const Eigen::Vector3d u =
            (X_WL.linear().transpose() * (w.X_WO * step.contacts[f]->p_OS - data.p_WT))
                .normalized();
        if (i > 0) slide += r * std::atan2(previous.cross(u).norm(), previous.dot(u));
        previous = u;
      }
      worst = std::max(worst, slide);
    }
  }
  return worst;
}

double PlanMaxApproachAngle(const std::vector<PlanStep>& steps, const HandModel& hand) {
  double worst = 0.0;
  for (const PlanStep& step : steps) {
    for (const PlanWaypoint& w : step.waypoints) {
      for (int f = 0; f < hand.num_fingers(); ++f) {
        if (step.contacts[f]) {
          worst = std::max(worst, ApproachAngle(hand, f, w.q[f], w.X_WO, *step.contacts[f]));
        }
      }
    }
    if (step.type == PlanStep::Type::kRegrasp) {
      const PlanWaypoint& end = step.waypoints.back();
      worst = std::max(worst, ApproachAngle(hand, step.finger, end.q[step.finger], end.X_WO,
                                            step.to));
    }
  }
  return worst;
}

double PlanCriticalFriction(const std::vector<PlanStep>& steps, const ObjectModel& object,
                            const ContactModelOptions& model) {
  const WrenchScale scale = WrenchScale::FromObject(object);
  ForceClosureWorkspace workspace;
  std::vector<PointContact> contacts;
  double worst = 0.0;
  for (const PlanStep& step : steps) {
    contacts.clear();
    for (const std::optional<SurfacePoint>& c : step.contacts) {
      if (c) contacts.push_back({c->p_OS, -c->n_O});
    }
    worst = std::max(worst, CriticalFriction(contacts, model, scale, &workspace));
  }
  return worst;
}

ForceClosureResult TestForceClosureWithMargin(std::span<const PointContact> contacts,
                                              const ValidityOptions& options,
                                              const WrenchScale& scale,
                                              ForceClosureWorkspace* workspace) {
  ForceClosureResult result = TestForceClosure(contacts, options.contact, scale, workspace);
  if (!result.force_closure || options.force_closure_margin == 0.0 ||
      options.contact.type == ContactType::kFrictionless) {
    return result;
  }
  ContactModelOptions reduced = options.contact;
  reduced.mu *= 1.0 - options.force_closure_margin;
  for (double turn : {0.0, std::numbers::pi / options.contact.cone_edges}) {
    reduced.cone_phase = options.contact.cone_phase + turn;
    if (!TestForceClosure(contacts, reduced, scale, workspace).force_closure) {
      result.force_closure = false;
      break;
    }
  }
  return result;
}

void ValidityOptions::Validate(const std::string& where) const {
  ValidityOptionsTable().Validate(*this, where);
}

std::string_view ToString(ValidityFailure failure) {
  switch (failure) {
    case ValidityFailure::kNone:
      return "none";
    case ValidityFailure::kIk:
      return "ik";
    case ValidityFailure::kJointLimits:
      return "limits";
    case ValidityFailure::kApproach:
      return "approach";
    case ValidityFailure::kForceClosure:
      return "force_closure";
    case ValidityFailure::kCollision:
      return "collision";
  }
  return "unknown";
}

std::string ValidityReport::Describe(const HandModel& hand) const {
  const auto finger_name = [&] {
    return finger >= 0 && finger < hand.num_fingers() ? hand.finger(finger).name
                                                      : std::string("?");
  };
  switch (failure) {
    case ValidityFailure::kNone:
      return "valid";
    case ValidityFailure::kIk:
      return fmt::format("ik: {} cannot reach its contact (closest {:.3g} mm)", finger_name(),
                         residual * 1e3);
    case ValidityFailure::kJointLimits:
      return fmt::format("limits: {} is outside its joint limits", finger_name());
    case ValidityFailure::kApproach:
      return fmt::format("approach: {} reaches its contact from inside the object",
                         finger_name());
    case ValidityFailure::kForceClosure:
      if (d_star > 0.0) {
        // The LP margin is positive: the wrench rank, or a test with the friction reduced by
        // force_closure_margin, failed.
        return fmt::format(
            "force_closure: the grasp is not force closure (d* = {:.3g}, but rank < 6 or not "
            "with mu reduced by force_closure_margin)",
            d_star);
      }
      return fmt::format("force_closure: the grasp is not force closure (d* = {:.3g})", d_star);
    case ValidityFailure::kCollision:
      return fmt::format("collision: {} / {}", DescribeBody(hand, a), DescribeBody(hand, b));
  }
  return "unknown";
}

ValidityChecker::ValidityChecker(const HandModel& hand, const ObjectModel& object,
                                 const ValidityOptions& options)
    : hand_(&hand),
      object_(&object),
      options_(options),
      fc_workspace_(hand.num_fingers() * PrimitiveWrenchesPerContact(options.contact),
                    options.force_closure),
      wrench_scale_(WrenchScale::FromObject(object)),
      world_(hand, object),
      data_(hand) {
  options_.Validate("validity");
  FingerIkOptions single_descent = options_.ik;
  single_descent.max_restarts = 0;
  single_descent.descent_damping = 0.0;
  for (int f = 0; f < hand.num_fingers(); ++f) {
    single_descent_ik_.push_back(std::make_unique<FastFingerIk>(hand, f, single_descent));
    const bool fallback =
        options_.ik_fallback == ValidityOptions::IkFallback::kAlways ||
        (options_.ik_fallback == ValidityOptions::IkFallback::kRedundantFingers &&
         hand.num_joints(f) > 3);
    if (fallback) {
      ik_.push_back(std::make_unique<CombinedFingerIk>(hand, f, options_.ik));
    } else {
      ik_.push_back(std::make_unique<FastFingerIk>(hand, f, options_.ik));
    }
  }
  contact_buffer_.reserve(hand.num_fingers());
}

ValidityChecker::~ValidityChecker() = default;

ValidityReport ValidityChecker::SolveFingertip(ManipulationConfiguration* config, int finger,
                                              const Eigen::Vector3d& p_WT, IkEffort effort) {
  ValidityReport report;
  ++counters_.ik_solves;
  FingerIkSolver& solver =
      effort == IkEffort::kSingleDescent ? *single_descent_ik_[finger] : *ik_[finger];
  const FingerIkResult ik = solver.Solve(p_WT, config->q[finger]);
  config->q[finger] = ik.q;
  if (ik.residual > options_.ik_tolerance || !hand_->WithinLimits(finger, ik.q, 1e-9)) {
    report.failure = ValidityFailure::kIk;
    report.finger = finger;
    report.residual = ik.residual;
  }
  return report;
}

ValidityReport ValidityChecker::SolveFinger(ManipulationConfiguration* config, int finger,
                                           IkEffort effort) {
  DEXPLAN_DEMAND(config->contacts[finger].has_value());
  const SurfacePoint& contact = *config->contacts[finger];
  ValidityReport report = SolveFingertip(
      config, finger, config->X_WO * hand_->finger(finger).TipCentreAt(contact.p_OS, contact.n_O),
      effort);
  if (!report.valid()) return report;
  if (options_.max_approach_angle < std::numbers::pi) {
    FingerData& data = data_.fingers[finger];
    UpdateFingerKinematics(*hand_, finger, config->q[finger], &data);
    const Approach a = DistalApproach(data, config->X_WO, contact);
    // A zero-length distal stretch gives no direction: nothing to check.
    if (a.link_length > 1e-12 && a.dot < a.link_length * std::cos(options_.max_approach_angle)) {
      report.failure = ValidityFailure::kApproach;
      report.finger = finger;
    }
  }
  return report;
}

ValidityReport ValidityChecker::TestContactBuffer() {
  ++counters_.fc_tests;
  const ForceClosureResult fc =
      TestForceClosureWithMargin(contact_buffer_, options_, wrench_scale_, &fc_workspace_);
  ValidityReport report;
  report.d_star = fc.d_star;
  if (!fc.force_closure) report.failure = ValidityFailure::kForceClosure;
  return report;
}

ValidityReport ValidityChecker::CheckForceClosure(const std::vector<SurfacePoint>& contacts) {
  contact_buffer_.clear();
  for (const SurfacePoint& c : contacts) contact_buffer_.push_back({c.p_OS, -c.n_O});
  return TestContactBuffer();
}

ValidityReport ValidityChecker::CheckForceClosure(const ManipulationConfiguration& config,
                                                  int without) {
  contact_buffer_.clear();
  for (int f = 0; f < config.num_fingers(); ++f) {
    const std::optional<SurfacePoint>& c = config.contacts[f];
    if (c && f != without) contact_buffer_.push_back({c->p_OS, -c->n_O});
  }
  return TestContactBuffer();
}

void ValidityChecker::PlaceInWorld(const ManipulationConfiguration& config) {
  world_.SetObjectPose(config.X_WO);
  for (int f = 0; f < hand_->num_fingers(); ++f) {
    UpdateFingerKinematics(*hand_, f, config.q[f], &data_.fingers[f]);
    world_.SetFinger(f, data_.fingers[f], config.grasping(f));
  }
}

namespace {

ValidityReport FromCollision(const CollisionReport& collision) {
  ValidityReport report;
  if (collision.in_collision) {
    report.failure = ValidityFailure::kCollision;
    report.a = collision.a;
    report.b = collision.b;
  }
  return report;
}

}  // namespace

ValidityReport ValidityChecker::CheckCollision(const ManipulationConfiguration& config) {
  PlaceInWorld(config);
  ++counters_.collision_checks;
  return FromCollision(world_.CheckCollision());
}

ValidityReport ValidityChecker::CheckFingerCollision(const ManipulationConfiguration& config,
                                                     int finger, bool exclude_tip) {
  PlaceInWorld(config);
  if (exclude_tip) world_.SetFinger(finger, data_.fingers[finger], /*grasping=*/true);
  ++counters_.collision_checks;
  return FromCollision(world_.CheckFinger(finger));
}

ValidityReport ValidityChecker::Check(ManipulationConfiguration* config) {
  DEXPLAN_DEMAND(config->num_fingers() == hand_->num_fingers());
  for (int f = 0; f < hand_->num_fingers(); ++f) {
    if (config->grasping(f)) {
      const ValidityReport ik = SolveFinger(config, f);
      if (!ik.valid()) return ik;
    } else if (!hand_->WithinLimits(f, config->q[f], 1e-9)) {
      ValidityReport report;
      report.failure = ValidityFailure::kJointLimits;
      report.finger = f;
      return report;
    }
  }
  const ValidityReport fc = CheckForceClosure(*config);
  if (!fc.valid()) return fc;
  ValidityReport collision = CheckCollision(*config);
  collision.d_star = fc.d_star;
  return collision;
}

}  // namespace dexplan
