// SPDX-License-Identifier: BSD-3-Clause
// Runs the dexplan command line in-process for the CLI tests.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "apps/cli.h"

namespace dexplan::cli::test {

/// Exit code and everything printed by one run.
struct CliResult {
  int code = -1;
  std::string out;
  std::string err;
};

inline CliResult RunCli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CliResult result;
  result.code = Run(args, out, err);
  result.out = out.str();
  result.err = err.str();
  return result;
}

}  // namespace dexplan::cli::test
