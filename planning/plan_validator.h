// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/problem.h"
#include "grasp/contact_model.h"
#include "planning/plan.h"

namespace dexplan {

/// Options of ValidatePlan(): how densely a plan is re-checked and with which tolerances.
/// The defaults re-check four times denser than the planner's own resolution
/// (PathResolution: 2 mm, 2 deg; FingerMotionOptions::resolution: 2 deg).
struct PlanValidationOptions {
  /// Contact model of the force-closure check (the seed paper's: point contact with
  /// friction, mu = 0.8, 8 cone edges).
  ContactModelOptions contact;
  /// A grasp is force closure when its Ferrari–Canny eps_L1 (qhull, grasp/quality.h) exceeds
  /// this (dimensionless, >= 0).
  double min_eps_l1 = 1e-6;
  /// Between two waypoints, checked samples differ by at most this much object translation
  /// (m), object rotation (rad) and joint motion (rad, max over all joints). Defaults 0.5 mm,
  /// 0.5 deg, 0.5 deg.
  double translation_step = 0.0005;
  double rotation_step = 0.5 * 3.14159265358979323846 / 180.0;
  double joint_step = 0.5 * 3.14159265358979323846 / 180.0;
  /// Upper bound on the samples of one segment between two waypoints.
  int max_samples_per_segment = 20000;
  /// Joint limits may be exceeded by this (rad).
  double limit_tolerance = 1e-9;
  /// A grasping fingertip must be within this (m) of its contact X_WO * p_OC at a waypoint
  /// (the planner's IK tolerance is 1e-6 m) ...
  double waypoint_contact_tolerance = 1e-5;
  /// ... and within this (m) between waypoints, where the joints are interpolated linearly
  /// and the tip drifts off the contact by a second-order amount. The same two bound how
  /// deep a regrasping fingertip may dip into the object (`penetration`).
  double interpolated_contact_tolerance = 5e-4;
  /// Contacts must lie within this (m) of the object surface.
  double surface_tolerance = 1e-6;
  /// Two contacts are the same when their points are within this (m): the grasp carried
  /// from step to step, the start and goal grasps.
  double contact_match_tolerance = 1e-6;
  /// Consecutive steps join, and a regrasp keeps the object pose and the other fingers'
  /// joints, to within this (m for translations, rad for rotations and joints). The default
  /// equals the planner's IK tolerance (ValidityOptions::ik_tolerance, 1e-6 m): a planner
  /// that re-solves IK at a step boundary moves the joints by far less; a larger jump is a
  /// discontinuity.
  double continuity_tolerance = 1e-6;
  /// The first and last object poses match the problem's start and goal to within this
  /// (m, rad).
  double endpoint_tolerance = 1e-6;
  /// Bodies must keep at least this clearance (m); 0 accepts touching, a negative value
  /// accepts penetration that deep.
  double collision_margin = 0.0;
  /// Smallest advance (m) of the sphere-traced capsule-against-object and -palm checks (a
  /// penetration shallower than half of this between two traced points may go unseen).
  double collision_min_step = 2e-4;
  /// If set, polled before every checked sample: when it returns true, ValidatePlan()
  /// returns at once with `interrupted` set and `passed` false (the failures found so far
  /// are kept). Lets a caller's time limit bound the check. Empty: never stops.
  std::function<bool()> stop;
  /// Threads that check the steps (1 to 64): the hulls of the force-closure checks and the
  /// samples of the steps are shared among them, each thread with geometry state of its
  /// own. The report is the same for any number (the failures are replayed in the order of
  /// the serial check), except which failures an interrupted check had found. `stop` is
  /// polled only on the calling thread.
  int threads = 1;

  /// @throws InputError naming `where` if a field is out of range.
  void Validate(const std::string& where = "validation") const;
};

/// One failed check, and where in the plan.
struct PlanValidationFailure {
  int step = -1;      ///< step index, -1 for the whole plan
  int waypoint = -1;  ///< the waypoint, when the failure is at one (else -1)
  int segment = -1;   ///< between waypoints `segment` and `segment + 1` (else -1)
  double s = 0.0;     ///< the parameter in [0, 1] along `segment`
  /// Stable check name: `structure`, `start`, `goal`, `continuity`, `grasp`, `surface`,
  /// `force_closure`, `joint_limits`, `collision`, `contact`, `regrasp_motion`,
  /// `regrasp_ends`, `penetration`.
  std::string check;
  std::string message;
  /// Samples of the same step where the same check failed for the same subject; the one
  /// reported is the worst (largest violation of a joint limit, contact tolerance or
  /// clearance; the first for the other checks).
  int occurrences = 1;

  /// One line, e.g. `step 3 segment 2 s=0.25: collision: east link 2 / object (clearance
  /// -1.2 mm)`.
  std::string Describe() const;
};

/// Outcome of ValidatePlan(): every failure found (not only the first) and what was checked.
struct PlanValidationReport {
  /// Every check ran and none failed.
  bool passed = false;
  /// PlanValidationOptions::stop ended the check before every sample was checked.
  bool interrupted = false;
  std::vector<PlanValidationFailure> failures;
  int steps = 0;
  int transfers = 0;
  int regrasps = 0;
  int waypoints = 0;
  std::int64_t samples = 0;          ///< configurations checked (waypoints + interpolated)
  std::int64_t fc_tests = 0;         ///< force-closure (qhull) evaluations
  /// Transfers whose force closure followed from a neighbouring regrasp's (its holding
  /// contacts are some of the transfer's, and they pass): no hull of their own.
  std::int64_t fc_implied = 0;
  std::int64_t collision_tests = 0;  ///< body-pair tests that were not culled
  std::int64_t contact_checks = 0;   ///< fingertip-on-contact checks
  /// The smallest eps_L1 of the steps' holding grasps (the plan's force-closure margin, in
  /// units of the summed normal force); infinity when no grasp was evaluated.
  double min_eps_l1 = std::numeric_limits<double>::infinity();

  /// True if some failure has this check name.
  bool Has(const std::string& check) const;
  /// The failures as lines (Describe()).
  std::string DescribeFailures() const;
};

/// Re-checks a plan against its problem (seed paper §II.A: transfer and regrasp paths),
/// independently of the planner: it shares the models (HandModel kinematics, ObjectModel
/// queries) but no acceptance code (no ValidityChecker, CollisionWorld, LocalPlanner or LP
/// force-closure test). Its CMake target, dexplan_plan_validator, links only core, grasp and
/// the plan type, so the build enforces that independence. Checks, at every waypoint and
/// at samples between waypoints (docs/plan-format.md, "Validation"):
/// - structure: joint and contact counts match the hand; every step has >= 2 waypoints;
/// - force closure of the holding contacts (eps_L1 of conv{w_ij} by qhull > min_eps_l1);
///   a transfer whose contacts include those of the regrasp next to it, which pass, passes
///   without a hull of its own (a larger set's hull contains the smaller's, so its eps_L1
///   is at least as large; `fc_implied` counts them);
/// - joint limits; no collision (own geometric tests: capsule segment–segment distances
///   between fingers, sphere tracing of capsule axes against the object's signed distance
///   and the palm box, object vertices against the palm box);
/// - transfer: every grasping fingertip on X_WO * p_OC;
/// - regrasp: object pose and the other fingers' joints constant, the moving finger's tip at
///   `from` first and `to` last, and never inside the object (while it moves, its tip
///   stretch is excluded from the capsule-against-object test, as for a grasping finger);
/// - continuity between steps, grasp carried over (after a regrasp the finger holds `to`);
/// - start at the problem's start (pose, grasp), end at its goal.
/// Allocates; a tool, not an inner loop.
/// @throws InputError if the options are invalid.
PlanValidationReport ValidatePlan(const Problem& problem, const Plan& plan,
                                  const PlanValidationOptions& options = {});

}  // namespace dexplan
