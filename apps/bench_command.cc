// SPDX-License-Identifier: BSD-3-Clause
// `dexplan bench BENCH.yaml --out DIR` and `dexplan bench merge DIR... --out DIR`: batch
// benchmarks from YAML (docs/bench-format.md).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/cli.h"
#include "apps/commands.h"
#include "apps/signals.h"
#include "bench/bench_config.h"
#include "bench/bench_report.h"
#include "bench/bench_runner.h"
#include "bench/run_record.h"
#include "core/errors.h"
#include "core/problem.h"

namespace dexplan::cli {
namespace {

namespace fs = std::filesystem;

struct BenchArgs {
  std::string config;
  std::string out;
  int runs = 0;
  std::vector<std::string> only;
  int jobs = 1;
  std::optional<double> optimise_time;  ///< overrides every experiment's optimise_time
  std::optional<int> threads;           ///< overrides every experiment's options.threads
  std::string shard;
  bool resume = false;
  std::vector<std::string> merge_dirs;
  std::string merge_out;
};

std::string Clock(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

// Writes the sorted runs.csv and the reports of `records` into `dir`.
void Finish(const fs::path& dir, std::vector<RunRecord> records, std::ostream& out,
            std::ostream& err) {
  SortRecords(&records);
  WriteRunsCsv(dir / "runs.csv", records);
  for (const std::string& warning : WriteReports(dir, records)) {
    err << "dexplan bench: warning: " << warning << "\n";
  }
  int solved = 0, validated = 0, invalid = 0;
  for (const RunRecord& r : records) {
    solved += r.solved() ? 1 : 0;
    validated += r.valid.empty() ? 0 : 1;
    invalid += r.invalid() ? 1 : 0;
  }
  out << fmt::format(
      "{} runs ({} solved; {} plans re-checked, {} invalid) in {}: runs.csv, summary.md, "
      "ompl/*.log, plots/\n",
      records.size(), solved, validated, invalid, dir.string());
  if (invalid > 0) {
    err << fmt::format("dexplan bench: warning: {} solved plans failed validation (runs.csv "
                       "column 'valid', the failure in 'message')\n",
                       invalid);
  }
}

void Merge(const BenchArgs& args, std::ostream& out, std::ostream& err) {
  if (args.merge_dirs.empty()) throw InputError("bench merge: expected at least one DIR");
  std::vector<RunRecord> all;
  std::map<std::pair<std::string, int>, std::string> seen;
  for (const std::string& dir : args.merge_dirs) {
    for (RunRecord& r : ReadRunsCsv(fs::path(dir) / "runs.csv")) {
      const auto [it, fresh] = seen.emplace(std::make_pair(r.experiment, r.run), dir);
      if (!fresh) {
        throw InputError(fmt::format("bench merge: run {} of experiment '{}' is in both {} and {}",
                                     r.run, r.experiment, it->second, dir));
      }
      all.push_back(std::move(r));
    }
  }
  fs::create_directories(args.merge_out);
  Finish(args.merge_out, std::move(all), out, err);
}

void RunBench(const BenchArgs& args, std::ostream& out, std::ostream& err) {
  if (args.config.empty()) throw InputError("bench: expected a BENCH.yaml file (or 'merge')");
  if (args.out.empty()) throw InputError("bench: --out DIR is required");
  if (args.jobs < 1) throw InputError(fmt::format("--jobs: expected >= 1, got {}", args.jobs));
  if (args.runs < 0) throw InputError(fmt::format("--runs: expected >= 1, got {}", args.runs));
  if (args.optimise_time && !(*args.optimise_time >= 0.0 && std::isfinite(*args.optimise_time))) {
    throw InputError(fmt::format(
        "--optimise-time: expected a finite number of seconds >= 0, got {}", *args.optimise_time));
  }
  if (args.threads && (*args.threads < 1 || *args.threads > 64)) {
    throw InputError(
        fmt::format("--threads: expected an integer in [1, 64], got {}", *args.threads));
  }
  const BenchConfig config = LoadBenchConfig(args.config);
  std::vector<BenchExperiment> experiments = SelectExperiments(config.experiments, args.only);
  if (args.optimise_time) {
    for (BenchExperiment& e : experiments) e.optimise_time = *args.optimise_time;
  }
  if (args.threads) {
    for (BenchExperiment& e : experiments) e.options.threads = *args.threads;
  }
  std::vector<RunSpec> runs = MakeBenchRuns(experiments, args.runs);
  if (!args.shard.empty()) {
    std::smatch m;
    if (!std::regex_match(args.shard, m, std::regex(R"((\d+)/(\d+))"))) {
      throw InputError(fmt::format("--shard: expected K/N (e.g. 2/8), got '{}'", args.shard));
    }
    runs = SelectShard(runs, std::stoi(m[1]), std::stoi(m[2]));
  }

  const fs::path dir = args.out;
  const fs::path csv = dir / "runs.csv";
  fs::create_directories(dir);
  std::vector<RunRecord> records;
  if (fs::exists(csv)) {
    records = ReadRunsCsv(csv);
    if (!records.empty() && !args.resume) {
      throw InputError(fmt::format("{}: holds {} runs already; pass --resume to continue that "
                                   "batch, or choose another --out",
                                   csv.string(), records.size()));
    }
    // In this version's columns (a runs.csv from before the `valid` column reads with it
    // empty), so the rows appended below match the header.
    WriteRunsCsv(csv, records);
  } else {
    WriteRunsCsv(csv, {});
  }
  std::map<std::pair<std::string, int>, std::uint64_t> done;
  for (const RunRecord& r : records) done[{r.experiment, r.run}] = r.seed;

  std::map<std::string, const BenchExperiment*> by_name;
  for (const BenchExperiment& e : experiments) by_name[e.name] = &e;
  std::map<fs::path, std::unique_ptr<Problem>> problems;
  std::vector<BenchTask> tasks;
  for (const RunSpec& spec : runs) {
    const auto it = done.find({spec.experiment, spec.run});
    if (it != done.end()) {
      if (it->second != spec.seed) {
        throw InputError(fmt::format(
            "{}: run {} of '{}' has seed {}, but this benchmark gives it seed {}: the file "
            "is from another benchmark or base seed; choose another --out",
            csv.string(), spec.run, spec.experiment, it->second, spec.seed));
      }
      continue;
    }
    const BenchExperiment* e = by_name.at(spec.experiment);
    auto& problem = problems[e->problem_file];
    if (!problem) problem = std::make_unique<Problem>(LoadProblem(e->problem_file));
    tasks.push_back({spec, e, problem.get()});
  }
  const int total = static_cast<int>(tasks.size());
  err << fmt::format("dexplan bench: {} runs to do ({} already in {}), {} at a time\n", total,
                     runs.size() - static_cast<std::size_t>(total), csv.string(), args.jobs);

  InstallStopHandlers();
  const bool tty = &err == &std::cerr && ::isatty(STDERR_FILENO) == 1;
  RunsCsvAppender appender(csv);
  const auto start = std::chrono::steady_clock::now();
  int finished = 0, failed = 0;
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto eta = [&] {
    return finished == 0 ? std::string("?")
                         : Clock(elapsed() / finished * (total - finished));
  };
  auto bar = [&](int running) {
    constexpr int kWidth = 28;
    const int filled = total == 0 ? kWidth : kWidth * finished / total;
    err << fmt::format("\r[{}{}] {}/{} runs, {} failed, {} running, elapsed {}, ETA {}  ",
                       std::string(filled, '#'), std::string(kWidth - filled, '-'), finished,
                       total, failed, running, Clock(elapsed()), eta())
        << std::flush;
  };
  BatchOptions options;
  options.jobs = args.jobs;
  options.stop = &StopRequested();
  options.on_record = [&](const RunRecord& r) {
    appender.Append(r);
    records.push_back(r);
    ++finished;
    if (!r.solved() || r.invalid()) ++failed;
    const std::string line = fmt::format(
        "[{}/{}] {} run {}: {}{} in {:.2f} s{}{}", finished, total, r.experiment, r.run,
        r.status, r.solved() && r.invalid() ? " but INVALID" : "", r.time_s,
        r.stats ? fmt::format(", {} nodes", r.stats->nodes) : "",
        r.message.empty() || (r.solved() && !r.invalid()) ? "" : " (" + r.message + ")");
    if (tty) {
      if (!r.solved() || r.invalid()) err << "\r\033[K" << line << "\n";
    } else {
      err << fmt::format("{} | {} failed, elapsed {}, ETA {}\n", line, failed, Clock(elapsed()),
                         eta())
          << std::flush;
    }
  };
  if (tty) options.on_tick = bar;
  const BatchOutcome outcome = RunBatch(tasks, options);
  if (tty) err << "\n";
  Finish(dir, records, out, err);
  if (outcome.stopped) {
    throw CommandFailure(fmt::format(
        "interrupted: {} of {} runs done and kept in {}; {} stopped runs are not recorded; "
        "continue with --resume",
        finished, total, csv.string(), outcome.interrupted));
  }
}

}  // namespace

void AddBenchCommand(CLI::App* app, std::ostream& out, std::ostream& err) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app->add_subcommand(
      "bench", "Run a benchmark from YAML (problems x planners x parameter sets), each run in "
               "its own process; write runs.csv, summary.md, OMPL logs and plots.");
  cmd->add_option("config", args->config, "Benchmark YAML file (docs/bench-format.md)");
  cmd->add_option("--out", args->out, "Output directory");
  cmd->add_option("--runs", args->runs, "Runs per experiment instead of the file's");
  cmd->add_option("--only", args->only,
                  "Only the experiments whose name matches (shell glob, repeatable), e.g. "
                  "'sphere.*'");
  cmd->add_option("--jobs", args->jobs, "Runs at once")->capture_default_str();
  cmd->add_option("--optimise-time", args->optimise_time,
                  "Seconds (>= 0) every run goes on improving its first plan, instead of each "
                  "experiment's optimise_time (0: return the first plan)");
  cmd->add_option("--threads", args->threads,
                  "Threads per run, 1 to 64, instead of each experiment's planner option "
                  "`threads` (the plans do not change; --jobs runs of this many threads each)");
  cmd->add_option("--shard", args->shard, "Only the K-th of N slices of the run list: K/N");
  cmd->add_flag("--resume", args->resume, "Skip the runs already in DIR/runs.csv");
  CLI::App* merge = cmd->add_subcommand(
      "merge", "Combine the outputs of shards into the files one batch would have written.");
  merge->add_option("dirs", args->merge_dirs, "Shard output directories")->required();
  merge->add_option("--out", args->merge_out, "Output directory")->required();
  cmd->callback([args, merge, &out, &err] {
    if (merge->parsed()) {
      Merge(*args, out, err);
    } else {
      RunBench(*args, out, err);
    }
  });
}

}  // namespace dexplan::cli
