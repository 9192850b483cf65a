// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/hand_model.h"
#include "planning/collision.h"

namespace dexplan {

template <typename Options>
class OptionTable;

/// Options of a free finger's joint-space motion (the middle part of a regrasp).
struct FingerMotionOptions {
  /// Iteration cap of RRT-Connect, >= 1 (an iteration count, not a clock, so that plans do
  /// not depend on the machine's speed). The default is well above what solved motions on
  /// the seed tasks need and bounds the cost of a motion that fails (docs/BENCHMARKS.md).
  int max_iterations = 2000;
  /// Joint-space collision-check resolution (rad): no two checked states along a motion are
  /// farther apart than this in the max-norm sense; > 0. The default, 2 degrees, moves a
  /// 9 cm finger's tip by at most about 3 mm between checks.
  double resolution = 2.0 * 3.14159265358979323846 / 180.0;
  /// How the RRT-Connect path is shortened (OMPL's PathSimplifier, seeded, so the result
  /// does not depend on the machine's speed):
  enum class Simplification {
    kNone,
    /// reduceVertices then shortcutPath, one call each with OMPL's default step counts.
    kShortcut,
    /// simplifyMax: vertex reduction, shortcutting and B-spline smoothing until nothing
    /// improves: slightly smoother finger paths at several times the cost of RRT-Connect
    /// itself.
    kFull,
  };
  Simplification simplification = Simplification::kShortcut;

  /// @throws InputError naming `where` if a field is out of range.
  void Validate(const std::string& where) const;
};

/// The fields of FingerMotionOptions: YAML keys and accepted values (core/option_table.h).
const OptionTable<FingerMotionOptions>& FingerMotionOptionsTable();

/// A joint path of one finger and what finding it cost.
struct FingerMotionResult {
  bool solved = false;
  /// Waypoints from start to goal (inclusive) when solved; consecutive waypoints are joined
  /// by straight joint-space segments that are collision-free at `resolution`.
  std::vector<FingerJointVector> path;
  std::int64_t collision_checks = 0;  ///< single-configuration checks
  double planning_time = 0.0;         ///< s
  std::string message;                ///< why it failed, when it failed
};

/// Plans a collision-free joint-space motion of finger `finger` from `q_start` to `q_goal`
/// with OMPL's RRT-Connect (Kuffner & LaValle 2000) under an iteration cap, then shortens it
/// with OMPL's PathSimplifier. The finger moves alone: `world` must hold the object pose and
/// the other fingers; the moving finger is checked as free (its tip included) against the
/// object, the palm and the other fingers (CollisionWorld::CheckFinger). Random choices are
/// fixed by `seed`: the same inputs and seed give the same path.
/// Before RRT-Connect, the straight segment is tried, then each of `vias` in order as a
/// two-segment path start -> via -> goal (a caller's guess of a detour; vias outside the
/// joint limits are skipped); the first that is free is the path, unsimplified.
/// @param stop (optional) polled once per RRT-Connect iteration; returning true ends the
/// search early (a caller's deadline) and the motion fails.
/// @pre q_start and q_goal have the finger's joint count and lie within its limits.
FingerMotionResult PlanFingerMotion(const HandModel& hand, int finger,
                                    const FingerJointVector& q_start,
                                    const FingerJointVector& q_goal, CollisionWorld* world,
                                    std::uint64_t seed, const FingerMotionOptions& options,
                                    const std::function<bool()>& stop = {},
                                    const std::vector<FingerJointVector>& vias = {});

/// True if the straight joint-space segment from q_a to q_b is collision-free for the free
/// finger `finger`, checked at `resolution` (rad, max-norm), both ends included.
/// `checks` (optional) is incremented by the number of configurations checked.
bool FingerSegmentIsFree(const HandModel& hand, int finger, const FingerJointVector& q_a,
                         const FingerJointVector& q_b, double resolution, CollisionWorld* world,
                         std::int64_t* checks = nullptr);

}  // namespace dexplan
