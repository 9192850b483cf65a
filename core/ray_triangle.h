// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <optional>

#include <Eigen/Geometry>

namespace dexplan {

/// Where the line origin + t·direction crosses a triangle.
struct LineTriangleCrossing {
  double t = 0.0;   ///< line parameter of the crossing (any sign; in units of |direction|)
  double b1 = 0.0;  ///< barycentric coordinate along the triangle's edge a → b
  double b2 = 0.0;  ///< barycentric coordinate along the triangle's edge a → c
  /// True if the crossing is inside the closed triangle without the tolerance.
  bool strictly_inside() const { return b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0; }
};

/// The crossing of the line origin + t·direction (t ∈ R) with triangle (a, b, c), by the
/// Möller–Trumbore test, or nullopt if there is none.
///
/// The line misses when it is parallel to the triangle's plane, or the triangle is
/// degenerate: |det| ≤ 1e-14 |b − a| |c − a| with det = (b − a) · (direction × (c − a)), a
/// bound relative to the edge lengths so that it does not depend on the mesh's scale. It
/// also misses when the crossing lies outside the triangle by more than
/// `barycentric_tolerance` in a barycentric coordinate (b1, b2 or 1 − b1 − b2); the slack
/// lets a line through a shared edge or vertex cross at least one of the triangles despite
/// rounding. Inline because mesh queries call it once per face.
inline std::optional<LineTriangleCrossing> IntersectLineTriangle(
    const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const Eigen::Vector3d& a,
    const Eigen::Vector3d& b, const Eigen::Vector3d& c, double barycentric_tolerance) {
  const Eigen::Vector3d e1 = b - a;
  const Eigen::Vector3d e2 = c - a;
  const Eigen::Vector3d pvec = direction.cross(e2);
  const double det = e1.dot(pvec);
  if (std::abs(det) <= 1e-14 * e1.norm() * e2.norm()) return std::nullopt;
  const double inv_det = 1.0 / det;
  const Eigen::Vector3d tvec = origin - a;
  LineTriangleCrossing crossing;
  crossing.b1 = tvec.dot(pvec) * inv_det;
  if (crossing.b1 < -barycentric_tolerance || crossing.b1 > 1.0 + barycentric_tolerance) {
    return std::nullopt;
  }
  const Eigen::Vector3d qvec = tvec.cross(e1);
  crossing.b2 = direction.dot(qvec) * inv_det;
  if (crossing.b2 < -barycentric_tolerance ||
      crossing.b1 + crossing.b2 > 1.0 + barycentric_tolerance) {
    return std::nullopt;
  }
  crossing.t = e2.dot(qvec) * inv_det;
  return crossing;
}

}  // namespace dexplan
