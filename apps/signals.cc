// SPDX-License-Identifier: BSD-3-Clause
#include "apps/signals.h"

#include <csignal>

namespace dexplan::cli {
namespace {

// Lock-free atomics are async-signal-safe to store into (static_assert below).
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void HandleStopSignal(int signal_number) {
  if (g_stop.load()) {
    // Second signal: give the user the default behaviour (terminate) back.
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
    return;
  }
  g_signal.store(signal_number);
  g_stop.store(true);
}

}  // namespace

const std::atomic<bool>& StopRequested() { return g_stop; }

int StopSignal() { return g_signal.load(); }

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = HandleStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking wait returns EINTR and sees the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void ResetStopRequest() {
  g_stop.store(false);
  g_signal.store(0);
}

}  // namespace dexplan::cli
