// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string_view>

namespace dexplan {

/// Outcome of a planning query, in the manner of OMPL's PlannerStatus.
enum class PlannerStatus {
  kSolved,        ///< a plan from start to goal was found (each step passed the planner's checks)
  kTimeout,       ///< the time limit ran out before start and goal were connected
  kInvalidStart,  ///< the start configuration fails a validity check
  kInvalidGoal,   ///< the goal configuration fails a validity check
  kGraphLimit,    ///< the graph reached its node cap before start and goal were connected
  kInterrupted,   ///< stopped by the caller (e.g. SIGINT)
  /// the plan found failed the final ValidatePlan() re-check (DmpPlannerOptions::
  /// validate_plan); the message names the first failure and no plan is returned
  kInvalidPlan,
  kFailure,       ///< any other failure; the result message says why
};

/// Stable lower-case name written in plans and benchmark results (`solved`, `timeout`, ...).
std::string_view ToString(PlannerStatus status);

}  // namespace dexplan
