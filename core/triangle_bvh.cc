// SPDX-License-Identifier: BSD-3-Clause
#include "core/triangle_bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "core/errors.h"

namespace dexplan::internal {
namespace {

// Faces per leaf at most, in the spatial and in the normal tree. A line query visits the
// normal tree's nodes along a band (those whose normals straddle n·d = 0), many of them, and
// checks each face of their leaves by one dot product, so larger leaves pay.
constexpr int kSpatialLeafSize = 4;
constexpr int kNormalLeafSize = 32;
// Box padding for closest-point queries, relative to the mesh's coordinates and size: far
// above the rounding of ClosestPointOnTriangle (a few ulps of the coordinates), far below
// any face.
constexpr double kBoxMarginRelative = 1e-12;
// A box is skipped by a closest-point search only if its squared distance, shrunk by this
// relative margin, exceeds the best so far: far above the few ulps of rounding in either.
constexpr double kPruneRelativeMargin = 1e-12;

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

  BuildTree(faces, faces.centroids, kSpatialLeafSize, &spatial_);
  BuildTree(faces, faces.unit_normals, kNormalLeafSize, &normal_);
}

void TriangleBvh::BuildTree(const FaceData& faces, const std::vector<Eigen::Vector3d>& keys,
                            int leaf_size, Tree* tree) {
  const int n = static_cast<int>(keys.size());
  tree->order.resize(n);
  std::iota(tree->order.begin(), tree->order.end(), 0);
  tree->nodes.reserve(2 * static_cast<std::size_t>(n) / leaf_size + 1);
  Build(0, n, faces, keys, leaf_size, tree);
  tree->triangles.resize(n);
  tree->scaled_normals.resize(n);
  for (int s = 0; s < n; ++s) {
    const int f = tree->order[s];
    tree->triangles[s] = faces.corners[f];
    tree->scaled_normals[s] = faces.sines[f] * faces.unit_normals[f];
  }
}

int TriangleBvh::Build(int begin, int end, const FaceData& faces,
                       const std::vector<Eigen::Vector3d>& keys, int leaf_size, Tree* tree) {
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

  if (end - begin <= leaf_size) {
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
  Build(begin, middle, faces, keys, leaf_size, tree);
  node.first = Build(middle, end, faces, keys, leaf_size, tree);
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

}  // namespace dexplan::internal
