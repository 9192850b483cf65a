// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the mesh loader (LoadMeshFile through assimp) and the object model's
// checks (closed, manifold, oriented, non-degenerate, enclosing a volume). The first byte
// picks the file name extension (the format assimp reads), the rest is the file.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "core/object_model.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static constexpr const char* kExtensions[] = {".stl", ".obj", ".ply", ".off"};
  const char* extension = kExtensions[data[0] % 4];
  const std::filesystem::path file = dexplan::fuzz::ScratchDir() / (std::string("mesh") + extension);
  dexplan::fuzz::WriteFile(file, data + 1, size - 1);
  dexplan::fuzz::ExpectInputErrorOnly([&] {
    dexplan::TriangleMesh mesh = dexplan::LoadMeshFile(file);
    dexplan::ObjectModel object("fuzz", std::move(mesh), file.string(), std::nullopt,
                                std::nullopt);
    (void)object.FindClosestPoint(Eigen::Vector3d(0.01, 0.02, 0.03));
    (void)object.RadialRayCast(Eigen::Vector3d(1.0, 0.5, 0.25));
  });
  return 0;
}
