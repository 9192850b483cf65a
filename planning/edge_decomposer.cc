// SPDX-License-Identifier: BSD-3-Clause
#include "planning/edge_decomposer.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "core/random.h"
#include "planning/node_sampler.h"

namespace dexplan {

EdgeDecomposer::EdgeDecomposer(Roadmap* roadmap, MotionSequencer* sequencer,
                               DecompositionMethod method, double min_fraction,
                               bool lookahead)
    : roadmap_(roadmap),
      sequencer_(sequencer),
      method_(method),
      min_fraction_(min_fraction),
      lookahead_(lookahead) {}

std::optional<std::vector<PlanStep>> EdgeDecomposer::StepsOf(const std::vector<int>& path) {
  return method_ == DecompositionMethod::kLazy ? StepsOfLazily(path) : StepsOfDichotomic(path);
}

bool EdgeDecomposer::Decompose(const std::vector<ManipulationConfiguration>& configs, int i,
                               int j, std::vector<PlanStep>* steps) {
  if (sequencer_->TimeUp()) return false;
  MotionSequence sequence = sequencer_->TransferRegraspEitherOrder(configs[i], configs[j]);
  if (sequence.complete) {
    steps->insert(steps->end(), sequence.steps.begin(), sequence.steps.end());
    return true;
  }
  const int n = static_cast<int>(configs.size()) - 1;
  if (j - i <= std::max(1, static_cast<int>(n * min_fraction_))) return false;
  const int mid = (i + j) / 2;
  return Decompose(configs, i, mid, steps) && Decompose(configs, mid, j, steps);
}

namespace {

// `c` with every contact disambiguated (DisambiguateContact): a relocation puts these
// contacts into the plan, and the plan validator looks their normals up by closest point.
ManipulationConfiguration WithUnambiguousContacts(const ObjectModel& object,
                                                  ManipulationConfiguration c) {
  for (std::optional<SurfacePoint>& contact : c.contacts) {
    if (contact) *contact = DisambiguateContact(object, *contact);
  }
  return c;
}

}  // namespace

std::vector<int> EdgeDecomposer::RelocationTargets(int stop, int n) const {
  std::vector<int> targets;
  if (lookahead_) {
    // The path's contacts furthest on first (the end of the edge, then halfway back, ...,
    // the next piece), then its contacts at this pose: a finger put where the path's
    // contact will be further on holds it for the transfers up to there, where one put on
    // the path's contact at this pose is blocked again a piece or two later.
    for (int t = n; t > stop; t = stop + (t - stop) / 2) targets.push_back(t);
    targets.push_back(stop);
  } else {
    // The path's contacts at this pose, then where they are a little further on (at this
    // pose the current contacts may already be the path's own).
    const int d = std::max(1, (n - stop) / 8);
    for (int t : {stop, stop + d, stop + 2 * d, stop + 4 * d}) {
      if (t <= n) targets.push_back(t);
    }
  }
  return targets;
}

// From *current (at the path's first pose, with whatever contacts the plan has reached)
// transfer as far along the path as the current contacts allow (the furthest reachable
// checked pose, found by halving the remaining part), then relocate one finger (the one that
// blocked the transfer first) to the path's contact at one of RelocationTargets(), the
// first that works, and repeat. If no finger can be relocated there, the transfer stops
// earlier (halving back towards its start) and the relocation is tried at that pose instead.
// Leaves *current at the path's last pose.
bool EdgeDecomposer::DecomposeLazily(const std::vector<ManipulationConfiguration>& configs,
                                     ManipulationConfiguration* current,
                                     std::vector<PlanStep>* steps) {
  const int n = static_cast<int>(configs.size()) - 1;
  int k = 0;
  // Relocations in a row without moving on, at most one per finger: each one that does not
  // let the transfer go on adds a regrasp the plan may keep (docs/planning.md).
  int stalls = 0;
  // The grasps the plan has had at pose k, since it got there. A relocation at pose k that
  // would return to one of them is not tried: it would only repeat the transfers that
  // failed from there (otherwise a finger that blocks every transfer and cannot let go has
  // another finger move back and forth between two targets).
  std::vector<ManipulationConfiguration> seen;
  while (k < n) {
    if (sequencer_->TimeUp()) return false;
    const int k_before = k;
    seen.push_back(*current);
    int furthest = k;
    int blocking = -1;
    // Whether the blocking finger failed on its own (its IK, limits or approach side, not a
    // collision with another body): then no other finger's move lets the transfer go on
    // unless the blocking finger can move next, which needs the others in force closure.
    bool blocked_alone = false;
    LocalPathResult transfer;
    for (int m = n; m > k; m = k + (m - k) / 2) {
      transfer = sequencer_->CheckTransfer(*current, configs[m].X_WO);
      if (transfer.valid) {
        furthest = m;
        break;
      }
      blocking = transfer.reason.finger;
      blocked_alone = blocking >= 0 && transfer.reason.failure != ValidityFailure::kCollision &&
                      transfer.reason.failure != ValidityFailure::kForceClosure;
      if (sequencer_->TimeUp()) return false;
    }
    if (furthest == n) {
      steps->push_back(TransferStep(transfer));
      *current = transfer.configurations.back();
      break;
    }
    // Stops to relocate at: the furthest pose reached, then halfway back, and so on; with no
    // transfer possible, the current pose. A second pass, only if the first made no
    // relocation anywhere and the blocking finger failed alone, moves another finger off the
    // edge where the blocking one cannot let go (RelocateToUnblock): a last resort, since
    // each such move is a regrasp the edge's own contacts would not need.
    bool progressed = false;
    const LocalPathResult furthest_transfer = transfer;
    const int passes = blocked_alone && unblock_draws_ > 0 ? 2 : 1;
    for (int pass = 0; pass < passes && !progressed; ++pass) {
      for (int stop = furthest; !progressed; stop = k + (stop - k) / 2) {
        ManipulationConfiguration at = *current;
        std::vector<PlanStep> motions;
        if (stop > k) {
          transfer = stop == furthest ? furthest_transfer
                                      : sequencer_->CheckTransfer(*current, configs[stop].X_WO);
          if (!transfer.valid) continue;
          motions.push_back(TransferStep(transfer));
          at = transfer.configurations.back();
        }
        std::vector<PlanStep> relocation;
        ManipulationConfiguration relocated = at;
        bool moved = false;
        if (pass == 1) {
          moved = !sequencer_->Releasable(at, blocking) &&
                  RelocateToUnblock(at, blocking, &relocated, &relocation);
        } else {
          for (int target : RelocationTargets(stop, n)) {
            const ManipulationConfiguration to =
                WithUnambiguousContacts(sequencer_->object(), configs[target]);
            // Moves not worth planning: one that returns to a grasp already had at this
            // pose, and, where the blocking finger failed alone, another finger's move after
            // which the blocking finger still could not let go.
            auto futile = [&](const ManipulationConfiguration& before, int f) {
              ManipulationConfiguration after = before;
              after.contacts[f] = to.contacts[f];
              if (blocked_alone && f != blocking && !sequencer_->Releasable(after, blocking)) {
                return true;
              }
              if (stop != k) return false;
              return std::any_of(seen.begin(), seen.end(),
                                 [&](const ManipulationConfiguration& had) {
                                   return SameContacts(had, after);
                                 });
            };
            int moves = 0;
            std::vector<PlanStep> tried;
            ManipulationConfiguration reached = at;
            sequencer_->Relocate(&reached, to, blocking, 1, &tried, &moves, futile);
            if (moves == 0) continue;
            relocation = std::move(tried);
            relocated = std::move(reached);
            moved = true;
            break;
          }
        }
        if (moved) {
          steps->insert(steps->end(), motions.begin(), motions.end());
          steps->insert(steps->end(), relocation.begin(), relocation.end());
          *current = std::move(relocated);
          k = stop;
          progressed = true;
        }
        if (stop == k || sequencer_->TimeUp()) break;
      }
    }
    if (!progressed) return false;  // stuck: no relocation anywhere along the transfer
    if (k == k_before) {
      ++stalls;
    } else {
      stalls = 0;
      seen.clear();
    }
    if (stalls > current->num_fingers()) return false;
  }
  return true;
}

namespace {

// RelocateToUnblock: the regrasps planned per finger, for the first candidates drawn.
constexpr int kUnblockRegraspsPerFinger = 2;

}  // namespace

bool EdgeDecomposer::RelocateToUnblock(const ManipulationConfiguration& at, int blocking,
                                       ManipulationConfiguration* relocated,
                                       std::vector<PlanStep>* steps) {
  RandomGenerator rng(DeriveSeed(unblock_seed_, unblock_calls_++));
  const HandModel& hand = sequencer_->hand();
  const ObjectModel& object = sequencer_->object();
  FingerJointVector q;
  for (int g = 0; g < at.num_fingers(); ++g) {
    if (g == blocking || !at.contacts[g]) continue;
    int regrasps_tried = 0;
    for (int draw = 0; draw < unblock_draws_; ++draw) {
      if (sequencer_->TimeUp()) return false;
      const Eigen::Vector3d p_OT = DrawFingertip(hand, g, at.X_WO, &rng, &q);
      const SurfacePoint point = InsetIntoFace(object, object.FindClosestPoint(p_OT).point);
      if ((p_OT - point.p_OS).dot(point.n_O) <= 0.0) continue;
      ManipulationConfiguration target = at;
      target.contacts[g] = point;
      if (!sequencer_->Releasable(target, blocking)) continue;
      ManipulationConfiguration moved = at;
      std::vector<PlanStep> regrasp;
      int moves = 0;
      sequencer_->Relocate(&moved, target, g, 1, &regrasp, &moves);
      if (moves == 0) {
        // The draws are cheap, the regrasps planned for them are not.
        if (++regrasps_tried == kUnblockRegraspsPerFinger) break;
        continue;
      }
      *relocated = std::move(moved);
      steps->insert(steps->end(), regrasp.begin(), regrasp.end());
      return true;
    }
  }
  return false;
}

bool Splice(std::vector<PlanStep> sequence, const ManipulationConfiguration& from,
            const ManipulationConfiguration& to, ManipulationConfiguration* current,
            std::vector<PlanStep>* steps) {
  if (sequence.empty() || !SameContacts(*current, from) ||
      !current->X_WO.isApprox(from.X_WO, 1e-12) ||
      !SameJoints(WaypointOf(*current), sequence.front().waypoints.front(), 1e-7)) {
    return false;
  }
  PlanStep& first = sequence.front();
  if (first.type == PlanStep::Type::kTransfer) {
    first.waypoints.front().q = current->q;
  } else {
    for (PlanWaypoint& w : first.waypoints) {
      for (int f = 0; f < current->num_fingers(); ++f) {
        if (f != first.finger) w.q[f] = current->q[f];
      }
    }
    first.waypoints.front().q[first.finger] = current->q[first.finger];
  }
  steps->insert(steps->end(), sequence.begin(), sequence.end());
  *current = to;
  return true;
}

// The contacts the plan has reached are carried from edge to edge, and relocated to a
// node's own only where a stored transfer-regrasp sequence starts and at the goal.
std::optional<std::vector<PlanStep>> EdgeDecomposer::StepsOfLazily(const std::vector<int>& path) {
  const ManipulationGraph& graph = roadmap_->graph();
  std::vector<PlanStep> steps;
  ManipulationConfiguration current = graph.node(0);
  int at = 0;  // the start node
  // The edges this path shares with the last decomposed one, from the start, are not
  // decomposed again: their steps and the configuration they reach are reused.
  std::size_t reused = 0;
  while (reused < path.size() && reused < prefix_.size() && prefix_[reused].edge == path[reused]) {
    ++reused;
  }
  prefix_.resize(reused);
  if (reused > 0) {
    const DecomposedEdge& last = prefix_.back();
    steps.assign(prefix_steps_.begin(),
                 prefix_steps_.begin() + static_cast<std::ptrdiff_t>(last.steps_end));
    current = last.end;
    at = last.node;
  }
  constexpr int kAll = std::numeric_limits<int>::max();
  for (std::size_t i = reused; i < path.size(); ++i) {
    const int e = path[i];
    const GraphEdge edge = graph.edge(e);
    const bool forward = edge.a == at;
    const int next = forward ? edge.b : edge.a;
    if (edge.type == GraphEdgeType::kGsPath) {
      std::vector<ManipulationConfiguration> configs = roadmap_->gs_path(edge);
      if (!forward) std::reverse(configs.begin(), configs.end());
      const std::size_t steps_before = steps.size();
      const ManipulationConfiguration reached = current;
      bool ok = DecomposeLazily(configs, &current, &steps);
      if (!ok && !SameContacts(reached, graph.node(at))) {
        // From the contacts reached this edge does not decompose: relocate to the node's own
        // contacts (those the edge was checked with) and decompose from there.
        steps.resize(steps_before);
        current = reached;
        ok = sequencer_->Relocate(&current, graph.node(at), -1, kAll, &steps) &&
             DecomposeLazily(configs, &current, &steps);
      }
      if (!ok) {
        prefix_steps_ = std::move(steps);
        roadmap_->Block(e);
        return std::nullopt;
      }
    } else {
      // The stored sequence, forwards or run backwards, from where it starts: the plan is
      // there, or gets there by relocating the fingers whose carried contacts differ.
      std::vector<PlanStep> stored =
          forward ? roadmap_->sequence(edge) : Reversed(roadmap_->sequence(edge));
      const ManipulationConfiguration& from = forward ? graph.node(at) : roadmap_->sequence_end(edge);
      const ManipulationConfiguration& to = forward ? roadmap_->sequence_end(edge) : graph.node(next);
      bool ok = Splice(stored, from, to, &current, &steps);
      if (!ok && !SameContacts(current, from)) {
        ManipulationConfiguration relocated = current;
        std::vector<PlanStep> relocation;
        if (sequencer_->Relocate(&relocated, from, -1, kAll, &relocation) &&
            Splice(std::move(stored), from, to, &relocated, &relocation)) {
          steps.insert(steps.end(), relocation.begin(), relocation.end());
          current = relocated;
          ok = true;
        }
      }
      if (!ok) {
        // Else from the contacts reached straight to the next node, planned afresh.
        MotionSequence sequence = sequencer_->TransferRegraspEitherOrder(current, graph.node(next));
        if (!sequence.complete) {
          prefix_steps_ = std::move(steps);
          roadmap_->Block(e);
          return std::nullopt;
        }
        steps.insert(steps.end(), sequence.steps.begin(), sequence.steps.end());
        current = sequence.end;
      }
    }
    at = next;
    prefix_.push_back({e, next, steps.size(), current});
  }
  prefix_steps_ = steps;
  // The goal's own contacts (the path ends at node `at`), unless any grasp will do.
  if (!goal_contacts_free_ && !sequencer_->Relocate(&current, graph.node(at), -1, kAll, &steps)) {
    if (!path.empty()) roadmap_->Block(path.back());
    return std::nullopt;
  }
  return steps;
}

std::optional<std::vector<PlanStep>> EdgeDecomposer::StepsOfDichotomic(
    const std::vector<int>& path) {
  const ManipulationGraph& graph = roadmap_->graph();
  std::vector<PlanStep> steps;
  int at = 0;  // the start node
  for (int e : path) {
    const GraphEdge& edge = graph.edge(e);
    const bool forward = edge.a == at;
    const int next = forward ? edge.b : edge.a;
    if (edge.type == GraphEdgeType::kTransferRegrasp) {
      if (!forward) {
        // Transfer-regrasp sequences are stored from a to b; plan the reverse afresh.
        MotionSequence sequence =
            sequencer_->TransferRegraspEitherOrder(graph.node(at), graph.node(next));
        const bool ok = sequence.complete;
        if (ok) steps.insert(steps.end(), sequence.steps.begin(), sequence.steps.end());
        if (!ok) {
          roadmap_->Block(e);
          return std::nullopt;
        }
      } else {
        const std::vector<PlanStep>& seq = roadmap_->sequence(edge);
        steps.insert(steps.end(), seq.begin(), seq.end());
      }
    } else {
      std::vector<ManipulationConfiguration> configs = roadmap_->gs_path(edge);
      if (!forward) std::reverse(configs.begin(), configs.end());
      if (!Decompose(configs, 0, static_cast<int>(configs.size()) - 1, &steps)) {
        roadmap_->Block(e);
        return std::nullopt;
      }
    }
    at = next;
  }
  return steps;
}

}  // namespace dexplan
