// SPDX-License-Identifier: BSD-3-Clause
#include "core/option_table.h"

#include <cmath>

#include <fmt/format.h>

namespace dexplan {

std::string FormatYamlNumber(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  // fmt's "{}" is the shortest decimal that parses back to the same double.
  return fmt::format("{}", value);
}

}  // namespace dexplan
