// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/hand_model.h"
#include "core/object_model.h"

namespace dexplan {

/// What a collision body is: the palm box, the object mesh, or capsule `capsule` of finger
/// `finger` (an index into FingerModel::capsules).
struct BodyId {
  enum class Type { kPalm, kObject, kLink };
  Type type = Type::kPalm;
  int finger = -1;
  int capsule = -1;

  bool operator==(const BodyId&) const = default;
};

/// Human-readable name of a body: `palm`, `object`, `east link 2` (link = the capsule's link
/// index in its finger).
std::string DescribeBody(const HandModel& hand, const BodyId& body);

/// Outcome of a collision query: the first colliding pair found, if any.
struct CollisionReport {
  bool in_collision = false;
  BodyId a;  ///< valid when in_collision
  BodyId b;
};

/// Smallest distance over the checked pairs, with the pair and its nearest points (W).
/// Negative when bodies penetrate (FCL's signed distance estimate).
struct DistanceReport {
  double distance = 0.0;  ///< m
  BodyId a;
  BodyId b;
  Eigen::Vector3d p_Wa = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_Wb = Eigen::Vector3d::Zero();
};

/// Work counters of a CollisionWorld, for benchmarks and planner statistics.
struct CollisionStats {
  std::int64_t queries = 0;     ///< CheckCollision / CheckFinger / MinimumDistance calls
  std::int64_t pair_tests = 0;  ///< narrow-phase pair tests that passed the AABB cull
};

/// The collision world of one hand and one object (FCL): the palm box, every link capsule of
/// the hand model, and the object's mesh as FCL BVHs (OBB for collision, OBBRSS for
/// distance).
///
/// Pairs checked: every link against the object, links against links of other fingers, links
/// against the palm (except the links of joint 0, which are mounted on the palm), and the
/// object against the palm. A grasping fingertip touches the object by definition, so for a
/// finger marked grasping, only the stretch of its distal link within `tip_length` of the
/// fingertip (FingerModel::tip_length, measured along the capsule axis, plus the capsule
/// radius) is excluded from the object check; the rest of that finger is checked as usual.
/// Links of one finger are not checked against each other. A round fingertip (a tip sphere,
/// Capsule::is_tip) of a grasping finger is checked against the object shrunk by
/// kTipContactAllowance and without the margin: it touches the object at its contact, and
/// must not penetrate it anywhere else (a concave region, an edge next to the contact).
///
/// Every link capsule is inflated by `link_margin` (m). The planner checks paths at discrete
/// configurations (2 mm / 2 degrees apart by default, PathResolution and
/// FingerMotionOptions), and a link can graze into a curved body between two checked
/// configurations that are both free (a chord of the link's sweep cuts into a convex body);
/// the plan validator, which samples more densely with exact geometry, would reject such a
/// plan. The margin also makes touching bodies count as colliding (FCL reports slightly
/// overlapping capsules as free). Distances are measured to the inflated capsules.
///
/// `hand` and `object` must outlive the world. Usage: SetObjectPose(), SetFinger() for every
/// finger, then query. Collision queries do not allocate; the first distance query builds the
/// object's OBBRSS mesh.
class CollisionWorld {
 public:
  /// Default margin: 0.25 mm, far below the links' radii and the seed grasps' clearances
  /// (3 mm or more).
  static constexpr double kDefaultLinkMargin = 2.5e-4;
  /// How far (m) a grasping finger's tip sphere may reach into the object: 0.1 mm, far below
  /// fingertip radii, so a sphere resting on its contact (at distance 0, up to the IK
  /// tolerance) does not count as colliding.
  static constexpr double kTipContactAllowance = 1e-4;
  CollisionWorld(const HandModel& hand, const ObjectModel& object,
                 double link_margin = kDefaultLinkMargin);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Places the object: X_WO is the object frame in the world.
  void SetObjectPose(const Eigen::Isometry3d& X_WO);
  /// Places a finger's capsules from its kinematics; `grasping` excludes its tip stretch
  /// from the object check.
  void SetFinger(int finger, const FingerData& data, bool grasping);

  /// All pairs; stops at the first collision.
  CollisionReport CheckCollision();
  /// Only the pairs that involve finger `finger` (its links against the object, the palm and
  /// the other fingers): the check of a finger moving alone during a regrasp.
  CollisionReport CheckFinger(int finger);
  /// Every colliding pair, in the order CheckCollision() tests them (a diagnosis, not the
  /// planner's fast path).
  std::vector<CollisionReport> CollidingPairs();
  /// Smallest signed distance over all pairs (clearance).
  DistanceReport MinimumDistance();
  /// Smallest distance between finger `finger`'s links and the object, with the tip stretch
  /// excluded if the finger is grasping.
  DistanceReport FingerObjectDistance(int finger);

  const CollisionStats& stats() const { return stats_; }
  void ResetStats() { stats_ = {}; }
  const HandModel& hand() const { return *hand_; }

 private:
  struct Impl;
  const HandModel* hand_;
  std::unique_ptr<Impl> impl_;
  CollisionStats stats_;
};

}  // namespace dexplan
