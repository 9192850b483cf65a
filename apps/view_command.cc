// SPDX-License-Identifier: BSD-3-Clause
// `dexplan view PLAN.json --problem PROBLEM.yaml -o plan.html`: writes the plan viewer, one
// self-contained HTML page (viewer/plan_viewer.h, docs/viewer.md).
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli.h"
#include "apps/commands.h"
#include "core/problem.h"
#include "planning/plan.h"
#include "viewer/plan_viewer.h"

namespace dexplan::cli {
namespace {

struct ViewArgs {
  std::string plan;
  std::string problem;
  std::string out;
  ViewerOptions options;
};

}  // namespace

void AddViewCommand(CLI::App* app, std::ostream& out, std::ostream& err) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app->add_subcommand(
      "view",
      "Write a plan as one self-contained HTML page (3D view, playback, step list, eps_L1 "
      "plot) that works offline: open it in a browser.");
  cmd->add_option("plan", args->plan, "Plan JSON file (docs/plan-format.md)")->required();
  cmd->add_option("--problem", args->problem, "Problem YAML file the plan solves")->required();
  cmd->add_option("-o,--out", args->out, "HTML file to write")->required();
  cmd->add_option("--max-frames", args->options.max_frames,
                  "Largest number of display frames (the plan is resampled to at most this)")
      ->capture_default_str();
  cmd->callback([args, &out, &err] {
    args->options.Validate("--max-frames");
    const Problem problem = LoadProblem(args->problem);
    const Plan plan = LoadPlan(args->plan, problem.hand);
    if (!plan.problem.empty() && plan.problem != problem.name) {
      err << fmt::format("dexplan: warning: the plan was made for problem '{}', not '{}'\n",
                         plan.problem, problem.name);
    }
    const PlanScene scene = BuildPlanScene(problem, plan, args->options);
    WritePlanScene(problem, scene, args->out);
    out << fmt::format("written     {} ({} frames, {:.1f} s of play, {} steps)\n", args->out,
                       scene.frames.size(), scene.duration, scene.steps.size());
  });
}

}  // namespace dexplan::cli
