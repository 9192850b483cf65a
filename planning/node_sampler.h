// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <functional>
#include <optional>

#include "core/problem.h"
#include "core/random.h"
#include "planning/configuration.h"
#include "planning/validity.h"
#include "solvers/gs_projection.h"

namespace dexplan {

/// Where GsNodeSampler draws each finger's contacts.
enum class ContactSampling {
  /// Within contact_cone_angle of the horizontal direction from the object to the finger's
  /// base, facing it: suits hands whose fingers stand around the object (the seed's).
  kFacingBases,
  /// Where the finger reaches: its fingertip at joints drawn uniformly within their limits,
  /// and the object's surface point nearest it (for star-shaped objects, along the ray from
  /// the reference point), kept if the surface faces the fingertip. Needs nothing of the
  /// hand's layout (fingers in a row, an opposed thumb).
  kReachable,
};

/// How GsNodeSampler moves a sample onto GS_n.
enum class NodeProjection {
  /// The seed paper's projection (§II.B.1): the object pose, the contacts and the joints
  /// move together to the nearest configuration of GS_n (GsProjector: Ipopt, or Newton
  /// steps). One failed finger rejects the whole sample.
  kFreePose,
  /// The object pose stays where it was drawn, and each finger is projected on its own
  /// (ProjectAtPose: IK and the nearest surface point, alternately). A finger that cannot
  /// reach the object, reaches it from inside or collides is drawn again, up to
  /// kFingerDraws times, without redrawing the others; a grasp that is not force closure
  /// has one of its fingers drawn again. For hands whose fingers reach a small part of the
  /// object each (the Allegro-like and Shadow-like hands): there the free-pose projection
  /// fails on most samples and each failure costs a full solve.
  kFixedPose,
};

struct NodeSamplerOptions {
  /// Object positions are drawn uniformly in the box spanned by the start and goal
  /// positions, grown by this margin (m, >= 0) on every side; orientations uniformly.
  double position_margin = 0.02;
  /// Contact directions, and the outward surface normals there, are drawn within this angle
  /// (rad, > 0) of the horizontal direction from the object to each finger's base (the side
  /// each finger can reach and approach from outside).
  double contact_cone_angle = 1.0471975511965976;  // 60 degrees
  /// The fraction of samples (in [0, 1]) whose orientation is drawn from the informed set
  /// instead of uniformly: the orientations R with angle(R_start, R) + angle(R, R_goal) <=
  /// angle(R_start, R_goal) + informed_slack, those a rotation from start to goal through R
  /// turns at most informed_slack (rad, > 0) more than it must (InformedRotation()). As
  /// informed RRT* samples its ellipsoid: a node far off the start-goal rotation gives a
  /// path that turns the object back and forth, and more regrasps. The uniform rest keeps
  /// every orientation reachable, for tasks that must turn further. The defaults were
  /// chosen by measurement (docs/BENCHMARKS.md, "bridges, informed sampling and anytime
  /// restarts").
  double informed_fraction = 0.9;
  double informed_slack = 0.2;
  /// The defaults are `reachable` and `fixed_pose` (the seed's are `facing_bases` and
  /// `free_pose`): they are the only pair that plans for the Allegro-like and Shadow-like
  /// hands, and on the seed tasks they plan as well as the seed's pair (the same regrasps;
  /// the sphere in 0.73x the time, the box the same, the pencil in 1.16x; docs/BENCHMARKS.md,
  /// "Current figures: the default node sampler").
  ContactSampling contact_sampling = ContactSampling::kReachable;
  NodeProjection node_projection = NodeProjection::kFixedPose;
  /// kFixedPose: the effort of each IK solve of the projection (IkEffort). The projection
  /// starts IK where the sample's joints put the fingertip and draws the finger again when
  /// IK fails, so the IK's restarts from other postures mostly repeat a failure at a far
  /// higher cost than a new draw (docs/BENCHMARKS.md, "one IK descent per projection
  /// step"). `kSingleDescent` (the default) gives each solve one descent; `kFull` the IK's
  /// restarts.
  IkEffort ik_effort = IkEffort::kSingleDescent;
};

/// kFixedPose: draws of one finger's contact before the sample is given up ...
inline constexpr int kFingerDraws = 20;
/// ... and rounds of redrawing a finger that fails the validity check of the whole grasp
/// (collision with another finger, no force closure).
inline constexpr int kGraspRepairs = 8;

/// Tries of InformedRotation().
inline constexpr int kInformedRotationTries = 1000;

/// A uniform random rotation R with angle(R_start, R) + angle(R, R_goal) <= angle(R_start,
/// R_goal) + `slack` (rad), by rejection from uniform rotations within that bound of
/// R_start: the first of kInformedRotationTries draws inside the set, else the last draw.
Eigen::Matrix3d InformedRotation(const Eigen::Matrix3d& R_start, const Eigen::Matrix3d& R_goal,
                                 double slack, RandomGenerator* rng);

/// A uniform random object pose of the problem's goal region (GoalRegion): the position
/// uniform in the ball of radius position_tolerance about the goal position; the
/// orientation the goal's, turned about the free axis by a uniform angle, then by a uniform
/// rotation of at most orientation_tolerance. The goal pose itself for an exact region;
/// no draw from `rng` then.
Eigen::Isometry3d SampleGoalPose(const Problem& problem, RandomGenerator* rng);

/// Projection onto GS_n with the object pose fixed. With the pose fixed the fingers do not
/// interact in the constraints, so each finger is projected on its own by alternating
/// projections between the set its fingertip reaches and the surface: IK to the contact
/// (warm-started from config->q), then the contact moved to the surface point closest to
/// the fingertip IK reached (InsetIntoFace), up to kGoalProjectionSteps times, until IK
/// reaches it. True if
/// every grasping finger reaches its contact (joints in config->q).
bool ProjectAtPose(ValidityChecker* checker, ManipulationConfiguration* config);

/// ProjectAtPose of finger f alone (it must grasp in `config`), each IK solve with `effort`
/// (IkEffort).
bool ProjectFingerAtPose(ValidityChecker* checker, ManipulationConfiguration* config, int f,
                         IkEffort effort = IkEffort::kFull);

/// Alternations of ProjectAtPose per finger.
inline constexpr int kGoalProjectionSteps = 6;

/// How far (m) ProjectAtPose keeps a contact from the edges of its face: 0.1 mm.
inline constexpr double kFaceInset = 1e-4;

/// A fingertip position of finger `finger` drawn where it reaches: joints uniform within its
/// limits (one Uniform draw per joint, in order), written to `*q`, and the fingertip there,
/// in the object frame of pose `X_WO`. The reachable contact sampler and the lazy
/// decomposition's unblocking draws start from it.
Eigen::Vector3d DrawFingertip(const HandModel& hand, int finger, const Eigen::Isometry3d& X_WO,
                              RandomGenerator* rng, FingerJointVector* q);

/// `point` moved towards its face's centroid until it lies kFaceInset from every edge of
/// the face (at most to the centroid; unchanged if it already does). The surface point
/// closest to an outside point lies on an edge or a vertex whenever the outside point is in
/// that feature's Voronoi region, which happens with positive probability; there the normal
/// is that of whichever face the query returned, and another query (the plan validator's)
/// may return the neighbour's: on the pencil's 90-degree edges its grasps then stopped being
/// force closure. ProjectAtPose insets every closest point it takes.
SurfacePoint InsetIntoFace(const ObjectModel& object, SurfacePoint point);

/// `point` unchanged where the object's closest-point query (the plan validator's way to
/// find a contact's normal) gives it its own face's normal; otherwise, a point on an edge or
/// a vertex shared with a face of another normal, InsetIntoFace(point). Contacts evaluated
/// on surface paths lie on edges wherever a path runs along one (a geodesic through a
/// valley), and closest points wherever the query point is in an edge's or a vertex's
/// Voronoi region; the force-closure verdict of a grasp can depend on which normal it gets.
SurfacePoint DisambiguateContact(const ObjectModel& object, const SurfacePoint& point);

/// Samples configurations of GS_n for Algorithm 1's explore() (seed paper §II.B.1): a
/// random object pose and one random surface contact per finger (radial ray casts on a
/// star-shaped object, uniform surface samples otherwise), projected onto GS_n by
/// GsProjector (Ipopt), then checked by the ValidityChecker (reach, force closure, approach,
/// collision). Not thread-safe (the projector and checker are not).
class GsNodeSampler {
 public:
  /// `problem`, `projector` and `checker` must outlive the sampler and belong to the same
  /// hand and object.
  GsNodeSampler(const Problem& problem, const NodeSamplerOptions& options,
                GsProjector* projector, ValidityChecker* checker);

  /// One sample: a valid configuration of GS_n (joints by IK, every finger grasping), or
  /// nullopt if no contact guess was found in the cone, the projection failed or the
  /// projected configuration is not valid. Draws from `rng` only.
  std::optional<ManipulationConfiguration> Sample(RandomGenerator* rng);

  /// One goal configuration: an object pose drawn in the problem's goal region
  /// (SampleGoalPose) and, when the problem gives a goal grasp, that grasp; otherwise one
  /// random contact per finger, each moved to one its finger reaches by projection onto
  /// GS_n with the object pose fixed (ProjectAtPose; with kFixedPose, fingers that fail are
  /// drawn again as in Sample()). nullopt if it is not valid. Draws from `rng` only.
  std::optional<ManipulationConfiguration> SampleGoal(RandomGenerator* rng);

  /// Polled before each finger draw of the fixed-pose projection (a sample can take
  /// hundreds of IK solves): when it returns true, the sample is given up (nullopt). The
  /// free-pose projection polls its projector's own stop (GsProjector::SetStop).
  void SetStop(std::function<bool()> stop) { stop_ = std::move(stop); }

 private:
  // A random surface point for finger f with the object at X_WO: within the contact cone
  // of the direction to the finger's base, its normal facing the finger; nullopt after 200
  // draws outside it.
  // With kReachable, `q` (if not null) receives the joints whose fingertip chose the point.
  std::optional<SurfacePoint> SampleContact(int f, const Eigen::Isometry3d& X_WO,
                                            RandomGenerator* rng,
                                            FingerJointVector* q = nullptr) const;
  // kFixedPose: draws finger f's contact at node->X_WO until the finger reaches it from
  // outside (ProjectFingerAtPose), up to kFingerDraws draws. False if none did
  // (node->contacts[f] is then unset).
  bool DrawFingerAtPose(int f, ManipulationConfiguration* node, RandomGenerator* rng);
  std::optional<ManipulationConfiguration> SampleFixedPose(const Eigen::Isometry3d& X_WO,
                                                           RandomGenerator* rng);

  const Problem& problem_;
  NodeSamplerOptions options_;
  GsProjector* projector_;
  ValidityChecker* checker_;
  std::function<bool()> stop_;
};

}  // namespace dexplan
