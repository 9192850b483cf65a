// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/problem.h"
#include "grasp/contact_model.h"
#include "planning/plan.h"

namespace dexplan {

/// Options of the plan viewer (BuildPlanScene, WritePlanHtml; docs/viewer.md).
struct ViewerOptions {
  /// Largest number of display frames. A plan is resampled uniformly in play time, so a plan
  /// of thousands of steps still embeds at most this many frames (>= 2).
  int max_frames = 2000;
  /// Display frames per second of play time at speed 1 (> 0): a short plan gets
  /// duration * frame_rate + 1 frames when that is fewer than max_frames.
  double frame_rate = 30.0;
  /// Play-time pace at speed 1: each segment between two waypoints lasts as long as its
  /// slowest part takes at these speeds: object translation (m/s), object rotation (rad/s),
  /// joint motion (rad/s, the largest over all joints). All > 0.
  double translation_speed = 0.02;
  double rotation_speed = 0.5;
  double joint_speed = 1.0;
  /// eps_L1 is one qhull evaluation per step (contacts are fixed within a step). Plans with
  /// more steps than this get it at this many evenly spaced steps (>= 1), the others none.
  int max_quality_steps = 1000;
  /// The contact model of eps_L1 and of the friction cones drawn (half-angle atan(mu)); the
  /// default is the validator's (point contact with friction, mu 0.8, 8 cone edges).
  ContactModelOptions contact;

  /// Throws InputError naming `where` and the field if a value is out of range.
  void Validate(const std::string& where = "viewer options") const;
};

/// A holding contact at one display frame, in the world frame.
struct ViewerContact {
  int finger = -1;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< contact point (m)
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< unit inward normal (into the object)
};

/// One display frame: the plan's interpolated state at play time `time`, with every link
/// frame from the hand's forward kinematics (UpdateFingerKinematics).
struct ViewerFrame {
  double time = 0.0;  ///< play time (s) at speed 1
  int step = 0;       ///< index of the plan step the frame lies in
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  /// X_WL[f][j]: the child link frame of joint j of finger f, in W.
  std::vector<std::vector<Eigen::Isometry3d>> X_WL;
  std::vector<Eigen::Vector3d> p_WT;      ///< p_WT[f]: fingertip of finger f in W
  std::vector<ViewerContact> contacts;    ///< the step's holding contacts, in W
};

/// One plan step as the viewer lists it.
struct ViewerStep {
  PlanStep::Type type = PlanStep::Type::kTransfer;
  int finger = -1;        ///< regrasp: the relocating finger
  /// regrasp: where the relocating finger leaves and lands, in W (the object is still)
  Eigen::Vector3d p_W_from = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W_to = Eigen::Vector3d::Zero();
  double time_begin = 0.0;  ///< play time (s) of its first waypoint
  double time_end = 0.0;    ///< play time (s) of its last waypoint
  /// Display frames of the step: [first_frame, last_frame]; both -1 if the resampling put
  /// no frame in it (a step far shorter than a frame interval).
  int first_frame = -1;
  int last_frame = -1;
  /// Ferrari–Canny eps_L1 of the holding contacts (grasp/quality.h; 0 if not force
  /// closure), or nullopt when this step was not evaluated (see max_quality_steps).
  std::optional<double> eps_l1;
};

/// Everything the viewer page shows of a plan, before it is written out.
struct PlanScene {
  std::string title;  ///< `problem name, planner, seed`
  double duration = 0.0;             ///< play time (s) at speed 1
  double friction_half_angle = 0.0;  ///< atan(mu) of the contact model (rad)
  double rho = 0.0;                  ///< torque scale of the eps_L1 values (m)
  std::vector<ViewerFrame> frames;   ///< at least 2; the first at the plan's start, the
                                     ///< last at its end
  std::vector<ViewerStep> steps;     ///< one per plan step
};

/// Resamples `plan` into display frames (uniform in play time, at most max_frames, the first
/// and last exactly the plan's first and last waypoints), evaluates the hand's forward
/// kinematics and the holding contacts at each, and eps_L1 per step. Throws InputError
/// if `options` are bad or the plan does not fit the problem's hand (finger or joint counts).
PlanScene BuildPlanScene(const Problem& problem, const Plan& plan,
                         const ViewerOptions& options = {});

/// The JSON the page embeds (schema: docs/viewer.md): the object mesh, palm box and link
/// capsules once, then the frames (positions rounded to 1e-6 m, unit quaternions to 1e-6),
/// the steps and eps_L1. Deterministic.
std::string PlanSceneToJson(const Problem& problem, const PlanScene& scene);

/// One self-contained HTML page (works offline from file://): the viewer's template, CSS
/// and script, three.js and the scene JSON, all inline.
std::string PlanSceneToHtml(const Problem& problem, const PlanScene& scene);

/// Writes PlanSceneToHtml to `file`. Throws InputError naming the file if it cannot be
/// written.
void WritePlanScene(const Problem& problem, const PlanScene& scene,
                    const std::filesystem::path& file);

/// BuildPlanScene, then WritePlanScene; returns the scene (for a summary). Throws InputError
/// for the reasons of both.
PlanScene WritePlanHtml(const Problem& problem, const Plan& plan, const ViewerOptions& options,
                        const std::filesystem::path& file);

}  // namespace dexplan
