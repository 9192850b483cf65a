// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/solver_status.h"

namespace dexplan {

std::string_view ToString(SolverStatus status) {
  switch (status) {
    case SolverStatus::kSuccess:
      return "success";
    case SolverStatus::kInfeasible:
      return "infeasible";
    case SolverStatus::kMaxIterations:
      return "max_iterations";
    case SolverStatus::kNumericalFailure:
      return "numerical_failure";
  }
  return "unknown";
}

}  // namespace dexplan
