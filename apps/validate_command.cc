// SPDX-License-Identifier: BSD-3-Clause
// `dexplan validate PLAN.json --problem PROBLEM.yaml`: the independent re-check of a plan
// (planning/plan_validator.h, docs/plan-format.md).
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "apps/cli.h"
#include "apps/commands.h"
#include "core/problem.h"
#include "planning/plan.h"
#include "planning/plan_validator.h"

namespace dexplan::cli {

void AddValidateCommand(CLI::App* app, std::ostream& out, std::ostream& err) {
  CLI::App* cmd = app->add_subcommand(
      "validate",
      "Re-check a plan against its problem, independently of the planner: force closure, "
      "joint limits, collisions, contacts, regrasps, continuity, start and goal. Exit 0 if it "
      "passes, 1 if not (the failures are listed), 2 on bad input.");
  auto plan_file = std::make_shared<std::string>();
  auto problem_file = std::make_shared<std::string>();
  cmd->add_option("plan", *plan_file, "Plan JSON file (docs/plan-format.md)")->required();
  cmd->add_option("--problem", *problem_file, "Problem YAML file the plan solves")->required();
  auto threads = std::make_shared<int>(1);
  cmd->add_option("--threads", *threads,
                  "Threads that share the check, 1 to 64 (the result does not depend on it)")
      ->check(CLI::Range(1, 64));
  cmd->callback([plan_file, problem_file, threads, &out, &err] {
    const Problem problem = LoadProblem(*problem_file);
    const Plan plan = LoadPlan(*plan_file, problem.hand);
    if (!plan.problem.empty() && plan.problem != problem.name) {
      err << fmt::format("dexplan: warning: the plan was made for problem '{}', not '{}'\n",
                         plan.problem, problem.name);
    }
    // A goal record that is not the problem's goal: the plan is checked against the problem
    // all the same (its `goal` check decides), so this only warns.
    if (plan.goal) {
      const std::vector<std::string> differences =
          GoalDifferences(*plan.goal, GoalOf(problem), problem.hand);
      if (!differences.empty()) {
        err << fmt::format("dexplan: warning: the plan was made for another goal: {}\n",
                           fmt::join(differences, "; "));
      }
    }
    PlanValidationOptions options;
    options.threads = *threads;
    const PlanValidationReport report = ValidatePlan(problem, plan, options);
    constexpr double kRadToDeg = 180.0 / std::numbers::pi;
    out << fmt::format(
        "plan      {}: {} steps ({} transfers, {} regrasps), {} waypoints; "
        "planner '{}', seed {}\n",
        *plan_file, report.steps, report.transfers, report.regrasps, report.waypoints, plan.planner,
        plan.seed);
    out << fmt::format("problem   {} ({})\n", problem.name, problem.source.string());
    out << fmt::format(
        "checked   {} samples (every waypoint, and between them at most {:g} mm, {:g} deg, "
        "{:g} deg of joint motion apart)\n",
        report.samples, options.translation_step * 1000.0, options.rotation_step * kRadToDeg,
        options.joint_step * kRadToDeg);
    out << fmt::format(
        "          force closure {} times (qhull eps_L1 > {:g}; {} more transfers implied by "
        "the regrasp next to them), joint limits, {} collision pair tests, {} "
        "fingertip-on-contact checks, regrasp motions, continuity, start, goal\n",
        report.fc_tests, options.min_eps_l1, report.fc_implied, report.collision_tests,
        report.contact_checks);
    if (report.passed) {
      out << "result    PASSED\n";
      return;
    }
    out << fmt::format("result    FAILED: {} failures\n", report.failures.size());
    std::string failures = report.DescribeFailures();
    if (!failures.empty() && failures.back() == '\n') failures.pop_back();
    throw CommandFailure(fmt::format("{}: the plan fails validation ({} failures):\n{}", *plan_file,
                                     report.failures.size(), failures));
  });
}

}  // namespace dexplan::cli
