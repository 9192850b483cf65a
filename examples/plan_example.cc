// SPDX-License-Identifier: BSD-3-Clause
// Plans a problem with the DMP planner, re-checks the plan with the independent validator and
// writes it as JSON: the planner's C++ API end to end (README, "C++ API").
// Usage: plan_example PROBLEM.yaml [SEED] [PLAN.json]
// Exit code 0 when a plan was found and passed validation, 1 when not, 2 on bad input.
#include <charconv>
#include <cstdint>
#include <iostream>
#include <string>
#include <system_error>

#include "core/errors.h"
#include "core/problem.h"
#include "planning/dmp_planner.h"
#include "planning/plan.h"
#include "planning/plan_validator.h"
#include "planning/planner_status.h"

namespace {

// The seed argument as a whole unsigned number; anything else is bad input, not seed 0.
std::uint64_t ParseSeed(const std::string& text) {
  std::uint64_t seed = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, seed);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw dexplan::InputError("SEED: expected a non-negative whole number, got '" + text + "'");
  }
  return seed;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::cerr << "usage: plan_example PROBLEM.yaml [SEED] [PLAN.json]\n";
    return 2;
  }
  try {
    // The problem: hand, object, start and goal. Throws InputError on a bad file.
    const dexplan::Problem problem = dexplan::LoadProblem(argv[1]);
    const std::uint64_t seed = argc > 2 ? ParseSeed(argv[2]) : 1;

    // The planner keeps a reference to the problem, which must outlive it. Every random
    // choice follows from the seed: the same seed gives the same plan.
    dexplan::DmpPlanner planner(problem, dexplan::DmpPlannerOptions{}, seed);

    // When to stop and how to report progress. Termination holds a std::function, so it is
    // filled field by field rather than with designated initializers (which would leave the
    // other members to -Wmissing-field-initializers).
    dexplan::Termination termination;
    termination.time_limit = 30.0;  // s
    termination.progress = [](const dexplan::PlannerProgress& p) {
      std::cerr << "[" << p.elapsed << " s] nodes " << p.nodes << ", components "
                << p.components << "\n";
    };

    // Not finding a plan is an outcome, not an error: it comes back as a status.
    const dexplan::PlanResult result = planner.Solve(termination);
    std::cout << "status    " << dexplan::ToString(result.status);
    if (!result.message.empty()) std::cout << " (" << result.message << ")";
    std::cout << "\n";
    if (result.status != dexplan::PlannerStatus::kSolved) return 1;
    std::cout << "plan      " << result.plan->steps.size() << " steps, "
              << result.plan->num_regrasps() << " regrasps\n";

    // Re-check the plan independently of the planner (own force-closure and collision
    // tests, denser sampling); every failure is reported, not only the first.
    const dexplan::PlanValidationReport report = dexplan::ValidatePlan(problem, *result.plan);
    std::cout << "validated " << (report.passed ? "passed" : "FAILED") << " ("
              << report.samples << " configurations checked)\n";
    if (!report.passed) std::cerr << report.DescribeFailures();

    // The plan as JSON (docs/plan-format.md); `dexplan validate` reads it back.
    if (argc > 3) {
      dexplan::SavePlan(*result.plan, problem.hand, argv[3]);
      std::cout << "written   " << argv[3] << "\n";
    }
    return report.passed ? 0 : 1;
  } catch (const dexplan::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
