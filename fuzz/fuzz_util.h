// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the libFuzzer targets (docs/errors.md, "Fuzzing").
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/errors.h"

namespace dexplan::fuzz {

/// A folder of this process's own under the system temp folder (created once), so that
/// parallel fuzzers (-jobs, -workers) do not share their input files.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                    ("dexplan_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes `size` bytes to `file` (replacing it).
inline void WriteFile(const std::filesystem::path& file, const std::uint8_t* data,
                      std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", file.c_str());
    std::abort();
  }
}

/// Runs `load` on one input. Bad input must end in InputError (the CLI's exit code 2);
/// any other exception is what the CLI reports as an internal error (exit code 3), i.e. a
/// bug, so the fuzzer stops on it like on a crash.
template <typename Load>
void ExpectInputErrorOnly(Load load) {
  try {
    load();
  } catch (const InputError&) {
    // Expected for bad input.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: exception other than InputError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace dexplan::fuzz
