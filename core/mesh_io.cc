// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <string_view>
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

// ---------------------------------------------------------------- OFF

// dexplan reads OFF files itself, strictly, instead of through assimp: assimp 5.2's
// (Debian 12) OFF reader reads out of bounds and crashes (SEGV inside libassimp) on some
// malformed files (found by the mesh fuzzer: fuzz/regressions/mesh/off_reader_segv), and
// its Triangulate step aborts on others (fuzz/regressions/mesh/triangulate_assert).
//
// The format read: the line `OFF`; the line `V F E` (vertex, face and edge counts; E is not
// used); V lines `x y z`; F lines `n i0 ... i(n-1)` (n >= 3 vertex indices from 0, a polygon
// split into a triangle fan). `#` starts a comment to the end of its line; blank lines are
// skipped. Anything else (colours, normals, the COFF/NOFF/4OFF variants, text after the
// last face) is bad input, reported as `FILE:LINE: expected ..., got '...'`.
class OffReader {
 public:
  explicit OffReader(const std::filesystem::path& file) : file_(file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
      throw InputError(fmt::format("{}: cannot open mesh file", file.string()));
    }
    text_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  TriangleMesh Read() {
    std::vector<std::string_view> tokens = NextLine("the header 'OFF'");
    if (tokens.size() != 1 || tokens[0] != "OFF") Fail("the header 'OFF'");
    tokens = NextLine("the counts 'VERTICES FACES EDGES'");
    if (tokens.size() != 3) Fail("the counts 'VERTICES FACES EDGES' (3 integers)");
    const std::int64_t num_vertices = Integer(tokens[0], "the counts 'VERTICES FACES EDGES'");
    const std::int64_t num_faces = Integer(tokens[1], "the counts 'VERTICES FACES EDGES'");
    Integer(tokens[2], "the counts 'VERTICES FACES EDGES'");

    TriangleMesh mesh;
    for (std::int64_t i = 0; i < num_vertices; ++i) {
      const std::string what = fmt::format("vertex {} of {}: 'x y z'", i, num_vertices);
      tokens = NextLine(what);
      if (tokens.size() != 3) Fail(what);
      mesh.vertices.emplace_back(Number(tokens[0], what), Number(tokens[1], what),
                                 Number(tokens[2], what));
    }
    for (std::int64_t f = 0; f < num_faces; ++f) {
      const std::string what = fmt::format("face {} of {}: 'N I0 ... I(N-1)'", f, num_faces);
      tokens = NextLine(what);
      const std::int64_t n = Integer(tokens[0], what);
      if (n < 3 || static_cast<std::int64_t>(tokens.size()) != n + 1) {
        Fail(fmt::format("{} with N >= 3 followed by exactly N vertex indices", what));
      }
      std::vector<int> indices;
      for (std::int64_t k = 1; k <= n; ++k) {
        const std::int64_t index = Integer(tokens[k], what);
        if (index >= num_vertices) {
          Fail(fmt::format("face {}: vertex indices in [0, {}) (the file has {} vertices)", f,
                           num_vertices, num_vertices),
               tokens[k]);
        }
        indices.push_back(static_cast<int>(index));
      }
      for (std::size_t k = 2; k < indices.size(); ++k) {
        mesh.triangles.emplace_back(indices[0], indices[k - 1], indices[k]);
      }
    }
    if (!NextLine("").empty()) Fail(fmt::format("the end of the file after {} faces", num_faces));
    return mesh;
  }

 private:
  // The next line that holds something besides a comment, split at blanks; empty at the end
  // of the file (then `what` is what the caller expected, for the error).
  std::vector<std::string_view> NextLine(std::string_view what) {
    std::vector<std::string_view> tokens;
    while (tokens.empty() && position_ < text_.size()) {
      ++line_number_;
      const std::size_t end = std::min(text_.find('\n', position_), text_.size());
      line_ = std::string_view(text_).substr(position_, end - position_);
      position_ = end + 1;
      std::string_view content = line_.substr(0, line_.find('#'));
      std::size_t i = 0;
      while (i < content.size()) {
        if (IsBlank(content[i])) {
          ++i;
          continue;
        }
        std::size_t j = i;
        while (j < content.size() && !IsBlank(content[j])) ++j;
        tokens.push_back(content.substr(i, j - i));
        i = j;
      }
    }
    if (tokens.empty() && !what.empty()) {
      // The line after the last one.
      const bool ends_line = text_.empty() || text_.back() == '\n';
      Throw(line_number_ + (ends_line ? 1 : 0), what, "the end of the file");
    }
    return tokens;
  }

  static bool IsBlank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
  }

  std::int64_t Integer(std::string_view token, std::string_view what) {
    std::int64_t value = 0;
    const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    // At most 2^31 - 1: vertex indices are ints.
    if (error != std::errc() || ptr != token.data() + token.size() || value < 0 ||
        value > std::numeric_limits<int>::max()) {
      Fail(fmt::format("{} (integers in [0, 2^31))", what), token);
    }
    return value;
  }

  double Number(std::string_view token, std::string_view what) {
    double value = 0.0;
    const char* begin = token.data();
    const char* end = token.data() + token.size();
    if (begin != end && *begin == '+') ++begin;
    const auto [ptr, error] = std::from_chars(begin, end, value);
    if (error != std::errc() || ptr != end || !std::isfinite(value)) {
      Fail(fmt::format("{} (finite numbers)", what), token);
    }
    return value;
  }

  // Throws `FILE:LINE: expected WHAT, got 'TOKEN'` (the whole line by default; control bytes
  // escaped, cut at 60 characters).
  [[noreturn]] void Fail(std::string_view what) const { Fail(what, line_); }
  [[noreturn]] void Fail(std::string_view what, std::string_view token) const {
    std::string quoted = "'";
    for (const char c : token.substr(0, 60)) {
      const auto byte = static_cast<unsigned char>(c);
      quoted += byte < 0x20 || byte >= 0x7f ? fmt::format("\\x{:02x}", byte) : std::string(1, c);
    }
    quoted += token.size() > 60 ? "...'" : "'";
    Throw(line_number_, what, quoted);
  }
  [[noreturn]] void Throw(int line, std::string_view what, std::string_view got) const {
    throw InputError(fmt::format("{}:{}: expected {}, got {}", file_.string(), line, what, got));
  }

  const std::filesystem::path& file_;
  std::string text_;
  std::size_t position_ = 0;
  int line_number_ = 0;
  std::string_view line_;
};

// STL and OBJ through assimp; polygons become triangle fans.
TriangleMesh ReadWithAssimp(const std::filesystem::path& file) {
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
  return mesh;
}

double ReadPositive(const ConfigNode& node, std::string_view key) {
  const ConfigNode child = node.Child(key);
  const double value = child.AsDouble();
  if (!(value > 0.0)) child.Fail("a positive number (m)");
  return value;
}

// The optional integer `key` of `node` in [lo, hi], `fallback` when absent.
int ReadIntegerIn(const ConfigNode& node, const char* key, int fallback, int lo, int hi) {
  const auto child = node.Find(key);
  if (!child) return fallback;
  const int value = child->AsInt();
  if (value < lo || value > hi) child->Fail(fmt::format("an integer in [{}, {}]", lo, hi));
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
  // Only the formats whose readers are fuzzed (fuzz/mesh_fuzzer.cc): STL and OBJ through
  // assimp, OFF through OffReader above; assimp 5.2's PLY reader loops forever on some
  // truncated files (fuzz/regressions/mesh/), and the others are untested.
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".stl" && extension != ".obj" && extension != ".off") {
    throw InputError(fmt::format(
        "{}: expected a mesh file named *.stl, *.obj or *.off (the formats dexplan reads), "
        "got '{}'",
        file.string(), file.extension().string()));
  }

  TriangleMesh mesh = extension == ".off" ? OffReader(file).Read() : ReadWithAssimp(file);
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
    mesh = MakeIcosphere(radius, ReadIntegerIn(node, "subdivisions", 3, 0, 7));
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
  } else if (shape == "cylinder") {
    node.ExpectKeys({"shape", "name", "reference_point", "rho", "radius", "height",
                     "segments"});
    const double radius = ReadPositive(node, "radius");
    const double height = ReadPositive(node, "height");
    mesh = MakeCylinder(radius, height, ReadIntegerIn(node, "segments", 32, 3, 1024));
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
    shape_node.Fail("one of sphere, box, pencil, cylinder, mesh");
  }

  const std::string name = node.GetString("name", shape);
  std::optional<Eigen::Vector3d> reference_point;
  if (const auto child = node.Find("reference_point")) reference_point = child->AsVector3();
  std::optional<double> rho;
  if (node.Has("rho")) rho = ReadPositive(node, "rho");
  return ObjectModel(name, std::move(mesh), source, reference_point, rho);
}

}  // namespace dexplan
