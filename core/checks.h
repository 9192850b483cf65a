// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <limits>
#include <string>
#include <string_view>

namespace dexplan {

/// A set of accepted values of a number (an option, an argument), with the words an error
/// message uses for it (`a finite number > 0`). An interval of the extended reals whose ends
/// are open or closed; NaN is never accepted, an infinity only when the interval is closed
/// at it. Integer options use the same ranges (their values convert exactly).
struct NumberRange {
  double lower = -std::numeric_limits<double>::infinity();
  bool lower_closed = false;
  double upper = std::numeric_limits<double>::infinity();
  bool upper_closed = false;
  /// What an error message says was expected, e.g. `an integer >= 1`.
  std::string expected;

  /// True if `value` lies in the range (false for NaN).
  bool Contains(double value) const;
  /// True if +infinity or -infinity lies in the range.
  bool AcceptsInfinity() const;
};

/// (0, inf): a finite number > 0.
NumberRange Positive(std::string expected = "a finite number > 0");
/// [0, inf): a finite number >= 0.
NumberRange NonNegative(std::string expected = "a finite number >= 0");
/// [0, inf]: a number >= 0 or infinity.
NumberRange NonNegativeOrInfinity(std::string expected);
/// (0, 1).
NumberRange OpenUnitInterval(std::string expected = "a finite number in (0, 1)");
/// [min_value, inf) for integers; the message says `an integer >= MIN` unless given.
NumberRange AtLeast(int min_value, std::string expected = "");
/// Any interval; `expected` names it.
NumberRange Interval(double lower, bool lower_closed, double upper, bool upper_closed,
                     std::string expected);

/// Throws InputError `WHERE: expected EXPECTED, got VALUE` unless range.Contains(value).
/// `where` names the value, e.g. `planner.validity.ik.max_iterations`.
void Require(double value, const NumberRange& range, std::string_view where);

/// `where` extended by `key`: `where.key`, or `where` + `key` when `where` is empty or ends
/// with ": " (a `FILE: ` prefix).
std::string JoinKeyPath(std::string_view where, std::string_view key);

}  // namespace dexplan
