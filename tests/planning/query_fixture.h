// SPDX-License-Identifier: BSD-3-Clause
// The pieces a planning query is made of (checker, surface paths, local planner, motion
// sequencer), built for one seed problem, for the unit tests of the planner's units.
#pragma once

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "core/problem.h"
#include "planning/configuration.h"
#include "planning/local_paths.h"
#include "planning/motion_sequences.h"
#include "planning/validity.h"
#include "solvers/surface_path.h"
#include "tests/test_utils.h"

namespace dexplan::test {

/// A seed problem with its query machinery and its valid start configuration.
struct QueryFixture {
  explicit QueryFixture(const std::string& problem_name, std::uint64_t seed = 1)
      : problem(SeedProblem(problem_name)),
        checker(problem.hand, problem.object, ValidityOptions{}),
        paths(problem.object),
        local(&checker, &paths, LocalPlannerOptions{}),
        sequencer(&local, seed, [this] { return time_up; }) {
    start = MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
    const ValidityReport report = checker.Check(&start);
    EXPECT_TRUE(report.valid()) << report.Describe(problem.hand);
  }

  /// `c` with finger `finger`'s contact moved to the surface point in direction `u_O` (object
  /// frame) from the object's reference point (radial ray cast; the seed objects are
  /// star-shaped).
  ManipulationConfiguration WithContact(ManipulationConfiguration c, int finger,
                                        const Eigen::Vector3d& u_O) const {
    const std::optional<SurfacePoint> hit = problem.object.RadialRayCast(u_O.normalized());
    EXPECT_TRUE(hit.has_value());
    c.contacts[finger] = *hit;
    return c;
  }

  /// The direction of finger `finger`'s start contact from the object's reference point,
  /// turned by `angle` rad about the object's z axis.
  Eigen::Vector3d TurnedDirection(int finger, double angle) const {
    const Eigen::Vector3d d = start.contacts[finger]->p_OS - problem.object.reference_point();
    return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) * d;
  }

  /// The problem with its goal moved to configuration `c` (pose and contacts).
  Problem EndingAt(const ManipulationConfiguration& c) const {
    Problem p = problem;
    p.X_WO_goal = c.X_WO;
    p.goal_grasp.contacts.clear();
    for (int f = 0; f < c.num_fingers(); ++f) {
      if (c.contacts[f]) p.goal_grasp.contacts.push_back({f, *c.contacts[f]});
    }
    return p;
  }

  Problem problem;
  ValidityChecker checker;
  SurfacePathFactory paths;
  LocalPlanner local;
  bool time_up = false;  ///< what the sequencer's time_up predicate returns
  MotionSequencer sequencer;
  ManipulationConfiguration start;
};

/// `X` translated by `d` (world frame).
inline Eigen::Isometry3d Translated(Eigen::Isometry3d X, const Eigen::Vector3d& d) {
  X.translation() += d;
  return X;
}

}  // namespace dexplan::test
