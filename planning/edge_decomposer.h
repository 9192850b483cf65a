// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "planning/motion_sequences.h"
#include "planning/planner_options.h"
#include "planning/roadmap.h"

namespace dexplan {

/// Turns a path of the roadmap (from node 0, the start, to node 1, the goal) into
/// elementary motions: every GS_n edge is decomposed into transfers and regrasps (seed paper
/// §II.C) by DmpPlannerOptions::decomposition (lazy by default, or the paper's dichotomic
/// halving), transfer-regrasp edges contribute their stored steps (docs/planning.md,
/// "Decomposition").
///
/// An edge that cannot be decomposed is blocked in the roadmap (Roadmap::Block), so the
/// next A* path avoids it. With the lazy method the decomposition of the last path is
/// cached edge by edge from the start: a later path sharing those first edges reuses their
/// steps. Not thread-safe.
class EdgeDecomposer {
 public:
  /// `roadmap` and `sequencer` must outlive the decomposer. `min_fraction` is
  /// DmpPlannerOptions::min_decomposition_fraction (dichotomic method only), `lookahead`
  /// DmpPlannerOptions::lookahead_relocation (lazy method only).
  EdgeDecomposer(Roadmap* roadmap, MotionSequencer* sequencer, DecompositionMethod method,
                 double min_fraction, bool lookahead);

  /// The steps of `path` (edge ids, from the start node 0 to a goal node), ending in that
  /// node's contacts (see set_goal_contacts_free); nullopt
  /// if an edge could not be decomposed (that edge is then blocked) or the time ran out.
  std::optional<std::vector<PlanStep>> StepsOf(const std::vector<int>& path);

  /// With `free` (a problem without a goal grasp) the lazy method ends a path in the
  /// contacts it reached, not relocated to the last node's own: any valid grasp at a goal
  /// pose is a goal. Off by default.
  void set_goal_contacts_free(bool free) { goal_contacts_free_ = free; }

  /// Lazy method: where the finger that blocks a transfer failed on its own and cannot let
  /// go, up to `draws` contacts per other finger are drawn off the edge for one that would
  /// let it (RelocateToUnblock); 0 turns this off (the default). `seed` seeds the draws: the
  /// n-th such stop of the query draws from DeriveSeed(seed, n).
  void set_unblock_draws(int draws, std::uint64_t seed) {
    unblock_draws_ = draws;
    unblock_seed_ = seed;
  }

  /// Moves one finger other than `blocking`, which cannot let go at `at`, to a contact off
  /// the edge at which `blocking` can let go (the lazy method's last resort at a stop; see
  /// set_unblock_draws). For each grasping finger g != blocking in ascending order, up to
  /// `draws` draws of joints uniform within g's limits, each giving the surface point nearest
  /// g's fingertip (InsetIntoFace; kept only if it faces the fingertip and `blocking` is
  /// releasable with g there); the regrasp (MotionSequencer::Relocate) is planned for at
  /// most two such candidates per finger, and the first planned is taken. Each call draws
  /// from the next stream of the seed.
  /// @param[out] relocated the configuration after the regrasp (on success).
  /// @param[out] steps the regrasp is appended (on success).
  /// @return false if no draw gave a contact g's regrasp reaches, or draws is 0.
  bool RelocateToUnblock(const ManipulationConfiguration& at, int blocking,
                         ManipulationConfiguration* relocated, std::vector<PlanStep>* steps);

  /// Forgets the cached decomposition of the last path (its edge ids): for a new roadmap.
  void Reset() {
    prefix_.clear();
    prefix_steps_.clear();
  }

 private:
  // The seed paper's dichotomic decomposition of configs[i..j] (recursive halving).
  bool Decompose(const std::vector<ManipulationConfiguration>& configs, int i, int j,
                 std::vector<PlanStep>* steps);
  // The lazy decomposition of one GS_n path from *current (docs/planning.md).
  bool DecomposeLazily(const std::vector<ManipulationConfiguration>& configs,
                       ManipulationConfiguration* current, std::vector<PlanStep>* steps);
  // The indices of the path configurations whose contacts a finger blocked at `stop` (of
  // configurations 0..n) is relocated to, in the order they are tried.
  std::vector<int> RelocationTargets(int stop, int n) const;
  std::optional<std::vector<PlanStep>> StepsOfDichotomic(const std::vector<int>& path);
  std::optional<std::vector<PlanStep>> StepsOfLazily(const std::vector<int>& path);

  Roadmap* roadmap_;
  MotionSequencer* sequencer_;
  DecompositionMethod method_;
  double min_fraction_;
  bool lookahead_;
  bool goal_contacts_free_ = false;
  int unblock_draws_ = 0;
  std::uint64_t unblock_seed_ = 0;
  // RelocateToUnblock() calls made: the stream of the next one.
  std::uint64_t unblock_calls_ = 0;
  // The lazy decomposition of the last path, edge by edge from the start, as far as it got:
  // after path edge k the plan had prefix_[k].steps_end steps of prefix_steps_ and reached
  // node prefix_[k].node in configuration prefix_[k].end.
  struct DecomposedEdge {
    int edge;
    int node;
    std::size_t steps_end;
    ManipulationConfiguration end;
  };
  std::vector<DecomposedEdge> prefix_;
  std::vector<PlanStep> prefix_steps_;
};

/// Appends `sequence` (which starts in configuration `from` and ends in `to`) to `*steps` if
/// the plan is at `from`: `*current` has `from`'s object pose and contacts, and joints within
/// 1e-7 rad of the sequence's first waypoint (IK of the same contacts from other warm
/// starts). The sequence's first step then takes `*current`'s joints exactly, so the plan is
/// continuous, and `*current` becomes `to`.
/// @return false (and nothing changed) if the plan is not at `from`.
bool Splice(std::vector<PlanStep> sequence, const ManipulationConfiguration& from,
            const ManipulationConfiguration& to, ManipulationConfiguration* current,
            std::vector<PlanStep>* steps);

}  // namespace dexplan
