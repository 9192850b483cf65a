// SPDX-License-Identifier: BSD-3-Clause
#include "planning/validator_geometry.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace dexplan::internal {

double SegmentSegmentDistance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                              const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

double PointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

ObjectGeometry::ObjectGeometry(const ObjectModel& object) : object_(&object) {
  for (const Eigen::Vector3d& v : object.mesh().vertices) {
    bounding_radius_ = std::max(bounding_radius_, (v - object.reference_point()).norm());
  }
}

void ObjectGeometry::SetPose(const Eigen::Isometry3d& X_WO) {
  X_WO_ = X_WO;
  X_OW_ = X_WO.inverse();
  p_WC_ = X_WO * object_->reference_point();
}

double ObjectGeometry::SignedDistance(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_O = X_OW_ * p_W;
  const ClosestPoint closest = object_->FindClosestPoint(p_O);
  return Inside(p_O) ? -closest.distance : closest.distance;
}

bool ObjectGeometry::Inside(const Eigen::Vector3d& p_O) const {
  if (object_->is_star_shaped()) {
    const Eigen::Vector3d u = p_O - object_->reference_point();
    if (u.norm() == 0.0) return true;
    const std::optional<SurfacePoint> hit = object_->RadialRayCast(u);
    if (!hit) return false;
    return u.norm() < (hit->p_OS - object_->reference_point()).norm();
  }
  return object_->Contains(p_O);
}

double PalmSignedDistance(const Eigen::Isometry3d& X_BoxW, const Eigen::Vector3d& half,
                          const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d q = (X_BoxW * p_W).cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace dexplan::internal
