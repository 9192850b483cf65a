// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <cholmod.h>

#include "solvers/heat_geodesic.h"

// The heat-method solver's state, shared by its two source files: solvers/heat_geodesic.cc
// (refined mesh, operators, factorisation, distance) and solvers/heat_geodesic_path.cc
// (the path traced down the distance's gradient). It includes CHOLMOD's header, so only the
// solvers library may include it.

namespace dexplan {
namespace internal {

/// Barycentric tolerance for "on an edge / at a vertex" decisions during the trace.
constexpr double kBaryTolerance = 1e-9;

inline Eigen::Vector3d Barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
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

/// Clamps barycentric coordinates to the triangle (>= 0, sum 1).
inline Eigen::Vector3d ClampBarycentric(Eigen::Vector3d b) {
  b = b.cwiseMax(0.0);
  const double sum = b.sum();
  if (!(sum > 0.0)) return Eigen::Vector3d::Constant(1.0 / 3.0);
  return b / sum;
}

/// Frees CHOLMOD objects and ends the CHOLMOD session in its destructor.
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

}  // namespace internal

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

  internal::CholmodSession cholmod;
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

}  // namespace dexplan
