// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "core/random.h"
#include "planning/manipulation_graph.h"
#include "planning/motion_sequences.h"
#include "planning/plan.h"

namespace dexplan {

/// Options of Smooth() (the seed paper's last step, shortcutting).
struct SmoothingOptions {
  /// Windows of the plan tried; the attempt count, not the clock, decides the result (same
  /// seed, same plan).
  int attempts = 40;
  /// A window has at most this many consecutive steps (>= 2).
  int window = 5;
  /// Wall-clock budget (s, >= 0); infinity leaves the result to `attempts` alone, so a plan
  /// does not depend on the machine's speed.
  double time = std::numeric_limits<double>::infinity();
  /// NodeMetric::length_scale, for the object path length (m per rad).
  double length_scale = NodeMetric{}.length_scale;
};

/// Merges consecutive regrasps of one finger into one relocation (from the first one's
/// `from` to the second one's `to`) where that regrasp is feasible.
/// @param[in,out] steps a valid plan's steps; stays valid.
/// @return the number of merges.
int MinimiseRegrasps(MotionSequencer* sequencer, std::vector<PlanStep>* steps);

/// Removes relocations that are not needed: a regrasp of finger f followed later by another
/// regrasp of f is dropped when the steps in between, re-planned with f still on its old
/// contact, and the later regrasp (now from the old contact) all remain valid and end where
/// the next step starts (joints within 1e-7 rad; they are then stitched to it exactly).
/// @param[in,out] steps a valid plan's steps; stays valid.
/// @return the number of regrasps removed.
int RemoveRedundantRegrasps(MotionSequencer* sequencer, std::vector<PlanStep>* steps);

/// Whole-stretch shortcuts by the classic local planner: a stretch of steps [i, j) whose
/// regrasps outnumber the fingers whose contacts differ between its ends is replaced by one
/// transfer from its first configuration to its last pose and the relocations of those
/// fingers (MotionSequencer::TransferRegrasp, transfer first, or the relocations first
/// when the transfer with the stretch's last contacts is valid), when that sequence is
/// valid and ends in the stretch's last configuration. A path through the roadmap that turns
/// the object past the goal and back, or relocates one finger again and again, has such
/// stretches; Smooth()'s windows of a few steps cannot skip them. Stretches are tried by
/// the regrasps they would save (most first), then by the object motion between their ends
/// (least first); after each replacement the candidates are formed again from the new plan,
/// and no pair of end configurations is tried twice.
/// @param max_attempts the number of stretches tried at most (the count, not the clock,
///   bounds it, so the same seed gives the same plan); 0 changes nothing.
/// @param length_scale NodeMetric::length_scale, to rank the object motion.
/// @param[in,out] steps a valid plan's steps; stays valid.
/// @return the number of stretches replaced.
/// @throws InputError if `max_attempts` < 0.
int BridgeStretches(MotionSequencer* sequencer, int max_attempts, double length_scale,
                    std::vector<PlanStep>* steps);

/// Shortcutting: a random window of steps with at least two transfers is replaced by its
/// relocations (same fingers, same new contacts, same order) at the window's first pose
/// followed by one straight transfer to its last pose, or by that transfer first and the
/// relocations at the last pose, when every re-planned motion is valid, the window ends in
/// the same configuration and the object path gets shorter. Finger paths inside regrasps
/// are shortened by OMPL's simplifier as they are planned.
/// @param rng draws the windows and orders.
/// @param now seconds on a monotonic clock, for `options.time`.
/// @param[in,out] steps a valid plan's steps; stays valid.
/// @return the number of windows replaced.
/// @throws InputError if `options.window` < 2 or `options.attempts` < 0.
int Smooth(MotionSequencer* sequencer, RandomGenerator* rng, const SmoothingOptions& options,
           const std::function<double()>& now, std::vector<PlanStep>* steps);

}  // namespace dexplan
