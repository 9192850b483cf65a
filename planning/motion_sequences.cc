// SPDX-License-Identifier: BSD-3-Clause
#include "planning/motion_sequences.h"

#include <limits>

#include "core/random.h"

namespace dexplan {

PlanStep TransferStep(const LocalPathResult& transfer) {
  PlanStep step;
  step.type = PlanStep::Type::kTransfer;
  step.contacts = transfer.configurations.front().contacts;
  for (const ManipulationConfiguration& c : transfer.configurations) {
    step.waypoints.push_back(WaypointOf(c));
  }
  return step;
}

PlanStep RegraspStep(const ManipulationConfiguration& before, const RegraspResult& r) {
  PlanStep step;
  step.type = PlanStep::Type::kRegrasp;
  step.contacts = before.contacts;
  step.contacts[r.finger].reset();
  step.finger = r.finger;
  step.from = *before.contacts[r.finger];
  step.to = *r.end.contacts[r.finger];
  PlanWaypoint w = WaypointOf(before);
  for (const FingerJointVector& q : r.joint_path) {
    w.q[r.finger] = q;
    step.waypoints.push_back(w);
  }
  return step;
}

MotionSequencer::MotionSequencer(LocalPlanner* local, std::uint64_t seed,
                                 std::function<bool()> time_up)
    : local_(local), seed_(seed), time_up_(std::move(time_up)) {}

LocalPathResult MotionSequencer::CheckTransfer(const ManipulationConfiguration& a,
                                               const Eigen::Isometry3d& X_WO_end) {
  return local_->CheckTransfer(a, X_WO_end);
}

RegraspResult MotionSequencer::PlanRegrasp(const ManipulationConfiguration& a, int finger,
                                           const SurfacePoint& new_contact) {
  return local_->PlanRegrasp(a, finger, new_contact, DeriveSeed(seed_, ++regrasp_counter_));
}

bool MotionSequencer::Releasable(const ManipulationConfiguration& c, int finger) {
  return local_->checker().CheckForceClosure(c, finger).valid();
}

bool MotionSequencer::Relocate(ManipulationConfiguration* current,
                               const ManipulationConfiguration& target, int first,
                               int max_moves, std::vector<PlanStep>* steps, int* moves,
                               const std::function<bool(const ManipulationConfiguration&, int)>& skip) {
  std::vector<int> pending;
  for (int f = 0; f < current->num_fingers(); ++f) {
    if (!current->contacts[f] || !target.contacts[f]) continue;
    if (SameContact(*current->contacts[f], *target.contacts[f])) continue;
    if (f == first) {
      pending.insert(pending.begin(), f);
    } else {
      pending.push_back(f);
    }
  }
  int moved_count = 0;
  while (!pending.empty() && moved_count < max_moves) {
    bool moved = false;
    for (std::size_t k = 0; k < pending.size() && !moved; ++k) {
      if (TimeUp()) break;
      const int f = pending[k];
      if (skip && skip(*current, f)) continue;
      const RegraspResult r = PlanRegrasp(*current, f, *target.contacts[f]);
      if (!r.valid) continue;
      steps->push_back(RegraspStep(*current, r));
      *current = r.end;
      pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(k));
      moved = true;
    }
    if (!moved) break;
    ++moved_count;
  }
  if (moves != nullptr) *moves = moved_count;
  return pending.empty();
}

MotionSequence MotionSequencer::TransferRegrasp(const ManipulationConfiguration& a,
                                                const ManipulationConfiguration& b,
                                                bool transfer_first) {
  MotionSequence out;
  out.end = a;
  ManipulationConfiguration& current = out.end;
  auto transfer = [&]() {
    const LocalPathResult t = CheckTransfer(current, b.X_WO);
    if (!t.valid) return false;
    out.steps.push_back(TransferStep(t));
    current = t.configurations.back();
    return true;
  };
  if (transfer_first && !transfer()) return out;
  if (!Relocate(&current, b, -1, std::numeric_limits<int>::max(), &out.steps)) return out;
  if (!transfer_first && !transfer()) return out;
  out.complete = true;
  return out;
}

MotionSequence MotionSequencer::TransferRegraspEitherOrder(const ManipulationConfiguration& a,
                                                           const ManipulationConfiguration& b) {
  MotionSequence first = TransferRegrasp(a, b, true);
  if (first.complete || TimeUp()) return first;
  MotionSequence second = TransferRegrasp(a, b, false);
  if (second.complete || second.steps.size() > first.steps.size()) return second;
  return first;
}

}  // namespace dexplan
