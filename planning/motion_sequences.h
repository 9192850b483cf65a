// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "planning/configuration.h"
#include "planning/local_paths.h"
#include "planning/plan.h"

namespace dexplan {

/// The plan step of a valid transfer path (its configurations become the waypoints).
/// @pre `transfer.valid` and it has at least one configuration.
PlanStep TransferStep(const LocalPathResult& transfer);

/// The plan step of a valid regrasp of `before`'s finger `r.finger`: the other fingers hold
/// still at `before`'s joints while the finger follows `r.joint_path`.
/// @pre `r.valid`.
PlanStep RegraspStep(const ManipulationConfiguration& before, const RegraspResult& r);

/// Elementary motions from one configuration towards another, as far as they got.
struct MotionSequence {
  bool complete = false;          ///< reached the target configuration
  std::vector<PlanStep> steps;    ///< the motions that succeeded, in order
  ManipulationConfiguration end;  ///< the configuration they reach (valid, in GS_n)
};

/// Chains the local planner's transfers and regrasps into the sequences the planner builds
/// its edges, decompositions and post-processing from (seed paper §II.B and §III).
///
/// It owns the query's regrasp counter: the n-th regrasp planned through it is seeded with
/// DeriveSeed(seed, n), so the same calls in the same order give the same motions. Every
/// caller of one query must share one sequencer. Not thread-safe.
class MotionSequencer {
 public:
  /// `local` must outlive the sequencer. `time_up` is polled between motions; when it
  /// returns true the sequences stop where they are (incomplete).
  MotionSequencer(LocalPlanner* local, std::uint64_t seed, std::function<bool()> time_up);

  /// True once the query's time is up (the `time_up` predicate).
  bool TimeUp() const { return time_up_(); }
  /// The object the motions are planned for.
  const ObjectModel& object() const { return local_->checker().object(); }
  /// The hand the motions are planned for.
  const HandModel& hand() const { return local_->checker().hand(); }

  /// LocalPlanner::CheckTransfer.
  LocalPathResult CheckTransfer(const ManipulationConfiguration& a,
                                const Eigen::Isometry3d& X_WO_end);

  /// True if the grasping contacts of `c` other than finger `finger`'s are force closure:
  /// the condition for that finger to let go (a regrasp's first check).
  bool Releasable(const ManipulationConfiguration& c, int finger);

  /// LocalPlanner::PlanRegrasp with the next regrasp seed.
  RegraspResult PlanRegrasp(const ManipulationConfiguration& a, int finger,
                            const SurfacePoint& new_contact);

  /// Relocates the fingers of `*current` whose contacts differ from `target`'s to
  /// `target`'s contacts while the object stays still, one at a time in the first order that
  /// works: at each turn the first pending finger whose regrasp succeeds moves, `first` (if
  /// pending; -1 for none) tried before the others, which go in ascending order (the others'
  /// contacts, old or new, may be what keeps the grasp force closure). Stops after
  /// `max_moves` relocations or when no pending finger can move. A finger for which `skip`
  /// (if set) returns true, given the configuration before its move and the finger, is not
  /// tried at that turn: its regrasp is not planned.
  /// @param[in,out] current the configuration, updated by every relocation made.
  /// @param[out] steps the regrasps made are appended.
  /// @param[out] moves if not null, the number of relocations made.
  /// @return true if no finger is left pending.
  bool Relocate(ManipulationConfiguration* current, const ManipulationConfiguration& target,
                int first, int max_moves, std::vector<PlanStep>* steps, int* moves = nullptr,
                const std::function<bool(const ManipulationConfiguration&, int)>& skip = {});

  /// Transfer from a's pose to b's with a's contacts, then relocate every finger whose
  /// contact differs to b's (or, with `transfer_first` false, the relocations first, at a's
  /// pose). When a motion fails the sequence stops there, incomplete.
  MotionSequence TransferRegrasp(const ManipulationConfiguration& a,
                                 const ManipulationConfiguration& b, bool transfer_first);

  /// Both orders of TransferRegrasp: the first complete one (transfer first is tried
  /// first), else the longer partial one (the transfer-first one on a tie).
  MotionSequence TransferRegraspEitherOrder(const ManipulationConfiguration& a,
                                            const ManipulationConfiguration& b);

 private:
  LocalPlanner* local_;
  std::uint64_t seed_;
  std::uint64_t regrasp_counter_ = 0;
  std::function<bool()> time_up_;
};

}  // namespace dexplan
