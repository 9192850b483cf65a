// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string_view>

namespace dexplan {

/// Outcome of a numerical solve (IK, projection, LP). Infeasible is an outcome, not an
/// exception.
enum class SolverStatus {
  kSuccess,           ///< converged to the requested tolerance
  kInfeasible,        ///< no solution exists (e.g. target out of reach); result is the closest
  kMaxIterations,     ///< stopped at the iteration limit before converging
  kNumericalFailure,  ///< the solver broke down (singular system, NaN)
};

/// Stable lower-case name of a status, as written in result files (`success`, ...).
std::string_view ToString(SolverStatus status);

}  // namespace dexplan
