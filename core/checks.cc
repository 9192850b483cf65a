// SPDX-License-Identifier: BSD-3-Clause
#include "core/checks.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "core/errors.h"

namespace dexplan {

bool NumberRange::Contains(double value) const {
  const bool above = lower_closed ? value >= lower : value > lower;
  const bool below = upper_closed ? value <= upper : value < upper;
  return above && below;
}

bool NumberRange::AcceptsInfinity() const {
  return Contains(std::numeric_limits<double>::infinity()) ||
         Contains(-std::numeric_limits<double>::infinity());
}

NumberRange Positive(std::string expected) {
  return Interval(0.0, false, std::numeric_limits<double>::infinity(), false,
                  std::move(expected));
}

NumberRange NonNegative(std::string expected) {
  return Interval(0.0, true, std::numeric_limits<double>::infinity(), false,
                  std::move(expected));
}

NumberRange NonNegativeOrInfinity(std::string expected) {
  return Interval(0.0, true, std::numeric_limits<double>::infinity(), true,
                  std::move(expected));
}

NumberRange OpenUnitInterval(std::string expected) {
  return Interval(0.0, false, 1.0, false, std::move(expected));
}

NumberRange AtLeast(int min_value, std::string expected) {
  if (expected.empty()) expected = fmt::format("an integer >= {}", min_value);
  return Interval(min_value, true, std::numeric_limits<double>::infinity(), false,
                  std::move(expected));
}

NumberRange Interval(double lower, bool lower_closed, double upper, bool upper_closed,
                     std::string expected) {
  return NumberRange{lower, lower_closed, upper, upper_closed, std::move(expected)};
}

void Require(double value, const NumberRange& range, std::string_view where) {
  if (range.Contains(value)) return;
  throw InputError(fmt::format("{}: expected {}, got {}", where, range.expected, value));
}

std::string JoinKeyPath(std::string_view where, std::string_view key) {
  if (where.empty()) return std::string(key);
  if (where.ends_with(": ")) return fmt::format("{}{}", where, key);
  return fmt::format("{}.{}", where, key);
}

}  // namespace dexplan
