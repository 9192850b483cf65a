// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <atomic>

namespace dexplan::cli {

/// The flag SIGINT and SIGTERM set once InstallStopHandlers() has run: long commands (`plan`,
/// `bench`) pass it as their termination's stop flag, finish what they are doing, write their
/// results so far, and exit. Never reset by the handlers.
const std::atomic<bool>& StopRequested();

/// Installs async-signal-safe SIGINT and SIGTERM handlers that set StopRequested(). A second
/// signal of either kind, while stopping, restores the default action and re-raises it, so
/// a user can still kill a command that does not stop. Idempotent.
void InstallStopHandlers();

/// The number of the last signal that set the flag (SIGINT or SIGTERM), or 0.
int StopSignal();

/// Clears the flag (tests that run several commands in one process).
void ResetStopRequest();

}  // namespace dexplan::cli
