// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "planning/configuration.h"
#include "planning/finger_motion.h"
#include "planning/validity.h"
#include "solvers/surface_path.h"

namespace dexplan {

template <typename Options>
class OptionTable;

/// How densely a local path is checked: consecutive checked configurations differ by at
/// most one of each step (the path is cut into the largest number of equal pieces that any
/// of the four quantities asks for, capped by max_steps).
struct PathResolution {
  /// Contact travel along the object surface (m) — GS_n paths.
  double contact_step = 0.002;
  /// Object translation (m).
  double translation_step = 0.002;
  /// Object rotation (rad); the default is 2 degrees.
  double rotation_step = 2.0 * 3.14159265358979323846 / 180.0;
  /// Fingertip travel in the world (m), bounded above by translation + rotation x (distance
  /// of the contact from the object origin) + contact travel.
  double fingertip_step = 0.002;
  /// Upper bound on the pieces of one path (a path that needs more is checked at this many).
  int max_steps = 4000;

  /// @throws InputError naming `where` if a step is not positive or max_steps < 1.
  void Validate(const std::string& where) const;
};

/// The fields of PathResolution: YAML keys and accepted ranges (core/option_table.h).
const OptionTable<PathResolution>& PathResolutionTable();

/// Options of the local planners.
struct LocalPlannerOptions {
  PathResolution resolution;
  /// Regrasp: how far (m) the free fingertip lifts off its contact before it moves, and how
  /// far above the new contact it arrives. The lift-off (and, backwards, the landing) tries,
  /// in order: the outward surface normal, back along the distal link and halfway between
  /// (these two when the distal link points out of the surface), all at this height; then
  /// the normal at twice and at half this height. A try fails if IK or the collision check
  /// fails along the straight fingertip line, or if the lifted finger, fingertip stretch
  /// included, collides; the first that passes is taken.
  double lift_height = 0.01;
  /// Regrasp: the joint-space motion between lift-off and landing.
  FingerMotionOptions finger_motion;
  /// Transfers, GS_n paths and the straight fingertip lines of regrasps (lift-off and
  /// landing; there the fingertip must stay near the line): between two consecutive checked
  /// configurations the joints
  /// move linearly (as the plan is executed and validated). At the midpoint of each such
  /// step, every grasping fingertip must lie within this distance (m) of its contact's tip
  /// point (the mean of the two ends' in the object frame), or the path fails there. It
  /// catches IK solutions that jump between neighbouring configurations (a redundant finger
  /// moved to another stretch of its self-motion manifold by a joint limit), which the plan
  /// validator would reject: the default is the validator's default contact tolerance, so a
  /// step that fails here fails validation. (Steps of sharp 3-joint fingers on the seed
  /// tasks deviate up to 0.35 mm at their midpoints: the chord of the joint interpolation.)
  double max_tip_deviation = 5e-4;
  /// Transfers: how much work each IK solve of a fingertip at a checked object pose may
  /// spend. kSingleDescent (`single_descent`) is one damped Gauss-Newton descent from the
  /// warm start (the transfer's start for its end, a checked neighbour inside): the full
  /// IK's first attempt. kFull (`full`) adds the restarts and descents from other postures,
  /// which rarely succeed where the first descent failed and multiply the cost of every
  /// failure (docs/BENCHMARKS.md, "one IK descent per transfer step"). With kSingleDescent the
  /// transfers' IK never falls back to Ipopt, whatever `ValidityOptions::ik_fallback` says.
  IkEffort transfer_ik = IkEffort::kSingleDescent;

  /// @throws InputError naming the bad field under `where` if a field is out of range.
  void Validate(const std::string& where) const;
};

/// The fields of LocalPlannerOptions: YAML keys and accepted values (core/option_table.h).
const OptionTable<LocalPlannerOptions>& LocalPlannerOptionsTable();

/// Outcome of checking a GS_n linear path or a transfer path.
struct LocalPathResult {
  bool valid = false;
  /// When invalid: the path parameter where a check failed (the first failure found in
  /// bisection order), and why.
  double invalid_s = -1.0;
  ValidityReport reason;
  /// When valid: every checked configuration, at s = i / (size - 1), i = 0..size-1, with the
  /// joints IK found. The endpoints are the given ones (their joints re-solved).
  std::vector<ManipulationConfiguration> configurations;
  PlanningCounters spent;  ///< work done by this call
};

/// Outcome of planning one regrasp.
struct RegraspResult {
  bool valid = false;
  std::string message;  ///< why it failed, when it failed
  ValidityReport reason;
  int finger = -1;
  /// The moving finger's joint path (lift-off, free motion, landing), start to end;
  /// joint_path[lift_end] is the lifted configuration, joint_path[land_start] the one above
  /// the new contact. Consecutive waypoints are joined by straight joint-space segments.
  std::vector<FingerJointVector> joint_path;
  int lift_end = 0;
  int land_start = 0;
  /// The configuration after the regrasp (the finger on its new contact).
  ManipulationConfiguration end;
  PlanningCounters spent;
};

/// The local planners of the seed paper (§II.B): linear paths in GS_k^I (the object moves
/// while the contacts slide along their SurfacePaths), transfer paths (contacts fixed in the
/// object frame), and regrasp paths (one finger relocates while the object is still and the
/// other fingers keep force closure; its free motion is planned with RRT-Connect).
class LocalPlanner {
 public:
  /// `checker` and `paths` must outlive the planner and belong to the same hand and object.
  /// @throws InputError if the options are invalid.
  LocalPlanner(ValidityChecker* checker, SurfacePathFactory* paths,
               const LocalPlannerOptions& options = {});

  /// The linear path from `a` to `b`, which must have the same grasping fingers: the object
  /// pose is interpolated (lerp + slerp) and every contact moves along its SurfacePath at
  /// the same pace. Checked at the options' resolution, in bisection order (so an invalid
  /// path is rejected early), IK warm-started from the neighbouring checked step. The
  /// endpoints are assumed valid and are not re-checked beyond IK.
  LocalPathResult CheckLinearPath(const ManipulationConfiguration& a,
                                  const ManipulationConfiguration& b);

  /// The transfer path from `a` to object pose `X_WO_end`: contacts fixed in the object frame,
  /// free fingers keep their joints. Force closure is tested once (it does not depend on
  /// the object pose); IK and collision at every step.
  LocalPathResult CheckTransfer(const ManipulationConfiguration& a,
                                const Eigen::Isometry3d& X_WO_end);

  /// Relocates finger `finger` (grasping in `a`) to `new_contact` (object frame) while the
  /// object stays at a.X_WO: checks that the other grasping fingers are force closure, lifts
  /// the fingertip off its contact (LocalPlannerOptions::lift_height gives the directions
  /// and heights tried), plans the free motion to above the new contact (RRT-Connect, seeded
  /// by `seed`), lands, and checks the resulting configuration.
  RegraspResult PlanRegrasp(const ManipulationConfiguration& a, int finger,
                            const SurfacePoint& new_contact, std::uint64_t seed);

  /// Number of pieces the resolution asks for between two configurations with the given
  /// contact travel (m, largest over the contacts), translation (m), rotation (rad) and
  /// largest contact distance from the object origin (m).
  int NumSteps(double contact_travel, double translation, double rotation,
               double contact_radius) const;

  /// A condition polled inside long searches (RRT-Connect) that ends them early: a
  /// query's deadline. Empty (never) by default.
  void SetStop(std::function<bool()> stop) { stop_ = std::move(stop); }
  const LocalPlannerOptions& options() const { return options_; }
  ValidityChecker& checker() { return *checker_; }

 private:
  // A straight fingertip motion (world frame) of a grasping-side finger from `from` to `to`
  // with IK at every step; appends to `path`. False with a reason if a step fails.
  bool FingertipLine(ManipulationConfiguration* config, int finger, const Eigen::Vector3d& from,
                     const Eigen::Vector3d& to, std::vector<FingerJointVector>* path,
                     ValidityReport* reason);

  // Joints of free finger `finger` (the other fingers as in `held`) whose fingertip lies
  // above the midpoint of the fingertips at q_a and q_b: that midpoint pushed out from the
  // object's reference point to the farther fingertip's distance from it, then to
  // lift_height beyond. One IK descent each from the joints' midpoint; those that do not
  // reach are left out.
  std::vector<FingerJointVector> DetourVias(const ManipulationConfiguration& held, int finger,
                                            const FingerJointVector& q_a,
                                            const FingerJointVector& q_b);

  // Bitwise equality of pose, joints and contacts.
  static bool Identical(const ManipulationConfiguration& a, const ManipulationConfiguration& b);

  ValidityChecker* checker_;
  SurfacePathFactory* paths_;
  LocalPlannerOptions options_;
  std::function<bool()> stop_;
  // PlanRegrasp's most recent lift-offs (a pure function of the configuration and the
  // finger), oldest first.
  struct LiftOff {
    int finger = -1;
    ManipulationConfiguration from;
    bool ok = false;
    std::vector<FingerJointVector> path;
    ValidityReport reason;
  };
  static constexpr std::size_t kRecentLiftOffs = 8;
  std::deque<LiftOff> recent_lift_offs_;
};

}  // namespace dexplan
