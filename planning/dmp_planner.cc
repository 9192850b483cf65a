// SPDX-License-Identifier: BSD-3-Clause
#include "planning/dmp_planner.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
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
#include "planning/validity.h"
#include "solvers/allocator_tuning.h"
#include "solvers/gs_projection.h"

namespace dexplan {

namespace {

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
        roadmap(o.metric, o.regrasp_cost),
        sequencer(&local, seed, [this] { return TimeUp(); }),
        decomposer(&roadmap, &sequencer, o.decomposition, o.min_decomposition_fraction,
                   o.lookahead_relocation) {
    local.SetStop([this] { return TimeUp(); });
    projector.SetStop([this] { return TimeUp(); });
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

  double Elapsed() const { return now() - t0; }

  bool Stopped() const {
    return (termination.stop != nullptr && termination.stop->load()) ||
           (termination.stop_when && termination.stop_when());
  }

  // The query stops min(50 ms, a quarter of the limit) early (Termination::time_limit).
  bool TimeUp() const {
    const double reserve = std::min(0.05, 0.25 * termination.time_limit);
    return Elapsed() >= termination.time_limit - reserve || Stopped();
  }

  double Alpha() const {
    return options.alpha_end + (options.alpha_start - options.alpha_end) *
                                   std::exp2(-graph.num_nodes() / options.alpha_half_life);
  }

  // ---- Algorithm 1 ----------------------------------------------------------------

  void Explore() {
    const double sampling_start = now();
    std::optional<ManipulationConfiguration> sample = sampler.Sample(&rng);
    ++samples;
    time_sampling += now() - sampling_start;
    if (!sample) return;
    const int id = graph.AddNode(std::move(*sample));
    const std::vector<int> nearest = graph.Nearest(graph.node(id), options.neighbors + 1);
    if (strategy == ConnectionStrategy::kTransferRegrasp) {
      ConnectByTransferRegrasp(id, nearest);
    } else {
      ConnectByLinearPaths(id, nearest);
    }
  }

  // A candidate for a new edge from node `id`: another node, in another component (checked
  // again after every new edge), within max_connection_distance, not blocked, with time left.
  bool Connectable(int id, int other) {
    if (other == id || TimeUp() || graph.SameComponent(id, other)) return false;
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
  void ConnectByLinearPaths(int id, const std::vector<int>& candidates) {
    for (int other : candidates) {
      if (!Connectable(id, other)) continue;
      LocalPathResult path = local.CheckLinearPath(graph.node(other), graph.node(id));
      if (!path.valid) continue;
      roadmap.AddGsPathEdge(other, id, std::move(path.configurations));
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
      component = graph.Component(1);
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
    stats.nodes = graph.num_nodes();
    stats.edges = graph.num_edges();
    stats.components = graph.num_components();
    stats.samples = m.samples;
    stats.time_sampling = m.time_sampling;
    stats.counters = m.checker.counters();
    stats.time_total = m.Elapsed();
    if (result.plan) result.plan->stats = stats;
    return result;
  };
  auto stopped = [&] {
    return m.Stopped() ? finish(PlannerStatus::kInterrupted, "stopped")
                       : finish(PlannerStatus::kTimeout, "the time limit ran out");
  };

  ManipulationConfiguration start =
      MakeConfiguration(problem_.hand, problem_.X_WO_start, problem_.start_grasp);
  ManipulationConfiguration goal =
      MakeConfiguration(problem_.hand, problem_.X_WO_goal, problem_.goal_grasp);
  const int n = problem_.hand.num_fingers();
  if (start.num_grasping() != n || goal.num_grasping() != n) {
    return finish(start.num_grasping() != n ? PlannerStatus::kInvalidStart
                                            : PlannerStatus::kInvalidGoal,
                  "the DMP planner explores GS_n: every finger must grasp at the start and "
                  "the goal");
  }
  if (const ValidityReport r = m.checker.Check(&start); !r.valid()) {
    return finish(PlannerStatus::kInvalidStart, "invalid start: " + r.Describe(problem_.hand));
  }
  if (const ValidityReport r = m.checker.Check(&goal); !r.valid()) {
    return finish(PlannerStatus::kInvalidGoal, "invalid goal: " + r.Describe(problem_.hand));
  }
  // Transfers keep the contacts and a regrasp needs the other fingers to be force closure:
  // unless the goal has the start's contacts, both must let some finger go.
  if (!SameContacts(start, goal)) {
    if (const ReleaseReport r = CheckReleasable(problem_.object, start, options_.validity);
        !r.any()) {
      return finish(PlannerStatus::kInvalidStart, "invalid start: " + r.Describe(problem_.hand));
    }
    if (const ReleaseReport r = CheckReleasable(problem_.object, goal, options_.validity);
        !r.any()) {
      return finish(PlannerStatus::kInvalidGoal, "invalid goal: " + r.Describe(problem_.hand));
    }
  }
  stats.start_goal_angle = RotationAngle(start.X_WO.linear().transpose() * goal.X_WO.linear());
  stats.regrasps_lower_bound = RegraspLowerBound(start, goal);
  graph.AddNode(start);
  graph.AddNode(goal);
  double next_progress = termination.progress_interval;

  std::vector<PlanStep> steps;
  while (true) {
    // Every failed decomposition blocks an edge, so this loop ends; the clock bounds it.
    if (m.TimeUp()) return stopped();
    const double graph_start = m.now();
    while (!graph.SameComponent(0, 1)) {
      if (termination.progress && m.Elapsed() >= next_progress) {
        termination.progress(
            {m.Elapsed(), graph.num_nodes(), graph.num_edges(), graph.num_components()});
        next_progress = m.Elapsed() + termination.progress_interval;
      }
      if (m.TimeUp()) {
        stats.time_graph += m.now() - graph_start;
        return stopped();
      }
      if (graph.num_nodes() >= options_.max_nodes) {
        stats.time_graph += m.now() - graph_start;
        return finish(PlannerStatus::kGraphLimit, "the graph reached max_nodes");
      }
      if (strategy_ == ConnectionStrategy::kTransferRegrasp || m.rng.Uniform01() < m.Alpha()) {
        m.Explore();
      } else {
        m.ConnectComponents();
      }
    }
    stats.time_graph += m.now() - graph_start;

    const double search_start = m.now();
    std::optional<std::vector<int>> path = graph.ShortestPath(0, 1);
    stats.time_search += m.now() - search_start;
    DEXPLAN_DEMAND(path.has_value());
    if (options_.shortcut_paths && m.strategy == ConnectionStrategy::kGsPaths) {
      const double shortcut_start = m.now();
      if (m.ShortcutPath(*path)) path = graph.ShortestPath(0, 1);
      DEXPLAN_DEMAND(path.has_value());
      stats.time_search += m.now() - shortcut_start;
    }

    const double decompose_start = m.now();
    std::optional<std::vector<PlanStep>> decomposed = m.decomposer.StepsOf(*path);
    stats.time_decompose += m.now() - decompose_start;
    if (!decomposed) continue;  // the failing edge is gone: build the graph further
    steps = std::move(*decomposed);
    break;
  }

  stats.regrasps_before_minimisation = CountRegrasps(steps);
  const double minimise_start = m.now();
  MinimiseRegrasps(&m.sequencer, &steps);
  RemoveRedundantRegrasps(&m.sequencer, &steps);
  stats.time_minimise = m.now() - minimise_start;
  const double length_scale = options_.metric.length_scale;
  stats.path_length_before_smoothing = ObjectPathLength(steps, length_scale);
  const double smooth_start = m.now();
  Smooth(&m.sequencer, &m.rng, options_.smoothing_options(), m.now, &steps);
  stats.time_smooth = m.now() - smooth_start;
  stats.path_length = ObjectPathLength(steps, length_scale);
  stats.regrasps = CountRegrasps(steps);
  stats.rotation_travelled = ObjectRotationTravelled(steps);
  stats.short_transfers = CountShortTransfers(steps);
  stats.min_friction = PlanCriticalFriction(steps, problem_.object, options_.validity.contact);
  stats.max_approach_angle = PlanMaxApproachAngle(steps, problem_.hand);

  Plan plan;
  plan.problem = problem_.name;
  plan.planner = std::string(name());
  plan.seed = seed_;
  plan.steps = std::move(steps);
  if (options_.validate_plan) {
    // The net under the planner's own checks: the independent validator re-checks the plan
    // more densely; a plan that fails it is never returned.
    const double validate_start = m.now();
    PlanValidationOptions validation;
    validation.contact = options_.validity.contact;
    validation.stop = [&m] { return m.TimeUp(); };
    const PlanValidationReport report = ValidatePlan(problem_, plan, validation);
    stats.time_validate = m.now() - validate_start;
    stats.min_eps_l1 = report.min_eps_l1;
    if (report.interrupted) {
      // An unchecked plan is never returned, and the limit bounds the check too.
      return m.Stopped()
                 ? finish(PlannerStatus::kInterrupted, "stopped during the final check of a plan")
                 : finish(PlannerStatus::kTimeout,
                          "the time limit ran out during the final check of a plan "
                          "(validate_plan); a longer limit would let it finish");
    }
    if (!report.passed) {
      return finish(PlannerStatus::kInvalidPlan,
                    fmt::format("the plan failed validation ({} failures), first: {}",
                                report.failures.size(), report.failures.front().Describe()));
    }
  }
  result.plan = std::move(plan);
  return finish(PlannerStatus::kSolved, "");
}

}  // namespace dexplan
