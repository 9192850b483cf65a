// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <limits>
#include <string>

#include "planning/local_paths.h"
#include "planning/manipulation_graph.h"
#include "planning/node_sampler.h"
#include "planning/plan_postprocess.h"
#include "planning/validity.h"
#include "solvers/gs_projection.h"

namespace dexplan {

template <typename Options>
class OptionTable;

/// How GS_n edges of the solution become transfers and regrasps (docs/planning.md).
enum class DecompositionMethod {
  /// The seed paper's dichotomic algorithm: a piece [s0, s1] of an edge is "transfer with
  /// the contacts of s0, then relocate every finger to its contact at s1" (or the
  /// relocations first); a piece that fails is split at its midpoint.
  kDichotomic,
  /// Transfer as far along the edge as the current contacts allow, relocate the finger that
  /// blocked (to the edge's contact there), repeat; contacts are carried across edges and
  /// only relocated where needed. Far fewer regrasps, and it does not need every finger to
  /// be releasable at every piece boundary.
  kLazy,
};

/// Options of the DMP planner. Lengths in m, angles in rad.
struct DmpPlannerOptions {
  /// Algorithm 1's alpha (probability of explore() over connect_components()) as the graph
  /// grows: alpha(n) = alpha_end + (alpha_start - alpha_end) * 2^(-n / alpha_half_life) for n
  /// nodes. The seed paper recommends starting close to 1 and decreasing it as the graph
  /// grows; these defaults do that.
  double alpha_start = 0.95;
  double alpha_end = 0.3;
  double alpha_half_life = 50.0;  ///< nodes
  /// explore(): a new node is connected by GS_n linear paths to up to this many nearest
  /// nodes of other components ...
  int neighbors = 8;
  /// ... within this metric distance (NodeMetric, m). The default is wide enough that, on the
  /// seed tasks, it is the neighbour count that limits the connections.
  double max_connection_distance = 0.3;
  /// connect_components(): a node is tried against this many nearest nodes of other
  /// components.
  int connect_neighbors = 3;
  /// connect_components(): when a transfer-regrasp sequence towards another component fails
  /// part-way, keep the configuration its successful motions reached as a new node (it is
  /// in GS_n and nearer the other component) and try GS_n paths from it, unless it is a node
  /// already. An extension of the seed paper's connect_components() (docs/planning.md);
  /// false gives the paper's. Either way a pair of nodes is tried once.
  bool keep_partial_connections = true;
  /// GsNodeSampler's NodeSamplerOptions::position_margin (m) ...
  double position_margin = NodeSamplerOptions{}.position_margin;
  /// ... NodeSamplerOptions::contact_cone_angle (rad) ...
  double contact_cone_angle = NodeSamplerOptions{}.contact_cone_angle;
  /// ... NodeSamplerOptions::informed_fraction and ::informed_slack (rad).
  double informed_fraction = NodeSamplerOptions{}.informed_fraction;
  double informed_slack = NodeSamplerOptions{}.informed_slack;
  /// ... NodeSamplerOptions::contact_sampling (`facing_bases` or `reachable`) ...
  ContactSampling contact_sampling = NodeSamplerOptions{}.contact_sampling;
  /// ... NodeSamplerOptions::node_projection (`free_pose` or `fixed_pose`) ...
  NodeProjection node_projection = NodeSamplerOptions{}.node_projection;
  /// ... and NodeSamplerOptions::ik_effort (`single_descent` or `full`).
  IkEffort sample_ik = NodeSamplerOptions{}.ik_effort;
  /// Cap on graph nodes (memory bound); planning stops with kGraphLimit beyond it. The
  /// default is high enough that the time limit, not the cap, ends long queries on the seed
  /// tasks (docs/BENCHMARKS.md); the planner's choices do not depend on the cap until it is
  /// reached.
  int max_nodes = 20000;
  /// A* edge cost = metric distance + regrasp_cost * regrasps of the edge (m per regrasp).
  double regrasp_cost = 0.01;
  /// The weight of one regrasp in a plan's cost (PlanCost: regrasps * regrasp_weight +
  /// object path length), which the anytime improvement (Termination::optimise_time) lowers.
  double regrasp_weight = 1.0;
  /// Anytime improvement: each round grows the graph by this fraction of its nodes (at
  /// least 10 explore() samples) before planning again.
  double optimise_growth = 0.1;
  /// Anytime improvement: every this many rounds (>= 0; 0 never) the round is a restart
  /// instead: a new roadmap of the start and the goal alone, grown by Algorithm 1 to its
  /// first plan. The roadmap of one seed finds only so many plans; a fresh one draws another
  /// from the whole distribution of first plans, whose best is often cheaper. The default,
  /// every round, is the one measured best (docs/BENCHMARKS.md, "bridges, informed
  /// sampling and anytime restarts").
  int optimise_restart_rounds = 1;
  DecompositionMethod decomposition = DecompositionMethod::kLazy;
  /// kDichotomic decomposition of GS_n edges: a piece shorter than this fraction of its
  /// edge that still cannot be done by transfer + regrasps makes the edge fail.
  double min_decomposition_fraction = 1.0 / 64.0;
  /// kLazy decomposition: a finger that blocks a transfer is relocated to where the edge's
  /// contact is furthest on that it can reach (the edge's end first, then halfway back, and
  /// so on), so that it keeps that contact for as much of the edge as it can; false
  /// relocates it to the edge's contact where the transfer stopped, or a little further on.
  bool lookahead_relocation = true;
  /// kLazy decomposition, as a last resort where no relocation to the edge's contacts
  /// worked: where the finger that blocks a transfer failed on its own (its reach, limits or
  /// approach side) and cannot let go (the other fingers are not force closure without
  /// it), up to this many random contacts per other finger, drawn where that finger's
  /// fingertip reaches, are candidates for one at which the blocking finger can let go; the
  /// first whose regrasp is planned (at most two tried per finger) is made
  /// (docs/planning.md). 0 turns it off.
  int unblock_draws = 40;
  /// Before a path found by A* is decomposed, try GS_n linear paths between nodes of it that
  /// are not neighbours along it (from each node to the furthest one first) and add the
  /// valid ones as edges, so that the path decomposed skips the detours through the
  /// roadmap's random nodes. dmp only (the classic planner has no GS_n edges).
  bool shortcut_paths = true;
  /// BridgeStretches()' max_attempts: stretches of the plan whose regrasps outnumber the
  /// fingers whose contacts differ between their ends are tried as one transfer and those
  /// relocations, before the other post-processing (0: off). Most attempts fail on their
  /// first transfer check, which is cheap; the bound caps the pairs of a long plan.
  int bridge_attempts = 1000;
  /// Smooth()'s SmoothingOptions::attempts, ::window and ::time (s) (shortcutting,
  /// docs/planning.md); its length scale is metric.length_scale.
  int smoothing_attempts = SmoothingOptions{}.attempts;
  int smoothing_window = SmoothingOptions{}.window;
  double smoothing_time = SmoothingOptions{}.time;
  /// Re-check the final plan with ValidatePlan() (the independent validator, with
  /// `validity.contact` as its contact model) before returning it: a plan that fails is
  /// never returned; the status is then kInvalidPlan with the first failure. The time
  /// limit bounds the check: one it cuts short ends the query as kTimeout, without a plan.
  /// The check's cost is PlanStatistics::time_validate.
  bool validate_plan = true;
  /// Call TuneAllocatorForSolvers() (process-wide glibc malloc settings that keep Ipopt's
  /// per-solve workspaces in the heap) when the planner is built. Process-wide: it affects
  /// every later allocation of the process.
  bool tune_allocator = true;
  /// Threads of one query (1 to 64). Algorithm 1's samples (the random draws, their projection
  /// onto GS_n and their validity checks) are drawn by this many threads, each with its own
  /// solvers (SamplePool, planning/sample_pool.h); the graph, the local paths, the search and
  /// the post-processing stay in the query's thread. The plan does not depend on it: sample
  /// k comes from its own random stream whichever thread draws it, so a seed gives the same
  /// plan with any number of threads.
  int threads = 1;
  NodeMetric metric;
  ValidityOptions validity;
  LocalPlannerOptions local;
  GsProjectionOptions projection;

  /// The sampler's options (position_margin, contact_cone_angle, informed_*).
  NodeSamplerOptions sampler_options() const {
    return {position_margin, contact_cone_angle, informed_fraction, informed_slack,
            contact_sampling, node_projection, sample_ik};
  }
  /// Smooth()'s options (smoothing_*, metric.length_scale).
  SmoothingOptions smoothing_options() const {
    return {smoothing_attempts, smoothing_window, smoothing_time, metric.length_scale};
  }

  /// @throws InputError naming the field's key path under `where` (e.g.
  /// `planner.validity.ik.max_iterations: expected ...`) if a field is out of range.
  void Validate(const std::string& where = "planner") const;
};

/// The fields of DmpPlannerOptions, nested structs included: YAML keys, accepted values,
/// reading and writing (core/option_table.h, planning/planner_options_io.h).
const OptionTable<DmpPlannerOptions>& DmpPlannerOptionsTable();

}  // namespace dexplan
