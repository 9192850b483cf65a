// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/errors.h"
#include "core/ray_triangle.h"

namespace dexplan {

namespace internal {

/// Closest point of triangle (a, b, c) to p, by its Voronoi regions (Ericson, Real-Time
/// Collision Detection, §5.1.5). Degenerate triangles are allowed.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// The running result of a closest-point search over a mesh's triangles. Offers may come in
/// any order: the result is the smallest squared distance, ties going to the lowest face
/// index, which is what a loop over the faces in index order with a strict `<` keeps.
struct ClosestTriangleSearch {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< closest point found (m)
  double squared_distance = std::numeric_limits<double>::infinity();  ///< (m^2)
  int face = -1;  ///< its triangle, -1 before any offer is accepted

  /// Considers face `f` = (a, b, c) for the query point p.
  void Offer(int f, const Eigen::Vector3d& p, const Eigen::Vector3d& a,
             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d q = ClosestPointOnTriangle(p, a, b, c);
    const double squared = (q - p).squaredNorm();
    if (squared < squared_distance || (squared == squared_distance && f < face)) {
      squared_distance = squared;
      point = q;
      face = f;
    }
  }
};

/// The running result of a nearest-crossing search: among the faces the line crosses (by
/// IntersectLineTriangle), the crossing with the smallest |t|, ties going to the lowest face
/// index. Offers may come in any order.
struct NearestCrossingSearch {
  double t = std::numeric_limits<double>::infinity();
  int face = -1;

  /// Considers `crossing` (from IntersectLineTriangle, or none) of face f.
  void Offer(int f, const std::optional<LineTriangleCrossing>& crossing) {
    if (!crossing.has_value()) return;
    const double a = std::abs(crossing->t);
    const double best = std::abs(t);
    if (a < best || (a == best && f < face)) {
      t = crossing->t;
      face = f;
    }
  }
};

/// The running result of a radial ray cast: the farthest exit beyond `t_min` that is
/// strictly inside its triangle and the farthest within the barycentric tolerance, ties
/// going to the lowest face index. Offers may come in any order.
struct RadialExitSearch {
  double t_min = 0.0;
  double best_strict_t = -1.0;
  int best_strict_face = -1;
  double best_tolerant_t = -1.0;
  int best_tolerant_face = -1;

  /// Considers `crossing` (or none) of face f, whose normal makes a positive angle cosine
  /// with the ray (the caller skips entries).
  void Offer(int f, const std::optional<LineTriangleCrossing>& crossing) {
    if (!crossing.has_value()) return;
    const double t = crossing->t;
    if (!(t > t_min)) return;
    if (t > best_tolerant_t || (t == best_tolerant_t && f < best_tolerant_face)) {
      best_tolerant_t = t;
      best_tolerant_face = f;
    }
    if (crossing->strictly_inside() &&
        (t > best_strict_t || (t == best_strict_t && f < best_strict_face))) {
      best_strict_t = t;
      best_strict_face = f;
    }
  }
};

/// An axis-aligned bounding-box tree over a triangle mesh's faces, for exact closest-point
/// and line-crossing queries in time logarithmic in the face count on typical meshes.
///
/// Hand-written rather than taken from FCL: FCL's BVH has no ray or line queries, and its
/// distance code does different arithmetic and breaks ties in a different order, while the
/// object's queries must return bit-identical results to the brute-force loops over all
/// faces. The tree only decides which faces to
/// evaluate; each face is evaluated by the very same per-triangle function and the results
/// are combined by the order-independent searches above (ObjectModel keeps the loops, in
/// namespace internal). docs/BENCHMARKS.md ("Mesh queries
/// (BVH)") has the measured speedups.
///
/// Pruning is conservative against rounding. A closest-point search skips a box only if its
/// distance exceeds the best squared distance by a relative margin far above rounding; boxes
/// are padded by a margin above the rounding of ClosestPointOnTriangle. A line query visits
/// every box the line meets after padding it by (a) four times the barycentric tolerance
/// times the box's longest edge, which covers a crossing accepted within the tolerance, and
/// (b) a bound on how far rounding in the Möller–Trumbore test can move an accepted
/// crossing, which grows as the line becomes parallel to a face; each node keeps the range
/// of its faces' normals and their smallest corner sine, so this term stays tiny except for
/// boxes holding faces nearly parallel to the line.
class TriangleBvh {
 public:
  TriangleBvh() = default;
  /// Builds the tree over `triangles` (vertex index triples into `vertices`). Degenerate
  /// triangles are allowed. The arrays are copied.
  TriangleBvh(const std::vector<Eigen::Vector3d>& vertices,
              const std::vector<Eigen::Vector3i>& triangles);

  int num_triangles() const { return static_cast<int>(triangles_.size()); }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }

  /// Offers every face to `search` that could beat its current result: the same result as
  /// offering all faces in index order.
  void FindClosest(const Eigen::Vector3d& p, ClosestTriangleSearch* search) const;

  /// Calls visit(f, a, b, c) for each face f = (a, b, c) that
  /// IntersectLineTriangle(origin, direction, a, b, c, barycentric_tolerance) could accept
  /// (and some others), in no particular order. All faces if the line is not finite.
  /// @pre barycentric_tolerance >= 0.
  template <typename Visitor>
  void ForEachLineCandidate(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                            double barycentric_tolerance, Visitor&& visit) const;

 private:
  // Depth bound of the traversal stacks: the median split gives depth <= log2(n) + 1.
  static constexpr int kMaxStack = 64;

  struct Node {
    Eigen::Vector3d lo;          // box, padded by margin_
    Eigen::Vector3d hi;
    Eigen::Vector3d center;      // (lo + hi) / 2
    Eigen::Vector3d half;        // (hi - lo) / 2, rounded up
    Eigen::Vector3d normal_lo;   // componentwise range of the faces' unit normals
    Eigen::Vector3d normal_hi;
    double max_edge = 0.0;       // longest edge of its faces
    double min_sine = 0.0;       // smallest |e1 x e2| / (|e1| |e2|) at the faces' first vertex
    int first = 0;               // leaf: first slot in order_; inner: right child
    int count = 0;               // leaf: number of faces; inner: 0 (left child is next)
  };

  struct Corners {
    Eigen::Vector3d a, b, c;
  };

  struct FaceData;  // per-face inputs of the build

  int Build(int begin, int end, const FaceData& faces);
  double LinePad(const Node& node, const Eigen::Vector3d& direction, double direction_norm,
                 double reach, double barycentric_tolerance) const;
  static bool LineMeetsBox(const Eigen::Vector3d& m, const Eigen::Vector3d& d,
                           const Eigen::Vector3d& half, double pad);

  std::vector<Node> nodes_;
  std::vector<int> order_;            // face index of each slot
  std::vector<Corners> triangles_;    // corners of each slot's face, copied
  double margin_ = 0.0;
};

template <typename Visitor>
void TriangleBvh::ForEachLineCandidate(const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& direction,
                                       double barycentric_tolerance, Visitor&& visit) const {
  if (nodes_.empty()) return;
  const double direction_norm = direction.norm();
  const Node& root = nodes_[0];
  // Bounds |origin - a| for every vertex a.
  const double reach = (origin - root.center).norm() + root.half.norm();
  if (!std::isfinite(reach) || !std::isfinite(direction_norm)) {
    for (int s = 0; s < num_triangles(); ++s) {
      const Corners& k = triangles_[s];
      visit(order_[s], k.a, k.b, k.c);
    }
    return;
  }
  std::array<int, kMaxStack> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const double pad = LinePad(node, direction, direction_norm, reach, barycentric_tolerance);
    if (!LineMeetsBox(node.center - origin, direction, node.half, pad)) continue;
    if (node.count > 0) {
      for (int s = node.first; s < node.first + node.count; ++s) {
        const Corners& k = triangles_[s];
        visit(order_[s], k.a, k.b, k.c);
      }
      continue;
    }
    DEXPLAN_DEMAND(top + 2 <= kMaxStack);
    stack[top++] = node.first;
    stack[top++] = static_cast<int>(&node - nodes_.data()) + 1;
  }
}

}  // namespace internal
}  // namespace dexplan
