// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/hand_model.h"
#include "core/object_model.h"
#include "grasp/contact_model.h"
#include "grasp/force_closure.h"
#include "planning/collision.h"
#include "planning/configuration.h"
#include "planning/plan.h"
#include "solvers/finger_ik.h"

namespace dexplan {

template <typename Options>
class OptionTable;

/// How much work a fingertip IK solve may spend (ValidityChecker::SolveFinger).
enum class IkEffort {
  /// The IK as `ValidityOptions::ik` configures it: a damped Gauss-Newton descent from the
  /// warm start, then restarts and gradient-like descents while the target looks out of
  /// reach (FastFingerIk).
  kFull,
  /// One damped Gauss-Newton descent from the warm start, no restarts: for callers that
  /// draw the warm start themselves and draw again when it fails (the node sampler), or
  /// that follow a path in small steps. A target out of reach then costs one descent
  /// instead of up to 3 × (max_restarts + 1) of them (27 with the defaults: the first, one
  /// from each restart seed, then a damped and a polishing one from q_ref and each seed).
  /// Only FastFingerIk runs: `ValidityOptions::ik_fallback` does not apply.
  kSingleDescent,
};

/// The option names of IkEffort (`single_descent`, `full`), for the option tables that
/// choose one.
std::vector<std::pair<std::string, IkEffort>> IkEffortNames();

/// Options of the validity check of one configuration.
struct ValidityOptions {
  /// Contact model of the force-closure test (point contact with friction, mu = 0.8, 8 cone
  /// edges: the seed paper's).
  ContactModelOptions contact;
  ForceClosureOptions force_closure;
  FingerIkOptions ik;
  /// Largest accepted fingertip-to-contact distance (m) after IK.
  double ik_tolerance = 1e-6;
  /// Which fingers' IK falls back to Ipopt (CombinedFingerIk) when the fast solver fails.
  /// A finger with at most 3 joints reaching a point has finitely many solutions, which the
  /// fast solver's restarts cover, so Ipopt only adds cost there (docs/BENCHMARKS.md, "IK
  /// fallback"). Redundant fingers could stall on joint limits where Ipopt still found a
  /// solution, until the fast solver's SQP polish (issue H): it now solves 100 % of 10,000
  /// reachable targets of a 4-joint finger. The fallback runs on near misses, which on a
  /// redundant finger are mostly targets just out of reach, where Ipopt fails too: on the
  /// Allegro-like ball task (fixed-pose sampler, seeds 1-3) `redundant_fingers` took 2.0-3.5 s
  /// per plan and `never` 0.4-1.5 s, with identical plans and work counts
  /// (docs/BENCHMARKS.md). Hence the default `never`; Ipopt remains the formulation.
  enum class IkFallback { kNever, kRedundantFingers, kAlways };
  IkFallback ik_fallback = IkFallback::kNever;
  /// A grasping finger must reach its contact from outside the object: the angle between
  /// its distal link (from the last joint to the tip) and the inward surface normal must be
  /// below this (rad, in (0, pi]). The collision check ignores the fingertip stretch, so
  /// without this a thin object could be touched from its far side through itself. pi
  /// disables the check. The default, 90 degrees, is where a rounded fingertip's cap ends:
  /// a fingertip sphere touches the surface at the point of the sphere whose direction from
  /// its centre is the inward normal, which lies on the hemisphere in front of the distal
  /// link exactly when this angle is at most 90 degrees; beyond it the link's side would
  /// touch. A tighter bound costs regrasps (70 degrees: 26 %, 19 % and 7 % more on the
  /// sphere, the box and the pencil; docs/BENCHMARKS.md, "How steeply fingertips meet the
  /// surface").
  double max_approach_angle = 1.5707963267948966;
  /// A grasp is force closure only if it stays so with the friction coefficient reduced by
  /// this fraction (in [0, 1)), both with the cone's edges where `contact` puts them and
  /// turned by half an edge spacing (TestForceClosureWithMargin). 0 tests `contact` alone.
  /// Without a margin, grasps that are force closure only for a friction coefficient a few
  /// percent under the model's, whose verdict flips when the linearised cone turns, pass:
  /// they hold on paper and slip on a real hand.
  double force_closure_margin = 0.1;

  /// @throws InputError naming `where` if a field is out of range.
  void Validate(const std::string& where) const;
};

/// The force-closure test of `contacts` under `options.contact`, and, if that passes and
/// options.force_closure_margin > 0 (for a model with friction), under the same model with
/// mu * (1 - margin), at the model's cone phase and at that phase + pi / cone_edges: all
/// three must pass. The result is the first test's (its d_star), with force_closure false
/// when a reduced test fails. With a margin of at least 1 - cos(pi / cone_edges) (7.6 % for
/// 8 edges) both reduced cones lie inside the model's linearised cone, and inside the true
/// cone of mu * (1 - margin) up to the linearisation. Allocation-free within the workspace's
/// size.
ForceClosureResult TestForceClosureWithMargin(std::span<const PointContact> contacts,
                                              const ValidityOptions& options,
                                              const WrenchScale& scale,
                                              ForceClosureWorkspace* workspace);

/// The smallest friction coefficient at which the holding grasp of every step of a plan is
/// force closure under `model` (CriticalFriction() of each step's contacts, the largest of
/// them; +inf if one is not force closure at model.mu; 0 without steps). Contacts as the
/// steps give them (object frame, outward normals).
double PlanCriticalFriction(const std::vector<PlanStep>& steps, const ObjectModel& object,
                            const ContactModelOptions& model);

/// The angle (rad, in [0, pi]) between finger `finger`'s distal link (from its last joint to
/// the fingertip) at joints `q` and the inward normal of `contact` on the object at X_WO: 0
/// when the fingertip meets the surface head on, pi / 2 when it grazes it. 0 for a
/// zero-length distal stretch (no direction).
double ApproachAngle(const HandModel& hand, int finger, const FingerJointVector& q,
                     const Eigen::Isometry3d& X_WO, const SurfacePoint& contact);

/// The largest ApproachAngle() over a plan: every grasping finger at every waypoint of every
/// step, and the regrasping finger on its new contact at the end of each regrasp. 0 without
/// steps.
double PlanMaxApproachAngle(const std::vector<PlanStep>& steps, const HandModel& hand);

/// How far (m) a contact slides over a round fingertip during a transfer, at most over the
/// plan: in a transfer the contact stays fixed on the object while the finger turns about
/// it, so the point of the fingertip sphere that touches the object moves. Per transfer and
/// holding finger of tip radius r, r times the angle the contact's direction from the
/// sphere's centre turns in the distal link's frame, summed over consecutive waypoints; the
/// largest of these. 0 for sharp tips and plans without transfers.
double PlanMaxTipSlide(const std::vector<PlanStep>& steps, const HandModel& hand);

/// The fields of ValidityOptions: YAML keys and accepted values (core/option_table.h).
const OptionTable<ValidityOptions>& ValidityOptionsTable();

/// Which check of a configuration failed.
enum class ValidityFailure {
  kNone,          ///< valid
  kIk,            ///< a grasping fingertip cannot reach its contact within the joint limits
  kJointLimits,   ///< a free finger's joints are outside their limits
  kApproach,      ///< a grasping finger reaches its contact from inside the object
  kForceClosure,  ///< the grasping contacts are not force closure
  kCollision,     ///< two bodies collide (a, b say which)
};

/// Stable name of a failure (`none`, `ik`, `limits`, `approach`, `force_closure`,
/// `collision`).
std::string_view ToString(ValidityFailure failure);

/// Outcome of a validity check, with enough detail to say why a configuration failed.
struct ValidityReport {
  ValidityFailure failure = ValidityFailure::kNone;
  int finger = -1;       ///< kIk, kJointLimits, kApproach: which finger
  BodyId a;              ///< kCollision: the pair
  BodyId b;
  double residual = 0;   ///< kIk: closest reachable distance (m)
  double d_star = 0;     ///< force-closure LP margin of the grasp (when tested)

  bool valid() const { return failure == ValidityFailure::kNone; }
  /// One line such as `collision: east link 2 / object` or `ik: north (residual 3.1 mm)`.
  std::string Describe(const HandModel& hand) const;
};

/// Validity of configurations in GS_k^I (seed paper §II): IK of every grasping finger within
/// its limits, the approach side of every grasping finger, force closure of the grasping
/// contacts, no collision (free fingers with their tips, grasping fingers without their tip
/// stretch), free fingers within their limits. Checks run cheapest-first and stop at the
/// first failure. One checker per thread (it holds IK solvers and workspaces).
class ValidityChecker {
 public:
  /// The hand and object must outlive the checker.
  /// @throws InputError if the options are invalid.
  ValidityChecker(const HandModel& hand, const ObjectModel& object,
                  const ValidityOptions& options = {});
  ~ValidityChecker();

  /// The full check. Solves IK of every grasping finger, warm-started from config->q, and
  /// writes the solutions into config->q.
  ValidityReport Check(ManipulationConfiguration* config);

  /// IK of one grasping finger (warm-started from config->q[finger], written back), with the
  /// approach check, with the IK's full effort or a single descent (IkEffort).
  /// @pre the finger grasps in `config`.
  ValidityReport SolveFinger(ManipulationConfiguration* config, int finger,
                             IkEffort effort = IkEffort::kFull);
  /// Force closure of the grasping contacts of `config` (depends only on the contacts),
  /// finger `without`'s left out if it is not -1: whether that finger can let go.
  ValidityReport CheckForceClosure(const ManipulationConfiguration& config, int without = -1);
  /// Force closure of an explicit set of contacts (object frame, outward normals).
  ValidityReport CheckForceClosure(const std::vector<SurfacePoint>& contacts);
  /// Collision of the whole configuration (joints as given).
  ValidityReport CheckCollision(const ManipulationConfiguration& config);
  /// Collision of finger `finger` alone against everything else (joints as given). With
  /// `exclude_tip`, its fingertip stretch is ignored against the object whether or not it
  /// grasps (a fingertip lifting off or landing).
  ValidityReport CheckFingerCollision(const ManipulationConfiguration& config, int finger,
                                      bool exclude_tip = false);
  /// IK of finger `finger` to the world point p_WT, warm-started from config->q[finger]
  /// (written back); no approach check. kIk if it is out of reach.
  ValidityReport SolveFingertip(ManipulationConfiguration* config, int finger,
                                const Eigen::Vector3d& p_WT, IkEffort effort = IkEffort::kFull);
  /// Puts the configuration into the collision world (object pose, every finger).
  void PlaceInWorld(const ManipulationConfiguration& config);

  const HandModel& hand() const { return *hand_; }
  const ObjectModel& object() const { return *object_; }
  const ValidityOptions& options() const { return options_; }
  CollisionWorld& collision_world() { return world_; }
  /// Work done so far (IK solves, force-closure tests, collision checks).
  const PlanningCounters& counters() const { return counters_; }
  void ResetCounters() { counters_ = {}; }

 private:
  // Force closure of contact_buffer_ (inward normals), counted.
  ValidityReport TestContactBuffer();

  const HandModel* hand_;
  const ObjectModel* object_;
  ValidityOptions options_;
  std::vector<std::unique_ptr<FingerIkSolver>> ik_;
  // IkEffort::kSingleDescent's solvers: FastFingerIk with no restarts and no descent phase.
  std::vector<std::unique_ptr<FingerIkSolver>> single_descent_ik_;
  ForceClosureWorkspace fc_workspace_;
  WrenchScale wrench_scale_;
  CollisionWorld world_;
  HandData data_;
  std::vector<PointContact> contact_buffer_;
  PlanningCounters counters_;
};

}  // namespace dexplan
