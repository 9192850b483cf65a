// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <ostream>

#include <CLI/CLI.hpp>

namespace dexplan::cli {

/// Registers `dexplan inspect` on `app`; the callback writes to `out`.
void AddInspectCommand(CLI::App* app, std::ostream& out);

/// Registers `dexplan quality` on `app`; results go to `out`, progress and row errors to `err`.
void AddQualityCommand(CLI::App* app, std::ostream& out, std::ostream& err);

/// Registers `dexplan plan` on `app`; the summary goes to `out`, progress lines to `err`.
void AddPlanCommand(CLI::App* app, std::ostream& out, std::ostream& err);

/// Registers `dexplan validate` on `app`.
void AddValidateCommand(CLI::App* app, std::ostream& out, std::ostream& err);

/// Registers `dexplan view` (the plan viewer's HTML page) on `app`.
void AddViewCommand(CLI::App* app, std::ostream& out, std::ostream& err);

/// Registers `dexplan bench` (and `dexplan bench merge`) on `app`; the final summary line goes
/// to `out`, progress to `err`.
void AddBenchCommand(CLI::App* app, std::ostream& out, std::ostream& err);

/// Registers `dexplan generate` (a random soak problem) on `app`; the YAML path goes to `out`,
/// the attempt counts to `err`.
void AddGenerateCommand(CLI::App* app, std::ostream& out, std::ostream& err);

}  // namespace dexplan::cli
