// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/heat_geodesic.h"
#include "solvers/heat_geodesic_internal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <utility>

#include <Eigen/Geometry>
#include <cholmod.h>
#include <fmt/format.h>

#include "core/errors.h"

namespace dexplan {

void HeatGeodesicOptions::Validate() const {
  if (!(std::isfinite(time_factor) && time_factor > 0.0)) {
    throw InputError(fmt::format("heat_geodesic.time_factor: expected a finite number > 0, got {}",
                                 time_factor));
  }
  if (min_vertices < 0) {
    throw InputError(
        fmt::format("heat_geodesic.min_vertices: expected an integer >= 0, got {}", min_vertices));
  }
  if (!(std::isfinite(max_trace_steps_per_face) && max_trace_steps_per_face > 0.0)) {
    throw InputError(fmt::format(
        "heat_geodesic.max_trace_steps_per_face: expected a finite number > 0, got {}",
        max_trace_steps_per_face));
  }
}

namespace {

using internal::Barycentric;
using internal::ClampBarycentric;
using internal::kBaryTolerance;

// Refinement is capped so that a tiny min_vertices on a huge mesh or a huge one on a tiny
// mesh cannot exhaust memory.
constexpr int kMaxSubdivisions = 128;
struct Triplet {
  int row;
  int col;
  double value;
};

}  // namespace

void HeatGeodesicSolver::Impl::BuildRefinedMesh() {
  const TriangleMesh& mesh = object->mesh();
  const long num_v = static_cast<long>(mesh.vertices.size());
  const long num_f = static_cast<long>(mesh.triangles.size());
  const long num_e = 3 * num_f / 2;
  n = 1;
  while (n < kMaxSubdivisions) {
    const long count = num_v + num_e * (n - 1) + num_f * (n - 1) * (n - 2) / 2;
    if (count >= options.min_vertices) break;
    ++n;
  }
  up_offset.assign(n, 0);
  down_offset.assign(std::max(n - 1, 1), 0);
  for (int j = 1; j < n; ++j) up_offset[j] = up_offset[j - 1] + (n - (j - 1));
  for (int j = 1; j < n - 1; ++j) down_offset[j] = down_offset[j - 1] + (n - 1 - (j - 1));

  vertices = mesh.vertices;
  std::unordered_map<long, int> edge_base;  // (min, max) -> first of its n - 1 inner vertices
  auto edge_vertex = [&](int a, int b, int k) {  // vertex k/n of the way from a to b
    const long key = static_cast<long>(std::min(a, b)) * num_v + std::max(a, b);
    auto it = edge_base.find(key);
    if (it == edge_base.end()) {
      const int lo = std::min(a, b);
      const int hi = std::max(a, b);
      const int base = static_cast<int>(vertices.size());
      for (int m = 1; m < n; ++m) {
        const double s = static_cast<double>(m) / n;
        vertices.push_back((1.0 - s) * mesh.vertices[lo] + s * mesh.vertices[hi]);
      }
      it = edge_base.emplace(key, base).first;
    }
    return a < b ? it->second + (k - 1) : it->second + (n - 1 - k);
  };
  faces.clear();
  faces.reserve(static_cast<std::size_t>(num_f) * n * n);
  std::vector<int> grid((n + 1) * (n + 1), -1);
  for (long f = 0; f < num_f; ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    auto g = [&](int i, int j) -> int& { return grid[j * (n + 1) + i]; };
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i + j <= n; ++i) {
        int index;
        if (i == 0 && j == 0) {
          index = t[0];
        } else if (i == n) {
          index = t[1];
        } else if (j == n) {
          index = t[2];
        } else if (j == 0) {
          index = edge_vertex(t[0], t[1], i);
        } else if (i == 0) {
          index = edge_vertex(t[0], t[2], j);
        } else if (i + j == n) {
          index = edge_vertex(t[1], t[2], j);
        } else {
          index = static_cast<int>(vertices.size());
          const double s = static_cast<double>(i) / n;
          const double r = static_cast<double>(j) / n;
          vertices.push_back((1.0 - s - r) * a + s * b + r * c);
        }
        g(i, j) = index;
      }
    }
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i + j < n; ++i) faces.emplace_back(g(i, j), g(i + 1, j), g(i, j + 1));
    }
    for (int j = 0; j + 1 < n; ++j) {
      for (int i = 0; i + j + 1 < n; ++i) {
        faces.emplace_back(g(i + 1, j), g(i + 1, j + 1), g(i, j + 1));
      }
    }
  }
}

void HeatGeodesicSolver::Impl::BuildTopology() {
  const int num_v = static_cast<int>(vertices.size());
  const int num_f = static_cast<int>(faces.size());
  std::unordered_map<long, int> directed;  // (a, b) -> face holding the edge a -> b
  directed.reserve(3 * static_cast<std::size_t>(num_f));
  for (int f = 0; f < num_f; ++f) {
    for (int k = 0; k < 3; ++k) {
      directed.emplace(static_cast<long>(faces[f][k]) * num_v + faces[f][(k + 1) % 3], f);
    }
  }
  neighbor.assign(num_f, {-1, -1, -1});
  grad_b.resize(num_f);
  cot.resize(num_f);
  face_normal.resize(num_f);
  double edge_sum = 0.0;
  long edge_count = 0;
  for (int f = 0; f < num_f; ++f) {
    const Eigen::Vector3i& t = faces[f];
    const Eigen::Vector3d normal_area =
        (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    const double twice_area = normal_area.norm();
    const Eigen::Vector3d normal = normal_area / twice_area;
    face_normal[f] = normal;
    for (int k = 0; k < 3; ++k) {
      const int a = t[(k + 1) % 3];
      const int b = t[(k + 2) % 3];
      const auto it = directed.find(static_cast<long>(b) * num_v + a);
      DEXPLAN_DEMAND(it != directed.end());  // ObjectModel guarantees a closed manifold
      neighbor[f][k] = it->second;
      const Eigen::Vector3d e = vertices[b] - vertices[a];
      grad_b[f][k] = normal.cross(e) / twice_area;
      const Eigen::Vector3d e1 = vertices[a] - vertices[t[k]];
      const Eigen::Vector3d e2 = vertices[b] - vertices[t[k]];
      cot[f][k] = e1.dot(e2) / e1.cross(e2).norm();
      if (f < it->second) {
        edge_sum += e.norm();
        ++edge_count;
      }
    }
  }
  stats.mean_edge_length = edge_sum / static_cast<double>(edge_count);

  vertex_face_start.assign(num_v + 1, 0);
  for (const Eigen::Vector3i& t : faces) {
    for (int k = 0; k < 3; ++k) ++vertex_face_start[t[k] + 1];
  }
  for (int v = 0; v < num_v; ++v) vertex_face_start[v + 1] += vertex_face_start[v];
  vertex_faces.assign(vertex_face_start.back(), -1);
  std::vector<int> fill(vertex_face_start.begin(), vertex_face_start.end() - 1);
  for (int f = 0; f < num_f; ++f) {
    for (int k = 0; k < 3; ++k) vertex_faces[fill[faces[f][k]]++] = f;
  }
  // On a closed manifold each vertex has as many neighbours as faces: the successor of v
  // in each incident face.
  vertex_adj_start = vertex_face_start;
  vertex_adj.assign(vertex_faces.size(), -1);
  for (int v = 0; v < num_v; ++v) {
    for (int k = vertex_face_start[v]; k < vertex_face_start[v + 1]; ++k) {
      const Eigen::Vector3i& t = faces[vertex_faces[k]];
      const int corner = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      vertex_adj[k] = t[(corner + 1) % 3];
    }
  }
}

void HeatGeodesicSolver::Impl::Factorise() {
  const int num_v = static_cast<int>(vertices.size());
  stats.heat_time = options.time_factor * stats.mean_edge_length * stats.mean_edge_length;
  const double t = stats.heat_time;
  std::vector<double> mass(num_v, 0.0);
  std::vector<Triplet> laplacian;  // upper triangle (row <= col), duplicates summed later
  laplacian.reserve(9 * faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Eigen::Vector3i& tri = faces[f];
    const double area = 0.5 * (vertices[tri[1]] - vertices[tri[0]])
                                  .cross(vertices[tri[2]] - vertices[tri[0]])
                                  .norm();
    for (int k = 0; k < 3; ++k) {
      mass[tri[k]] += area / 3.0;
      const int a = tri[(k + 1) % 3];
      const int b = tri[(k + 2) % 3];
      const double w = 0.5 * cot[f][k];
      laplacian.push_back({std::min(a, b), std::max(a, b), -w});
      laplacian.push_back({a, a, w});
      laplacian.push_back({b, b, w});
    }
  }

  cholmod_common* c = &cholmod.common;
  auto factorise = [&](bool heat) -> cholmod_factor* {
    cholmod_triplet* triplet = cholmod_allocate_triplet(num_v, num_v, laplacian.size() + num_v,
                                                        /*stype=*/1, CHOLMOD_REAL, c);
    if (triplet == nullptr) return nullptr;
    auto* rows = static_cast<int*>(triplet->i);
    auto* cols = static_cast<int*>(triplet->j);
    auto* values = static_cast<double*>(triplet->x);
    std::size_t nnz = 0;
    for (const Triplet& e : laplacian) {
      // The Poisson matrix pins vertex 0 (phi_0 = 0): its row and column become the
      // identity's. The right-hand side sums to zero, so this changes only the constant.
      if (!heat && (e.row == 0 || e.col == 0)) continue;
      rows[nnz] = e.row;
      cols[nnz] = e.col;
      values[nnz] = heat ? t * e.value : e.value;
      ++nnz;
    }
    for (int v = 0; v < num_v; ++v) {
      if (heat) {
        rows[nnz] = v;
        cols[nnz] = v;
        values[nnz] = mass[v];
        ++nnz;
      } else if (v == 0) {
        rows[nnz] = 0;
        cols[nnz] = 0;
        values[nnz] = 1.0;
        ++nnz;
      }
    }
    triplet->nnz = nnz;
    cholmod_sparse* matrix = cholmod_triplet_to_sparse(triplet, nnz, c);
    cholmod_free_triplet(&triplet, c);
    if (matrix == nullptr) return nullptr;
    cholmod_factor* factor = cholmod_analyze(matrix, c);
    if (factor != nullptr) {
      cholmod_factorize(matrix, factor, c);
      if (c->status != CHOLMOD_OK || factor->minor < factor->n) {
        cholmod_free_factor(&factor, c);
      }
    }
    cholmod_free_sparse(&matrix, c);
    return factor;
  };
  cholmod.heat = factorise(true);
  if (cholmod.heat == nullptr) {
    message = fmt::format("CHOLMOD failed to factorise M + tL (status {})", c->status);
    return;
  }
  cholmod.poisson = factorise(false);
  if (cholmod.poisson == nullptr) {
    message = fmt::format("CHOLMOD failed to factorise the pinned L (status {})", c->status);
    return;
  }
  cholmod.rhs = cholmod_zeros(num_v, 1, CHOLMOD_REAL, c);
  if (cholmod.rhs == nullptr) {
    message = "CHOLMOD failed to allocate a right-hand side";
    return;
  }
  unit_field.assign(faces.size(), Eigen::Vector3d::Zero());
  status = SolverStatus::kSuccess;
}

bool HeatGeodesicSolver::Impl::Solve(cholmod_factor* factor) {
  // cholmod_solve2 reuses the solution and workspace objects after the first call.
  const int ok = cholmod_solve2(CHOLMOD_A, factor, cholmod.rhs, nullptr, &cholmod.solution,
                                nullptr, &cholmod.work_y, &cholmod.work_e, &cholmod.common);
  return ok != 0 && cholmod.common.status == CHOLMOD_OK;
}

HeatGeodesicSolver::Impl::Location HeatGeodesicSolver::Impl::Locate(
    const SurfacePoint& point) const {
  int f = point.face;
  Eigen::Vector3d p = point.p_OS;
  Eigen::Vector3d bary;
  bool on_face = false;
  if (f >= 0 && f < object->num_triangles()) {
    const Eigen::Vector3i& t = object->mesh().triangles[f];
    const auto& v = object->mesh().vertices;
    const double off_plane = object->face_normal(f).dot(p - v[t[0]]);
    bary = Barycentric(p, v[t[0]], v[t[1]], v[t[2]]);
    const double tolerance = 1e-9 * size;
    const double scale = (v[t[1]] - v[t[0]]).norm() + (v[t[2]] - v[t[0]]).norm();
    on_face = std::abs(off_plane) <= tolerance &&
              bary.minCoeff() >= -tolerance / std::max(scale, 1e-300);
  }
  if (!on_face) {
    const ClosestPoint closest = object->FindClosestPoint(p);
    f = closest.point.face;
    p = closest.point.p_OS;
    const Eigen::Vector3i& t = object->mesh().triangles[f];
    const auto& v = object->mesh().vertices;
    bary = Barycentric(p, v[t[0]], v[t[1]], v[t[2]]);
  }
  bary = ClampBarycentric(bary);
  // Grid cell of the n x n refinement that holds the point.
  const double x = n * bary[1];
  const double y = n * bary[2];
  const int j = std::clamp(static_cast<int>(std::floor(y)), 0, n - 1);
  const int i = std::clamp(static_cast<int>(std::floor(x)), 0, n - 1 - j);
  const bool up = (x - i) + (y - j) <= 1.0 || i + j >= n - 1;
  Location out;
  out.original_face = f;
  out.face = f * n * n + LocalFace(i, j, up);
  const Eigen::Vector3i& rt = faces[out.face];
  out.bary = ClampBarycentric(Barycentric(p, vertices[rt[0]], vertices[rt[1]], vertices[rt[2]]));
  out.p = PointAt(out.face, out.bary);
  return out;
}

HeatGeodesicSolver::HeatGeodesicSolver(const ObjectModel& object,
                                       const HeatGeodesicOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.Validate();
  impl_->object = &object;
  impl_->options = options;
  impl_->size = std::max((object.bbox_max() - object.bbox_min()).norm(), 1e-300);
  impl_->BuildRefinedMesh();
  impl_->BuildTopology();
  impl_->stats.subdivisions = impl_->n;
  impl_->stats.num_vertices = static_cast<int>(impl_->vertices.size());
  impl_->stats.num_faces = static_cast<int>(impl_->faces.size());
  impl_->Factorise();
}

HeatGeodesicSolver::~HeatGeodesicSolver() = default;
HeatGeodesicSolver::HeatGeodesicSolver(HeatGeodesicSolver&&) noexcept = default;
HeatGeodesicSolver& HeatGeodesicSolver::operator=(HeatGeodesicSolver&&) noexcept = default;

SolverStatus HeatGeodesicSolver::status() const { return impl_->status; }
const std::string& HeatGeodesicSolver::message() const { return impl_->message; }
const HeatGeodesicStatistics& HeatGeodesicSolver::statistics() const { return impl_->stats; }
const ObjectModel& HeatGeodesicSolver::object() const { return *impl_->object; }

GeodesicDistanceField HeatGeodesicSolver::ComputeDistance(const SurfacePoint& source) {
  Impl& m = *impl_;
  GeodesicDistanceField field;
  if (m.status != SolverStatus::kSuccess) {
    field.status = m.status;
    field.message = m.message;
    return field;
  }
  const Impl::Location loc = m.Locate(source);
  field.source.p_OS = loc.p;
  field.source.face = loc.original_face;
  field.source.n_O = m.object->face_normal(loc.original_face);

  const int num_v = static_cast<int>(m.vertices.size());
  auto* rhs = static_cast<double*>(m.cholmod.rhs->x);
  std::fill(rhs, rhs + num_v, 0.0);
  for (int k = 0; k < 3; ++k) rhs[m.faces[loc.face][k]] += loc.bary[k];
  if (!m.Solve(m.cholmod.heat)) {
    field.message = "CHOLMOD heat-flow solve failed";
    return field;
  }
  const auto* u = static_cast<const double*>(m.cholmod.solution->x);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Eigen::Vector3i& t = m.faces[f];
    const Eigen::Vector3d g =
        u[t[0]] * m.grad_b[f][0] + u[t[1]] * m.grad_b[f][1] + u[t[2]] * m.grad_b[f][2];
    const double norm = g.norm();
    m.unit_field[f] = norm > 0.0 ? Eigen::Vector3d(-g / norm) : Eigen::Vector3d::Zero();
  }
  // Integrated divergence of X at each vertex (Crane et al. 2013, §3.2), negated because
  // our L is the positive semidefinite one.
  std::fill(rhs, rhs + num_v, 0.0);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Eigen::Vector3i& t = m.faces[f];
    const Eigen::Vector3d& X = m.unit_field[f];
    for (int k = 0; k < 3; ++k) {
      const int i = t[k];
      const int j = t[(k + 1) % 3];
      const int l = t[(k + 2) % 3];
      const double div = 0.5 * (m.cot[f][(k + 2) % 3] * (m.vertices[j] - m.vertices[i]).dot(X) +
                                m.cot[f][(k + 1) % 3] * (m.vertices[l] - m.vertices[i]).dot(X));
      rhs[i] -= div;
    }
  }
  rhs[0] = 0.0;  // pinned vertex
  if (!m.Solve(m.cholmod.poisson)) {
    field.message = "CHOLMOD Poisson solve failed";
    return field;
  }
  const auto* phi = static_cast<const double*>(m.cholmod.solution->x);
  field.distance.assign(phi, phi + num_v);
  // Offset calibration (our refinement of Crane et al.): the distance is a cone at the
  // source, which the piecewise-linear phi cannot represent inside the source's triangle;
  // phi interpolated at the source lies above the cone's apex by about h / 2, and shifting
  // by it would bias every distance by that much. The vertices of the source's triangle lie
  // on the far field's cone, and their exact distances are the straight segments inside the
  // triangle, so the shift matches phi to those (docs/architecture.md).
  const Eigen::Vector3i& t = m.faces[loc.face];
  double shift = 0.0;
  for (int k = 0; k < 3; ++k) shift += (phi[t[k]] - (m.vertices[t[k]] - loc.p).norm()) / 3.0;
  for (double& d : field.distance) d -= shift;
  for (double d : field.distance) {
    if (!std::isfinite(d)) {
      field.message = "non-finite distance";
      return field;
    }
  }
  field.status = SolverStatus::kSuccess;
  return field;
}

double HeatGeodesicSolver::InterpolateDistance(const GeodesicDistanceField& field,
                                               const SurfacePoint& p) const {
  DEXPLAN_DEMAND(field.distance.size() == impl_->vertices.size());
  const Impl::Location loc = impl_->Locate(p);
  const Impl::Location src = impl_->Locate(field.source);
  // Inside the source's triangle the distance is the straight segment (see the shift).
  if (loc.face == src.face) return (loc.p - src.p).norm();
  const Eigen::Vector3i& t = impl_->faces[loc.face];
  return loc.bary[0] * field.distance[t[0]] + loc.bary[1] * field.distance[t[1]] +
         loc.bary[2] * field.distance[t[2]];
}

GeodesicPathResult HeatGeodesicSolver::ComputePath(const SurfacePoint& source,
                                                   const SurfacePoint& target) {
  const GeodesicDistanceField field = ComputeDistance(source);
  if (field.status != SolverStatus::kSuccess) {
    GeodesicPathResult result;
    result.status = field.status;
    result.message = field.message;
    return result;
  }
  return TracePath(field, target);
}

}  // namespace dexplan
