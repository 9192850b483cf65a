// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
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

/// Axis-aligned bounding-box trees over a triangle mesh's faces, for exact closest-point
/// and line-crossing queries in far less than linear time in the face count.
///
/// Hand-written rather than taken from FCL: FCL's BVH has no ray or line queries, and its
/// distance code does different arithmetic and breaks ties in a different order, while the
/// object's queries must return bit-identical results to the brute-force loops over all
/// faces. The trees only decide which faces to evaluate; each face is evaluated by the very
/// same per-triangle function and the results are combined by the order-independent
/// searches above (ObjectModel keeps the loops, in namespace internal). docs/BENCHMARKS.md
/// ("Mesh queries (BVH)") has the measured speedups.
///
/// Pruning is conservative against rounding. A closest-point search skips a box only if its
/// distance exceeds the best squared distance by a relative margin far above rounding; boxes
/// are padded by a margin above the rounding of ClosestPointOnTriangle.
///
/// A line query must visit every face IntersectLineTriangle accepts, and rounding in that
/// test can accept a face the line passes at a distance of up to about 30 unit roundoffs
/// times (|origin − a| + |edge|) / δ, where δ = |det| / (|e1| |e2|) = sine of the face's
/// corner angle × |n·d| (it rejects δ ≤ 1e-14, so near the parallel limit that distance
/// is a sizeable fraction of the object). So faces are split by δ. Those with δ ≥ kGrazing
/// are found in the spatial tree, which visits every box the line meets once padded by
/// 4 × tolerance × its longest edge (a crossing accepted within the barycentric tolerance)
/// plus that rounding bound at δ = kGrazing (a tiny pad). Those with δ < kGrazing, few, are
/// found in a second tree over the faces' unit normals, a band about the plane n·d = 0,
/// skipping faces whose δ is so small that the test surely rejects them (faces exactly
/// parallel to the line, common on boxes). The band's nodes grow as the square root of the
/// face count, so line queries do too, with a small constant; closest-point queries are
/// logarithmic.
class TriangleBvh {
 public:
  TriangleBvh() = default;
  /// Builds the trees over `triangles` (vertex index triples into `vertices`). Degenerate
  /// triangles are allowed. The arrays are copied.
  TriangleBvh(const std::vector<Eigen::Vector3d>& vertices,
              const std::vector<Eigen::Vector3i>& triangles);

  int num_triangles() const { return static_cast<int>(spatial_.triangles.size()); }
  /// Nodes of the spatial tree.
  int num_nodes() const { return static_cast<int>(spatial_.nodes.size()); }

  /// Offers every face to `search` that could beat its current result: the same result as
  /// offering all faces in index order.
  void FindClosest(const Eigen::Vector3d& p, ClosestTriangleSearch* search) const;

  /// Calls visit(f, a, b, c) for each face f = (a, b, c) that
  /// IntersectLineTriangle(origin, direction, a, b, c, barycentric_tolerance) could accept
  /// (and some others; a face may come twice), in no particular order. All faces if the
  /// line is not finite.
  /// @pre barycentric_tolerance >= 0.
  template <typename Visitor>
  void ForEachLineCandidate(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                            double barycentric_tolerance, Visitor&& visit) const;

 private:
  // Depth bound of the traversal stacks: the median split gives depth <= log2(n) + 1.
  static constexpr int kMaxStack = 64;
  // Faces with δ below this are left to the normal tree.
  static constexpr double kGrazing = 1e-6;
  static constexpr double kUnitRoundoff = 0.5 * std::numeric_limits<double>::epsilon();
  // Absolute slack on stored sines and normal components, above their rounding.
  static constexpr double kUnitSlack = 16.0 * kUnitRoundoff;
  // IntersectLineTriangle rejects |det| <= kParallelTolerance |e1| |e2|.
  static constexpr double kParallelTolerance = 1e-14;
  // Its computed det is within this many unit roundoffs times |e1| |direction| |e2| of the
  // exact one (the rounding of the edges, the cross and the dot product add up to about 10).
  static constexpr double kDetRoundingFactor = 16.0;
  // Bound factor on how far rounding in IntersectLineTriangle moves an accepted crossing,
  // per (|origin - a| + |edge|) |direction| / δ. The first-order rounding analysis of the
  // Möller–Trumbore test gives about 30 unit roundoffs (7e-15); this is 15 times that.
  static constexpr double kCrossingRoundingFactor = 1e-13;

  struct Node {
    Eigen::Vector3d lo;          // box, padded by margin_
    Eigen::Vector3d hi;
    Eigen::Vector3d center;      // (lo + hi) / 2
    Eigen::Vector3d half;        // (hi - lo) / 2
    Eigen::Vector3d normal_lo;   // componentwise range of the faces' unit normals
    Eigen::Vector3d normal_hi;
    double max_edge = 0.0;       // longest edge of its faces
    double min_sine = 0.0;       // range of |e1 x e2| / (|e1| |e2|) at the faces' first vertex
    double max_sine = 0.0;
    int first = 0;               // leaf: first slot; inner: right child
    int count = 0;               // leaf: number of faces; inner: 0 (left child is next)
  };

  struct Corners {
    Eigen::Vector3d a, b, c;
  };

  // A tree: its nodes, the face of each slot, the face's corners (copied) and its sine
  // times unit normal, (e1 x e2) / (|e1| |e2|): δ = |that · d|.
  struct Tree {
    std::vector<Node> nodes;
    std::vector<int> order;
    std::vector<Corners> triangles;
    std::vector<Eigen::Vector3d> scaled_normals;
  };

  struct FaceData;  // per-face inputs of the build

  void BuildTree(const FaceData& faces, const std::vector<Eigen::Vector3d>& keys, int leaf_size,
                 Tree* tree);
  int Build(int begin, int end, const FaceData& faces, const std::vector<Eigen::Vector3d>& keys,
            int leaf_size, Tree* tree);
  // Bounds of |n·d| over normals in the box [normal_lo, normal_hi], by interval
  // arithmetic, widened by the rounding of the stored normals.
  static void CosineRange(const Eigen::Vector3d& normal_lo, const Eigen::Vector3d& normal_hi,
                          const Eigen::Vector3d& d, double d_norm, double* lower,
                          double* upper) {
    double lo = 0.0;
    double hi = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double x = normal_lo[i] * d[i];
      const double y = normal_hi[i] * d[i];
      lo += std::min(x, y);
      hi += std::max(x, y);
    }
    const double slack = kUnitSlack * d_norm;
    *lower = std::max(0.0, (lo > 0.0 ? lo : (hi < 0.0 ? -hi : 0.0)) - slack);
    *upper = std::max(std::abs(lo), std::abs(hi)) + slack;
  }
  // Below this δ IntersectLineTriangle surely rejects a face: its computed |det| is at most
  // the threshold.
  static double SureRejection(double d_norm) {
    return kParallelTolerance * (1.0 - 1e-12) - kDetRoundingFactor * kUnitRoundoff * d_norm;
  }
  // Whether a node's faces may have δ < kGrazing without being surely rejected.
  static bool MayHoldGrazingFaces(const Node& node, const Eigen::Vector3d& d, double d_norm,
                                  double sure_rejection) {
    double lower = 0.0;
    double upper = 0.0;
    CosineRange(node.normal_lo, node.normal_hi, d, d_norm, &lower, &upper);
    if (std::max(0.0, node.min_sine - kUnitSlack) * lower * (1.0 - 1e-12) >= kGrazing) {
      return false;  // all have δ >= kGrazing: the spatial tree finds them
    }
    return !((node.max_sine + kUnitSlack) * upper * (1.0 + 1e-12) < sure_rejection);
  }
  // Whether the line origin + t d meets the box center ± (half + pad), m = center - origin:
  // the separating axes of a line and a box are the three d × e_i.
  static bool LineMeetsBox(const Eigen::Vector3d& m, const Eigen::Vector3d& d,
                           const Eigen::Vector3d& half, double pad) {
    const Eigen::Vector3d h = half.array() + pad;
    const Eigen::Vector3d ad = d.cwiseAbs();
    const Eigen::Vector3d c = m.cross(d);
    return std::abs(c.x()) <= h.y() * ad.z() + h.z() * ad.y() &&
           std::abs(c.y()) <= h.z() * ad.x() + h.x() * ad.z() &&
           std::abs(c.z()) <= h.x() * ad.y() + h.y() * ad.x();
  }

  Tree spatial_;  // split on the face centroids
  Tree normal_;   // split on the face normals
  double margin_ = 0.0;
};

template <typename Visitor>
void TriangleBvh::ForEachLineCandidate(const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& direction,
                                       double barycentric_tolerance, Visitor&& visit) const {
  if (spatial_.nodes.empty()) return;
  const double d_norm = direction.norm();
  const Node& root = spatial_.nodes[0];
  // Bounds |origin - a| for every vertex a.
  const double reach = (origin - root.center).norm() + root.half.norm();
  if (!std::isfinite(reach) || !std::isfinite(d_norm)) {
    for (int s = 0; s < num_triangles(); ++s) {
      const Corners& k = spatial_.triangles[s];
      visit(spatial_.order[s], k.a, k.b, k.c);
    }
    return;
  }
  std::array<int, kMaxStack> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int index = stack[--top];
    const Node& node = spatial_.nodes[index];
    // The faces this tree must find have δ >= kGrazing (the normal tree has the others).
    const double pad = 4.0 * barycentric_tolerance * node.max_edge +
                       kCrossingRoundingFactor * d_norm * (reach + 2.0 * node.max_edge) /
                           kGrazing;
    if (!(pad < std::numeric_limits<double>::infinity()) ||
        LineMeetsBox(node.center - origin, direction, node.half, pad)) {
      if (node.count > 0) {
        for (int s = node.first; s < node.first + node.count; ++s) {
          const Corners& k = spatial_.triangles[s];
          visit(spatial_.order[s], k.a, k.b, k.c);
        }
      } else {
        DEXPLAN_DEMAND(top + 2 <= kMaxStack);
        stack[top++] = node.first;
        stack[top++] = index + 1;
      }
    }
  }
  const double slack = kUnitSlack * d_norm;
  const double sure_rejection = SureRejection(d_norm);
  top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int index = stack[--top];
    const Node& node = normal_.nodes[index];
    if (!MayHoldGrazingFaces(node, direction, d_norm, sure_rejection)) continue;
    if (node.count > 0) {
      for (int s = node.first; s < node.first + node.count; ++s) {
        // δ of the face, up to the rounding of the stored vector and of the product.
        const double delta = std::abs(normal_.scaled_normals[s].dot(direction));
        if (delta - slack >= kGrazing || delta + slack < sure_rejection) continue;
        const Corners& k = normal_.triangles[s];
        visit(normal_.order[s], k.a, k.b, k.c);
      }
      continue;
    }
    DEXPLAN_DEMAND(top + 2 <= kMaxStack);
    stack[top++] = node.first;
    stack[top++] = index + 1;
  }
}

}  // namespace internal
}  // namespace dexplan
