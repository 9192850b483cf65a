// SPDX-License-Identifier: BSD-3-Clause
#include "core/option_table.h"

#include <cmath>

#include <fmt/format.h>

namespace dexplan {

std::string FormatYamlNumber(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  // fmt's "{}" is the shortest decimal that parses back to the same double; a '.0' keeps
  // integral values floats for readers that type scalars by their spelling (YAML 1.2's
  // core schema, the Python module's options dict).
  std::string text = fmt::format("{}", value);
  if (text.find_first_of(".eE") == std::string::npos) text += ".0";
  return text;
}

}  // namespace dexplan
