// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <ostream>

#include <CLI/CLI.hpp>

namespace dexplan::cli {

/// Registers `dexplan inspect` on `app`; the callback writes to `out`.
void AddInspectCommand(CLI::App* app, std::ostream& out);

}  // namespace dexplan::cli
