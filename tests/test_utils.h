// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the test files: the seed models and problems, degrees, random joints,
// error messages, meshes.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/hand_loader.h"
#include "core/hand_model.h"
#include "core/object_model.h"
#include "core/problem.h"
#include "core/random.h"
#include "planning/planner.h"

namespace dexplan::test {

/// The factor on the time limits and the time slack of the tests: the environment variable
/// DEXPLAN_TEST_TIME_SCALE (a number >= 1; default 1). scripts/sanitize.sh sets it, because
/// the planner runs several times slower under AddressSanitizer + UndefinedBehaviorSanitizer
/// and a query that solves in 1 s in Release can miss a 15 s limit there. It scales the
/// limits of queries a test expects to solve and the slack of time bounds (never a limit a
/// test expects to end in timeout), so a sanitizer build checks the same facts
/// (docs/errors.md, "Sanitizers"). Any other value aborts the test binary with a message.
inline double TimeScale() {
  static const double scale = [] {
    const char* text = std::getenv("DEXPLAN_TEST_TIME_SCALE");
    if (text == nullptr || *text == '\0') return 1.0;
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (*end != '\0' || !std::isfinite(value) || value < 1.0) {
      std::fprintf(stderr, "DEXPLAN_TEST_TIME_SCALE: expected a number >= 1, got '%s'\n", text);
      std::abort();
    }
    return value;
  }();
  return scale;
}

/// One degree in radians: `30 * kDeg` is 30 degrees.
inline constexpr double kDeg = std::numbers::pi / 180.0;

/// `seconds` times TimeScale().
inline double Scaled(double seconds) { return seconds * TimeScale(); }

/// The seed hand, configs/hands/four_finger_hand.yaml.
inline HandModel FourFingerHand() {
  return LoadHandFile(DEXPLAN_SOURCE_DIR "/configs/hands/four_finger_hand.yaml");
}

/// The file of a problem of configs/problems by name: the seed tasks `sphere_reorientation`,
/// `box_reorientation`, `pencil_inverting`, or `five_finger_sphere`.
inline std::string SeedProblemFile(const std::string& name) {
  return std::string(DEXPLAN_SOURCE_DIR "/configs/problems/") + name + ".yaml";
}

/// A termination for a query the test expects to solve: a time limit of `seconds` times
/// TimeScale().
inline Termination ScaledLimit(double seconds) {
  Termination termination;
  termination.time_limit = Scaled(seconds);
  return termination;
}

/// The problem of SeedProblemFile(name), loaded.
inline Problem SeedProblem(const std::string& name) { return LoadProblem(SeedProblemFile(name)); }

/// Joints of `finger` drawn uniformly inside its limits.
inline FingerJointVector RandomInLimits(const HandModel& hand, int finger,
                                        RandomGenerator* rng) {
  const FingerJointVector lower = hand.LowerLimits(finger);
  const FingerJointVector upper = hand.UpperLimits(finger);
  FingerJointVector q(lower.size());
  for (int k = 0; k < q.size(); ++k) q[k] = rng->Uniform(lower[k], upper[k]);
  return q;
}

/// A one-finger hand whose finger is seed finger `base_finger` with its distal link split in
/// two by an extra flexion joint: 4 joints, redundant for a fingertip position target.
inline HandModel RedundantHand(int base_finger) {
  const HandModel seed = FourFingerHand();
  FingerModel finger = seed.finger(base_finger);
  finger.name = "redundant";
  finger.joints[2].name = "middle";
  finger.joints[2].lower = 0.0;
  finger.joints[2].upper = 90.0 * kDeg;
  JointModel distal = finger.joints[2];
  distal.name = "distal";
  distal.X_PJ = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.025));
  finger.joints.push_back(distal);
  finger.capsules.clear();
  finger.p_LT = Eigen::Vector3d(0.0, 0.0, 0.02);
  return HandModel("redundant_hand", seed.X_WH(), seed.palm(), {finger}, "test");
}

/// The smallest value of `f` on [lo, hi], by ternary search: exact (to rounding) for a
/// function that decreases, then increases on the interval.
template <typename Function>
double MinimumOfUnimodal(const Function& f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double m1 = lo + (hi - lo) / 3.0;
    const double m2 = hi - (hi - lo) / 3.0;
    if (f(m1) < f(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return f(0.5 * (lo + hi));
}

/// The message of the InputError `fn` throws, or a test failure and "".
inline std::string InputErrorMessage(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

}  // namespace dexplan::test
