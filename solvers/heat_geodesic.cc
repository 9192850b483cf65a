// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/heat_geodesic.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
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

// Refinement is capped so that a tiny min_vertices on a huge mesh or a huge one on a tiny
// mesh cannot exhaust memory.
constexpr int kMaxSubdivisions = 128;
// Barycentric tolerance for "on an edge / at a vertex" decisions during the trace.
constexpr double kBaryTolerance = 1e-9;

Eigen::Vector3d Barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d v0 = b - a;
  const Eigen::Vector3d v1 = c - a;
  const Eigen::Vector3d v2 = p - a;
  const double d00 = v0.dot(v0);
  const double d01 = v0.dot(v1);
  const double d11 = v1.dot(v1);
  const double d20 = v2.dot(v0);
  const double d21 = v2.dot(v1);
  const double denom = d00 * d11 - d01 * d01;
  const double v = (d11 * d20 - d01 * d21) / denom;
  const double w = (d00 * d21 - d01 * d20) / denom;
  return {1.0 - v - w, v, w};
}

// Clamps barycentric coordinates to the triangle (>= 0, sum 1).
Eigen::Vector3d ClampBarycentric(Eigen::Vector3d b) {
  b = b.cwiseMax(0.0);
  const double sum = b.sum();
  if (!(sum > 0.0)) return Eigen::Vector3d::Constant(1.0 / 3.0);
  return b / sum;
}

// Frees CHOLMOD objects and ends the CHOLMOD session in its destructor.
struct CholmodSession {
  cholmod_common common{};
  bool started = false;
  cholmod_factor* heat = nullptr;
  cholmod_factor* poisson = nullptr;
  cholmod_dense* rhs = nullptr;
  cholmod_dense* solution = nullptr;
  cholmod_dense* work_y = nullptr;
  cholmod_dense* work_e = nullptr;

  CholmodSession() {
    cholmod_start(&common);
    started = true;
    common.print = 0;  // statuses are returned, not printed
  }
  ~CholmodSession() {
    if (!started) return;
    if (heat != nullptr) cholmod_free_factor(&heat, &common);
    if (poisson != nullptr) cholmod_free_factor(&poisson, &common);
    if (rhs != nullptr) cholmod_free_dense(&rhs, &common);
    if (solution != nullptr) cholmod_free_dense(&solution, &common);
    if (work_y != nullptr) cholmod_free_dense(&work_y, &common);
    if (work_e != nullptr) cholmod_free_dense(&work_e, &common);
    cholmod_finish(&common);
  }
  CholmodSession(const CholmodSession&) = delete;
  CholmodSession& operator=(const CholmodSession&) = delete;
};

struct Triplet {
  int row;
  int col;
  double value;
};

}  // namespace

struct HeatGeodesicSolver::Impl {
  const ObjectModel* object = nullptr;
  HeatGeodesicOptions options;
  HeatGeodesicStatistics stats;
  SolverStatus status = SolverStatus::kNumericalFailure;
  std::string message;
  double size = 1.0;  // object bounding-box diagonal (m)

  // Refined mesh: object face f owns refined faces [f n^2, (f + 1) n^2).
  int n = 1;
  std::vector<int> up_offset;    // local index of up-triangle (0, j)
  std::vector<int> down_offset;  // local index of down-triangle (0, j)
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
  std::vector<std::array<int, 3>> neighbor;           // face across the edge opposite corner k
  std::vector<std::array<Eigen::Vector3d, 3>> grad_b;  // gradient of barycentric k
  std::vector<std::array<double, 3>> cot;              // cotangent of corner k
  std::vector<Eigen::Vector3d> face_normal;            // unit outward normal
  std::vector<int> vertex_face_start, vertex_faces;    // CSR: faces around each vertex
  std::vector<int> vertex_adj_start, vertex_adj;       // CSR: vertices adjacent to each vertex

  CholmodSession cholmod;
  std::vector<Eigen::Vector3d> unit_field;  // workspace: X per face

  int OriginalFace(int refined_face) const { return refined_face / (n * n); }

  int LocalFace(int i, int j, bool up) const {
    return up ? up_offset[j] + i : n * (n + 1) / 2 + down_offset[j] + i;
  }

  void BuildRefinedMesh();
  void BuildTopology();
  void Factorise();
  bool Solve(cholmod_factor* factor);

  // A located surface point: refined face and barycentric coordinates in it.
  struct Location {
    int face = -1;
    Eigen::Vector3d bary = Eigen::Vector3d::Constant(1.0 / 3.0);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    int original_face = -1;
  };
  Location Locate(const SurfacePoint& point) const;
  Eigen::Vector3d PointAt(int face, const Eigen::Vector3d& bary) const {
    const Eigen::Vector3i& t = faces[face];
    return bary[0] * vertices[t[0]] + bary[1] * vertices[t[1]] + bary[2] * vertices[t[2]];
  }
  Eigen::Vector3d FaceGradient(int face, const std::vector<double>& phi) const {
    const Eigen::Vector3i& t = faces[face];
    return phi[t[0]] * grad_b[face][0] + phi[t[1]] * grad_b[face][1] + phi[t[2]] * grad_b[face][2];
  }
  int FaceWithEdge(int a, int b) const {
    for (int k = vertex_face_start[a]; k < vertex_face_start[a + 1]; ++k) {
      const Eigen::Vector3i& t = faces[vertex_faces[k]];
      if (t[0] == b || t[1] == b || t[2] == b) return vertex_faces[k];
    }
    return -1;
  }
};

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
        if (db[k] < 0.0) {
          const double tk = std::max(bary[k], 0.0) / -db[k];
          if (tk < tau) {
            tau = tk;
            exit_corner = k;
          }
        }
      }
      DEXPLAN_DEMAND(exit_corner >= 0);  // db sums to zero and d != 0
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
