// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/object_model.h"

// The plan validator's own geometry (planning/plan_validator.cc): distances between
// segments and points, the object's signed distance and the palm box's, and a sphere trace
// of a clearance along a segment. It is written apart from the planner's FCL world on
// purpose, so that the two can be checked against each other.

namespace dexplan::internal {

/// Distance between segments [p1, q1] and [p2, q2], from their closest points (Ericson,
/// Real-Time Collision Detection, §5.1.9). Degenerate segments (points) are allowed.
double SegmentSegmentDistance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                              const Eigen::Vector3d& p2, const Eigen::Vector3d& q2);

/// Distance from point p to segment [a, b].
double PointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b);

/// The object in the world: signed distance (negative inside) by an exact closest-point
/// query and an inside test: for a star-shaped object, inside iff nearer to its reference
/// point c than the surface along the ray from c; otherwise the winding number. (The side of
/// the closest face's plane would not do: where the closest point is a vertex or an edge,
/// the face the query picked may have an outside point behind its plane, e.g. off a torus'
/// outer rim.)
class ObjectGeometry {
 public:
  /// `object` must outlive this.
  explicit ObjectGeometry(const ObjectModel& object);
  void SetPose(const Eigen::Isometry3d& X_WO);
  /// Signed distance of world point p_W to the surface (m), negative inside.
  double SignedDistance(const Eigen::Vector3d& p_W) const;
  /// True if p_O (object frame) is inside the object.
  bool Inside(const Eigen::Vector3d& p_O) const;
  /// The reference point c in the world.
  const Eigen::Vector3d& p_WC() const { return p_WC_; }
  /// Largest distance of a mesh vertex from c (m).
  double bounding_radius() const { return bounding_radius_; }
  const Eigen::Isometry3d& X_WO() const { return X_WO_; }

 private:
  const ObjectModel* object_;
  Eigen::Isometry3d X_WO_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_OW_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d p_WC_ = Eigen::Vector3d::Zero();
  double bounding_radius_ = 0.0;
};

/// Signed distance from world point p_W to the palm box of half sizes `half` (m), with
/// X_BoxW the world-to-box transform.
double PalmSignedDistance(const Eigen::Isometry3d& X_BoxW, const Eigen::Vector3d& half,
                          const Eigen::Vector3d& p_W);

/// Smallest value of distance(x) - radius along segment [a, b], by sphere tracing: distance
/// is 1-Lipschitz, so no point within (clearance - margin) of a traced point is closer than
/// `margin`, and the trace advances by that much (at least `min_step`). Once below `margin`
/// (a failure), it goes on at `min_step` to report the smallest clearance along the segment.
/// @pre min_step > 0.
template <typename Distance>
double TraceClearance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                      double margin, double min_step, Distance distance) {
  const double length = (b - a).norm();
  double clearance = distance(a) - radius;
  double smallest = clearance;
  double t = 0.0;
  while (t < length) {
    t = std::min(length, t + std::max(min_step, clearance - margin));
    clearance = distance(a + (b - a) * (t / length)) - radius;
    smallest = std::min(smallest, clearance);
  }
  return smallest;
}

}  // namespace dexplan::internal
