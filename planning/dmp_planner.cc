// SPDX-License-Identifier: BSD-3-Clause
#include "planning/dmp_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <unordered_set>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/random.h"
#include "core/se3.h"
#include "solvers/allocator_tuning.h"

namespace dexplan {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

PlanWaypoint Waypoint(const ManipulationConfiguration& c) { return {c.X_WO, c.q}; }

bool SameContact(const SurfacePoint& a, const SurfacePoint& b) {
  return (a.p_OS - b.p_OS).norm() < 1e-12;
}

}  // namespace

struct DmpPlanner::Impl {
  Impl(const Problem& p, const DmpPlannerOptions& o, std::uint64_t s, bool c)
      : problem(p),
        options(o),
        seed(s),
        classic(c),
        rng(s),
        checker(p.hand, p.object, o.validity),
        paths(p.object),
        local(&checker, &paths, o.local),
        projector(p.hand, p.object, o.projection),
        graph(o.metric) {}

  const Problem& problem;
  DmpPlannerOptions options;
  std::uint64_t seed;
  bool classic;  // ClassicPlanner: transfer-regrasp local planner, no GS_n paths
  RandomGenerator rng;
  ValidityChecker checker;
  SurfacePathFactory paths;
  LocalPlanner local;
  GsProjector projector;
  ManipulationGraph graph;
  std::vector<std::vector<ManipulationConfiguration>> gs_paths;  // payloads of GS_n edges
  std::vector<std::vector<PlanStep>> sequences;  // payloads of transfer-regrasp edges
  std::vector<ManipulationConfiguration> sequence_ends;  // where each sequence ends
  // Node pairs whose edge could not be turned into elementary motions (a GS_n edge that
  // cannot be decomposed, a transfer-regrasp edge that cannot be re-planned backwards).
  std::set<std::pair<int, int>> blocked;
  // connect_components() attempts made, as ConnectionKey(from, towards).
  std::unordered_set<std::uint64_t> tried_connections;
  // The lazy decomposition of the last A* path, edge by edge from the start, as far as it
  // got: after path edge k the plan had decomposed_prefix[k].steps_end steps of
  // decomposed_steps and reached node decomposed_prefix[k].node in configuration .end.
  struct DecomposedEdge {
    int edge;
    int node;
    std::size_t steps_end;
    ManipulationConfiguration end;
  };
  std::vector<DecomposedEdge> decomposed_prefix;
  std::vector<PlanStep> decomposed_steps;
  std::uint64_t regrasp_counter = 0;
  int samples = 0;
  double time_sampling = 0.0;
  Clock::time_point t0;
  Termination termination;

  // The planner stops min(50 ms, a quarter of the limit) early: that is the room the last
  // motion check or sample projection may take (up to ~80 ms on the pencil) before Solve
  // returns, so that it returns within the limit plus 5 % plus 50 ms.
  bool TimeUp() const {
    const double reserve = std::min(0.05, 0.25 * termination.time_limit);
    return Seconds(t0) >= termination.time_limit - reserve ||
           (termination.stop != nullptr && termination.stop->load());
  }

  double Alpha() const {
    return options.alpha_end + (options.alpha_start - options.alpha_end) *
                                   std::exp2(-graph.num_nodes() / options.alpha_half_life);
  }

  // ---- elementary motions as plan steps ---------------------------------------------

  static PlanStep TransferStep(const LocalPathResult& transfer) {
    PlanStep step;
    step.type = PlanStep::Type::kTransfer;
    step.contacts = transfer.configurations.front().contacts;
    for (const ManipulationConfiguration& c : transfer.configurations) {
      step.waypoints.push_back(Waypoint(c));
    }
    return step;
  }

  static PlanStep RegraspStep(const ManipulationConfiguration& before, const RegraspResult& r) {
    PlanStep step;
    step.type = PlanStep::Type::kRegrasp;
    step.contacts = before.contacts;
    step.contacts[r.finger].reset();
    step.finger = r.finger;
    step.from = *before.contacts[r.finger];
    step.to = *r.end.contacts[r.finger];
    PlanWaypoint w = Waypoint(before);
    for (const FingerJointVector& q : r.joint_path) {
      w.q[r.finger] = q;
      step.waypoints.push_back(w);
    }
    return step;
  }

  // Relocates the fingers of *current whose contacts differ from target's (the object stays
  // still) to target's contacts, one at a time in the first order that works: at each turn
  // the first pending finger whose regrasp succeeds moves, `first` (if pending) tried before
  // the others, which go in ascending order (the others' contacts, old or new, may be what
  // keeps the grasp force closure). Stops after `max_moves` relocations or when no pending
  // finger can move. Appends the regrasps; true if no finger is left pending.
  bool Relocate(ManipulationConfiguration* current, const ManipulationConfiguration& target,
                int first, int max_moves, std::vector<PlanStep>* steps, int* moves = nullptr) {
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
        const RegraspResult r = local.PlanRegrasp(*current, f, *target.contacts[f],
                                                  DeriveSeed(seed, ++regrasp_counter));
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

  // Elementary motions from one configuration towards another, as far as they got.
  struct Sequence {
    bool complete = false;         // reached the target configuration
    std::vector<PlanStep> steps;   // the motions that succeeded, in order
    ManipulationConfiguration end; // the configuration they reach (valid, in GS_n)
  };

  // Transfer from a's pose to b's with a's contacts, then relocate every finger whose
  // contact differs to b's (or the relocations first, at a's pose). When a motion fails the
  // sequence stops there, incomplete.
  Sequence TransferRegrasp(const ManipulationConfiguration& a, const ManipulationConfiguration& b,
                           bool transfer_first) {
    Sequence out;
    out.end = a;
    ManipulationConfiguration& current = out.end;
    auto transfer = [&]() {
      const LocalPathResult t = local.CheckTransfer(current, b.X_WO);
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

  // Both orders of TransferRegrasp; the first complete one, else the longer partial one
  // (the transfer-first one on a tie).
  Sequence TransferRegraspEitherOrder(const ManipulationConfiguration& a,
                                      const ManipulationConfiguration& b) {
    Sequence first = TransferRegrasp(a, b, true);
    if (first.complete || TimeUp()) return first;
    Sequence second = TransferRegrasp(a, b, false);
    if (second.complete || second.steps.size() > first.steps.size()) return second;
    return first;
  }

  static int CountRegrasps(const std::vector<PlanStep>& steps) {
    int regrasps = 0;
    for (const PlanStep& s : steps) regrasps += s.type == PlanStep::Type::kRegrasp;
    return regrasps;
  }

  // ---- Algorithm 1 ----------------------------------------------------------------

  std::optional<ManipulationConfiguration> SampleNode() {
    const HandModel& hand = problem.hand;
    GsSample sample;
    const Eigen::Vector3d lo = problem.X_WO_start.translation().cwiseMin(
                                   problem.X_WO_goal.translation()) -
                               Eigen::Vector3d::Constant(options.position_margin);
    const Eigen::Vector3d hi = problem.X_WO_start.translation().cwiseMax(
                                   problem.X_WO_goal.translation()) +
                               Eigen::Vector3d::Constant(options.position_margin);
    sample.X_WO.linear() = RandomRotation(&rng);
    for (int k = 0; k < 3; ++k) sample.X_WO.translation()[k] = rng.Uniform(lo[k], hi[k]);
    const double min_cos = std::cos(options.contact_cone_angle);
    const Eigen::Vector3d c_W = sample.X_WO * problem.object.reference_point();
    for (int f = 0; f < hand.num_fingers(); ++f) {
      Eigen::Vector3d towards = (hand.X_WH() * hand.finger(f).X_HB).translation() - c_W;
      towards.z() = 0.0;
      if (towards.norm() < 1e-9) towards = Eigen::Vector3d::UnitX();
      towards.normalize();
      Contact contact;
      contact.finger = f;
      bool found = false;
      for (int attempt = 0; attempt < 200 && !found; ++attempt) {
        if (problem.object.is_star_shaped()) {
          const Eigen::Vector3d d_W = rng.UnitVector();
          if (d_W.dot(towards) < min_cos) continue;
          const auto hit =
              problem.object.RadialRayCast(sample.X_WO.linear().transpose() * d_W);
          if (!hit) continue;
          contact.point = *hit;
        } else {
          contact.point = problem.object.SampleSurface(&rng);
          const Eigen::Vector3d d_W =
              (sample.X_WO * contact.point.p_OS - c_W).normalized();
          if (d_W.dot(towards) < min_cos) continue;
        }
        // The surface must face the finger too, or its distal link cannot approach it from
        // outside (the validity check's approach test).
        if ((sample.X_WO.linear() * contact.point.n_O).dot(towards) < min_cos) continue;
        found = true;
      }
      if (!found) return std::nullopt;
      sample.grasp.contacts.push_back(contact);
    }
    const GsProjectionResult projected = projector.Project(sample);
    if (projected.status != SolverStatus::kSuccess) return std::nullopt;
    ManipulationConfiguration node =
        MakeConfiguration(hand, projected.X_WO, projected.grasp);
    for (std::size_t j = 0; j < projected.grasp.contacts.size(); ++j) {
      node.q[projected.grasp.contacts[j].finger] = projected.q[j];
    }
    if (!checker.Check(&node).valid()) return std::nullopt;
    return node;
  }

  void Explore() {
    const Clock::time_point sampling_start = Clock::now();
    std::optional<ManipulationConfiguration> sample = SampleNode();
    ++samples;
    time_sampling += Seconds(sampling_start);
    if (!sample) return;
    const int id = graph.AddNode(std::move(*sample));
    if (classic) {
      ConnectByTransferRegrasp(id, graph.Nearest(graph.node(id), options.neighbors + 1));
    } else {
      ConnectByLinearPaths(id, graph.Nearest(graph.node(id), options.neighbors + 1));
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
    return !blocked.count({std::min(id, other), std::max(id, other)});
  }

  // The classic PRM's local planner (seed paper, Section III): node `id` is joined to those
  // `candidates` in other components within max_connection_distance by one transfer and
  // the relocations, in either order (TransferRegraspEitherOrder); only complete sequences
  // make edges.
  void ConnectByTransferRegrasp(int id, const std::vector<int>& candidates) {
    for (int other : candidates) {
      if (!Connectable(id, other)) continue;
      Sequence sequence = TransferRegraspEitherOrder(graph.node(other), graph.node(id));
      if (sequence.complete) AddSequenceEdge(other, id, std::move(sequence));
    }
  }

  // Joins node `id` by GS_n linear paths to those `candidates` that lie in other
  // components (re-checked after every new edge) within max_connection_distance.
  void ConnectByLinearPaths(int id, const std::vector<int>& candidates) {
    for (int other : candidates) {
      if (!Connectable(id, other)) continue;
      const double distance = graph.metric().Distance(graph.node(id), graph.node(other));
      LocalPathResult path = local.CheckLinearPath(graph.node(other), graph.node(id));
      if (!path.valid) continue;
      gs_paths.push_back(std::move(path.configurations));
      graph.AddEdge({other, id, GraphEdgeType::kGsPath, distance,
                     static_cast<int>(gs_paths.size()) - 1});
    }
  }

  // Adds a transfer-regrasp edge from u to v (a new node when v < 0) with these steps.
  int AddSequenceEdge(int u, int v, Sequence sequence) {
    const int regrasps = CountRegrasps(sequence.steps);
    sequences.push_back(std::move(sequence.steps));
    sequence_ends.push_back(std::move(sequence.end));
    graph.AddEdge({u, v, GraphEdgeType::kTransferRegrasp,
                   graph.metric().Distance(graph.node(u), graph.node(v)) +
                       options.regrasp_cost * regrasps,
                   static_cast<int>(sequences.size()) - 1});
    return v;
  }

  // connect_components(): picks a component (the start's or the goal's half of the time,
  // otherwise one uniformly among all), a random node u of it, and tries to join u to its
  // nearest nodes in other components by transfer + regrasps, both orders.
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
      if (blocked.count({std::min(u, v), std::max(u, v)})) continue;
      // A pair tried before would give the same motions again (only the finger paths'
      // random seeds differ): on the pencil most attempts were such repeats.
      if (!tried_connections.insert(ConnectionKey(u, v)).second) continue;
      Sequence sequence = TransferRegraspEitherOrder(graph.node(u), graph.node(v));
      if (sequence.complete) {
        AddSequenceEdge(u, v, std::move(sequence));
        return;
      }
      if (options.keep_partial_connections && !sequence.steps.empty() && !TimeUp() &&
          graph.metric().Distance(graph.node(u), sequence.end) > 1e-9) {
        // The motions that succeeded reach a valid GS_n configuration nearer v: keep it as
        // a node of u's component and try to join it to the others by GS_n paths. Where
        // that configuration is a node already (the same motions from another node of the
        // same stuck stretch: 80 % of these ends on the pencil), no node is added: it would
        // repeat that node's GS_n paths and their failures. The sequence then joins the
        // node only if it lies in another component.
        const std::vector<int> nearest = graph.Nearest(sequence.end, 1);
        if (!nearest.empty() &&
            graph.metric().Distance(graph.node(nearest[0]), sequence.end) <= 1e-9) {
          if (graph.SameComponent(u, nearest[0])) continue;
          AddSequenceEdge(u, nearest[0], std::move(sequence));
          return;
        }
        const int w = graph.AddNode(sequence.end);
        AddSequenceEdge(u, w, std::move(sequence));
        ConnectByLinearPaths(w, graph.NearestOutside(w, options.neighbors));
        return;
      }
    }
  }

  static std::uint64_t ConnectionKey(int u, int v) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(u)) << 32) |
           static_cast<std::uint32_t>(v);
  }

  // ---- decomposition ----------------------------------------------------------------

  bool Decompose(const std::vector<ManipulationConfiguration>& configs, int i, int j,
                 std::vector<PlanStep>* steps) {
    if (TimeUp()) return false;
    Sequence sequence = TransferRegraspEitherOrder(configs[i], configs[j]);
    if (sequence.complete) {
      steps->insert(steps->end(), sequence.steps.begin(), sequence.steps.end());
      return true;
    }
    const int n = static_cast<int>(configs.size()) - 1;
    if (j - i <= std::max(1, static_cast<int>(n * options.min_decomposition_fraction))) {
      return false;
    }
    const int mid = (i + j) / 2;
    return Decompose(configs, i, mid, steps) && Decompose(configs, mid, j, steps);
  }

  // The lazy decomposition of a GS_n path (docs/planning.md): from *current (at the path's
  // first pose, with whatever contacts the plan has reached) transfer as far along the path
  // as the current contacts allow (the furthest reachable checked pose, found by halving
  // the remaining part), then relocate one finger (the one that blocked the transfer first)
  // to the path's contact at that pose (or, failing that, to the path's contacts a little
  // further on), and repeat. If no finger can be relocated there, the transfer stops
  // earlier (halving back towards its start) and the relocation is tried at that pose
  // instead. Leaves *current at the path's last pose.
  bool DecomposeLazily(const std::vector<ManipulationConfiguration>& configs,
                       ManipulationConfiguration* current, std::vector<PlanStep>* steps) {
    const int n = static_cast<int>(configs.size()) - 1;
    int k = 0;
    // Relocations in a row without moving on: each finger may be relocated back and forth
    // between the targets below, so this bounds the loop.
    int stalls = 0;
    while (k < n) {
      if (TimeUp()) return false;
      const int k_before = k;
      int furthest = k;
      int blocking = -1;
      LocalPathResult transfer;
      for (int m = n; m > k; m = k + (m - k) / 2) {
        transfer = local.CheckTransfer(*current, configs[m].X_WO);
        if (transfer.valid) {
          furthest = m;
          break;
        }
        blocking = transfer.reason.finger;
        if (TimeUp()) return false;
      }
      if (furthest == n) {
        steps->push_back(TransferStep(transfer));
        *current = transfer.configurations.back();
        break;
      }
      // Stops to relocate at: the furthest pose reached, then halfway back, and so on; with
      // no transfer possible, the current pose.
      bool progressed = false;
      for (int stop = furthest; !progressed; stop = k + (stop - k) / 2) {
        ManipulationConfiguration at = *current;
        std::vector<PlanStep> motions;
        if (stop > k) {
          if (stop != furthest) transfer = local.CheckTransfer(*current, configs[stop].X_WO);
          if (!transfer.valid) continue;
          motions.push_back(TransferStep(transfer));
          at = transfer.configurations.back();
        }
        // Relocation targets: the path's contacts at this pose, then where they are
        // further on (at this pose the current contacts may already be the path's own).
        const int d = std::max(1, (n - stop) / 8);
        for (int target : {stop, stop + d, stop + 2 * d, stop + 4 * d}) {
          if (target > n || progressed) break;
          int moves = 0;
          std::vector<PlanStep> relocation;
          ManipulationConfiguration relocated = at;
          Relocate(&relocated, configs[target], blocking, 1, &relocation, &moves);
          if (moves == 0) continue;
          steps->insert(steps->end(), motions.begin(), motions.end());
          steps->insert(steps->end(), relocation.begin(), relocation.end());
          *current = relocated;
          k = stop;
          progressed = true;
        }
        if (stop == k || TimeUp()) break;
      }
      if (!progressed) return false;  // stuck: no relocation anywhere along the transfer
      stalls = k == k_before ? stalls + 1 : 0;
      if (stalls > 2 * current->num_fingers()) return false;
    }
    return true;
  }

  static bool SameContacts(const ManipulationConfiguration& a,
                           const ManipulationConfiguration& b) {
    for (int f = 0; f < a.num_fingers(); ++f) {
      if (a.contacts[f].has_value() != b.contacts[f].has_value()) return false;
      if (a.contacts[f] && !SameContact(*a.contacts[f], *b.contacts[f])) return false;
    }
    return true;
  }

  // A stored sequence run backwards: its motions reversed, in reverse order (a regrasp's
  // `from` and `to` swapped). Every check of a motion is a check of the configurations it
  // passes through, so the reverse of a valid sequence is valid.
  static std::vector<PlanStep> Reversed(const std::vector<PlanStep>& sequence) {
    std::vector<PlanStep> reversed(sequence.rbegin(), sequence.rend());
    for (PlanStep& step : reversed) {
      std::reverse(step.waypoints.begin(), step.waypoints.end());
      if (step.type == PlanStep::Type::kRegrasp) std::swap(step.from, step.to);
    }
    return reversed;
  }

  // Appends `sequence` (which starts in configuration `from` and ends in `to`) if the plan
  // is at `from`: the same object pose and contacts, and joints within 1e-7 rad (IK of the
  // same contacts from other warm starts); the sequence's first step then takes the plan's
  // joints exactly (continuity). *current becomes `to`.
  static bool Splice(std::vector<PlanStep> sequence, const ManipulationConfiguration& from,
                     const ManipulationConfiguration& to, ManipulationConfiguration* current,
                     std::vector<PlanStep>* steps) {
    if (sequence.empty() || !SameContacts(*current, from) ||
        !current->X_WO.isApprox(from.X_WO, 1e-12) ||
        !SameJoints(Waypoint(*current), sequence.front().waypoints.front(), 1e-7)) {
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

  // StepsOf with the lazy decomposition: the contacts the plan has reached are carried from
  // edge to edge, and relocated to a node's own only where a stored transfer-regrasp
  // sequence starts and at the goal.
  std::optional<std::vector<PlanStep>> StepsOfLazily(const std::vector<int>& path) {
    std::vector<PlanStep> steps;
    ManipulationConfiguration current = graph.node(0);
    int at = 0;  // the start node
    // The edges this path shares with the last decomposed one, from the start, are not
    // decomposed again: their steps and the configuration they reach are reused.
    std::size_t reused = 0;
    while (reused < path.size() && reused < decomposed_prefix.size() &&
           decomposed_prefix[reused].edge == path[reused]) {
      ++reused;
    }
    decomposed_prefix.resize(reused);
    if (reused > 0) {
      const DecomposedEdge& last = decomposed_prefix.back();
      steps.assign(decomposed_steps.begin(),
                   decomposed_steps.begin() + static_cast<std::ptrdiff_t>(last.steps_end));
      current = last.end;
      at = last.node;
    }
    for (std::size_t i = reused; i < path.size(); ++i) {
      const int e = path[i];
      const GraphEdge edge = graph.edge(e);
      const bool forward = edge.a == at;
      const int next = forward ? edge.b : edge.a;
      if (edge.type == GraphEdgeType::kGsPath) {
        std::vector<ManipulationConfiguration> configs = gs_paths[edge.payload];
        if (!forward) std::reverse(configs.begin(), configs.end());
        const std::size_t steps_before = steps.size();
        const ManipulationConfiguration reached = current;
        bool ok = DecomposeLazily(configs, &current, &steps);
        if (!ok && !SameContacts(reached, graph.node(at))) {
          // From the contacts reached this edge does not decompose: relocate to the node's
          // own contacts (those the edge was checked with) and decompose from there.
          steps.resize(steps_before);
          current = reached;
          ok = Relocate(&current, graph.node(at), -1, std::numeric_limits<int>::max(), &steps) &&
               DecomposeLazily(configs, &current, &steps);
        }
        if (!ok) {
          decomposed_steps = std::move(steps);
          Block(e);
          return std::nullopt;
        }
      } else {
        // The stored sequence, forwards or run backwards, from where it starts: the plan
        // is there, or gets there by relocating the fingers whose carried contacts differ.
        std::vector<PlanStep> stored = forward ? sequences[edge.payload]
                                               : Reversed(sequences[edge.payload]);
        const ManipulationConfiguration& from =
            forward ? graph.node(at) : sequence_ends[edge.payload];
        const ManipulationConfiguration& to =
            forward ? sequence_ends[edge.payload] : graph.node(next);
        bool ok = Splice(stored, from, to, &current, &steps);
        if (!ok && !SameContacts(current, from)) {
          ManipulationConfiguration relocated = current;
          std::vector<PlanStep> relocation;
          if (Relocate(&relocated, from, -1, std::numeric_limits<int>::max(), &relocation) &&
              Splice(std::move(stored), from, to, &relocated, &relocation)) {
            steps.insert(steps.end(), relocation.begin(), relocation.end());
            current = relocated;
            ok = true;
          }
        }
        if (!ok) {
          // Else from the contacts reached straight to the next node, planned afresh.
          Sequence sequence = TransferRegraspEitherOrder(current, graph.node(next));
          if (!sequence.complete) {
            decomposed_steps = std::move(steps);
            Block(e);
            return std::nullopt;
          }
          steps.insert(steps.end(), sequence.steps.begin(), sequence.steps.end());
          current = sequence.end;
        }
      }
      at = next;
      decomposed_prefix.push_back({e, next, steps.size(), current});
    }
    decomposed_steps = steps;
    // The goal's own contacts.
    if (!Relocate(&current, graph.node(1), -1, std::numeric_limits<int>::max(), &steps)) {
      if (!path.empty()) Block(path.back());
      return std::nullopt;
    }
    return steps;
  }

  // Removes an edge that could not be turned into elementary motions, and keeps its ends
  // from being joined again the same way.
  void Block(int e) {
    const GraphEdge& edge = graph.edge(e);
    blocked.insert({std::min(edge.a, edge.b), std::max(edge.a, edge.b)});
    graph.RemoveEdge(e);
  }

  // The steps of the A* path, or nullopt (with the failing edge blocked) if a GS_n edge
  // cannot be decomposed.
  std::optional<std::vector<PlanStep>> StepsOf(const std::vector<int>& path) {
    std::vector<PlanStep> steps;
    int at = 0;  // the start node
    for (int e : path) {
      const GraphEdge& edge = graph.edge(e);
      const bool forward = edge.a == at;
      const int next = forward ? edge.b : edge.a;
      if (edge.type == GraphEdgeType::kTransferRegrasp) {
        if (!forward) {
          // Transfer-regrasp sequences are stored from a to b; plan the reverse afresh.
          Sequence sequence = TransferRegraspEitherOrder(graph.node(at), graph.node(next));
          const bool ok = sequence.complete;
          if (ok) steps.insert(steps.end(), sequence.steps.begin(), sequence.steps.end());
          if (!ok) {
            Block(e);
            return std::nullopt;
          }
        } else {
          const auto& seq = sequences[edge.payload];
          steps.insert(steps.end(), seq.begin(), seq.end());
        }
      } else {
        std::vector<ManipulationConfiguration> configs = gs_paths[edge.payload];
        if (!forward) std::reverse(configs.begin(), configs.end());
        if (!Decompose(configs, 0, static_cast<int>(configs.size()) - 1, &steps)) {
          Block(e);
          return std::nullopt;
        }
      }
      at = next;
    }
    return steps;
  }

  // The configuration a step starts from.
  static ManipulationConfiguration StartOf(const PlanStep& step) {
    ManipulationConfiguration c;
    c.X_WO = step.waypoints.front().X_WO;
    c.q = step.waypoints.front().q;
    c.contacts = step.contacts;
    if (step.type == PlanStep::Type::kRegrasp) c.contacts[step.finger] = step.from;
    return c;
  }

  // Re-plans steps [first, last) from `current` with their own targets (a transfer's end
  // pose, a regrasp's finger and new contact); appends to *out. False if one fails.
  bool Replay(const std::vector<PlanStep>& steps, std::size_t first, std::size_t last,
              ManipulationConfiguration current, std::vector<PlanStep>* out) {
    for (std::size_t i = first; i < last; ++i) {
      if (TimeUp()) return false;
      const PlanStep& step = steps[i];
      if (step.type == PlanStep::Type::kTransfer) {
        const LocalPathResult t = local.CheckTransfer(current, step.waypoints.back().X_WO);
        if (!t.valid) return false;
        out->push_back(TransferStep(t));
        current = t.configurations.back();
      } else {
        const RegraspResult r = local.PlanRegrasp(current, step.finger, step.to,
                                                  DeriveSeed(seed, ++regrasp_counter));
        if (!r.valid) return false;
        out->push_back(RegraspStep(current, r));
        current = r.end;
      }
    }
    return true;
  }

  // Makes re-planned steps end exactly where the next step of the plan starts, if they end
  // at its pose (and contacts) with joints within 1e-7 rad; false otherwise. The joints
  // differ because IK of the same contacts ran from other warm starts: near ill-conditioned
  // configurations by up to ~1e-6 rad, a jump at the step boundary that ValidatePlan
  // rejects (a classic sphere plan of the benchmark seeds did that, 2.1e-6 rad). A last
  // transfer takes the next step's joints; a last regrasp takes them for its finger only
  // (the others hold still during it, within 1e-7 rad of the next step's).
  static bool StitchTo(const PlanWaypoint& next, std::vector<PlanStep>* replayed) {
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

  // Removes relocations that are not needed: a regrasp of finger f followed later by another
  // regrasp of f is dropped when the steps in between, re-planned with f still on its old
  // contact, and the later regrasp (now from the old contact) all remain valid.
  int RemoveRedundantRegrasps(std::vector<PlanStep>* steps) {
    int removed = 0;
    for (std::size_t k = 0; k < steps->size();) {
      const PlanStep& first = (*steps)[k];
      std::size_t m = k + 1;
      while (m < steps->size() && !((*steps)[m].type == PlanStep::Type::kRegrasp &&
                                    (*steps)[m].finger == first.finger)) {
        ++m;
      }
      if (first.type != PlanStep::Type::kRegrasp || m >= steps->size() || TimeUp()) {
        ++k;
        continue;
      }
      std::vector<PlanStep> replayed;
      if (Replay(*steps, k + 1, m + 1, StartOf(first), &replayed) &&
          (m + 1 >= steps->size() || StitchTo((*steps)[m + 1].waypoints.front(), &replayed))) {
        steps->erase(steps->begin() + static_cast<std::ptrdiff_t>(k),
                     steps->begin() + static_cast<std::ptrdiff_t>(m) + 1);
        steps->insert(steps->begin() + static_cast<std::ptrdiff_t>(k), replayed.begin(),
                      replayed.end());
        ++removed;
        continue;  // the same position now holds the next step
      }
      ++k;
    }
    return removed;
  }

  // Object path length over the transfers (NodeMetric's pose distance between consecutive
  // waypoints: metres of translation + length_scale per radian of rotation).
  double ObjectPathLength(const std::vector<PlanStep>& steps) const {
    double length = 0.0;
    for (const PlanStep& step : steps) {
      if (step.type != PlanStep::Type::kTransfer) continue;
      for (std::size_t k = 1; k < step.waypoints.size(); ++k) {
        length += PoseDistance(step.waypoints[k - 1].X_WO, step.waypoints[k].X_WO,
                               options.metric.length_scale);
      }
    }
    return length;
  }

  static bool SameJoints(const PlanWaypoint& a, const PlanWaypoint& b, double tolerance) {
    for (std::size_t f = 0; f < a.q.size(); ++f) {
      if ((a.q[f] - b.q[f]).lpNorm<Eigen::Infinity>() > tolerance) return false;
    }
    return true;
  }

  // Shortcutting (the seed paper's last step): a random window of steps with at least two
  // transfers is replaced by its relocations (same fingers, same new contacts, same order)
  // at the window's first pose followed by one straight transfer to its last pose, or by
  // that transfer first and the relocations at the last pose, when every re-planned motion
  // is valid, the window ends in the same configuration and the object path gets shorter.
  // Finger paths inside regrasps are shortened by OMPL's simplifier as they are planned.
  // Tries `smoothing_attempts` windows (deterministic), within `smoothing_time`.
  int Smooth(std::vector<PlanStep>* steps) {
    const Clock::time_point smooth_start = Clock::now();
    int accepted = 0;
    for (int attempt = 0; attempt < options.smoothing_attempts; ++attempt) {
      if (TimeUp() || Seconds(smooth_start) >= options.smoothing_time) break;
      const std::size_t n = steps->size();
      if (n < 2) break;
      const std::size_t i = rng.UniformIndex(n - 1);
      // i < j <= n - 1, windows of at most smoothing_window steps: short windows succeed
      // far more often (their relocations are near each other), and repeated ones add up.
      const std::size_t span = std::min<std::size_t>(
          n - 1 - i, static_cast<std::size_t>(options.smoothing_window) - 1);
      const std::size_t j = i + 1 + rng.UniformIndex(span);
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
      const bool transfer_first = rng.Uniform01() < 0.5;
      plan.insert(transfer_first ? plan.begin() : plan.end(), transfer);
      std::vector<PlanStep> replayed;
      if (!Replay(plan, 0, plan.size(), StartOf((*steps)[i]), &replayed)) continue;
      const PlanWaypoint& old_end = (*steps)[j].waypoints.back();
      const PlanWaypoint& new_end = replayed.back().waypoints.back();
      if (!new_end.X_WO.isApprox(old_end.X_WO, 1e-12) || !SameJoints(new_end, old_end, 1e-7)) {
        continue;
      }
      const auto window_begin = steps->begin() + static_cast<std::ptrdiff_t>(i);
      const auto window_end = steps->begin() + static_cast<std::ptrdiff_t>(j) + 1;
      const double old_length = ObjectPathLength({window_begin, window_end});
      if (!(ObjectPathLength(replayed) < old_length - 1e-9)) continue;
      replayed.back().waypoints.back() = old_end;  // the next step starts exactly there
      steps->erase(window_begin, window_end);
      steps->insert(steps->begin() + static_cast<std::ptrdiff_t>(i), replayed.begin(),
                    replayed.end());
      ++accepted;
    }
    return accepted;
  }

  // Merges consecutive regrasps of one finger into one relocation when that is feasible.
  int MinimiseRegrasps(std::vector<PlanStep>* steps) {
    int merged = 0;
    for (std::size_t i = 0; i + 1 < steps->size();) {
      PlanStep& a = (*steps)[i];
      const PlanStep& b = (*steps)[i + 1];
      if (a.type != PlanStep::Type::kRegrasp || b.type != PlanStep::Type::kRegrasp ||
          a.finger != b.finger) {
        ++i;
        continue;
      }
      ManipulationConfiguration before;
      before.X_WO = a.waypoints.front().X_WO;
      before.q = a.waypoints.front().q;
      before.contacts = a.contacts;
      before.contacts[a.finger] = a.from;
      const RegraspResult r = local.PlanRegrasp(before, a.finger, b.to,
                                                DeriveSeed(seed, ++regrasp_counter));
      if (!r.valid) {
        ++i;
        continue;
      }
      PlanStep replacement = RegraspStep(before, r);
      // Keep the joints the next step starts from (the second regrasp's end).
      if (SameContact(replacement.to, b.to)) {
        a = std::move(replacement);
        a.waypoints.back() = b.waypoints.back();
        steps->erase(steps->begin() + static_cast<std::ptrdiff_t>(i) + 1);
        ++merged;
      } else {
        ++i;
      }
    }
    return merged;
  }
};

DmpPlanner::DmpPlanner(const Problem& problem, const DmpPlannerOptions& options,
                       std::uint64_t seed)
    : DmpPlanner(problem, options, seed, false) {}

DmpPlanner::DmpPlanner(const Problem& problem, const DmpPlannerOptions& options,
                       std::uint64_t seed, bool classic) {
  options.Validate();
  if (options.tune_allocator) TuneAllocatorForSolvers();
  impl_ = std::make_unique<Impl>(problem, options, seed, classic);
}

DmpPlanner::~DmpPlanner() = default;

PlanResult DmpPlanner::Solve(const Termination& termination) {
  Impl& m = *impl_;
  m.t0 = Clock::now();
  m.termination = termination;
  m.local.SetStop([&m] { return m.TimeUp(); });
  PlanResult result;
  Plan& plan = result.plan;
  plan.problem = m.problem.name;
  plan.planner = m.classic ? "classic" : "dmp";
  plan.seed = m.seed;
  auto finish = [&](PlannerStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    plan.stats.nodes = m.graph.num_nodes();
    plan.stats.edges = m.graph.num_edges();
    plan.stats.components = m.graph.num_components();
    plan.stats.samples = m.samples;
    plan.stats.time_sampling = m.time_sampling;
    plan.stats.counters = m.checker.counters();
    plan.stats.time_total = Seconds(m.t0);
    return result;
  };

  ManipulationConfiguration start =
      MakeConfiguration(m.problem.hand, m.problem.X_WO_start, m.problem.start_grasp);
  ManipulationConfiguration goal =
      MakeConfiguration(m.problem.hand, m.problem.X_WO_goal, m.problem.goal_grasp);
  const int n = m.problem.hand.num_fingers();
  if (start.num_grasping() != n || goal.num_grasping() != n) {
    return finish(start.num_grasping() != n ? PlannerStatus::kInvalidStart
                                            : PlannerStatus::kInvalidGoal,
                  "the DMP planner explores GS_n: every finger must grasp at the start and "
                  "the goal");
  }
  if (const ValidityReport r = m.checker.Check(&start); !r.valid()) {
    return finish(PlannerStatus::kInvalidStart, "invalid start: " + r.Describe(m.problem.hand));
  }
  if (const ValidityReport r = m.checker.Check(&goal); !r.valid()) {
    return finish(PlannerStatus::kInvalidGoal, "invalid goal: " + r.Describe(m.problem.hand));
  }
  m.graph.AddNode(start);
  m.graph.AddNode(goal);
  double next_progress = termination.progress_interval;

  while (true) {
    // Every failed decomposition blocks an edge, so this loop ends; the clock bounds it.
    if (m.TimeUp()) {
      const bool stopped = termination.stop != nullptr && termination.stop->load();
      return finish(stopped ? PlannerStatus::kInterrupted : PlannerStatus::kTimeout,
                    stopped ? "stopped" : "the time limit ran out");
    }
    const Clock::time_point graph_start = Clock::now();
    while (!m.graph.SameComponent(0, 1)) {
      if (termination.progress && Seconds(m.t0) >= next_progress) {
        termination.progress({Seconds(m.t0), m.graph.num_nodes(), m.graph.num_edges(),
                              m.graph.num_components()});
        next_progress = Seconds(m.t0) + termination.progress_interval;
      }
      if (m.TimeUp()) {
        plan.stats.time_graph += Seconds(graph_start);
        const bool stopped = termination.stop != nullptr && termination.stop->load();
        return finish(stopped ? PlannerStatus::kInterrupted : PlannerStatus::kTimeout,
                      stopped ? "stopped" : "the time limit ran out");
      }
      if (m.graph.num_nodes() >= m.options.max_nodes) {
        plan.stats.time_graph += Seconds(graph_start);
        return finish(PlannerStatus::kGraphLimit, "the graph reached max_nodes");
      }
      if (m.classic || m.rng.Uniform01() < m.Alpha()) {
        m.Explore();
      } else {
        m.ConnectComponents();
      }
    }
    plan.stats.time_graph += Seconds(graph_start);

    const Clock::time_point search_start = Clock::now();
    const std::optional<std::vector<int>> path = m.graph.ShortestPath(0, 1);
    plan.stats.time_search += Seconds(search_start);
    DEXPLAN_DEMAND(path.has_value());

    const Clock::time_point decompose_start = Clock::now();
    std::optional<std::vector<PlanStep>> steps =
        m.options.decomposition == DecompositionMethod::kLazy ? m.StepsOfLazily(*path)
                                                              : m.StepsOf(*path);
    plan.stats.time_decompose += Seconds(decompose_start);
    if (!steps) {
      continue;  // the failing edge is gone: build the graph further
    }
    plan.steps = std::move(*steps);
    break;
  }

  plan.stats.regrasps_before_minimisation = plan.num_regrasps();
  const Clock::time_point minimise_start = Clock::now();
  m.MinimiseRegrasps(&plan.steps);
  m.RemoveRedundantRegrasps(&plan.steps);
  plan.stats.time_minimise = Seconds(minimise_start);
  plan.stats.path_length_before_smoothing = m.ObjectPathLength(plan.steps);
  const Clock::time_point smooth_start = Clock::now();
  m.Smooth(&plan.steps);
  plan.stats.time_smooth = Seconds(smooth_start);
  plan.stats.path_length = m.ObjectPathLength(plan.steps);
  plan.stats.regrasps = plan.num_regrasps();
  return finish(PlannerStatus::kSolved, "");
}

}  // namespace dexplan
