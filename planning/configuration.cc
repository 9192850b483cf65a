// SPDX-License-Identifier: BSD-3-Clause
#include "planning/configuration.h"

namespace dexplan {

std::vector<int> ManipulationConfiguration::GraspingFingers() const {
  std::vector<int> out;
  for (int f = 0; f < num_fingers(); ++f) {
    if (contacts[f]) out.push_back(f);
  }
  return out;
}

int ManipulationConfiguration::num_grasping() const {
  int n = 0;
  for (const auto& c : contacts) n += c.has_value() ? 1 : 0;
  return n;
}

ManipulationConfiguration MakeConfiguration(const HandModel& hand, const Eigen::Isometry3d& X_WO,
                                            const Grasp& grasp) {
  ManipulationConfiguration config;
  config.X_WO = X_WO;
  config.contacts.resize(hand.num_fingers());
  config.q.resize(hand.num_fingers());
  for (int f = 0; f < hand.num_fingers(); ++f) config.q[f] = hand.MidConfiguration(f);
  for (const Contact& c : grasp.contacts) config.contacts[c.finger] = c.point;
  return config;
}

ManipulationConfiguration MakeStartConfiguration(const Problem& problem) {
  ManipulationConfiguration config =
      MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
  for (std::size_t f = 0; f < problem.start_q.size(); ++f) {
    if (problem.start_q[f]) config.q[f] = *problem.start_q[f];
  }
  return config;
}

ManipulationConfiguration MakeGoalConfiguration(const Problem& problem) {
  return MakeConfiguration(problem.hand, problem.X_WO_goal, problem.goal_grasp);
}

PlanningCounters& PlanningCounters::operator+=(const PlanningCounters& other) {
  ik_solves += other.ik_solves;
  fc_tests += other.fc_tests;
  collision_checks += other.collision_checks;
  return *this;
}

PlanningCounters& PlanningCounters::operator-=(const PlanningCounters& other) {
  ik_solves -= other.ik_solves;
  fc_tests -= other.fc_tests;
  collision_checks -= other.collision_checks;
  return *this;
}

PlanningCounters operator-(PlanningCounters a, const PlanningCounters& b) { return a -= b; }

}  // namespace dexplan
