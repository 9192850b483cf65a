// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the plan loader (PlanFromJson) with the four-finger hand of the seed
// problems.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/hand_loader.h"
#include "core/hand_model.h"
#include "fuzz/fuzz_util.h"
#include "planning/plan.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dexplan::HandModel hand =
      dexplan::LoadHandFile(DEXPLAN_SOURCE_DIR "/configs/hands/four_finger_hand.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  dexplan::fuzz::ExpectInputErrorOnly(
      [&] { (void)dexplan::PlanFromJson(text, hand, "fuzz.json"); });
  return 0;
}
