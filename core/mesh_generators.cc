// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "core/errors.h"
#include "core/object_model.h"

namespace dexplan {
namespace {

void DemandPositive(const char* function, const char* what, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw InputError(fmt::format("{}: {} must be a positive finite number (m), got {}",
                                 function, what, value));
  }
}

// Winds every triangle counter-clockwise seen from outside. Valid for the convex meshes
// made here, which all contain the origin strictly inside: a face is outward iff its normal
// points away from the origin.
void OrientOutwardAboutOrigin(TriangleMesh* mesh) {
  for (Eigen::Vector3i& t : mesh->triangles) {
    const Eigen::Vector3d& a = mesh->vertices[t[0]];
    const Eigen::Vector3d& b = mesh->vertices[t[1]];
    const Eigen::Vector3d& c = mesh->vertices[t[2]];
    if ((b - a).cross(c - a).dot(a + b + c) < 0.0) std::swap(t[1], t[2]);
  }
}

// Splits every triangle into four at its edge midpoints, each made once by
// `midpoint(a, b)` from the edge's end points and shared by both triangles of the edge.
template <typename Midpoint>
void SplitTriangles(TriangleMesh* mesh, const Midpoint& midpoint_of) {
  std::unordered_map<std::uint64_t, int> midpoints;
  midpoints.reserve(mesh->triangles.size() * 2);
  auto midpoint = [&](int i, int j) {
    const std::uint64_t key =
        (static_cast<std::uint64_t>(std::min(i, j)) << 32) |
        static_cast<std::uint64_t>(std::max(i, j));
    const auto [it, inserted] = midpoints.try_emplace(key, 0);
    if (inserted) {
      it->second = static_cast<int>(mesh->vertices.size());
      mesh->vertices.push_back(midpoint_of(mesh->vertices[i], mesh->vertices[j]));
    }
    return it->second;
  };
  std::vector<Eigen::Vector3i> finer;
  finer.reserve(mesh->triangles.size() * 4);
  for (const Eigen::Vector3i& t : mesh->triangles) {
    const int ab = midpoint(t[0], t[1]);
    const int bc = midpoint(t[1], t[2]);
    const int ca = midpoint(t[2], t[0]);
    finer.emplace_back(t[0], ab, ca);
    finer.emplace_back(t[1], bc, ab);
    finer.emplace_back(t[2], ca, bc);
    finer.emplace_back(ab, bc, ca);
  }
  mesh->triangles = std::move(finer);
}

}  // namespace

TriangleMesh SubdivideMesh(TriangleMesh mesh, int levels) {
  if (levels < 0 || levels > 7) {
    throw InputError(
        fmt::format("SubdivideMesh: levels must be an integer in [0, 7], got {}", levels));
  }
  for (int level = 0; level < levels; ++level) {
    SplitTriangles(&mesh, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return Eigen::Vector3d(0.5 * (a + b));
    });
  }
  return mesh;
}

TriangleMesh MakeIcosphere(double radius, int subdivisions) {
  DemandPositive("MakeIcosphere", "radius", radius);
  if (subdivisions < 0 || subdivisions > 7) {
    throw InputError(fmt::format(
        "MakeIcosphere: subdivisions must be an integer in [0, 7], got {}", subdivisions));
  }
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh mesh;
  mesh.vertices = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                   {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                   {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  for (Eigen::Vector3d& v : mesh.vertices) v.normalize();
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};

  for (int s = 0; s < subdivisions; ++s) {
    SplitTriangles(&mesh, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return Eigen::Vector3d((a + b).normalized());
    });
  }
  for (Eigen::Vector3d& v : mesh.vertices) v *= radius;
  OrientOutwardAboutOrigin(&mesh);
  return mesh;
}

TriangleMesh MakeBox(const Eigen::Vector3d& size) {
  DemandPositive("MakeBox", "size.x", size.x());
  DemandPositive("MakeBox", "size.y", size.y());
  DemandPositive("MakeBox", "size.z", size.z());
  const Eigen::Vector3d half = 0.5 * size;
  TriangleMesh mesh;
  // Vertex i has coordinate k at +half[k] if bit k of i is set, else at -half[k].
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                               (i & 4) ? half.z() : -half.z());
  }
  for (int k = 0; k < 3; ++k) {
    const int j = 1 << ((k + 1) % 3);
    const int l = 1 << ((k + 2) % 3);
    for (int side = 0; side < 2; ++side) {
      const int base = side << k;
      mesh.triangles.emplace_back(base, base | j, base | j | l);
      mesh.triangles.emplace_back(base, base | j | l, base | l);
    }
  }
  OrientOutwardAboutOrigin(&mesh);
  return mesh;
}

TriangleMesh MakePencil(double length, double width, double tip_length) {
  DemandPositive("MakePencil", "length", length);
  DemandPositive("MakePencil", "width", width);
  if (!std::isfinite(tip_length) || tip_length < 0.0 || !(tip_length < length)) {
    throw InputError(fmt::format(
        "MakePencil: tip_length must be a finite number in [0, length = {}) (m), got {}",
        length, tip_length));
  }
  // Hexagon corners at 0°, 60°, ...; the circumradius follows from the width across flats.
  const double circumradius = width / std::sqrt(3.0);
  const double z_bottom = -0.5 * length;
  const double z_top = 0.5 * length - tip_length;
  TriangleMesh mesh;
  for (double z : {z_bottom, z_top}) {
    for (int k = 0; k < 6; ++k) {
      const double angle = k * std::numbers::pi / 3.0;
      mesh.vertices.emplace_back(circumradius * std::cos(angle),
                                 circumradius * std::sin(angle), z);
    }
  }
  for (int k = 0; k < 6; ++k) {
    const int next = (k + 1) % 6;
    mesh.triangles.emplace_back(k, next, 6 + next);
    mesh.triangles.emplace_back(k, 6 + next, 6 + k);
  }
  for (int k = 1; k < 5; ++k) mesh.triangles.emplace_back(0, k, k + 1);  // bottom cap
  if (tip_length > 0.0) {
    const int apex = static_cast<int>(mesh.vertices.size());
    mesh.vertices.emplace_back(0.0, 0.0, 0.5 * length);
    for (int k = 0; k < 6; ++k) mesh.triangles.emplace_back(6 + k, 6 + (k + 1) % 6, apex);
  } else {
    for (int k = 1; k < 5; ++k) mesh.triangles.emplace_back(6, 6 + k, 6 + k + 1);  // top cap
  }
  OrientOutwardAboutOrigin(&mesh);
  return mesh;
}

TriangleMesh MakeCylinder(double radius, double height, int segments) {
  DemandPositive("MakeCylinder", "radius", radius);
  DemandPositive("MakeCylinder", "height", height);
  if (segments < 3) {
    throw InputError(
        fmt::format("MakeCylinder: need at least 3 segments around the axis, got {}", segments));
  }
  // Bands along the axis about as tall as a segment is wide, so that the side's triangles
  // are not slivers (the geodesic solver and the surface paths work on the triangles).
  const double width = 2.0 * radius * std::sin(std::numbers::pi / segments);
  const int bands = std::max(1, static_cast<int>(std::lround(height / width)));
  TriangleMesh mesh;
  for (int b = 0; b <= bands; ++b) {
    const double z = -0.5 * height + height * b / bands;
    for (int k = 0; k < segments; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / segments;
      mesh.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
    }
  }
  auto id = [&](int b, int k) { return b * segments + k % segments; };
  for (int b = 0; b < bands; ++b) {
    for (int k = 0; k < segments; ++k) {
      mesh.triangles.emplace_back(id(b, k), id(b, k + 1), id(b + 1, k + 1));
      mesh.triangles.emplace_back(id(b, k), id(b + 1, k + 1), id(b + 1, k));
    }
  }
  // Each cap a fan about its centre.
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.0, 0.0, -0.5 * height);
  const int top = bottom + 1;
  mesh.vertices.emplace_back(0.0, 0.0, 0.5 * height);
  for (int k = 0; k < segments; ++k) {
    mesh.triangles.emplace_back(bottom, id(0, k + 1), id(0, k));
    mesh.triangles.emplace_back(top, id(bands, k), id(bands, k + 1));
  }
  OrientOutwardAboutOrigin(&mesh);
  return mesh;
}

TriangleMesh MakeTorus(double major, double minor, int n_major, int n_minor) {
  if (!(minor > 0.0) || !(major > minor) || !std::isfinite(major) || n_major < 3 ||
      n_minor < 3) {
    throw InputError(fmt::format(
        "torus: need major > minor > 0 (finite) and at least 3 segments each way, got major {} "
        "m, minor {} m, {} x {} segments",
        major, minor, n_major, n_minor));
  }
  TriangleMesh mesh;
  for (int i = 0; i < n_major; ++i) {
    const double u = 2 * std::numbers::pi * i / n_major;
    for (int j = 0; j < n_minor; ++j) {
      const double v = 2 * std::numbers::pi * j / n_minor;
      const double r = major + minor * std::cos(v);
      mesh.vertices.emplace_back(r * std::cos(u), r * std::sin(u), minor * std::sin(v));
    }
  }
  auto id = [&](int i, int j) { return (i % n_major) * n_minor + (j % n_minor); };
  for (int i = 0; i < n_major; ++i) {
    for (int j = 0; j < n_minor; ++j) {
      mesh.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      mesh.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return mesh;
}

}  // namespace dexplan
