// SPDX-License-Identifier: BSD-3-Clause
#include "planning/dmp_planner.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <unordered_set>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/random.h"
#include "core/se3.h"
#include "planning/edge_decomposer.h"
#include "planning/local_paths.h"
#include "planning/motion_sequences.h"
#include "planning/node_sampler.h"
#include "planning/plan_postprocess.h"
#include "planning/plan_validator.h"
#include "planning/problem_checks.h"
#include "planning/roadmap.h"
#include "planning/sample_pool.h"
#include "planning/validity.h"
#include "solvers/allocator_tuning.h"
#include "solvers/gs_projection.h"

namespace dexplan {

PlanValidationOptions FinalCheckOptions(const DmpPlannerOptions& options) {
  PlanValidationOptions validation;
  validation.contact = options.validity.contact;
  validation.threads = options.threads;
  return validation;
}

namespace {

// Anytime improvement: the fewest iterations of Algorithm 1's loop per round.
constexpr int kMinOptimiseIterations = 10;
// A goal region or a goal without a grasp: the fraction of explore() samples that are goal
// configurations (GsNodeSampler::SampleGoal).
constexpr double kGoalSampleFraction = 0.1;

// Sample k of a query comes from the stream DeriveSeed(DeriveSeed(seed ^ kSampleStreams, 0),
// k) (SamplePool): apart from the query's own stream, RandomGenerator(seed), and the regrasp
// seeds, DeriveSeed(seed, i).
constexpr std::uint64_t kSampleStreams = 0x73616d706c657321;  // "samples!"
// The decomposition's draws of contacts off an edge (DmpPlannerOptions::unblock_draws) come
// from the streams DeriveSeed(DeriveSeed(seed ^ kUnblockStreams, 0), n).
constexpr std::uint64_t kUnblockStreams = 0x756e626c6f636b21;  // "unblock!"

// With threads, the samples drawn ahead of the graph: this many per thread.
constexpr int kSampleLookahead = 32;
// Tries for the first goal configuration of such a goal before the query starts.
constexpr int kFirstGoalTries = 1000;

// First plans that fail the final check (validate_plan) before the query gives up.
constexpr int kFirstPlanAttempts = 3;
// Anytime improvement: the largest random factor on an edge's cost beyond 1.
constexpr double kPathPerturbation = 1.0;

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::uint64_t ConnectionKey(int u, int v) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(u)) << 32) |
         static_cast<std::uint32_t>(v);
}

// One query: Algorithm 1's graph and everything that plans motions for it. Built afresh by
// every Solve(), so a second call repeats the first.
struct Query {
  Query(const Problem& p, const DmpPlannerOptions& o, std::uint64_t seed, ConnectionStrategy s,
        const Termination& t)
      : problem(p),
        options(o),
        strategy(s),
        termination(t),
        now(t.clock ? t.clock : std::function<double()>(SteadySeconds)),
        t0(now()),
        rng(seed),
        checker(p.hand, p.object, o.validity),
        paths(p.object),
        local(&checker, &paths, o.local),
        projector(p.hand, p.object, o.projection),
        sampler(p, o.sampler_options(), &projector, &checker),
        pool(p, o, DeriveSeed(seed ^ kSampleStreams, 0), &sampler, &checker, o.threads,
             kSampleLookahead * o.threads),
        roadmap(o.metric, o.regrasp_cost),
        sequencer(&local, seed, [this] { return TimeUp(); }),
        decomposer(&roadmap, &sequencer, o.decomposition, o.min_decomposition_fraction,
                   o.lookahead_relocation) {
    local.SetStop([this] { return TimeUp(); });
    projector.SetStop([this] { return TimeUp(); });
    sampler.SetStop([this] { return TimeUp(); });
    decomposer.set_unblock_draws(o.unblock_draws, DeriveSeed(seed ^ kUnblockStreams, 0));
  }

  const Problem& problem;
  const DmpPlannerOptions& options;
  ConnectionStrategy strategy;
  const Termination& termination;
  std::function<double()> now;
  // The query's clock starts before the members below are built (the geodesic solver's
  // factorisation, the collision models), so the time limit counts that set-up too.
  double t0 = 0.0;
  RandomGenerator rng;
  ValidityChecker checker;
  SurfacePathFactory paths;
  LocalPlanner local;
  GsProjector projector;
  GsNodeSampler sampler;
  SamplePool pool;
  Roadmap roadmap;
  MotionSequencer sequencer;
  EdgeDecomposer decomposer;
  ManipulationGraph& graph = roadmap.graph();
  // connect_components() attempts made, as ConnectionKey(from, towards).
  std::unordered_set<std::uint64_t> tried_connections;
  // ShortcutPath() attempts made, as ConnectionKey(smaller node, larger node).
  std::unordered_set<std::uint64_t> tried_shortcuts;
  int samples = 0;
  double time_sampling = 0.0;
  // The goal nodes: node 1, and with sample_goals those explore() adds.
  std::vector<int> goal_nodes = {1};
  // The nodes and edges of the roadmaps Restart() dropped.
  int dropped_nodes = 0;
  int dropped_edges = 0;
  // The problem's goal is a region of poses or any grasp (no goal grasp).
  bool sample_goals = false;

  // True if the start's component holds a goal node.
  bool ReachesGoal() {
    for (int g : goal_nodes) {
      if (graph.SameComponent(0, g)) return true;
    }
    return false;
  }

  double Elapsed() const { return now() - t0; }

  // A new roadmap of `start` (node 0) and `goal` (node 1) alone, for an anytime restart
  // (DmpPlannerOptions::optimise_restart_rounds). What names nodes or edges of the old one
  // goes with it; the random stream, the regrasp seeds and the clock go on.
  void Restart(const ManipulationConfiguration& start, const ManipulationConfiguration& goal) {
    dropped_nodes += graph.num_nodes();
    dropped_edges += graph.num_edges();
    roadmap = Roadmap(options.metric, options.regrasp_cost);
    decomposer.Reset();
    tried_connections.clear();
    tried_shortcuts.clear();
    goal_nodes = {1};
    graph.AddNode(start);
    graph.AddNode(goal);
  }

  bool Stopped() const {
    return (termination.stop != nullptr && termination.stop->load()) ||
           (termination.stop_when && termination.stop_when());
  }

  // The end of the anytime improvement (Termination::optimise_time) once the first plan is
  // found; every check that polls TimeUp() then stops there.
  double optimise_deadline = std::numeric_limits<double>::infinity();

  // The query stops min(50 ms, a quarter of the limit) early (Termination::time_limit).
  bool TimeUp() const {
    const double reserve = std::min(0.05, 0.25 * termination.time_limit);
    const double elapsed = Elapsed();
    return elapsed >= termination.time_limit - reserve || elapsed >= optimise_deadline ||
           Stopped();
  }

  double Alpha() const {
    return options.alpha_end + (options.alpha_start - options.alpha_end) *
                                   std::exp2(-graph.num_nodes() / options.alpha_half_life);
  }

  // ---- Algorithm 1 ----------------------------------------------------------------

  // One iteration of Algorithm 1's loop: explore() with probability alpha, otherwise
  // connect_components() (the classic planner only explores).
  void Iterate() {
    if (strategy == ConnectionStrategy::kTransferRegrasp || rng.Uniform01() < Alpha()) {
      Explore();
    } else {
      ConnectComponents();
    }
  }

  void Explore() {
    const double sampling_start = now();
    SampleDraw draw = pool.Next([this] { return TimeUp(); });
    ++samples;
    time_sampling += now() - sampling_start;
    if (!draw.configuration) return;
    const int id = graph.AddNode(std::move(*draw.configuration));
    if (draw.goal) goal_nodes.push_back(id);
    const std::vector<int> nearest = graph.Nearest(graph.node(id), options.neighbors + 1);
    if (strategy == ConnectionStrategy::kTransferRegrasp) {
      ConnectByTransferRegrasp(id, nearest);
    } else {
      ConnectByLinearPaths(id, nearest);
    }
  }

  // During the anytime improvement a new node is joined to its neighbours in its own
  // component too: the cycles give A* shorter paths than the first plan's tree.
  bool join_within_components = false;

  // A candidate for a new edge from node `id`: another node, in another component (checked
  // again after every new edge; any component with join_within_components), within
  // max_connection_distance, not blocked, with time left.
  bool Connectable(int id, int other) {
    if (other == id || TimeUp()) return false;
    if (!join_within_components && graph.SameComponent(id, other)) return false;
    if (graph.metric().Distance(graph.node(id), graph.node(other)) >
        options.max_connection_distance) {
      return false;
    }
    return !roadmap.Blocked(id, other);
  }

  // The classic PRM's local planner (seed paper, Section III): node `id` is joined to those
  // `candidates` that are Connectable() by one transfer and the relocations, in either
  // order; only complete sequences make edges.
  void ConnectByTransferRegrasp(int id, const std::vector<int>& candidates) {
    for (int other : candidates) {
      if (!Connectable(id, other)) continue;
      MotionSequence sequence =
          sequencer.TransferRegraspEitherOrder(graph.node(other), graph.node(id));
      if (sequence.complete) roadmap.AddSequenceEdge(other, id, std::move(sequence));
    }
  }

  // Joins node `id` by GS_n linear paths to those `candidates` that are Connectable().
  // With threads, the paths are checked in waves of up to `threads` candidates at once
  // (SamplePool::CheckLinearPaths), each wave the next candidates that are Connectable();
  // a path is used, and its work counted, only if its candidate is still Connectable() after
  // the edges of the candidates before it in the wave (an edge can join it to `id`'s
  // component). That is the one-by-one loop's outcome: Connectable() only turns false as
  // edges are added, and a path's check does not depend on when or where it runs.
  void ConnectByLinearPaths(int id, const std::vector<int>& candidates) {
    const std::size_t width = static_cast<std::size_t>(options.threads);
    std::size_t next = 0;
    while (next < candidates.size()) {
      std::vector<int> wave;
      std::vector<std::pair<const ManipulationConfiguration*, const ManipulationConfiguration*>>
          pairs;
      for (; next < candidates.size() && wave.size() < width; ++next) {
        const int other = candidates[next];
        if (!Connectable(id, other)) continue;
        wave.push_back(other);
        pairs.emplace_back(&graph.node(other), &graph.node(id));
      }
      if (wave.empty()) return;
      std::vector<LocalPathResult> paths = pool.CheckLinearPaths(&local, pairs, [this] {
        return TimeUp();
      });
      for (std::size_t i = 0; i < wave.size(); ++i) {
        if (i > 0 && !Connectable(id, wave[i])) continue;
        pool.Consume(paths[i].spent);
        if (!paths[i].valid) continue;
        roadmap.AddGsPathEdge(wave[i], id, std::move(paths[i].configurations));
      }
    }
  }

  // Shortcuts of an A* path (edge ids from the start): from each node of the path, a GS_n
  // linear path is tried to the furthest later node of the path it is not yet joined to
  // directly, then to the next furthest, and so on; the first that is valid becomes an edge
  // and the search goes on from its far end. Each pair of nodes is tried once per query.
  // A path through the roadmap's random nodes turns the object back and forth (a 180
  // degree turn of the sphere travelled about 290 degrees), and every extra degree is
  // more fingers at the ends of their reach, so more regrasps. Returns true if an edge was
  // added (A* then finds a shorter path: a direct edge costs the metric distance of its
  // ends, at most the sum over the stretch it skips).
  bool ShortcutPath(const std::vector<int>& path) {
    std::vector<int> nodes = {0};
    for (int e : path) {
      const GraphEdge& edge = graph.edge(e);
      nodes.push_back(edge.a == nodes.back() ? edge.b : edge.a);
    }
    bool added = false;
    const int m = static_cast<int>(nodes.size()) - 1;
    for (int i = 0; i + 2 <= m;) {
      int next = i + 1;
      for (int j = m; j >= i + 2; --j) {
        if (TimeUp()) return added;
        const int u = nodes[i];
        const int v = nodes[j];
        if (roadmap.Blocked(u, v) ||
            !tried_shortcuts.insert(ConnectionKey(std::min(u, v), std::max(u, v))).second) {
          continue;
        }
        LocalPathResult linear = local.CheckLinearPath(graph.node(u), graph.node(v));
        if (!linear.valid) continue;
        roadmap.AddGsPathEdge(u, v, std::move(linear.configurations));
        added = true;
        next = j;
        break;
      }
      i = next;
    }
    return added;
  }

  // connect_components(): picks a component (the start's or the goal's a quarter of the
  // time each, otherwise one uniformly among all), a random node u of it, and tries to join
  // u to its nearest nodes in other components by transfer + regrasps, both orders.
  void ConnectComponents() {
    if (graph.num_components() < 2) return;
    const double r = rng.Uniform01();
    int component;
    if (r < 0.25) {
      component = graph.Component(0);
    } else if (r < 0.5) {
      component = graph.Component(
          sample_goals ? goal_nodes[rng.UniformIndex(goal_nodes.size())] : 1);
    } else {
      const std::vector<int> components = graph.Components();
      component = components[rng.UniformIndex(components.size())];
    }
    const std::vector<int> members = graph.Members(component);
    const int u = members[rng.UniformIndex(members.size())];
    for (int v : graph.NearestOutside(u, options.connect_neighbors)) {
      if (TimeUp()) return;
      if (roadmap.Blocked(u, v)) continue;
      // A pair tried before would give the same motions again (only the finger paths'
      // random seeds differ), so each pair is tried once.
      if (!tried_connections.insert(ConnectionKey(u, v)).second) continue;
      MotionSequence sequence = sequencer.TransferRegraspEitherOrder(graph.node(u), graph.node(v));
      if (sequence.complete) {
        roadmap.AddSequenceEdge(u, v, std::move(sequence));
        return;
      }
      if (options.keep_partial_connections && !sequence.steps.empty() && !TimeUp() &&
          graph.metric().Distance(graph.node(u), sequence.end) > 1e-9) {
        // The motions that succeeded reach a valid GS_n configuration nearer v: keep it as
        // a node of u's component and try to join it to the others by GS_n paths. Where
        // that configuration is a node already (the same motions from another node of the
        // same stuck stretch), no node is added: it would repeat that node's GS_n paths and
        // their failures. The sequence then joins the node only if it lies in another
        // component.
        const std::vector<int> nearest = graph.Nearest(sequence.end, 1);
        if (!nearest.empty() &&
            graph.metric().Distance(graph.node(nearest[0]), sequence.end) <= 1e-9) {
          if (graph.SameComponent(u, nearest[0])) continue;
          roadmap.AddSequenceEdge(u, nearest[0], std::move(sequence));
          return;
        }
        const int w = graph.AddNode(sequence.end);
        roadmap.AddSequenceEdge(u, w, std::move(sequence));
        ConnectByLinearPaths(w, graph.NearestOutside(w, options.neighbors));
        return;
      }
    }
  }
};

}  // namespace

DmpPlanner::DmpPlanner(const Problem& problem, const DmpPlannerOptions& options,
                       std::uint64_t seed, ConnectionStrategy strategy)
    : problem_(problem), options_(options), seed_(seed), strategy_(strategy) {
  options_.Validate();
  if (options_.tune_allocator) TuneAllocatorForSolvers();
}

DmpPlanner::~DmpPlanner() = default;

std::string_view DmpPlanner::name() const {
  return strategy_ == ConnectionStrategy::kTransferRegrasp ? "classic" : "dmp";
}

PlanResult DmpPlanner::Solve(const Termination& termination) {
  Query m(problem_, options_, seed_, strategy_, termination);
  ManipulationGraph& graph = m.graph;
  PlanResult result;
  PlanStatistics& stats = result.stats;
  auto finish = [&](PlannerStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    stats.nodes = m.dropped_nodes + graph.num_nodes();
    stats.edges = m.dropped_edges + graph.num_edges();
    stats.components = graph.num_components();
    stats.samples = m.samples;
    stats.time_sampling = m.time_sampling;
    // The checks of the samples the graph got, wherever they were drawn, and the rest of the
    // query's checker's.
    stats.counters = m.checker.counters() - m.pool.caller_counters();
    stats.counters += m.pool.consumed_counters();
    stats.time_total = m.Elapsed();
    if (result.plan) result.plan->stats = stats;
    return result;
  };
  auto stopped = [&] {
    return m.Stopped() ? finish(PlannerStatus::kInterrupted, "stopped")
                       : finish(PlannerStatus::kTimeout, "the time limit ran out");
  };

  ManipulationConfiguration start = MakeStartConfiguration(problem_);
  ManipulationConfiguration goal = MakeGoalConfiguration(problem_);
  const int n = problem_.hand.num_fingers();
  // Without a goal grasp any valid grasp at a goal pose is a goal.
  const bool any_goal_grasp = problem_.goal_grasp.contacts.empty();
  if (start.num_grasping() != n || (!any_goal_grasp && goal.num_grasping() != n)) {
    return finish(start.num_grasping() != n ? PlannerStatus::kInvalidStart
                                            : PlannerStatus::kInvalidGoal,
                  "the DMP planner explores GS_n: every finger must grasp at the start and "
                  "the goal");
  }
  if (const ValidityReport r = m.checker.Check(&start); !r.valid()) {
    return finish(PlannerStatus::kInvalidStart, "invalid start: " + r.Describe(problem_.hand));
  }
  m.sample_goals = any_goal_grasp || !problem_.goal_region.exact();
  // A goal that is a region or any grasp is sampled as the graph grows: a
  // kGoalSampleFraction of the samples are goal configurations.
  if (m.sample_goals) m.pool.set_goal_fraction(kGoalSampleFraction);
  m.decomposer.set_goal_contacts_free(any_goal_grasp);
  if (any_goal_grasp) {
    // The first goal node: a goal configuration sampled at a goal pose.
    std::optional<ManipulationConfiguration> sampled;
    for (int i = 0; i < kFirstGoalTries && !sampled && !m.TimeUp(); ++i) {
      sampled = m.sampler.SampleGoal(&m.rng);
    }
    if (!sampled) {
      if (m.TimeUp()) return stopped();
      return finish(PlannerStatus::kInvalidGoal,
                    fmt::format("invalid goal: no valid grasp found at the goal pose in {} "
                                "samples (GsNodeSampler::SampleGoal)",
                                kFirstGoalTries));
    }
    goal = std::move(*sampled);
  } else if (const ValidityReport r = m.checker.Check(&goal); !r.valid()) {
    return finish(PlannerStatus::kInvalidGoal, "invalid goal: " + r.Describe(problem_.hand));
  }
  // Transfers keep the contacts and a regrasp needs the other fingers to be force closure:
  // unless the goal has the start's contacts, both must let some finger go. Any grasp will
  // do for a goal without one: the plan may end in the start's contacts.
  if (!any_goal_grasp && !SameContacts(start, goal)) {
    if (const ReleaseReport r = CheckReleasable(problem_.object, start, options_.validity);
        !r.any()) {
      return finish(PlannerStatus::kInvalidStart, "invalid start: " + r.Describe(problem_.hand));
    }
    if (const ReleaseReport r = CheckReleasable(problem_.object, goal, options_.validity);
        !r.any()) {
      return finish(PlannerStatus::kInvalidGoal, "invalid goal: " + r.Describe(problem_.hand));
    }
  }
  // The least rotation any plan must make: to the goal orientation, or into the region (the
  // turn about a free axis taken out, less the orientation tolerance).
  const GoalRegion& region = problem_.goal_region;
  stats.start_goal_angle =
      region.exact()
          ? RotationAngle(start.X_WO.linear().transpose() * goal.X_WO.linear())
          : std::max(0.0, GoalOrientationError(region, problem_.X_WO_goal.linear(),
                                               start.X_WO.linear()) -
                              region.orientation_tolerance);
  stats.regrasps_lower_bound = any_goal_grasp ? 0 : RegraspLowerBound(start, goal);
  graph.AddNode(start);
  graph.AddNode(goal);
  double next_progress = termination.progress_interval;
  auto report_progress = [&] {
    if (termination.progress && m.Elapsed() >= next_progress) {
      termination.progress(
          {m.Elapsed(), graph.num_nodes(), graph.num_edges(), graph.num_components()});
      next_progress = m.Elapsed() + termination.progress_interval;
    }
  };

  // Algorithm 1's loop until the start shares a component with a goal node, or the clock or max_nodes
  // ends it (false).
  auto grow = [&] {
    const double graph_start = m.now();
    bool ok = true;
    while (!m.ReachesGoal()) {
      report_progress();
      if (m.TimeUp() || graph.num_nodes() >= options_.max_nodes) {
        ok = false;
        break;
      }
      m.Iterate();
    }
    stats.time_graph += m.now() - graph_start;
    return ok;
  };

  // A* from start to goal, the path's shortcuts and its decomposition into steps; nullopt if
  // an edge of the path could not be decomposed (it is blocked, so the next search avoids
  // it). `path_out` receives the path decomposed.
  auto search_and_decompose = [&](std::vector<int>* path_out,
                                  const std::vector<double>& cost_scale = {}) {
    const double search_start = m.now();
    std::optional<std::vector<int>> path = graph.ShortestPathToAny(0, m.goal_nodes, cost_scale);
    DEXPLAN_DEMAND(path.has_value());
    if (options_.shortcut_paths && m.strategy == ConnectionStrategy::kGsPaths) {
      if (m.ShortcutPath(*path)) {
        // The shortcuts are new edges: they cost what they are.
        std::vector<double> scale = cost_scale;
        if (!scale.empty()) scale.resize(graph.num_edges(), 1.0);
        path = graph.ShortestPathToAny(0, m.goal_nodes, scale);
      }
      DEXPLAN_DEMAND(path.has_value());
    }
    stats.time_search += m.now() - search_start;
    *path_out = *path;
    const double decompose_start = m.now();
    std::optional<std::vector<PlanStep>> steps = m.decomposer.StepsOf(*path);
    stats.time_decompose += m.now() - decompose_start;
    return steps;
  };

  // A plan from decomposed steps: regrasp minimisation, then smoothing.
  struct Candidate {
    std::vector<PlanStep> steps;
    int regrasps_before_minimisation = 0;
    double path_length_before_smoothing = 0.0;
    double cost = 0.0;
    double min_eps_l1 = 0.0;
  };
  const double length_scale = options_.metric.length_scale;
  auto post_process = [&](std::vector<PlanStep> steps) {
    Candidate c;
    c.regrasps_before_minimisation = CountRegrasps(steps);
    const double minimise_start = m.now();
    BridgeStretches(&m.sequencer, options_.bridge_attempts, length_scale, &steps);
    MinimiseRegrasps(&m.sequencer, &steps);
    RemoveRedundantRegrasps(&m.sequencer, &steps);
    stats.time_minimise += m.now() - minimise_start;
    c.path_length_before_smoothing = ObjectPathLength(steps, length_scale);
    const double smooth_start = m.now();
    Smooth(&m.sequencer, &m.rng, options_.smoothing_options(), m.now, &steps);
    stats.time_smooth += m.now() - smooth_start;
    c.cost = PlanCost(steps, options_.regrasp_weight, length_scale);
    c.steps = std::move(steps);
    return c;
  };

  // The net under the planner's own checks: the independent validator re-checks a plan
  // more densely; a plan that fails it is never returned. Fills `c->min_eps_l1` and
  // `checked_at` (the query's clock when the check ended).
  enum class Verdict { kPassed, kFailed, kInterrupted };
  std::string failure;
  double checked_at = 0.0;
  auto validate = [&](Candidate* c) {
    if (!options_.validate_plan) {
      checked_at = m.Elapsed();
      return Verdict::kPassed;
    }
    const double validate_start = m.now();
    PlanValidationOptions validation = FinalCheckOptions(options_);
    validation.stop = [&m] { return m.TimeUp(); };
    Plan plan;
    plan.steps = c->steps;
    const PlanValidationReport report = ValidatePlan(problem_, plan, validation);
    const double validate_end = m.now();
    stats.time_validate += validate_end - validate_start;
    checked_at = validate_end - m.t0;
    c->min_eps_l1 = report.min_eps_l1;
    if (report.interrupted) return Verdict::kInterrupted;
    if (!report.passed) {
      failure = fmt::format("the plan failed validation ({} failures), first: {}",
                            report.failures.size(), report.failures.front().Describe());
      return Verdict::kFailed;
    }
    return Verdict::kPassed;
  };

  // The first plan: the graph grows until the start shares a component with a goal node,
  // and again
  // whenever an edge of the path found cannot be decomposed (it is blocked then, so this
  // loop ends; the clock bounds it).
  std::vector<int> path;
  std::optional<std::vector<PlanStep>> steps;
  // Algorithm 1 until a path to a goal decomposes (`path`, `steps`), or the clock or
  // max_nodes ends it (`steps` empty).
  auto grow_to_plan = [&] {
    while (!steps && !m.TimeUp() && grow()) steps = search_and_decompose(&path);
  };
  // A first plan that fails its final check is dropped, and a new roadmap is grown to
  // another (as an anytime restart), up to kFirstPlanAttempts plans while time is left: the
  // check samples the motions more densely than the planner's own checks, and a plan it
  // rejects (e.g. a link sweeping into the object between two checked configurations of a
  // transfer) says little about the next one. If every attempt fails, the status is
  // invalid_plan with the last failure.
  std::optional<Candidate> first;
  for (int attempt = 0; attempt < kFirstPlanAttempts; ++attempt) {
    if (attempt > 0) {
      if (m.TimeUp()) return stopped();
      m.Restart(start, goal);
      path.clear();
      steps.reset();
    }
    grow_to_plan();
    if (!steps) {
      return m.TimeUp() ? stopped()
                        : finish(PlannerStatus::kGraphLimit, "the graph reached max_nodes");
    }
    Candidate candidate = post_process(std::move(*steps));
    const Verdict verdict = validate(&candidate);
    if (verdict == Verdict::kInterrupted) {
      // An unchecked plan is never returned, and the limit bounds the check too.
      return m.Stopped()
                 ? finish(PlannerStatus::kInterrupted, "stopped during the final check of a plan")
                 : finish(PlannerStatus::kTimeout,
                          "the time limit ran out during the final check of a plan "
                          "(validate_plan); a longer limit would let it finish");
    }
    if (verdict == Verdict::kPassed) {
      first = std::move(candidate);
      break;
    }
  }
  if (!first) return finish(PlannerStatus::kInvalidPlan, failure);
  Candidate best = std::move(*first);
  stats.first_cost = best.cost;
  stats.first_cost_time = checked_at;
  stats.cost_history.push_back({stats.first_cost_time, best.cost});

  // Anytime improvement: each round grows the graph by a fraction of its nodes (or, every
  // optimise_restart_rounds, starts a new one), then plans again from it; a plan cheaper
  // than the best that passes its check replaces it. A round whose path A* found before is
  // not decomposed again. The deadline stops every check that polls the clock, so the round
  // in progress ends there; what it had not finished is dropped (a cut check fails, and an
  // unchecked plan is never kept).
  if (termination.optimise_time > 0.0 && termination.max_optimise_rounds > 0) {
    m.optimise_deadline = m.Elapsed() + termination.optimise_time;
    m.join_within_components = true;
    std::set<std::vector<int>> paths_tried = {path};
    const int restart_every = options_.optimise_restart_rounds;
    while (stats.optimise_rounds < termination.max_optimise_rounds && !m.TimeUp() &&
           graph.num_nodes() < options_.max_nodes) {
      ++stats.optimise_rounds;
      if (restart_every > 0 && stats.optimise_rounds % restart_every == 0) {
        // A restart: a new roadmap grown by Algorithm 1 (a forest, as for the first plan)
        // until a path of it decomposes.
        m.Restart(start, goal);
        m.join_within_components = false;
        paths_tried.clear();
        steps.reset();
        grow_to_plan();
        m.join_within_components = true;
        if (!steps || m.TimeUp()) continue;
        paths_tried.insert(path);
      } else {
        const int iterations =
            std::max(kMinOptimiseIterations,
                     static_cast<int>(std::ceil(options_.optimise_growth * graph.num_nodes())));
        // Only explore(): the components that hold neither the start nor a goal do not
        // matter to the path.
        const double graph_start = m.now();
        for (int i = 0;
             i < iterations && !m.TimeUp() && graph.num_nodes() < options_.max_nodes; ++i) {
          report_progress();
          m.Explore();
        }
        stats.time_graph += m.now() - graph_start;
        // A decomposition that failed removed an edge, which may have cut every path to a
        // goal: Algorithm 1 joins them again.
        if (m.TimeUp() || !grow()) break;
        // Every other round the search draws a factor in [1, 1 + kPathPerturbation] for
        // each edge's cost: the regrasps of a path depend on where its fingers run out of
        // reach, which the metric does not see, so paths a little longer than the cheapest
        // are as likely to need fewer.
        std::vector<double> cost_scale;
        if (stats.optimise_rounds % 2 == 0) {
          cost_scale.resize(graph.num_edges());
          for (double& f : cost_scale) f = 1.0 + kPathPerturbation * m.rng.Uniform01();
        }
        steps = search_and_decompose(&path, cost_scale);
        if (!steps || m.TimeUp() || !paths_tried.insert(path).second) continue;
      }
      Candidate candidate = post_process(std::move(*steps));
      if (m.TimeUp() || !(candidate.cost < best.cost)) continue;
      // A plan that fails its check is not kept; the best one so far is still returned.
      if (validate(&candidate) != Verdict::kPassed) continue;
      best = std::move(candidate);
      stats.cost_history.push_back({checked_at, best.cost});
    }
  }
  stats.final_cost = best.cost;
  stats.final_cost_time = stats.cost_history.back().time;

  stats.regrasps_before_minimisation = best.regrasps_before_minimisation;
  stats.path_length_before_smoothing = best.path_length_before_smoothing;
  stats.path_length = ObjectPathLength(best.steps, length_scale);
  stats.regrasps = CountRegrasps(best.steps);
  stats.rotation_travelled = ObjectRotationTravelled(best.steps);
  stats.short_transfers = CountShortTransfers(best.steps);
  stats.min_friction =
      PlanCriticalFriction(best.steps, problem_.object, options_.validity.contact);
  stats.max_approach_angle = PlanMaxApproachAngle(best.steps, problem_.hand);
  stats.max_tip_slide = PlanMaxTipSlide(best.steps, problem_.hand);
  stats.min_eps_l1 = best.min_eps_l1;

  Plan plan;
  plan.problem = problem_.name;
  plan.planner = std::string(name());
  plan.seed = seed_;
  plan.goal = GoalOf(problem_);
  plan.steps = std::move(best.steps);
  result.plan = std::move(plan);
  return finish(PlannerStatus::kSolved, "");
}

}  // namespace dexplan
