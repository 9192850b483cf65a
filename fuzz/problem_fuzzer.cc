// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the problem loader (LoadProblem: YAML, the hand and object loaders, the
// start and goal grasps). The input is a problem file; it is written to
// SCRATCH/problems/fuzz.yaml next to SCRATCH/hands -> configs/hands, so that the seed
// problems' `hand: ../hands/...` paths resolve.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <system_error>

#include "core/problem.h"
#include "fuzz/fuzz_util.h"

namespace {

const std::filesystem::path& ProblemFile() {
  static const std::filesystem::path file = [] {
    const std::filesystem::path dir = dexplan::fuzz::ScratchDir();
    std::filesystem::create_directories(dir / "problems");
    std::error_code ignored;
    std::filesystem::remove(dir / "hands", ignored);
    std::filesystem::create_directory_symlink(DEXPLAN_SOURCE_DIR "/configs/hands", dir / "hands");
    return dir / "problems" / "fuzz.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& file = ProblemFile();
  dexplan::fuzz::WriteFile(file, data, size);
  dexplan::fuzz::ExpectInputErrorOnly([&] { (void)dexplan::LoadProblem(file); });
  return 0;
}
