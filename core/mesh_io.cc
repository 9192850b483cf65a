// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include "core/config_node.h"
#include "core/errors.h"
#include "core/object_model.h"

namespace dexplan {
namespace {

// Vertices closer than this fraction of the bbox diagonal in every coordinate are one
// vertex. STL stores each facet's corners separately; assimp's JoinIdenticalVertices keeps
// them apart when their normals differ.
constexpr double kMergeRelativeTolerance = 1e-12;

// Merges (near-)identical vertices and drops unreferenced ones, in place.
void MergeVertices(TriangleMesh* mesh) {
  const int n = static_cast<int>(mesh->vertices.size());
  if (n == 0) return;
  Eigen::Vector3d lo = mesh->vertices[0];
  Eigen::Vector3d hi = mesh->vertices[0];
  for (const Eigen::Vector3d& v : mesh->vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double tol = kMergeRelativeTolerance * (hi - lo).norm();

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto& v = mesh->vertices;
  std::sort(order.begin(), order.end(), [&v](int a, int b) {
    if (v[a].x() != v[b].x()) return v[a].x() < v[b].x();
    if (v[a].y() != v[b].y()) return v[a].y() < v[b].y();
    if (v[a].z() != v[b].z()) return v[a].z() < v[b].z();
    return a < b;
  });
  std::vector<int> representative(n, -1);
  for (int i = 0; i < n; ++i) {
    const int a = order[i];
    if (representative[a] >= 0) continue;
    representative[a] = a;
    for (int j = i + 1; j < n && v[order[j]].x() - v[a].x() <= tol; ++j) {
      const int b = order[j];
      if (representative[b] < 0 && ((v[b] - v[a]).cwiseAbs().maxCoeff() <= tol)) {
        representative[b] = a;
      }
    }
  }

  std::vector<int> new_index(n, -1);
  std::vector<Eigen::Vector3d> vertices;
  for (Eigen::Vector3i& t : mesh->triangles) {
    for (int k = 0; k < 3; ++k) {
      const int r = representative[t[k]];
      if (new_index[r] < 0) {
        new_index[r] = static_cast<int>(vertices.size());
        vertices.push_back(v[r]);
      }
      t[k] = new_index[r];
    }
  }
  mesh->vertices = std::move(vertices);
}

double ReadPositive(const ConfigNode& node, std::string_view key) {
  const ConfigNode child = node.Child(key);
  const double value = child.AsDouble();
  if (!(value > 0.0)) child.Fail("a positive number (m)");
  return value;
}

}  // namespace

TriangleMesh LoadMeshFile(const std::filesystem::path& file, double scale) {
  if (!std::isfinite(scale) || !(scale > 0.0)) {
    throw InputError(fmt::format("{}: mesh scale must be a positive finite number, got {}",
                                 file.string(), scale));
  }
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw InputError(fmt::format("{}: cannot open mesh file (no such file)", file.string()));
  }
  // Only the formats whose assimp readers are fuzzed (fuzz/mesh_fuzzer.cc): assimp 5.2's
  // PLY reader loops forever on some truncated files (fuzz/regressions/mesh/), and the
  // others are untested.
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".stl" && extension != ".obj" && extension != ".off") {
    throw InputError(fmt::format(
        "{}: expected a mesh file named *.stl, *.obj or *.off (the formats dexplan reads), "
        "got '{}'",
        file.string(), file.extension().string()));
  }

  Assimp::Importer importer;
  // No aiProcess_Triangulate: assimp 5.2 (Debian 12) aborts in it (ai_assert) on some
  // malformed OFF files (fuzz/regressions/mesh/triangulate_assert); polygons are split into
  // triangle fans below instead.
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw InputError(fmt::format("{}: cannot read mesh file: {}", file.string(),
                                 importer.GetErrorString()));
  }

  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned i = 0; i < part->mNumVertices; ++i) {
      const aiVector3D& p = part->mVertices[i];
      mesh.vertices.emplace_back(p.x, p.y, p.z);
    }
    // Polygons become triangle fans (exact for the convex faces mesh files hold); points
    // and lines are not part of a surface.
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= part->mNumVertices) {
          throw InputError(fmt::format(
              "{}: face {} has vertex index {} out of range (the mesh has {} vertices)",
              file.string(), f, face.mIndices[k], part->mNumVertices));
        }
      }
      for (unsigned k = 2; k < face.mNumIndices; ++k) {
        mesh.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                    offset + static_cast<int>(face.mIndices[k - 1]),
                                    offset + static_cast<int>(face.mIndices[k]));
      }
    }
  }
  if (mesh.triangles.empty()) {
    throw InputError(fmt::format("{}: the mesh file holds no triangles", file.string()));
  }
  MergeVertices(&mesh);
  for (Eigen::Vector3d& p : mesh.vertices) p *= scale;
  return mesh;
}

ObjectModel LoadObject(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("a map with a 'shape' key");
  const ConfigNode shape_node = node.Child("shape");
  const std::string shape = shape_node.AsString();
  TriangleMesh mesh;
  std::string source = node.Where();
  if (shape == "sphere") {
    node.ExpectKeys({"shape", "name", "reference_point", "rho", "radius", "subdivisions"});
    const double radius = ReadPositive(node, "radius");
    int subdivisions = 3;
    if (const auto child = node.Find("subdivisions")) {
      subdivisions = child->AsInt();
      if (subdivisions < 0 || subdivisions > 7) child->Fail("an integer in [0, 7]");
    }
    mesh = MakeIcosphere(radius, subdivisions);
  } else if (shape == "box") {
    node.ExpectKeys({"shape", "name", "reference_point", "rho", "size"});
    const ConfigNode size_node = node.Child("size");
    const Eigen::Vector3d size = size_node.AsVector3();
    if (!(size.minCoeff() > 0.0)) size_node.Fail("a list of 3 positive numbers (m)");
    mesh = MakeBox(size);
  } else if (shape == "pencil") {
    node.ExpectKeys({"shape", "name", "reference_point", "rho", "length", "width",
                     "tip_length"});
    const double length = ReadPositive(node, "length");
    const double width = ReadPositive(node, "width");
    double tip_length = 0.0;
    if (const auto child = node.Find("tip_length")) {
      tip_length = child->AsDouble();
      if (tip_length < 0.0 || !(tip_length < length)) {
        child->Fail(fmt::format("a number in [0, length = {}) (m)", length));
      }
    }
    mesh = MakePencil(length, width, tip_length);
  } else if (shape == "mesh") {
    node.ExpectKeys({"shape", "name", "reference_point", "rho", "file", "scale"});
    const ConfigNode file_node = node.Child("file");
    const std::filesystem::path file = node.ResolvePath(file_node.AsString());
    double scale = 1.0;
    if (const auto child = node.Find("scale")) {
      scale = child->AsDouble();
      if (!(scale > 0.0)) child->Fail("a positive number");
    }
    try {
      mesh = LoadMeshFile(file, scale);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", file_node.Where(), e.what()));
    }
    source = fmt::format("{} ({})", file_node.Where(), file.string());
  } else {
    shape_node.Fail("one of sphere, box, pencil, mesh");
  }

  const std::string name = node.GetString("name", shape);
  std::optional<Eigen::Vector3d> reference_point;
  if (const auto child = node.Find("reference_point")) reference_point = child->AsVector3();
  std::optional<double> rho;
  if (node.Has("rho")) rho = ReadPositive(node, "rho");
  return ObjectModel(name, std::move(mesh), source, reference_point, rho);
}

}  // namespace dexplan
