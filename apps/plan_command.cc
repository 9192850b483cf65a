// SPDX-License-Identifier: BSD-3-Clause
// `dexplan plan PROBLEM.yaml`: plans a problem with the DMP planner and writes the plan.
#include <cmath>
#include <csignal>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "apps/cli.h"
#include "apps/commands.h"
#include "apps/signals.h"
#include "core/errors.h"
#include "core/problem.h"
#include "planning/planner.h"
#include "planning/plan.h"
#include "viewer/plan_viewer.h"
#include "planning/planner_options_io.h"

namespace dexplan::cli {
namespace {

struct PlanArgs {
  std::string problem;
  std::uint64_t seed = 1;
  double time_limit = 60.0;
  double optimise_time = 0.0;
  int optimise_rounds = std::numeric_limits<int>::max();
  std::string out;
  std::string html;
  std::string planner = "dmp";
  std::string options;
  std::optional<int> threads;
  bool quiet = false;
  bool no_timings = false;
  bool print_options = false;
};

}  // namespace

void AddPlanCommand(CLI::App* app, std::ostream& out, std::ostream& err) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app->add_subcommand(
      "plan", "Plan a problem with the DMP planner (seed paper, Algorithm 1) and write the plan.");
  // Required unless --print-options (checked in the callback).
  cmd->add_option("problem", args->problem, "Problem YAML file (docs/problem-format.md)");
  cmd->add_option("--seed", args->seed, "Seed of every random choice (same seed, same plan)")
      ->check(CLI::Validator(
          [](const std::string& text) {
            // Digits only, at most 2^64 - 1 (CLI11 would wrap "-1" and clamp overflows).
            const bool digits = !text.empty() &&
                                text.find_first_not_of("0123456789") == std::string::npos &&
                                (text.size() < 20 ||
                                 (text.size() == 20 && text <= "18446744073709551615"));
            return digits ? std::string()
                          : fmt::format("expected an integer in [0, 2^64), got '{}'", text);
          },
          "UINT64"))
      ->capture_default_str();
  cmd->add_option("--time-limit", args->time_limit, "Wall-clock limit in seconds")
      ->capture_default_str();
  cmd->add_option("--optimise-time", args->optimise_time,
                  "Seconds to go on improving the plan after the first (anytime; 0: off)")
      ->capture_default_str();
  cmd->add_option("--optimise-rounds", args->optimise_rounds,
                  "At most this many rounds of improvement (a count that does not depend on "
                  "the clock: with a long --optimise-time the plan is reproducible)");
  cmd->add_option("--out", args->out, "Write the plan as JSON here (docs/plan-format.md)");
  cmd->add_option("--planner", args->planner,
                  "dmp (the seed paper's method) or classic (its PRM baseline, transfer + "
                  "regrasp local planner)")
      ->check(CLI::IsMember(PlannerNames()))
      ->capture_default_str();
  cmd->add_option("--options", args->options,
                  "Planner options YAML (DmpPlannerOptions fields, docs/bench-format.md); "
                  "absent keys keep their defaults");
  cmd->add_option("--threads", args->threads,
                  "Threads that draw the samples, 1 to 64 (overrides the options' `threads`, "
                  "default 1); the plan is the same for any number");
  cmd->add_option("--html", args->html,
                  "Also write the plan viewer here: one self-contained HTML page (docs/viewer.md)");
  cmd->add_flag("--print-options", args->print_options,
                "Print every planner option as YAML, with its default (or its value in "
                "--options), and exit; the output is a valid --options file");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->add_flag("--no-timings", args->no_timings,
                "Leave the wall-clock times out of --out (then the same problem, options and "
                "seed give a byte-identical file; docs/plan-format.md)");
  cmd->callback([args, &out, &err] {
    if (args->problem.empty() && !args->print_options) throw CLI::RequiredError("problem");
    if (!(args->time_limit > 0.0) || !std::isfinite(args->time_limit)) {
      throw InputError(fmt::format("--time-limit: expected a positive number of seconds, got {}",
                                   args->time_limit));
    }
    if (!(args->optimise_time >= 0.0) || !std::isfinite(args->optimise_time)) {
      throw InputError(fmt::format(
          "--optimise-time: expected a number of seconds >= 0, got {}", args->optimise_time));
    }
    if (args->optimise_rounds < 0) {
      throw InputError(fmt::format("--optimise-rounds: expected a count >= 0, got {}",
                                   args->optimise_rounds));
    }
    DmpPlannerOptions options =
        args->options.empty() ? DmpPlannerOptions{} : LoadDmpPlannerOptions(args->options);
    if (args->threads) {
      if (*args->threads < 1 || *args->threads > 64) {
        throw InputError(
            fmt::format("--threads: expected an integer in [1, 64], got {}", *args->threads));
      }
      options.threads = *args->threads;
    }
    if (args->print_options) {
      out << WriteDmpPlannerOptions(options);
      return;
    }
    const Problem problem = LoadProblem(args->problem);
    Termination termination;
    termination.time_limit = args->time_limit;
    termination.optimise_time = args->optimise_time;
    termination.max_optimise_rounds = args->optimise_rounds;
    // SIGINT/SIGTERM stop the query: status interrupted, exit code 1, nothing written to
    // --out (docs/errors.md, "Limits and signals"). A second signal kills the process.
    InstallStopHandlers();
    termination.stop = &StopRequested();
    if (!args->quiet) {
      termination.progress = [&err](const PlannerProgress& p) {
        err << fmt::format("[{:6.1f} s] nodes {}, edges {}, components {}\n", p.elapsed,
                           p.nodes, p.edges, p.components);
      };
    }
    const PlanResult result =
        MakePlanner(args->planner, problem, options, args->seed)->Solve(termination);
    out << result.BriefReport();
    if (!result.solved()) {
      std::string why(ToString(result.status));
      if (result.status == PlannerStatus::kInterrupted && StopSignal() != 0) {
        why += StopSignal() == SIGINT ? " by SIGINT" : " by SIGTERM";
      }
      throw CommandFailure(fmt::format("no plan: {}{}", why,
                                       args->out.empty()
                                           ? ""
                                           : fmt::format("; {} not written", args->out)));
    }
    const Plan& plan = *result.plan;
    if (!args->out.empty()) {
      PlanJsonOptions json_options;
      json_options.timings = !args->no_timings;
      SavePlan(plan, problem.hand, args->out, json_options);
      out << fmt::format("written     {}\n", args->out);
    }
    if (!args->html.empty()) {
      WritePlanHtml(problem, plan, ViewerOptions{}, args->html);
      out << fmt::format("written     {}\n", args->html);
    }
  });
}

}  // namespace dexplan::cli
