// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dexplan::cli {

/// Exit codes of the dexplan tool (documented in the README).
inline constexpr int kExitSuccess = 0;
/// A run that could not do its job for a reason other than bad input (e.g. no plan found).
inline constexpr int kExitFailure = 1;
/// Bad input: a file, a key or an argument; a one-line message on stderr says which.
inline constexpr int kExitBadInput = 2;
/// An unexpected internal error (a bug): please report it.
inline constexpr int kExitInternalError = 3;

/// Thrown by a subcommand that ran on good input but could not do its job (no plan found, a
/// plan that fails validation); Run() prints its message and returns kExitFailure. The
/// message may span several lines (e.g. a validation report).
class CommandFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs the dexplan command line with `args` (without the program name), writing results to
/// `out` and messages to `err`. Returns the exit code. Never throws.
int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace dexplan::cli
