// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner_status.h"

namespace dexplan {

std::string_view ToString(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::kSolved:
      return "solved";
    case PlannerStatus::kTimeout:
      return "timeout";
    case PlannerStatus::kInvalidStart:
      return "invalid_start";
    case PlannerStatus::kInvalidGoal:
      return "invalid_goal";
    case PlannerStatus::kGraphLimit:
      return "graph_limit";
    case PlannerStatus::kInterrupted:
      return "interrupted";
    case PlannerStatus::kInvalidPlan:
      return "invalid_plan";
    case PlannerStatus::kFailure:
      return "failure";
  }
  return "unknown";
}

}  // namespace dexplan
