// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string>
#include <vector>

#include "core/hand_model.h"
#include "core/object_model.h"
#include "planning/configuration.h"
#include "planning/validity.h"

namespace dexplan {

/// Which grasping fingers of a configuration can let go: finger f can if the other grasping
/// contacts are force closure without it, the condition of every regrasp (seed paper §II.B).
struct ReleaseReport {
  /// Grasping contacts of the configuration tested.
  int num_contacts = 0;
  /// The grasping fingers that can let go, ascending.
  std::vector<int> fingers;
  /// d_star[f]: the force-closure LP margin d* of the grasping contacts other than finger
  /// f's, for every finger of the hand; 0 for a free finger.
  std::vector<double> d_star;

  /// True if some finger can let go.
  bool any() const { return !fingers.empty(); }
  /// `east, west can let go (d* without them 0.012, 0.011)`, or, when none can,
  /// `no finger can let go: no 3 of the 4 contacts are force closure`.
  std::string Describe(const HandModel& hand) const;
};

/// Tests, for every grasping finger of `config`, whether the other grasping contacts are
/// force closure, with the force-closure test and contact model of ValidityChecker
/// (`options.contact`, `options.force_closure`, the object's wrench scale). Uses its own
/// workspace: no checker's counters change, and it draws no random numbers.
/// @throws InputError if `options` are invalid.
ReleaseReport CheckReleasable(const ObjectModel& object, const ManipulationConfiguration& config,
                              const ValidityOptions& options);

/// Every check of ValidityChecker::Check on one configuration, each run whatever the others
/// gave, and which fingers can let go: what `dexplan inspect --check` lists.
struct ConfigurationCheckReport {
  /// reach[f]: distance (m) from grasping finger f's fingertip, after IK, to its contact; 0
  /// for a free finger.
  std::vector<double> reach;
  /// Every failing check, in this order: `ik` or `approach` for each grasping finger that
  /// fails it, `limits` for each free finger outside its joint limits, `force_closure`, then
  /// one `collision` per colliding pair (with the joints IK gave, also for fingers it did
  /// not place on their contact).
  std::vector<ValidityReport> failures;
  /// Force-closure LP margin d* of all grasping contacts.
  double d_star = 0.0;
  bool force_closure = false;
  /// Which fingers can let go (CheckReleasable()).
  ReleaseReport release;

  /// True if every check passes and some finger can let go.
  bool passed() const { return failures.empty() && release.any(); }
};

/// Runs every check of `checker` on `config` without stopping at the first failure: IK and
/// approach of every grasping finger (IK warm-started from config->q, solutions written
/// back), limits of every free finger, force closure, every colliding pair, and
/// CheckReleasable(). Leaves the checker's fast path, Check(), as it is.
ConfigurationCheckReport CheckAll(ValidityChecker* checker, ManipulationConfiguration* config);

}  // namespace dexplan
