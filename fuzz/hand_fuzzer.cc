// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the hand loader (LoadHandFile, native YAML format and URDF references).
// The input is a hand file, written to SCRATCH/hands/fuzz.yaml next to the test URDFs
// (SCRATCH/hands/*.urdf -> tests/data/hands/*.urdf).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <system_error>

#include "core/hand_loader.h"
#include "core/hand_model.h"
#include "fuzz/fuzz_util.h"

namespace {

const std::filesystem::path& HandFile() {
  static const std::filesystem::path file = [] {
    const std::filesystem::path dir = dexplan::fuzz::ScratchDir() / "hands";
    std::filesystem::create_directories(dir);
    for (const auto& entry :
         std::filesystem::directory_iterator(DEXPLAN_SOURCE_DIR "/tests/data/hands")) {
      if (entry.path().extension() != ".urdf") continue;
      std::error_code ignored;
      std::filesystem::remove(dir / entry.path().filename(), ignored);
      std::filesystem::create_symlink(entry.path(), dir / entry.path().filename());
    }
    return dir / "fuzz.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& file = HandFile();
  dexplan::fuzz::WriteFile(file, data, size);
  dexplan::fuzz::ExpectInputErrorOnly([&] { (void)dexplan::LoadHandFile(file); });
  return 0;
}
