// SPDX-License-Identifier: BSD-3-Clause
#include "planning/finger_motion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <fmt/format.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "core/errors.h"
#include "core/option_table.h"
#include "core/random.h"

namespace dexplan {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// OMPL draws its randomness from RNG objects seeded from one process-wide sequence. To make
// each motion depend only on its own seed, the sampler, the planner and the simplifier get
// local seeds derived from it (their RNG members are protected, hence these subclasses).
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRrtConnect : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

std::uint_fast32_t Seed32(std::uint64_t seed, std::uint64_t stream) {
  // OMPL's local seeds are 32-bit; 0 would mean "pick one", so avoid it.
  const auto s = static_cast<std::uint_fast32_t>(DeriveSeed(seed, stream) & 0xffffffffu);
  return s == 0 ? 1 : s;
}

bool FreeAt(const HandModel& hand, int finger, const Eigen::Ref<const Eigen::VectorXd>& q,
            CollisionWorld* world, FingerData* data) {
  UpdateFingerKinematics(hand, finger, q, data);
  world->SetFinger(finger, *data, /*grasping=*/false);
  return !world->CheckFinger(finger).in_collision;
}

}  // namespace

const OptionTable<FingerMotionOptions>& FingerMotionOptionsTable() {
  using O = FingerMotionOptions;
  static const OptionTable<O> table =
      OptionTable<O>()
          .Integer("max_iterations", &O::max_iterations,
                   AtLeast(1, "a positive number of iterations"))
          .Number("resolution", &O::resolution, Positive("a positive angle (rad)"))
          .Choice("simplification", &O::simplification,
                  {{"none", O::Simplification::kNone},
                   {"shortcut", O::Simplification::kShortcut},
                   {"full", O::Simplification::kFull}});
  return table;
}

void FingerMotionOptions::Validate(const std::string& where) const {
  FingerMotionOptionsTable().Validate(*this, where);
}

bool FingerSegmentIsFree(const HandModel& hand, int finger, const FingerJointVector& q_a,
                         const FingerJointVector& q_b, double resolution, CollisionWorld* world,
                         std::int64_t* checks) {
  DEXPLAN_DEMAND(resolution > 0.0);
  const double span = (q_b - q_a).cwiseAbs().maxCoeff();
  const int steps = std::max(1, static_cast<int>(std::ceil(span / resolution)));
  FingerData data;
  FingerJointVector q(q_a.size());
  for (int i = 0; i <= steps; ++i) {
    q = q_a + (q_b - q_a) * (static_cast<double>(i) / steps);
    if (checks != nullptr) ++*checks;
    if (!FreeAt(hand, finger, q, world, &data)) return false;
  }
  return true;
}

FingerMotionResult PlanFingerMotion(const HandModel& hand, int finger,
                                    const FingerJointVector& q_start,
                                    const FingerJointVector& q_goal, CollisionWorld* world,
                                    std::uint64_t seed, const FingerMotionOptions& options,
                                    const std::function<bool()>& stop,
                                    const std::vector<FingerJointVector>& vias) {
  DEXPLAN_DEMAND(finger >= 0 && finger < hand.num_fingers());
  const int n = hand.num_joints(finger);
  DEXPLAN_DEMAND(q_start.size() == n && q_goal.size() == n);
  const auto t0 = std::chrono::steady_clock::now();
  FingerMotionResult result;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);

  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  const FingerJointVector lower = hand.LowerLimits(finger), upper = hand.UpperLimits(finger);
  for (int k = 0; k < n; ++k) {
    bounds.setLow(k, lower[k]);
    bounds.setHigh(k, upper[k]);
    // A joint without range would make OMPL reject the bounds; give it a sliver.
    if (bounds.high[k] <= bounds.low[k]) bounds.high[k] = bounds.low[k] + 1e-9;
  }
  space->setBounds(bounds);
  const std::uint_fast32_t sampler_seed = Seed32(seed, 0);
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, sampler_seed);
  });
  // OMPL's discrete motion validator checks segments at a fraction of the space's extent;
  // choose it so that no step exceeds `resolution` in any joint.
  const double extent = space->getMaximumExtent();
  space->setLongestValidSegmentFraction(std::min(1.0, options.resolution / extent));

  auto si = std::make_shared<ob::SpaceInformation>(space);
  FingerData data;
  std::int64_t* checks = &result.collision_checks;
  si->setStateValidityChecker([&](const ob::State* state) {
    const double* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    ++*checks;
    return FreeAt(hand, finger, Eigen::Map<const Eigen::VectorXd>(values, n), world, &data);
  });
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  for (int k = 0; k < n; ++k) {
    start[k] = q_start[k];
    goal[k] = q_goal[k];
  }
  if (!si->isValid(start.get())) {
    result.message = "the start configuration of the finger motion is in collision";
  } else if (!si->isValid(goal.get())) {
    result.message = "the goal configuration of the finger motion is in collision";
  } else if (si->checkMotion(start.get(), goal.get())) {
    result.solved = true;  // the straight segment is free: no planning needed
    result.path = {q_start, q_goal};
  }
  for (const FingerJointVector& q_via : vias) {
    if (result.solved || !result.message.empty()) break;
    DEXPLAN_DEMAND(q_via.size() == n);
    if ((q_via.array() < lower.array()).any() || (q_via.array() > upper.array()).any()) continue;
    ob::ScopedState<ob::RealVectorStateSpace> via(space);
    for (int k = 0; k < n; ++k) via[k] = q_via[k];
    if (si->isValid(via.get()) && si->checkMotion(start.get(), via.get()) &&
        si->checkMotion(via.get(), goal.get())) {
      result.solved = true;
      result.path = {q_start, q_via, q_goal};
    }
  }
  if (!result.solved && result.message.empty()) {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal);
    auto planner = std::make_shared<SeededRrtConnect>(si, Seed32(seed, 1));
    planner->setProblemDefinition(pdef);
    planner->setup();
    // An iteration cap, not a clock: RRT-Connect evaluates the condition once per iteration,
    // so the result does not depend on the machine's speed (or on a sanitizer's slowdown).
    int iterations = 0;
    const ob::PlannerStatus status = planner->solve(ob::PlannerTerminationCondition(
        [&iterations, &options, &stop] {
          return ++iterations > options.max_iterations || (stop && stop());
        }));
    if (status == ob::PlannerStatus::EXACT_SOLUTION) {
      auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
      if (options.simplification != FingerMotionOptions::Simplification::kNone) {
        SeededSimplifier simplifier(si, Seed32(seed, 2));
        if (options.simplification == FingerMotionOptions::Simplification::kFull) {
          simplifier.simplifyMax(path);
        } else {
          simplifier.reduceVertices(path);
          simplifier.shortcutPath(path);
        }
      }
      result.solved = true;
      for (std::size_t i = 0; i < path.getStateCount(); ++i) {
        const double* values =
            path.getState(i)->as<ob::RealVectorStateSpace::StateType>()->values;
        result.path.push_back(Eigen::Map<const Eigen::VectorXd>(values, n));
      }
      // Exact endpoints (the simplifier keeps them, but copy bit-for-bit).
      result.path.front() = q_start;
      result.path.back() = q_goal;
    } else {
      result.message = fmt::format("RRT-Connect found no path in {} iterations", options.max_iterations);
    }
  }
  result.planning_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace dexplan
