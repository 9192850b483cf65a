// SPDX-License-Identifier: BSD-3-Clause
// The geodesic path of the heat method: traced from the target down the gradient of the
// source's distance field, face by face (solvers/heat_geodesic.h, TracePath).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/errors.h"
#include "solvers/heat_geodesic.h"
#include "solvers/heat_geodesic_internal.h"

namespace dexplan {
namespace {

using internal::Barycentric;
using internal::ClampBarycentric;
using internal::kBaryTolerance;

}  // namespace

GeodesicPathResult HeatGeodesicSolver::TracePath(const GeodesicDistanceField& field,
                                                 const SurfacePoint& target) const {
  const Impl& m = *impl_;
  GeodesicPathResult result;
  if (field.status != SolverStatus::kSuccess || field.distance.size() != m.vertices.size()) {
    result.status = SolverStatus::kNumericalFailure;
    result.message = "the distance field is not a successful field of this solver";
    return result;
  }
  const std::vector<double>& phi = field.distance;
  const Impl::Location src = m.Locate(field.source);
  const Impl::Location dst = m.Locate(target);

  // Refined faces whose closure holds the source: the trace ends on reaching any of them,
  // with a straight segment to the source inside that face. Barycentric() projects onto a
  // face's plane, so a face across a convex edge from the source, onto whose plane the
  // source projects inside it, also needs the source on its plane: otherwise that segment
  // would be a chord under the edge, off the surface.
  std::vector<int> source_faces;
  {
    const Eigen::Vector3i& t = m.faces[src.face];
    const double plane_tolerance = 1e-9 * m.size;
    for (int k = 0; k < 3; ++k) {
      for (int q = m.vertex_face_start[t[k]]; q < m.vertex_face_start[t[k] + 1]; ++q) {
        const int f = m.vertex_faces[q];
        if (std::find(source_faces.begin(), source_faces.end(), f) != source_faces.end()) continue;
        const Eigen::Vector3i& g = m.faces[f];
        const Eigen::Vector3d b =
            Barycentric(src.p, m.vertices[g[0]], m.vertices[g[1]], m.vertices[g[2]]);
        const bool on_plane =
            std::abs(m.face_normal[f].dot(src.p - m.vertices[g[0]])) <= plane_tolerance;
        if (f == src.face || (on_plane && b.minCoeff() >= -kBaryTolerance)) {
          source_faces.push_back(f);
        }
      }
    }
  }
  // Near field: faces around the source faces' vertices. There the trace heads straight
  // for the source (the direction to it, projected on the face) instead of following the
  // gradient of phi, whose piecewise-linear minimum is at a vertex, not at the source: the
  // gradient alone makes a detour of up to h through that vertex.
  std::vector<int> near_faces;
  for (int f : source_faces) {
    for (int k = 0; k < 3; ++k) {
      const int v = m.faces[f][k];
      for (int q = m.vertex_face_start[v]; q < m.vertex_face_start[v + 1]; ++q) {
        near_faces.push_back(m.vertex_faces[q]);
      }
    }
  }
  std::sort(near_faces.begin(), near_faces.end());
  near_faces.erase(std::unique(near_faces.begin(), near_faces.end()), near_faces.end());
  auto descent = [&](int f, const Eigen::Vector3d& p) -> Eigen::Vector3d {
    if (std::binary_search(near_faces.begin(), near_faces.end(), f)) {
      const Eigen::Vector3d& n = m.face_normal[f];
      const Eigen::Vector3d to_source = src.p - p;
      const Eigen::Vector3d in_plane = to_source - n.dot(to_source) * n;
      const double norm = in_plane.norm();
      return norm > 0.0 ? Eigen::Vector3d(in_plane / norm) : Eigen::Vector3d::Zero();
    }
    return -m.FaceGradient(f, phi);
  };
  auto is_source_face = [&](int f) {
    return std::find(source_faces.begin(), source_faces.end(), f) != source_faces.end();
  };
  auto source_face_with_vertex = [&](int v) {
    for (int f : source_faces) {
      const Eigen::Vector3i& t = m.faces[f];
      if (t[0] == v || t[1] == v || t[2] == v) return f;
    }
    return -1;
  };

  // Polyline from the target back to the source; seg_faces[i] holds points[i]..points[i+1].
  std::vector<Eigen::Vector3d> points{dst.p};
  std::vector<int> seg_faces;
  auto move_to = [&](const Eigen::Vector3d& q, int face) {
    points.push_back(q);
    seg_faces.push_back(face);
  };

  enum class Kind { kFace, kEdge, kVertex };
  Kind kind = Kind::kFace;
  int face = dst.face;   // kFace, kEdge: the face; kEdge: edge opposite corner `corner`
  int corner = -1;
  int vertex = -1;       // kVertex
  Eigen::Vector3d bary = dst.bary;  // kFace, kEdge: barycentric coordinates in `face`
  const double gradient_floor = 1e-12;
  const long max_steps = static_cast<long>(m.options.max_trace_steps_per_face *
                                           static_cast<double>(m.faces.size())) +
                         16;
  bool stalled = false;
  bool done = false;
  long steps = 0;
  while (!done) {
    if (++steps > max_steps) {
      stalled = true;
      break;
    }
    if (kind == Kind::kFace) {
      if (is_source_face(face)) {
        move_to(src.p, face);
        done = true;
        break;
      }
      const Eigen::Vector3d d = descent(face, m.PointAt(face, bary));
      if (d.norm() < gradient_floor) {
        stalled = true;
        break;
      }
      Eigen::Vector3d db;
      for (int k = 0; k < 3; ++k) db[k] = d.dot(m.grad_b[face][k]);
      double tau = std::numeric_limits<double>::infinity();
      int exit_corner = -1;
      for (int k = 0; k < 3; ++k) {
        // The vertex step admits a direction up to 1e-12 (relative) outside a face's wedge,
        // so an edge the trace lies on, which it leaves that slowly, is no exit. Were it one,
        // the trace would exit at no distance, back at the vertex, whose step would pick this
        // face again: a cycle to the step limit, then the edge fallback.
        const double along_edge = -1e-12 * d.norm() * m.grad_b[face][k].norm();
        if (db[k] < 0.0 && !(bary[k] <= 0.0 && db[k] >= along_edge)) {
          const double tk = std::max(bary[k], 0.0) / -db[k];
          if (tk < tau) {
            tau = tk;
            exit_corner = k;
          }
        }
      }
      if (exit_corner < 0) {  // db sums to zero and d != 0: only edges it runs along
        stalled = true;
        break;
      }
      Eigen::Vector3d next = bary + tau * db;
      next[exit_corner] = 0.0;
      next = ClampBarycentric(next);
      int zeros = 0;
      for (int k = 0; k < 3; ++k) zeros += next[k] <= kBaryTolerance ? 1 : 0;
      if (zeros >= 2) {
        int k_max = 0;
        for (int k = 1; k < 3; ++k) k_max = next[k] > next[k_max] ? k : k_max;
        vertex = m.faces[face][k_max];
        move_to(m.vertices[vertex], face);
        kind = Kind::kVertex;
      } else {
        bary = next;
        move_to(m.PointAt(face, bary), face);
        corner = exit_corner;
        kind = Kind::kEdge;
      }
    } else if (kind == Kind::kEdge) {
      const int other = m.neighbor[face][corner];
      if (is_source_face(face) || is_source_face(other)) {
        move_to(src.p, is_source_face(face) ? face : other);
        done = true;
        break;
      }
      const int a = m.faces[face][(corner + 1) % 3];
      const int b = m.faces[face][(corner + 2) % 3];
      const Eigen::Vector3i& t_other = m.faces[other];
      const int other_corner = (t_other[0] != a && t_other[0] != b) ? 0
                               : (t_other[1] != a && t_other[1] != b) ? 1
                                                                      : 2;
      const Eigen::Vector3d p_edge = m.PointAt(face, bary);
      const Eigen::Vector3d g_here = -descent(face, p_edge);
      const Eigen::Vector3d g_other = -descent(other, p_edge);
      const double into_here = -g_here.dot(m.grad_b[face][corner]);
      const double into_other = -g_other.dot(m.grad_b[other][other_corner]);
      const bool can_here = into_here > 0.0 && g_here.norm() >= gradient_floor;
      const bool can_other = into_other > 0.0 && g_other.norm() >= gradient_floor;
      if (can_here || can_other) {
        const bool go_other = can_other && (!can_here || g_other.norm() >= g_here.norm());
        if (go_other) {
          Eigen::Vector3d b_other = Eigen::Vector3d::Zero();
          for (int k = 0; k < 3; ++k) {
            if (t_other[k] == a) b_other[k] = bary[(corner + 1) % 3];
            if (t_other[k] == b) b_other[k] = bary[(corner + 2) % 3];
          }
          face = other;
          bary = ClampBarycentric(b_other);
        }
        kind = Kind::kFace;
      } else {
        // A valley: both faces descend towards the edge, so slide along it.
        const int lower = phi[a] <= phi[b] ? a : b;
        if (phi[a] == phi[b]) {
          stalled = true;
          break;
        }
        move_to(m.vertices[lower], face);
        vertex = lower;
        kind = Kind::kVertex;
      }
    } else {
      const int sf = source_face_with_vertex(vertex);
      if (sf >= 0) {
        move_to(src.p, sf);
        done = true;
        break;
      }
      // Steepest incident face whose descent direction points into its wedge at the vertex.
      int best_face = -1;
      double best_norm = 0.0;
      int best_corner = -1;
      for (int q = m.vertex_face_start[vertex]; q < m.vertex_face_start[vertex + 1]; ++q) {
        const int f = m.vertex_faces[q];
        const Eigen::Vector3i& t = m.faces[f];
        const int kv = t[0] == vertex ? 0 : (t[1] == vertex ? 1 : 2);
        const Eigen::Vector3d d = descent(f, m.vertices[vertex]);
        const double norm = d.norm();
        if (norm < gradient_floor) continue;
        const double scale = norm * m.grad_b[f][kv].norm();
        if (d.dot(m.grad_b[f][kv]) >= 0.0) continue;
        if (d.dot(m.grad_b[f][(kv + 1) % 3]) < -1e-12 * scale) continue;
        if (d.dot(m.grad_b[f][(kv + 2) % 3]) < -1e-12 * scale) continue;
        if (norm > best_norm) {
          best_norm = norm;
          best_face = f;
          best_corner = kv;
        }
      }
      if (best_face >= 0) {
        face = best_face;
        bary = Eigen::Vector3d::Zero();
        bary[best_corner] = 1.0;
        kind = Kind::kFace;
        continue;
      }
      // No face descends: follow the steepest descending edge.
      int best_vertex = -1;
      double best_slope = 0.0;
      for (int q = m.vertex_adj_start[vertex]; q < m.vertex_adj_start[vertex + 1]; ++q) {
        const int w = m.vertex_adj[q];
        const double slope = (phi[w] - phi[vertex]) / (m.vertices[w] - m.vertices[vertex]).norm();
        if (slope < best_slope) {
          best_slope = slope;
          best_vertex = w;
        }
      }
      if (best_vertex < 0) {
        stalled = true;  // a local minimum away from the source
        break;
      }
      move_to(m.vertices[best_vertex], m.FaceWithEdge(vertex, best_vertex));
      vertex = best_vertex;
    }
  }
  result.num_trace_steps = static_cast<int>(steps);

  if (stalled) {
    // Fallback: walk to a vertex of the current face, then the shortest edge path
    // (Dijkstra) to a vertex of a source face, then straight to the source.
    result.used_edge_fallback = true;
    int start = vertex;
    if (kind != Kind::kVertex) {
      int k_max = 0;
      for (int k = 1; k < 3; ++k) k_max = bary[k] > bary[k_max] ? k : k_max;
      start = m.faces[face][k_max];
      move_to(m.vertices[start], face);
    }
    const int num_v = static_cast<int>(m.vertices.size());
    std::vector<double> dist(num_v, std::numeric_limits<double>::infinity());
    std::vector<int> parent(num_v, -1);
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    dist[start] = 0.0;
    queue.emplace(0.0, start);
    int reached = -1;
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;
      if (source_face_with_vertex(v) >= 0) {
        reached = v;
        break;
      }
      for (int q = m.vertex_adj_start[v]; q < m.vertex_adj_start[v + 1]; ++q) {
        const int w = m.vertex_adj[q];
        const double nd = d + (m.vertices[w] - m.vertices[v]).norm();
        if (nd < dist[w]) {
          dist[w] = nd;
          parent[w] = v;
          queue.emplace(nd, w);
        }
      }
    }
    if (reached < 0) {
      result.status = SolverStatus::kNumericalFailure;
      result.message = "the source is unreachable on the mesh";
      return result;
    }
    std::vector<int> chain;
    for (int v = reached; v != start; v = parent[v]) chain.push_back(v);
    std::reverse(chain.begin(), chain.end());
    int previous = start;
    for (int v : chain) {
      move_to(m.vertices[v], m.FaceWithEdge(previous, v));
      previous = v;
    }
    move_to(src.p, source_face_with_vertex(reached));
  }

  // Reverse into source -> target, dropping zero-length segments; map faces to the object's.
  const double min_segment = 1e-14 * m.size;
  result.points.reserve(points.size());
  auto push = [&](const Eigen::Vector3d& p, int refined_face) {
    SurfacePoint sp;
    sp.p_OS = p;
    sp.face = refined_face >= 0 ? m.OriginalFace(refined_face) : dst.original_face;
    sp.n_O = m.object->face_normal(sp.face);
    result.points.push_back(sp);
  };
  push(points.back(), seg_faces.empty() ? dst.face : seg_faces.back());
  for (int i = static_cast<int>(points.size()) - 2; i >= 0; --i) {
    const bool last = i == 0;
    const double gap = (points[i] - result.points.back().p_OS).norm();
    if (gap <= min_segment && !last) {
      // Pi coincides with the previous point: the next segment, Pi -> Pi-1, is in its face.
      result.points.back().face = m.OriginalFace(seg_faces[i - 1]);
      result.points.back().n_O = m.object->face_normal(result.points.back().face);
      continue;
    }
    if (gap <= min_segment && last && result.points.size() > 1) result.points.pop_back();
    if (i > 0) {
      push(points[i], seg_faces[i - 1]);
    } else {
      push(points[i], -1);
    }
  }
  if (result.points.size() == 1) push(points.front(), -1);
  result.points.back().face = dst.original_face;
  result.points.back().n_O = m.object->face_normal(dst.original_face);
  for (std::size_t i = 1; i < result.points.size(); ++i) {
    result.length += (result.points[i].p_OS - result.points[i - 1].p_OS).norm();
  }
  result.heat_distance = InterpolateDistance(field, target);
  result.status = SolverStatus::kSuccess;
  return result;
}

}  // namespace dexplan
