// SPDX-License-Identifier: BSD-3-Clause
#include "core/triangle_bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "core/errors.h"

namespace dexplan::internal {
namespace {

// Faces per leaf at most.
constexpr int kLeafSize = 4;
// Box padding for closest-point queries, relative to the mesh's coordinates and size: far
// above the rounding of ClosestPointOnTriangle (a few ulps of the coordinates), far below
// any face.
constexpr double kBoxMarginRelative = 1e-12;
// A box is skipped by a closest-point search only if its squared distance, shrunk by this
// relative margin, exceeds the best so far: far above the few ulps of rounding in either.
constexpr double kPruneRelativeMargin = 1e-12;
// IntersectLineTriangle rejects |det| <= kParallelTolerance |e1| |e2|.
constexpr double kParallelTolerance = 1e-14;
constexpr double kUnitRoundoff = 0.5 * std::numeric_limits<double>::epsilon();
// Absolute slack on stored sines and normal components, above their rounding.
constexpr double kUnitSlack = 16.0 * kUnitRoundoff;
// IntersectLineTriangle's computed det is within this many unit roundoffs times
// |e1| |direction| |e2| of the exact one (the rounding of the edges, the cross and the dot
// product add up to about 10).
constexpr double kDetRoundingFactor = 16.0;
// Bound factor on how far rounding in IntersectLineTriangle moves an accepted crossing,
// per (|origin - a| + |edge|) |direction| / (|det| / (|e1| |e2|)). The first-order rounding
// analysis of the Möller–Trumbore test gives about 30 unit roundoffs (7e-15); this is 15
// times that.
constexpr double kCrossingRoundingFactor = 1e-13;

double BoxSquaredDistance(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          const Eigen::Vector3d& p) {
  const Eigen::Vector3d below = (lo - p).cwiseMax(0.0);
  const Eigen::Vector3d above = (p - hi).cwiseMax(0.0);
  return (below + above).squaredNorm();
}

bool CanBeat(double box_squared_distance, double best_squared_distance) {
  return !(box_squared_distance * (1.0 - kPruneRelativeMargin) > best_squared_distance);
}

}  // namespace

struct TriangleBvh::FaceData {
  std::vector<Corners> corners;
  std::vector<Eigen::Vector3d> centroids;
  std::vector<Eigen::Vector3d> unit_normals;  // zero for a degenerate face
  std::vector<double> sines;                  // |e1 x e2| / (|e1| |e2|), 0 if degenerate
  std::vector<double> longest_edges;
};

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;

  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return a + v * ab;
  }

  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return a + w * ac;
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return b + w * (c - b);
  }

  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom;
  const double w = vc * denom;
  return a + ab * v + ac * w;
}

TriangleBvh::TriangleBvh(const std::vector<Eigen::Vector3d>& vertices,
                         const std::vector<Eigen::Vector3i>& triangles) {
  const int n = static_cast<int>(triangles.size());
  if (n == 0) return;
  FaceData faces;
  std::vector<Corners>& corners = faces.corners;
  std::vector<Eigen::Vector3d>& centroids = faces.centroids;
  corners.resize(n);
  centroids.resize(n);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  double largest_coordinate = 0.0;
  for (int f = 0; f < n; ++f) {
    const Eigen::Vector3i& t = triangles[f];
    for (int k = 0; k < 3; ++k) {
      DEXPLAN_DEMAND(t[k] >= 0 && t[k] < static_cast<int>(vertices.size()));
    }
    corners[f] = {vertices[t[0]], vertices[t[1]], vertices[t[2]]};
    centroids[f] = (corners[f].a + corners[f].b + corners[f].c) / 3.0;
    for (const Eigen::Vector3d* v : {&corners[f].a, &corners[f].b, &corners[f].c}) {
      lo = lo.cwiseMin(*v);
      hi = hi.cwiseMax(*v);
      largest_coordinate = std::max(largest_coordinate, v->cwiseAbs().maxCoeff());
    }
  }
  margin_ = kBoxMarginRelative * (largest_coordinate + (hi - lo).norm());

  faces.unit_normals.resize(n);
  faces.sines.resize(n);
  faces.longest_edges.resize(n);
  for (int f = 0; f < n; ++f) {
    const Eigen::Vector3d e1 = corners[f].b - corners[f].a;
    const Eigen::Vector3d e2 = corners[f].c - corners[f].a;
    const Eigen::Vector3d cross = e1.cross(e2);
    const double norm = cross.norm();
    const double sine = norm / (e1.norm() * e2.norm());
    faces.sines[f] = sine > 0.0 ? sine : 0.0;  // also for 0 / 0
    faces.unit_normals[f] =
        norm > 0.0 ? Eigen::Vector3d(cross / norm) : Eigen::Vector3d::Zero();
    faces.longest_edges[f] = std::max({e1.norm(), e2.norm(), (corners[f].c - corners[f].b).norm()});
  }

  BuildTree(faces, faces.centroids, &spatial_);
  BuildTree(faces, faces.unit_normals, &normal_);
}

void TriangleBvh::BuildTree(const FaceData& faces, const std::vector<Eigen::Vector3d>& keys,
                            Tree* tree) {
  const int n = static_cast<int>(keys.size());
  tree->order.resize(n);
  std::iota(tree->order.begin(), tree->order.end(), 0);
  tree->nodes.reserve(2 * static_cast<std::size_t>(n) / kLeafSize + 1);
  Build(0, n, faces, keys, tree);
  tree->triangles.resize(n);
  tree->normals.resize(n);
  tree->sines.resize(n);
  for (int s = 0; s < n; ++s) {
    const int f = tree->order[s];
    tree->triangles[s] = faces.corners[f];
    tree->normals[s] = faces.unit_normals[f];
    tree->sines[s] = faces.sines[f];
  }
}

int TriangleBvh::Build(int begin, int end, const FaceData& faces,
                       const std::vector<Eigen::Vector3d>& keys, Tree* tree) {
  const std::vector<Corners>& corners = faces.corners;
  std::vector<int>& order = tree->order;
  const int index = static_cast<int>(tree->nodes.size());
  tree->nodes.emplace_back();
  Node node;
  node.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  node.hi = -node.lo;
  node.normal_lo = Eigen::Vector3d::Constant(1.0);
  node.normal_hi = Eigen::Vector3d::Constant(-1.0);
  node.min_sine = 1.0;
  node.max_sine = 0.0;
  Eigen::Vector3d key_lo = node.lo;
  Eigen::Vector3d key_hi = node.hi;
  for (int s = begin; s < end; ++s) {
    const int f = order[s];
    for (const Eigen::Vector3d* v : {&corners[f].a, &corners[f].b, &corners[f].c}) {
      node.lo = node.lo.cwiseMin(*v);
      node.hi = node.hi.cwiseMax(*v);
    }
    key_lo = key_lo.cwiseMin(keys[f]);
    key_hi = key_hi.cwiseMax(keys[f]);
    if (faces.sines[f] > 0.0) {
      node.normal_lo = node.normal_lo.cwiseMin(faces.unit_normals[f]);
      node.normal_hi = node.normal_hi.cwiseMax(faces.unit_normals[f]);
    } else {
      node.normal_lo.setConstant(-1.0);
      node.normal_hi.setConstant(1.0);
    }
    node.min_sine = std::min(node.min_sine, faces.sines[f]);
    node.max_sine = std::max(node.max_sine, faces.sines[f]);
    node.max_edge = std::max(node.max_edge, faces.longest_edges[f]);
  }
  node.lo.array() -= margin_;
  node.hi.array() += margin_;
  // The rounding of center and half is a few ulps of the coordinates, well inside margin_,
  // so center ± half still covers the faces.
  node.center = 0.5 * (node.lo + node.hi);
  node.half = 0.5 * (node.hi - node.lo);

  if (end - begin <= kLeafSize) {
    node.first = begin;
    node.count = end - begin;
    tree->nodes[index] = node;
    return index;
  }
  int axis = 0;
  (key_hi - key_lo).maxCoeff(&axis);
  const int middle = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                   [&](int x, int y) {
                     const double kx = keys[x][axis];
                     const double ky = keys[y][axis];
                     return kx < ky || (kx == ky && x < y);
                   });
  Build(begin, middle, faces, keys, tree);
  node.first = Build(middle, end, faces, keys, tree);
  node.count = 0;
  tree->nodes[index] = node;
  return index;
}

void TriangleBvh::FindClosest(const Eigen::Vector3d& p, ClosestTriangleSearch* search) const {
  DEXPLAN_DEMAND(search != nullptr);
  const std::vector<Node>& nodes = spatial_.nodes;
  if (nodes.empty()) return;
  struct Entry {
    int node;
    double squared_distance;
  };
  std::array<Entry, kMaxStack> stack;
  int top = 0;
  stack[top++] = {0, BoxSquaredDistance(nodes[0].lo, nodes[0].hi, p)};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (!CanBeat(entry.squared_distance, search->squared_distance)) continue;
    const Node& node = nodes[entry.node];
    if (node.count > 0) {
      for (int s = node.first; s < node.first + node.count; ++s) {
        const Corners& k = spatial_.triangles[s];
        search->Offer(spatial_.order[s], p, k.a, k.b, k.c);
      }
      continue;
    }
    const int left = entry.node + 1;
    const int right = node.first;
    const double left_distance = BoxSquaredDistance(nodes[left].lo, nodes[left].hi, p);
    const double right_distance = BoxSquaredDistance(nodes[right].lo, nodes[right].hi, p);
    DEXPLAN_DEMAND(top + 2 <= kMaxStack);
    // The nearer child goes on top, to be searched first.
    if (left_distance <= right_distance) {
      stack[top++] = {right, right_distance};
      stack[top++] = {left, left_distance};
    } else {
      stack[top++] = {left, left_distance};
      stack[top++] = {right, right_distance};
    }
  }
}

void TriangleBvh::CosineRange(const Eigen::Vector3d& normal_lo,
                              const Eigen::Vector3d& normal_hi, const Eigen::Vector3d& d,
                              double d_norm, double* lower, double* upper) {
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

double TriangleBvh::LinePad(const Node& node, const Eigen::Vector3d& d, double d_norm,
                            double reach, double barycentric_tolerance) {
  double lower = 0.0;
  double upper = 0.0;
  CosineRange(node.normal_lo, node.normal_hi, d, d_norm, &lower, &upper);
  // δ of the faces this tree must find: at least kGrazing (the normal tree has the others).
  const double delta = std::max(std::max(0.0, node.min_sine - kUnitSlack) * lower, kGrazing);
  return 4.0 * barycentric_tolerance * node.max_edge +
         kCrossingRoundingFactor * d_norm * (reach + 2.0 * node.max_edge) / delta;
}

bool TriangleBvh::MayBeGrazing(double lower, double upper, double min_sine, double max_sine,
                               double d_norm) {
  // All faces have δ >= kGrazing: the spatial tree finds them.
  if (std::max(0.0, min_sine - kUnitSlack) * lower * (1.0 - 1e-12) >= kGrazing) return false;
  // All faces have δ so small that the computed |det| is surely at most the threshold.
  const double sure_rejection =
      kParallelTolerance * (1.0 - 1e-12) - kDetRoundingFactor * kUnitRoundoff * d_norm;
  return !((max_sine + kUnitSlack) * upper * (1.0 + 1e-12) < sure_rejection);
}

bool TriangleBvh::LineMeetsBox(const Eigen::Vector3d& m, const Eigen::Vector3d& d,
                               const Eigen::Vector3d& half, double pad) {
  if (!std::isfinite(pad)) return true;
  // Separating axes of a line and a box: the three d × e_i.
  const Eigen::Vector3d h = half.array() + pad;
  const Eigen::Vector3d ad = d.cwiseAbs();
  const Eigen::Vector3d c = m.cross(d);
  return std::abs(c.x()) <= h.y() * ad.z() + h.z() * ad.y() &&
         std::abs(c.y()) <= h.z() * ad.x() + h.x() * ad.z() &&
         std::abs(c.z()) <= h.x() * ad.y() + h.y() * ad.x();
}

}  // namespace dexplan::internal
