// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the input of `dexplan quality` (docs/quality.md). The first byte picks
// the reader: a contacts file in YAML or JSON (normals from the file or from an object), or
// a batch CSV (header, then every data row). The rest is the file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>

#include "fuzz/fuzz_util.h"
#include "grasp/grasp_io.h"

namespace {

void ParseCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return;
  const int max_contacts = dexplan::ParseGraspCsvHeader(line, "fuzz.csv");
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    // As the quality command does: blank lines and comments are skipped, a bad row is one
    // error row and the next rows are still read.
    if (line.empty() || line[0] == '#') continue;
    dexplan::fuzz::ExpectInputErrorOnly([&] {
      (void)dexplan::ParseGraspCsvRow(line, line_number, max_contacts, "fuzz.csv");
    });
    (void)dexplan::GraspCsvRowId(line);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int mode = data[0] % 5;
  ++data;
  --size;
  if (mode == 4) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    dexplan::fuzz::ExpectInputErrorOnly([&] { ParseCsv(text); });
    return 0;
  }
  const std::filesystem::path file =
      dexplan::fuzz::ScratchDir() / (mode % 2 == 0 ? "contacts.yaml" : "contacts.json");
  dexplan::fuzz::WriteFile(file, data, size);
  const dexplan::NormalSource normals =
      mode < 2 ? dexplan::NormalSource::kFile : dexplan::NormalSource::kObject;
  dexplan::fuzz::ExpectInputErrorOnly([&] {
    const dexplan::GraspSpec spec = dexplan::LoadContactsFile(file, normals);
    if (normals == dexplan::NormalSource::kFile) {
      (void)dexplan::ResolveWrenchScale(spec, nullptr, file.string());
    }
  });
  return 0;
}
