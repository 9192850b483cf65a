// SPDX-License-Identifier: BSD-3-Clause
#include "solvers/solver_status.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace dexplan {
namespace {

TEST(SolverStatusTest, NamesAreDistinctAndStable) {
  EXPECT_EQ(ToString(SolverStatus::kSuccess), "success");
  EXPECT_EQ(ToString(SolverStatus::kInfeasible), "infeasible");
  std::set<std::string> names;
  for (SolverStatus s : {SolverStatus::kSuccess, SolverStatus::kInfeasible,
                         SolverStatus::kMaxIterations, SolverStatus::kNumericalFailure}) {
    names.insert(std::string(ToString(s)));
  }
  EXPECT_EQ(names.size(), 4u);
}

}  // namespace
}  // namespace dexplan
