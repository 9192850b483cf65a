// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/hand_model.h"
#include "core/object_model.h"
#include "core/problem.h"
#include "planning/configuration.h"

namespace dexplan {

/// One state of a plan: the object pose and the joints of every finger. Consecutive
/// waypoints of a step are joined by interpolation: object pose by lerp + slerp
/// (InterpolatePose), joints linearly.
struct PlanWaypoint {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::vector<FingerJointVector> q;  ///< q[f]: finger f's joints (rad)
};

/// One elementary motion of a plan (seed paper §II.A.2).
struct PlanStep {
  enum class Type {
    /// The object moves; the grasping fingers' contacts stay fixed in the object frame.
    kTransfer,
    /// The object is still; finger `finger` leaves contact `from` and lands on `to` while
    /// the other grasping fingers hold the object.
    kRegrasp,
  };
  Type type = Type::kTransfer;
  /// The contacts that hold the object during the step (object frame): contacts[f] for
  /// every finger f; nullopt for free fingers. For a regrasp the moving finger is free here.
  std::vector<std::optional<SurfacePoint>> contacts;
  int finger = -1;   ///< regrasp: the finger that relocates
  SurfacePoint from; ///< regrasp: its contact before (object frame)
  SurfacePoint to;   ///< regrasp: its contact after (object frame)
  /// At least two waypoints. A transfer's object poses change and its joints follow IK; a
  /// regrasp's object pose and every other finger's joints stay fixed.
  std::vector<PlanWaypoint> waypoints;
};

/// Stable names `transfer`, `regrasp`.
std::string_view ToString(PlanStep::Type type);

/// A point of a query's anytime improvement: a plan found, and when.
struct CostPoint {
  double time = 0.0;  ///< s of the query's clock when the plan passed its final check
  double cost = 0.0;  ///< its PlanCost()
};

/// What planning cost. Times are wall-clock seconds.
struct PlanStatistics {
  double time_total = 0.0;
  double time_graph = 0.0;      ///< Algorithm 1 (graph construction)
  double time_sampling = 0.0;   ///< part of time_graph: sampling and projecting new nodes
  double time_search = 0.0;     ///< A* on the graph
  double time_decompose = 0.0;  ///< GS_n edges into transfer/regrasp sequences
  double time_minimise = 0.0;   ///< regrasp minimisation
  double time_smooth = 0.0;     ///< path smoothing
  /// The final ValidatePlan() re-check (DmpPlannerOptions::validate_plan); 0 when off.
  double time_validate = 0.0;
  int nodes = 0;
  int edges = 0;
  int components = 0;
  int samples = 0;              ///< explore() samples tried (nodes = accepted ones + 2)
  PlanningCounters counters;    ///< IK solves, force-closure tests, collision checks
  int regrasps = 0;                     ///< regrasps in the final plan
  int regrasps_before_minimisation = 0;
  /// Object path length over the transfers (m + NodeMetric::length_scale per rad).
  double path_length = 0.0;
  double path_length_before_smoothing = 0.0;
  /// The object's rotation over the transfers (rad): the sum of the rotation angles between
  /// consecutive waypoints (ObjectRotationTravelled) ...
  double rotation_travelled = 0.0;
  /// ... beside the angle of the rotation from the start pose to the goal pose (rad), its
  /// lower bound.
  double start_goal_angle = 0.0;
  /// Transfers that move the object less than 1 mm and 1 degree (CountShortTransfers).
  int short_transfers = 0;
  /// A lower bound of the regrasps of any plan for the problem (RegraspLowerBound).
  int regrasps_lower_bound = 0;
  /// The plan's force-closure margins: the smallest eps_L1 of the steps' holding grasps
  /// (from the final ValidatePlan check; 0 when it did not run) ...
  double min_eps_l1 = 0.0;
  /// ... and the smallest friction coefficient at which every one of them is still force
  /// closure (CriticalFriction of each, the largest; 0 for a plan without steps).
  double min_friction = 0.0;
  /// The steepest fingertip approach along the plan (rad): the largest angle between a
  /// grasping finger's distal link and the inward surface normal (PlanMaxApproachAngle).
  double max_approach_angle = 0.0;
  /// The farthest a contact slides over a round fingertip in one transfer (m,
  /// PlanMaxTipSlide); 0 with sharp tips.
  double max_tip_slide = 0.0;
  /// Anytime improvement (Termination::optimise_time). The cost (PlanCost) of the first
  /// plan found and the query's clock when it was found (s, its final check included) ...
  double first_cost = 0.0;
  double first_cost_time = 0.0;
  /// ... and of the plan returned, the lowest found (the first when there was no
  /// optimisation, or none improved on it).
  double final_cost = 0.0;
  double final_cost_time = 0.0;
  /// Rounds of improvement run after the first plan (each grows the graph, then plans
  /// again from it).
  int optimise_rounds = 0;
  /// Each plan that lowered the cost, the first included, in the order found: time
  /// increasing, cost decreasing. Its last point is (final_cost_time, final_cost).
  std::vector<CostPoint> cost_history;
};

/// @name Step helpers
/// What a step starts from and ends in, shared by the planner, its post-processing, the
/// validator and the tests. Each assumes a well-formed step (at least one waypoint; for a
/// regrasp, `finger` indexes `contacts`).
/// @{

/// The contacts held just before the step: `step.contacts`, plus the regrasping finger on
/// its `from` contact.
std::vector<std::optional<SurfacePoint>> GraspBefore(const PlanStep& step);

/// The contacts held just after the step: `step.contacts`, plus the regrasping finger on its
/// `to` contact. The validator carries this grasp from step to step.
std::vector<std::optional<SurfacePoint>> GraspAfter(const PlanStep& step);

/// The configuration the step starts from (first waypoint, GraspBefore()).
ManipulationConfiguration StartOf(const PlanStep& step);

/// The configuration the step ends in (last waypoint, GraspAfter()).
ManipulationConfiguration EndOf(const PlanStep& step);

/// The waypoint of a configuration (its object pose and joints).
PlanWaypoint WaypointOf(const ManipulationConfiguration& c);

/// Steps run backwards: in reverse order, each with its waypoints reversed and, for a
/// regrasp, `from` and `to` swapped. Every check of a motion is a check of the
/// configurations it passes through, so the reverse of a valid sequence is valid.
std::vector<PlanStep> Reversed(const std::vector<PlanStep>& steps);

/// The number of regrasp steps.
int CountRegrasps(const std::vector<PlanStep>& steps);

/// The cost the anytime improvement lowers: regrasps * `regrasp_weight` + the object path
/// length (ObjectPathLength with `length_scale`).
double PlanCost(const std::vector<PlanStep>& steps, double regrasp_weight, double length_scale);

/// The object's path length over the transfers: the sum of PoseDistance() between
/// consecutive waypoints (m of translation + `length_scale` m per rad of rotation).
double ObjectPathLength(const std::vector<PlanStep>& steps, double length_scale);

/// The object's rotation over the transfers: the sum of the rotation angles between
/// consecutive waypoints (rad).
double ObjectRotationTravelled(const std::vector<PlanStep>& steps);

/// The transfers whose object motion is under both bounds: at most `max_translation` (m)
/// from their first pose and at most `max_rotation` (rad) of turn from it, at every
/// waypoint. Defaults: 1 mm and 1 degree.
int CountShortTransfers(const std::vector<PlanStep>& steps, double max_translation = 1e-3,
                        double max_rotation = 0.017453292519943295);

/// A lower bound of the regrasps of any plan from `start` to `goal`: the fingers that grasp
/// in both with different contacts (SameContact). A regrasp relocates one finger and a
/// transfer keeps every contact, so each of them needs at least one regrasp. (Not tighter:
/// a rotation that one grasp can carry all the way needs no more.)
int RegraspLowerBound(const ManipulationConfiguration& start,
                      const ManipulationConfiguration& goal);

/// True if the two contacts are the same point (within 1e-12 m in the object frame).
bool SameContact(const SurfacePoint& a, const SurfacePoint& b);

/// True if the two configurations hold the same fingers on the same contacts (SameContact).
bool SameContacts(const ManipulationConfiguration& a, const ManipulationConfiguration& b);

/// True if every joint of the two waypoints differs by at most `tolerance` rad.
/// @pre both have the same fingers and joint counts.
bool SameJoints(const PlanWaypoint& a, const PlanWaypoint& b, double tolerance);

/// @}

/// The goal as the problem gave it, recorded in the plan file (its `goal` key) so that a
/// reader knows what the plan was for without the problem file.
struct PlanGoal {
  /// The goal's object pose (Problem::X_WO_goal).
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  /// The goal poses around it (Problem::goal_region); the pose alone when default.
  GoalRegion region;
  /// The goal's contacts (object frame): grasp[f] for every finger f, nullopt for a finger
  /// the goal leaves free; empty when the problem gives no grasp (any grasp is a goal).
  std::vector<std::optional<SurfacePoint>> grasp;
};

/// The goal of `problem`: its goal pose, region and grasp (empty when it gives none).
PlanGoal GoalOf(const Problem& problem);

/// How two goals differ, one phrase per differing part ("object pose: ...", "region: ...",
/// "grasp: ..."), with `a` named "the plan's" and `b` "the problem's"; empty when they are
/// the same. The same: poses within 1e-9 m and 1e-9 rad, region tolerances within 1e-9 (m,
/// rad), free axes within 1e-9 per component, the same fingers grasping, each contact within
/// 1e-9 m. Finger names from `hand`.
/// @pre both grasps are empty or have hand.num_fingers() entries.
std::vector<std::string> GoalDifferences(const PlanGoal& a, const PlanGoal& b,
                                         const HandModel& hand);

/// A manipulation plan: an ordered list of transfer and regrasp steps from the problem's
/// start to its goal. The end of each step is the start of the next.
struct Plan {
  std::string problem;       ///< the problem's name
  std::string planner;       ///< `dmp` or `classic`
  std::uint64_t seed = 0;
  std::vector<PlanStep> steps;
  PlanStatistics stats;
  /// The goal the plan was made for (GoalOf() of its problem); none in plans from before
  /// the record and in hand-made plans that leave it out. (Last and initialised, so that the
  /// aggregate initialisations `Plan{name, planner, seed, steps, stats}` stay valid.)
  std::optional<PlanGoal> goal = std::nullopt;

  int num_regrasps() const;
};

/// What PlanToJson writes besides the plan itself.
struct PlanJsonOptions {
  /// Write the wall-clock times of the statistics (`time_*`, and the anytime improvement's
  /// `first_cost_time`, `final_cost_time` and the times of `cost_history`). They differ from
  /// run to run; without them the same problem, options and seed give byte-identical files
  /// (`dexplan plan --no-timings`, docs/plan-format.md).
  bool timings = true;
};

/// Writes a plan as JSON (schema: docs/plan-format.md). Deterministic: the same plan gives
/// the same bytes. Numbers are written in the shortest form that reads back to the same
/// double (at most 17 significant digits), so the round trip is exact.
std::string PlanToJson(const Plan& plan, const HandModel& hand,
                       const PlanJsonOptions& options = {});

/// Reads a plan written by PlanToJson. A plan written without timings reads with every
/// time 0.
/// @throws InputError naming `source` and the JSON path of the first problem (missing key,
/// wrong type, wrong joint count, unknown finger, non-finite number, unknown step type,
/// fewer than two waypoints, some but not all `time_*` keys, some but not all of the anytime
/// improvement's keys, a cost time in a plan without the other times, a `goal` region with a
/// negative tolerance, an orientation tolerance above pi or a free axis neither zero nor
/// unit).
Plan PlanFromJson(const std::string& json, const HandModel& hand, const std::string& source);

/// Writes plan statistics as the `statistics` object of a plan file (docs/plan-format.md) on
/// one line, numbers in the shortest form that reads back to the same double. The benchmark
/// sends a run's statistics to the batch process in this form.
std::string PlanStatisticsToJson(const PlanStatistics& stats,
                                 const PlanJsonOptions& options = {});

/// Reads PlanStatisticsToJson()'s output, with PlanFromJson()'s checks of `statistics`.
/// Written without timings, every time reads as 0.
/// @throws InputError naming `source` and the first problem.
PlanStatistics PlanStatisticsFromJson(const std::string& json, const std::string& source);

/// File versions of the two; throw InputError if the file cannot be written or read.
void SavePlan(const Plan& plan, const HandModel& hand, const std::filesystem::path& file,
              const PlanJsonOptions& options = {});
Plan LoadPlan(const std::filesystem::path& file, const HandModel& hand);

}  // namespace dexplan
