// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner_status.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace dexplan {
namespace {

TEST(PlannerStatusTest, NamesAreDistinctAndStable) {
  EXPECT_EQ(ToString(PlannerStatus::kSolved), "solved");
  EXPECT_EQ(ToString(PlannerStatus::kTimeout), "timeout");
  EXPECT_EQ(ToString(PlannerStatus::kInvalidStart), "invalid_start");
  EXPECT_EQ(ToString(PlannerStatus::kInvalidGoal), "invalid_goal");
  EXPECT_EQ(ToString(PlannerStatus::kInvalidPlan), "invalid_plan");
  std::set<std::string> names;
  for (PlannerStatus s : {PlannerStatus::kSolved, PlannerStatus::kTimeout,
                          PlannerStatus::kInvalidStart, PlannerStatus::kInvalidGoal,
                          PlannerStatus::kGraphLimit, PlannerStatus::kInterrupted,
                          PlannerStatus::kFailure, PlannerStatus::kInvalidPlan}) {
    names.insert(std::string(ToString(s)));
  }
  EXPECT_EQ(names.size(), 8u);
}

}  // namespace
}  // namespace dexplan
