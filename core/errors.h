// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <stdexcept>
#include <string>

namespace dexplan {

/// Bad user input: a config file, a mesh, a plan file or an argument that cannot be used.
///
/// The message is one line that names the file, the line (when known) and the key, and says
/// what was expected, e.g.
/// `configs/problems/x.yaml:12: start.grasp.index: expected a list of 3 finite numbers`.
/// The command-line tool prints it and exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace internal {
[[noreturn]] void DemandFailed(const char* condition, const char* file, int line);
}  // namespace internal

}  // namespace dexplan

/// Always-on internal invariant: aborts with file:line when `condition` is false. For bugs,
/// never for bad input (throw InputError for that).
#define DEXPLAN_DEMAND(condition)                                         \
  do {                                                                    \
    if (!(condition)) {                                                   \
      ::dexplan::internal::DemandFailed(#condition, __FILE__, __LINE__);  \
    }                                                                     \
  } while (false)
