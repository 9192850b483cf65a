// SPDX-License-Identifier: BSD-3-Clause
#include "bench/bench_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <new>
#include <string>

#include <fmt/format.h>

#include "bench/io_internal.h"
#include "core/errors.h"
#include "planning/planner.h"

namespace dexplan {
namespace {

using Clock = std::chrono::steady_clock;

// AddressSanitizer reserves terabytes of address space for its shadow memory at start-up and
// maps more as the process runs, so under any RLIMIT_AS a run's process dies at once
// ("ERROR: Failed to mmap"). A sanitizer build therefore runs without memory limits.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSpaceLimits = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSpaceLimits = false;
#else
constexpr bool kAddressSpaceLimits = true;
#endif
#else
constexpr bool kAddressSpaceLimits = true;
#endif

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return "unknown";
  return name;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// The fields every record of a task has, whatever happened to the run.
RunRecord BaseRecord(const BenchTask& task) {
  const BenchExperiment& e = *task.experiment;
  RunRecord r;
  r.experiment = e.name;
  r.problem = e.problem;
  r.planner = e.planner;
  r.params = e.params;
  r.run = task.spec.run;
  r.seed = task.spec.seed;
  r.time_limit_s = e.time_limit;
  r.optimise_time_s = e.optimise_time;
  r.memory_limit_mb = e.memory_limit;
  r.host = HostName();
  r.start_time = UtcNow();
  return r;
}

// Reads what is available (non-blocking fd); false at end of file or error.
bool ReadAvailable(int fd, std::string* buffer) {
  char chunk[4096];
  while (true) {
    const ssize_t n = ::read(fd, chunk, sizeof(chunk));
    if (n > 0) {
      buffer->append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
    return false;
  }
}

// The body of a run's process. Never returns.
[[noreturn]] void RunChild(const BenchTask& task, int fd, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(120);
  // The batch process handles SIGINT (a terminal's Ctrl-C reaches the whole process group)
  // and kills its runs itself.
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_DFL);
  const double limit_mb = task.experiment->memory_limit;
  if (limit_mb > 0.0 && kAddressSpaceLimits) {
    const auto bytes = static_cast<rlim_t>(limit_mb * 1024.0 * 1024.0);
    const struct rlimit limit = {bytes, bytes};
    ::setrlimit(RLIMIT_AS, &limit);
  }
  int code = 0;
  std::string line;
  try {
    line = ToJsonLine(ExecuteRun(task));
  } catch (const std::bad_alloc&) {
    RunRecord r = BaseRecord(task);
    r.status = "crash";
    r.message = fmt::format("out of memory (memory limit {} MiB)", limit_mb);
    line = ToJsonLine(r);
    code = 1;
  } catch (const std::exception& e) {
    RunRecord r = BaseRecord(task);
    r.status = "crash";
    r.message = e.what();
    line = ToJsonLine(r);
    code = 1;
  }
  internal::WriteFully(fd, line);  // nothing to do on failure: the batch records a crash
  ::close(fd);
  ::_exit(code);
}

struct RunningRun {
  std::size_t task = 0;
  pid_t pid = -1;
  int fd = -1;
  std::string output;
  Clock::time_point start;
  Clock::time_point deadline;
  std::string start_time;
  bool killed_at_deadline = false;
};

RunRecord RecordOfExitedRun(const BenchTask& task, const RunningRun& run, int wait_status,
                            const struct rusage& usage) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - run.start).count();
  RunRecord r;
  bool have_record = false;
  const std::size_t newline = run.output.find('\n');
  if (newline != std::string::npos) {
    try {
      r = FromJsonLine(run.output.substr(0, newline));
      have_record = true;
    } catch (const InputError&) {
      have_record = false;
    }
  }
  if (!have_record) {
    r = BaseRecord(task);
    r.start_time = run.start_time;
    r.time_s = elapsed;
    if (run.killed_at_deadline) {
      r.status = "timeout";
      r.message = fmt::format("killed after {:.1f} s (time limit {} s + grace {} s)", elapsed,
                              task.experiment->time_limit, task.experiment->kill_grace);
    } else if (WIFSIGNALED(wait_status)) {
      r.status = "crash";
      r.message = fmt::format("killed by signal {} ({})", WTERMSIG(wait_status),
                              ::strsignal(WTERMSIG(wait_status)));
    } else {
      r.status = "crash";
      r.message = fmt::format("exit code {} without a result record",
                              WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1);
    }
  }
  r.max_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  return r;
}

}  // namespace

bool MemoryLimitsEnforced() { return kAddressSpaceLimits; }

RunRecord ExecuteRun(const BenchTask& task) {
  const BenchExperiment& e = *task.experiment;
  RunRecord r = BaseRecord(task);
  Termination termination;
  termination.time_limit = e.time_limit;
  termination.optimise_time = e.optimise_time;
  // The experiment's `validate` key decides the planner's final ValidatePlan() re-check
  // (DmpPlannerOptions::validate_plan): a plan that fails it ends as invalid_plan.
  DmpPlannerOptions options = e.options;
  options.validate_plan = e.validate;
  const PlanResult result =
      MakePlanner(e.planner, *task.problem, options, task.spec.seed)->Solve(termination);
  r.status = std::string(ToString(result.status));
  r.message = result.message;
  r.time_s = result.stats.time_total;
  r.stats = result.stats;
  if (e.validate && result.solved()) r.valid = "true";
  if (result.status == PlannerStatus::kInvalidPlan) r.valid = "false";

  return r;
}

BatchOutcome RunBatch(const std::vector<BenchTask>& tasks, const BatchOptions& options) {
  if (options.jobs < 1) {
    throw InputError(fmt::format("--jobs: expected >= 1, got {}", options.jobs));
  }
  BatchOutcome outcome;
  std::vector<RunningRun> running;
  std::size_t next = 0;
  const pid_t self = ::getpid();
  Clock::time_point last_tick = Clock::now();

  auto launch = [&](std::size_t index) {
    const BenchTask& task = tasks[index];
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
    }
    RunningRun run;
    run.task = index;
    run.start_time = UtcNow();
    run.start = Clock::now();
    run.deadline = run.start + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(task.experiment->time_limit +
                                                                 task.experiment->kill_grace));
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
    }
    if (pid == 0) {
      ::close(fds[0]);
      RunChild(task, fds[1], self);
    }
    ::close(fds[1]);
    ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
    run.pid = pid;
    run.fd = fds[0];
    running.push_back(std::move(run));
  };

  while (true) {
    if (options.stop != nullptr && options.stop->load()) {
      for (RunningRun& run : running) ::kill(run.pid, SIGKILL);
      for (RunningRun& run : running) {
        int status = 0;
        while (::waitpid(run.pid, &status, 0) < 0 && errno == EINTR) {
        }
        ::close(run.fd);
      }
      outcome.interrupted = static_cast<int>(running.size());
      outcome.stopped = true;
      return outcome;
    }
    while (static_cast<int>(running.size()) < options.jobs && next < tasks.size()) {
      launch(next++);
    }
    if (running.empty()) break;

    std::vector<pollfd> fds;
    for (const RunningRun& run : running) fds.push_back({run.fd, POLLIN, 0});
    const int timeout_ms = static_cast<int>(std::clamp(options.tick, 0.01, 0.2) * 1000.0);
    ::poll(fds.data(), fds.size(), timeout_ms);  // EINTR: the loop checks the stop flag
    for (RunningRun& run : running) ReadAvailable(run.fd, &run.output);

    bool finished_any = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      struct rusage usage {};
      const pid_t done = ::wait4(it->pid, &status, WNOHANG, &usage);
      if (done == it->pid) {
        ReadAvailable(it->fd, &it->output);
        ::close(it->fd);
        const RunRecord record = RecordOfExitedRun(tasks[it->task], *it, status, usage);
        ++outcome.finished;
        it = running.erase(it);
        finished_any = true;
        if (options.on_record) options.on_record(record);
        continue;
      }
      if (!it->killed_at_deadline && Clock::now() > it->deadline) {
        ::kill(it->pid, SIGKILL);
        it->killed_at_deadline = true;
      }
      ++it;
    }
    const Clock::time_point now = Clock::now();
    if (options.on_tick &&
        (finished_any || std::chrono::duration<double>(now - last_tick).count() >= options.tick)) {
      last_tick = now;
      options.on_tick(static_cast<int>(running.size()));
    }
  }
  if (options.on_tick) options.on_tick(0);
  return outcome;
}

}  // namespace dexplan
