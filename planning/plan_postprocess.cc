// SPDX-License-Identifier: BSD-3-Clause
#include "planning/plan_postprocess.h"

#include <algorithm>
#include <limits>
#include <set>
#include <tuple>

#include "core/errors.h"
#include "core/se3.h"

namespace dexplan {

namespace {

// Replaces steps [first, last) of *steps by `with`.
void ReplaceSteps(std::size_t first, std::size_t last, const std::vector<PlanStep>& with,
                  std::vector<PlanStep>* steps) {
  const auto begin = steps->begin() + static_cast<std::ptrdiff_t>(first);
  steps->insert(steps->erase(begin, begin + static_cast<std::ptrdiff_t>(last - first)),
                with.begin(), with.end());
}

// Re-plans steps [first, last) from `current` with their own targets (a transfer's end
// pose, a regrasp's finger and new contact); appends to *out. False if one fails.
bool Replay(MotionSequencer* sequencer, const std::vector<PlanStep>& steps, std::size_t first,
            std::size_t last, ManipulationConfiguration current, std::vector<PlanStep>* out) {
  for (std::size_t i = first; i < last; ++i) {
    if (sequencer->TimeUp()) return false;
    const PlanStep& step = steps[i];
    if (step.type == PlanStep::Type::kTransfer) {
      const LocalPathResult t = sequencer->CheckTransfer(current, step.waypoints.back().X_WO);
      if (!t.valid) return false;
      out->push_back(TransferStep(t));
      current = t.configurations.back();
    } else {
      const RegraspResult r = sequencer->PlanRegrasp(current, step.finger, step.to);
      if (!r.valid) return false;
      out->push_back(RegraspStep(current, r));
      current = r.end;
    }
  }
  return true;
}

// Makes re-planned steps end exactly where the next step of the plan starts, if they end at
// its pose (and contacts) with joints within 1e-7 rad; false otherwise. The joints differ
// because IK of the same contacts ran from other warm starts (near ill-conditioned
// configurations by more than the validator's continuity tolerance). A last transfer takes
// the next step's joints; a last regrasp takes them for its finger only (the others hold
// still during it, within 1e-7 rad of the next step's).
bool StitchTo(const PlanWaypoint& next, std::vector<PlanStep>* replayed) {
  PlanStep& last = replayed->back();
  PlanWaypoint& end = last.waypoints.back();
  if (!end.X_WO.isApprox(next.X_WO, 1e-12) || !SameJoints(end, next, 1e-7)) return false;
  if (last.type == PlanStep::Type::kTransfer) {
    end.q = next.q;
  } else {
    end.q[last.finger] = next.q[last.finger];
  }
  return true;
}

// The configurations between the steps: before step k for k < size, after the last one.
std::vector<ManipulationConfiguration> Boundaries(const std::vector<PlanStep>& steps) {
  std::vector<ManipulationConfiguration> out;
  out.reserve(steps.size() + 1);
  for (const PlanStep& step : steps) out.push_back(StartOf(step));
  if (!steps.empty()) out.push_back(EndOf(steps.back()));
  return out;
}

// What identifies a boundary configuration for BridgeStretches' tried pairs: its pose and
// its contacts, exactly (an unchanged step keeps them bit for bit).
std::vector<double> BoundaryKey(const ManipulationConfiguration& c) {
  std::vector<double> key(c.X_WO.matrix().data(), c.X_WO.matrix().data() + 12);
  for (const std::optional<SurfacePoint>& contact : c.contacts) {
    if (contact) key.insert(key.end(), contact->p_OS.data(), contact->p_OS.data() + 3);
  }
  return key;
}

// Replaces steps [i, j) by `bridge`'s if it is complete, holds the contacts of `target` (the
// configuration before step j, or after the last step for j = size) and, for j < size, ends
// where step j starts (StitchTo). False, and nothing changes, otherwise.
bool ReplaceStretch(MotionSequence* bridge, const ManipulationConfiguration& target,
                    std::size_t i, std::size_t j, std::vector<PlanStep>* steps) {
  if (!bridge->complete || bridge->steps.empty()) return false;
  if (!SameContacts(bridge->end, target)) return false;
  if (j < steps->size() && !StitchTo((*steps)[j].waypoints.front(), &bridge->steps)) {
    return false;
  }
  ReplaceSteps(i, j, bridge->steps, steps);
  return true;
}

// One transfer from `a` to b's pose and the relocations to b's contacts, in the first order
// that completes: the transfer first, then the relocations first. The second order needs the
// transfer with b's contacts from a's pose, the same path as b's transfer to a's pose run
// backwards, which is checked before the relocations (they are the costly part). Without
// object motion, the relocations alone (a transfer would have length 0).
MotionSequence Bridge(MotionSequencer* sequencer, const ManipulationConfiguration& a,
                      const ManipulationConfiguration& b) {
  if (a.X_WO.isApprox(b.X_WO, 1e-12)) {
    MotionSequence relocations;
    relocations.end = a;
    relocations.complete = sequencer->Relocate(&relocations.end, b, -1,
                                               std::numeric_limits<int>::max(),
                                               &relocations.steps);
    return relocations;
  }
  MotionSequence transfer_first = sequencer->TransferRegrasp(a, b, true);
  if (transfer_first.complete || sequencer->TimeUp() ||
      !sequencer->CheckTransfer(b, a.X_WO).valid) {
    return transfer_first;
  }
  return sequencer->TransferRegrasp(a, b, false);
}

}  // namespace

int BridgeStretches(MotionSequencer* sequencer, int max_attempts, double length_scale,
                    std::vector<PlanStep>* steps) {
  if (max_attempts < 0) throw InputError("BridgeStretches: max_attempts: expected >= 0");
  std::set<std::pair<std::vector<double>, std::vector<double>>> tried;
  int attempts = 0;
  int bridged = 0;
  while (attempts < max_attempts && !sequencer->TimeUp()) {
    const std::vector<ManipulationConfiguration> ends = Boundaries(*steps);
    const std::size_t n = steps->size();
    // regrasps_before[k]: the regrasps of steps [0, k).
    std::vector<int> regrasps_before(n + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      regrasps_before[k + 1] =
          regrasps_before[k] + ((*steps)[k].type == PlanStep::Type::kRegrasp ? 1 : 0);
    }
    // (saved regrasps, object motion, i, j) of every stretch that would save one or more.
    std::vector<std::tuple<int, double, std::size_t, std::size_t>> candidates;
    for (std::size_t i = 0; i + 2 <= n; ++i) {
      for (std::size_t j = i + 2; j <= n; ++j) {
        const int saved = regrasps_before[j] - regrasps_before[i] -
                          RegraspLowerBound(ends[i], ends[j]);
        if (saved < 1) continue;
        candidates.emplace_back(-saved, PoseDistance(ends[i].X_WO, ends[j].X_WO, length_scale),
                                i, j);
      }
    }
    std::sort(candidates.begin(), candidates.end());
    bool replaced = false;
    for (const auto& [minus_saved, motion, i, j] : candidates) {
      if (attempts >= max_attempts || sequencer->TimeUp()) break;
      if (!tried.emplace(BoundaryKey(ends[i]), BoundaryKey(ends[j])).second) continue;
      ++attempts;
      MotionSequence bridge = Bridge(sequencer, ends[i], ends[j]);
      if (ReplaceStretch(&bridge, ends[j], i, j, steps)) {
        ++bridged;
        replaced = true;
        break;
      }
    }
    if (!replaced) break;
  }
  return bridged;
}

int MinimiseRegrasps(MotionSequencer* sequencer, std::vector<PlanStep>* steps) {
  int merged = 0;
  for (std::size_t i = 0; i + 1 < steps->size();) {
    PlanStep& a = (*steps)[i];
    const PlanStep& b = (*steps)[i + 1];
    if (a.type != PlanStep::Type::kRegrasp || b.type != PlanStep::Type::kRegrasp ||
        a.finger != b.finger) {
      ++i;
      continue;
    }
    const ManipulationConfiguration before = StartOf(a);
    const RegraspResult r = sequencer->PlanRegrasp(before, a.finger, b.to);
    if (!r.valid) {
      ++i;
      continue;
    }
    PlanStep replacement = RegraspStep(before, r);
    // End the regrasping finger on the joints the next step starts from (the second
    // regrasp's end). Only that finger: the object and the holding fingers stay exactly
    // where the merged step started, even where b started within the continuity tolerance
    // of a's end rather than on it.
    if (SameContact(replacement.to, b.to)) {
      a = std::move(replacement);
      a.waypoints.back().q[a.finger] = b.waypoints.back().q[a.finger];
      steps->erase(steps->begin() + static_cast<std::ptrdiff_t>(i) + 1);
      ++merged;
    } else {
      ++i;
    }
  }
  return merged;
}

int RemoveRedundantRegrasps(MotionSequencer* sequencer, std::vector<PlanStep>* steps) {
  int removed = 0;
  for (std::size_t k = 0; k < steps->size();) {
    const PlanStep& first = (*steps)[k];
    std::size_t m = k + 1;
    while (m < steps->size() && !((*steps)[m].type == PlanStep::Type::kRegrasp &&
                                  (*steps)[m].finger == first.finger)) {
      ++m;
    }
    if (first.type != PlanStep::Type::kRegrasp || m >= steps->size() || sequencer->TimeUp()) {
      ++k;
      continue;
    }
    std::vector<PlanStep> replayed;
    if (Replay(sequencer, *steps, k + 1, m + 1, StartOf(first), &replayed) &&
        (m + 1 >= steps->size() || StitchTo((*steps)[m + 1].waypoints.front(), &replayed))) {
      ReplaceSteps(k, m + 1, replayed, steps);
      ++removed;
      continue;  // the same position now holds the next step
    }
    ++k;
  }
  return removed;
}

int Smooth(MotionSequencer* sequencer, RandomGenerator* rng, const SmoothingOptions& options,
           const std::function<double()>& now, std::vector<PlanStep>* steps) {
  if (options.window < 2) throw InputError("Smooth: window: expected >= 2");
  if (options.attempts < 0) throw InputError("Smooth: attempts: expected >= 0");
  const double smooth_start = now();
  int accepted = 0;
  for (int attempt = 0; attempt < options.attempts; ++attempt) {
    if (sequencer->TimeUp() || now() - smooth_start >= options.time) break;
    const std::size_t n = steps->size();
    if (n < 2) break;
    const std::size_t i = rng->UniformIndex(n - 1);
    // i < j <= n - 1, windows of at most `window` steps: short windows succeed far more
    // often (their relocations are near each other), and repeated ones add up.
    const std::size_t span =
        std::min<std::size_t>(n - 1 - i, static_cast<std::size_t>(options.window) - 1);
    const std::size_t j = i + 1 + rng->UniformIndex(span);
    int transfers = 0;
    std::vector<PlanStep> plan;  // the window's motions, in the new order
    for (std::size_t k = i; k <= j; ++k) {
      if ((*steps)[k].type == PlanStep::Type::kTransfer) {
        ++transfers;
      } else {
        plan.push_back((*steps)[k]);
      }
    }
    if (transfers < 2) continue;
    PlanStep transfer;  // Replay reads a transfer's target pose from its last waypoint
    transfer.type = PlanStep::Type::kTransfer;
    transfer.waypoints.push_back((*steps)[j].waypoints.back());
    const bool transfer_first = rng->Uniform01() < 0.5;
    plan.insert(transfer_first ? plan.begin() : plan.end(), transfer);
    std::vector<PlanStep> replayed;
    if (!Replay(sequencer, plan, 0, plan.size(), StartOf((*steps)[i]), &replayed)) continue;
    const PlanWaypoint& old_end = (*steps)[j].waypoints.back();
    const PlanWaypoint& new_end = replayed.back().waypoints.back();
    if (!new_end.X_WO.isApprox(old_end.X_WO, 1e-12) || !SameJoints(new_end, old_end, 1e-7)) {
      continue;
    }
    const auto window_begin = steps->begin() + static_cast<std::ptrdiff_t>(i);
    const auto window_end = steps->begin() + static_cast<std::ptrdiff_t>(j) + 1;
    const double old_length = ObjectPathLength({window_begin, window_end}, options.length_scale);
    if (!(ObjectPathLength(replayed, options.length_scale) < old_length - 1e-9)) continue;
    // The next step starts exactly where the window now ends. A last regrasp takes only its
    // finger's joints: the object and the holding fingers stay as they were during it.
    PlanStep& last = replayed.back();
    if (last.type == PlanStep::Type::kTransfer) {
      last.waypoints.back() = old_end;
    } else {
      last.waypoints.back().q[last.finger] = old_end.q[last.finger];
    }
    ReplaceSteps(i, j + 1, replayed, steps);
    ++accepted;
  }
  return accepted;
}

}  // namespace dexplan
