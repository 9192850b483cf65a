// SPDX-License-Identifier: BSD-3-Clause
// Finger IK (fast LM backend, Ipopt backend, KDL's LMA as the peer) on the seed hand's
// 3-joint finger and on a 4-joint (redundant) Allegro-like index finger, and GS_4 sample
// projection. Each benchmark runs one pass over a fixed, seeded input set per iteration and
// reports the per-solve median (counter median_us / median_ms, measured solve by solve: wall
// clock for the fast IK and KDL, thread CPU time for Ipopt and the projection) and the
// success rate; Google Benchmark's own time is the whole pass.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <memory>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "bench/micro/allegro_index_hand.h"
#include "core/errors.h"
#include "core/hand_loader.h"
#include "core/hand_model.h"
#include "core/problem.h"
#include "core/random.h"
#include "core/se3.h"
#include "grasp/contact_model.h"
#include "grasp/force_closure.h"
#include "grasp/wrench.h"
#include "solvers/finger_ik.h"
#include "solvers/gs_projection.h"
#include "solvers/ipopt_finger_ik.h"

namespace dexplan {
namespace {

constexpr int kFinger = 0;            // east; the four seed fingers are identical
constexpr int kNumTargets = 10000;    // cold targets and warm path steps
constexpr int kNumIpoptTargets = 1000;  // Ipopt: the first 1000 of the same sets
constexpr double kSuccessResidual = 1e-6;  // m

using Clock = std::chrono::steady_clock;

// Thread CPU time (s): the per-solve measure of the millisecond-scale benchmarks (Ipopt,
// projection), which a loaded 2-core machine would otherwise stretch by time slicing. The
// microsecond-scale solves use the wall clock: a time slice rarely interrupts one of them,
// and the median ignores those that are.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

const HandModel& Hand() {
  static const HandModel hand =
      LoadHandFile(DEXPLAN_SOURCE_DIR "/configs/hands/four_finger_hand.yaml");
  return hand;
}

const HandModel& Allegro() {
  static const HandModel hand = AllegroIndexHand();
  return hand;
}

// One input set of an IK benchmark: fingertip targets of one finger and the reference
// configuration (the initial guess) of each solve.
struct IkInputs {
  const HandModel* hand = nullptr;
  int finger = 0;
  std::vector<Eigen::Vector3d> targets;
  // Empty: the targets are a path, each step solved from the previous step's solution
  // (targets[0], its start, is solved from mid-range and not timed).
  std::vector<FingerJointVector> q_refs;
};

// FK images of `count` uniformly random in-limit configurations (`seed`): reachable
// targets. Appends the configurations to `q_true` if not null.
std::vector<Eigen::Vector3d> ReachableTargets(const HandModel& hand, int finger, int count,
                                              std::uint64_t seed,
                                              std::vector<FingerJointVector>* q_true = nullptr) {
  const FingerJointVector lower = hand.LowerLimits(finger), upper = hand.UpperLimits(finger);
  RandomGenerator rng(seed);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i) {
    FingerJointVector q(lower.size());
    for (int k = 0; k < q.size(); ++k) q[k] = rng.Uniform(lower[k], upper[k]);
    out.push_back(FingertipPosition(hand, finger, q));
    if (q_true != nullptr) q_true->push_back(q);
  }
  return out;
}

// Seed hand, cold: reachable targets (seed 7), each solved from mid-range.
const IkInputs& ColdInputs() {
  static const IkInputs inputs = [] {
    IkInputs in{&Hand(), kFinger, ReachableTargets(Hand(), kFinger, kNumTargets, 7), {}};
    in.q_refs.assign(kNumTargets, Hand().MidConfiguration(kFinger));
    return in;
  }();
  return inputs;
}

// Seed hand, warm: a reachable path (seed 8), a random walk in joint space inside the
// limits whose fingertip moves at most 1 mm per step.
const IkInputs& WarmInputs() {
  static const IkInputs inputs = [] {
    const HandModel& hand = Hand();
    const FingerJointVector lower = hand.LowerLimits(kFinger), upper = hand.UpperLimits(kFinger);
    RandomGenerator rng(8);
    FingerJointVector q = hand.MidConfiguration(kFinger);
    IkInputs in{&hand, kFinger, {FingertipPosition(hand, kFinger, q)}, {}};
    std::vector<Eigen::Vector3d>& out = in.targets;
    while (static_cast<int>(out.size()) < kNumTargets + 1) {
      FingerJointVector next = q;
      for (int k = 0; k < q.size(); ++k) next[k] += rng.Uniform(-0.02, 0.02);
      next = next.cwiseMax(lower).cwiseMin(upper);
      Eigen::Vector3d p = FingertipPosition(hand, kFinger, next);
      while ((p - out.back()).norm() > 1e-3) {
        next = 0.5 * (next + q);
        p = FingertipPosition(hand, kFinger, next);
      }
      q = next;
      out.push_back(p);
    }
    return in;
  }();
  return inputs;
}

// The 4-joint finger: reachable targets (seed 12). Cold: each solved from mid-range. Warm:
// from the configuration the target came from, every joint moved by 0.05 rad up or down
// (random signs, seed 13) and clamped into its limits. Cold and warm share the targets.
const IkInputs& AllegroInputs(bool warm) {
  static const std::array<IkInputs, 2> inputs = [] {
    const HandModel& hand = Allegro();
    std::vector<FingerJointVector> q_true;
    IkInputs cold{&hand, 0, ReachableTargets(hand, 0, kNumTargets, 12, &q_true), {}};
    cold.q_refs.assign(kNumTargets, hand.MidConfiguration(0));
    IkInputs perturbed = cold;
    RandomGenerator rng(13);
    for (int i = 0; i < kNumTargets; ++i) {
      FingerJointVector& q = perturbed.q_refs[i];
      q = q_true[i];
      for (int k = 0; k < q.size(); ++k) q[k] += rng.Uniform01() < 0.5 ? -0.05 : 0.05;
      q = q.cwiseMax(hand.LowerLimits(0)).cwiseMin(hand.UpperLimits(0));
    }
    return std::array<IkInputs, 2>{cold, perturbed};
  }();
  return inputs[warm ? 1 : 0];
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(p * values.size()));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

bool Succeeded(const IkInputs& in, const FingerJointVector& q, const Eigen::Vector3d& target) {
  return (FingertipPosition(*in.hand, in.finger, q) - target).norm() <= kSuccessResidual &&
         in.hand->WithinLimits(in.finger, q);
}

// Per-solve statistics of one pass over an input set, written as the counters.
struct IkTally {
  std::vector<double> times_us;
  int successes = 0;
  double iterations = 0.0;
  double ref_distance = 0.0;  // sum over the successes of |q − q_ref| (rad)

  void Clear() {
    times_us.clear();
    successes = 0;
    iterations = ref_distance = 0.0;
  }
  void Report(benchmark::State& state, bool with_ref_distance) const {
    const double count = static_cast<double>(times_us.size());
    state.counters["median_us"] = Median(times_us);
    state.counters["p99_us"] = Percentile(times_us, 0.99);
    state.counters["success_rate"] = successes / count;
    state.counters["mean_iterations"] = iterations / count;
    // Redundant chains: how close to q_ref the solutions are (the objective of the IK).
    if (with_ref_distance) {
      state.counters["mean_ref_distance"] = successes > 0 ? ref_distance / successes : 0.0;
    }
    state.counters["solves"] = count;
  }
};

// Solves the first `count` targets of `in` and sets the counters.
void RunIk(benchmark::State& state, FingerIkSolver* solver, const IkInputs& in, int count,
           bool cpu_clock = false) {
  const bool path = in.q_refs.empty();
  const FingerJointVector q_mid = in.hand->MidConfiguration(in.finger);
  IkTally tally;
  tally.times_us.reserve(count);
  for (auto _ : state) {
    tally.Clear();
    FingerJointVector q_prev = q_mid;
    if (path) q_prev = solver->Solve(in.targets[0], q_mid).q;  // the path's first point
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d& target = path ? in.targets[i + 1] : in.targets[i];
      const FingerJointVector& q_ref = path ? q_prev : in.q_refs[i];
      const auto start = Clock::now();
      const double cpu_start = cpu_clock ? ThreadCpuSeconds() : 0.0;
      const FingerIkResult result = solver->Solve(target, q_ref);
      const double cpu_stop = cpu_clock ? ThreadCpuSeconds() : 0.0;
      const auto stop = Clock::now();
      benchmark::DoNotOptimize(result.q.data());
      tally.times_us.push_back(
          cpu_clock ? 1e6 * (cpu_stop - cpu_start)
                    : std::chrono::duration<double, std::micro>(stop - start).count());
      if (Succeeded(in, result.q, target)) {
        ++tally.successes;
        tally.ref_distance += (result.q - q_ref).norm();
      }
      tally.iterations += result.iterations;
      if (path) q_prev = result.q;
    }
  }
  tally.Report(state, in.hand->num_joints(in.finger) > 3);
}

void BM_IkWarm(benchmark::State& state) {
  FastFingerIk solver(Hand(), kFinger);
  RunIk(state, &solver, WarmInputs(), kNumTargets);
}
BENCHMARK(BM_IkWarm)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_IkCold(benchmark::State& state) {
  FastFingerIk solver(Hand(), kFinger);
  RunIk(state, &solver, ColdInputs(), kNumTargets);
}
BENCHMARK(BM_IkCold)->Unit(benchmark::kMillisecond)->Iterations(3);

// Unreachable targets (seed 11): 12-20 cm from the finger base in random directions (the
// finger reaches at most 10.5 cm). What a reachability test of a random contact costs when
// it fails: every restart and the closest-point descent run.
void BM_IkUnreachable(benchmark::State& state) {
  const HandModel& hand = Hand();
  const Eigen::Vector3d p_WB = (hand.X_WH() * hand.finger(kFinger).X_HB).translation();
  RandomGenerator rng(11);
  std::vector<Eigen::Vector3d> targets;
  for (int i = 0; i < 1000; ++i) {
    targets.push_back(p_WB + rng.Uniform(0.12, 0.2) * rng.UnitVector());
  }
  FastFingerIk solver(hand, kFinger);
  const FingerJointVector q_mid = hand.MidConfiguration(kFinger);
  std::vector<double> times_us;
  int infeasible = 0;
  for (auto _ : state) {
    times_us.clear();
    infeasible = 0;
    for (const Eigen::Vector3d& target : targets) {
      const auto start = Clock::now();
      const FingerIkResult result = solver.Solve(target, q_mid);
      const auto stop = Clock::now();
      times_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
      if (result.status == SolverStatus::kInfeasible) ++infeasible;
    }
  }
  state.counters["median_us"] = Median(times_us);
  state.counters["infeasible_rate"] = static_cast<double>(infeasible) / targets.size();
}
BENCHMARK(BM_IkUnreachable)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_IkCombinedCold(benchmark::State& state) {
  CombinedFingerIk solver(Hand(), kFinger);
  RunIk(state, &solver, ColdInputs(), kNumTargets);
}
BENCHMARK(BM_IkCombinedCold)->Unit(benchmark::kMillisecond)->Iterations(1);

// Arg 0: cold (from mid-range, no warm start); arg 1: warm (path steps, previous solution
// and multipliers). The first 1000 targets of the same sets.
void BM_IkIpopt(benchmark::State& state) {
  const bool warm = state.range(0) == 1;
  FingerIkOptions options;
  options.ipopt_warm_start = warm;
  IpoptFingerIk solver(Hand(), kFinger, options);
  RunIk(state, &solver, warm ? WarmInputs() : ColdInputs(), kNumIpoptTargets,
        /*cpu_clock=*/true);
}
BENCHMARK(BM_IkIpopt)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

KDL::Frame ToKdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2),
                                  R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

// The finger as a KDL chain: a fixed segment to the first joint frame, then per joint a
// rotation about its axis followed by the fixed offset to the next joint frame (the tip
// point after the last).
KDL::Chain KdlChain(const HandModel& hand, int finger) {
  const FingerModel& f = hand.finger(finger);
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed),
                                ToKdl(hand.X_WH() * f.X_HB * f.joints[0].X_PJ)));
  for (int k = 0; k < f.num_joints(); ++k) {
    const Eigen::Vector3d& a = f.joints[k].axis_J;
    const Eigen::Isometry3d next =
        k + 1 < f.num_joints() ? f.joints[k + 1].X_PJ
                               : Eigen::Isometry3d(Eigen::Translation3d(f.p_LT));
    chain.addSegment(KDL::Segment(
        KDL::Joint(KDL::Vector::Zero(), KDL::Vector(a.x(), a.y(), a.z()), KDL::Joint::RotAxis),
        ToKdl(next)));
  }
  return chain;
}

// KDL's LMA solver on every target of `in`, from its q_ref (not a path), position only.
// Sets the counters of RunIk; mean_iterations is KDL's own count.
void RunKdl(benchmark::State& state, const IkInputs& in) {
  DEXPLAN_DEMAND(!in.q_refs.empty());
  const HandModel& hand = *in.hand;
  const KDL::Chain chain = KdlChain(hand, in.finger);
  const int n = static_cast<int>(chain.getNrOfJoints());
  // Check the chain against our FK once.
  {
    KDL::ChainFkSolverPos_recursive fk(chain);
    const FingerJointVector q = hand.MidConfiguration(in.finger);
    KDL::JntArray jq(n);
    for (int k = 0; k < n; ++k) jq(k) = q[k];
    KDL::Frame X;
    fk.JntToCart(jq, X);
    const Eigen::Vector3d p(X.p.x(), X.p.y(), X.p.z());
    if ((p - FingertipPosition(hand, in.finger, q)).norm() > 1e-12) {
      state.SkipWithError("KDL chain does not match the hand's FK");
      return;
    }
  }
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1.0, 1.0, 1.0, 0.0, 0.0, 0.0;  // position only
  KDL::ChainIkSolverPos_LMA ik(chain, weights, /*eps=*/1e-9, /*maxiter=*/500,
                               /*eps_joints=*/1e-15);
  KDL::JntArray q_init(n), q_out(n);
  FingerJointVector q(n);
  IkTally tally;
  tally.times_us.reserve(in.targets.size());
  for (auto _ : state) {
    tally.Clear();
    for (std::size_t i = 0; i < in.targets.size(); ++i) {
      const Eigen::Vector3d& target = in.targets[i];
      for (int k = 0; k < n; ++k) q_init(k) = in.q_refs[i][k];
      const KDL::Frame goal(KDL::Vector(target.x(), target.y(), target.z()));
      const auto start = Clock::now();
      ik.CartToJnt(q_init, goal, q_out);
      const auto stop = Clock::now();
      tally.times_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
      for (int k = 0; k < n; ++k) q[k] = q_out(k);
      if (Succeeded(in, q, target)) {
        ++tally.successes;
        tally.ref_distance += (q - in.q_refs[i]).norm();
      }
      tally.iterations += ik.lastNrOfIter;
    }
  }
  tally.Report(state, n > 3);
}

void BM_KdlLma(benchmark::State& state) { RunKdl(state, ColdInputs()); }
BENCHMARK(BM_KdlLma)->Unit(benchmark::kMillisecond)->Iterations(1);

// The 4-joint finger (AllegroIndexHand) beside KDL on the same targets. Arg 0: cold
// (from mid-range); arg 1: warm (from the true configuration moved 0.05 rad per joint).
void BM_Ik4Joint(benchmark::State& state) {
  FastFingerIk solver(Allegro(), 0);
  RunIk(state, &solver, AllegroInputs(state.range(0) == 1), kNumTargets);
}
BENCHMARK(BM_Ik4Joint)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_KdlLma4Joint(benchmark::State& state) {
  RunKdl(state, AllegroInputs(state.range(0) == 1));
}
BENCHMARK(BM_KdlLma4Joint)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

const Problem& SphereProblem() {
  static const Problem problem =
      LoadProblem(DEXPLAN_SOURCE_DIR "/configs/problems/sphere_reorientation.yaml");
  return problem;
}

// Random GS_4 samples for the seed hand and sphere (seed 9). Arg 0 ("uniform"): object
// position uniform in a 2 cm ball around the start position, uniformly random orientation,
// contacts uniform on the surface. Arg 1 ("facing"): same pose distribution, each finger's
// contact direction uniform within 60 degrees of the horizontal direction from the object
// centre to that finger's base (the side of the object the finger can reach).
std::vector<GsSample> Gs4Samples(bool facing, int count) {
  const Problem& problem = SphereProblem();
  const ObjectModel& object = problem.object;
  RandomGenerator rng(facing ? 10 : 9);
  std::vector<GsSample> samples;
  for (int i = 0; i < count; ++i) {
    GsSample sample;
    sample.X_WO = Eigen::Isometry3d::Identity();
    sample.X_WO.linear() = RandomRotation(&rng);
    sample.X_WO.translation() = problem.X_WO_start.translation() + rng.InBall(0.02);
    for (int finger = 0; finger < problem.hand.num_fingers(); ++finger) {
      Contact contact;
      contact.finger = finger;
      if (facing) {
        Eigen::Vector3d towards_base =
            (problem.hand.X_WH() * problem.hand.finger(finger).X_HB).translation() -
            sample.X_WO.translation();
        towards_base.z() = 0.0;
        towards_base.normalize();
        Eigen::Vector3d d_W;
        do {
          d_W = rng.UnitVector();
        } while (d_W.dot(towards_base) < std::cos(std::numbers::pi / 3.0));
        contact.point = *object.RadialRayCast(sample.X_WO.linear().transpose() * d_W);
      } else {
        contact.point = object.SampleSurface(&rng);
      }
      sample.grasp.contacts.push_back(contact);
    }
    samples.push_back(sample);
  }
  return samples;
}

// Arg 0: the sample distribution (above); arg 1: the method, 0 Ipopt, 1 Newton (Ipopt when
// it fails). Both methods see the same samples, so their success rates, times and mean
// distances to the samples compare directly.
void BM_ProjectGs4(benchmark::State& state) {
  const bool facing = state.range(0) == 1;
  const Problem& problem = SphereProblem();
  const int count = 200;
  const std::vector<GsSample> samples = Gs4Samples(facing, count);
  GsProjectionOptions options;
  options.method = state.range(1) == 1 ? ProjectionMethod::kNewton : ProjectionMethod::kIpopt;
  GsProjector projector(problem.hand, problem.object, options);
  ForceClosureWorkspace workspace;
  const ContactModelOptions model;
  const WrenchScale scale = WrenchScale::FromObject(problem.object);
  std::vector<double> times_ms;
  int successes = 0, force_closure = 0, newton = 0, newton_converged = 0;
  double total_s = 0.0, iterations = 0.0, distance = 0.0, newton_iterations = 0.0;
  for (auto _ : state) {
    times_ms.clear();
    successes = force_closure = newton = newton_converged = 0;
    total_s = iterations = distance = newton_iterations = 0.0;
    for (const GsSample& sample : samples) {
      const double start = ThreadCpuSeconds();
      const GsProjectionResult result = projector.Project(sample);
      bool valid = false;
      if (result.status == SolverStatus::kSuccess) {
        std::vector<PointContact> contacts;
        for (const Contact& c : result.grasp.contacts) {
          contacts.push_back({c.point.p_OS, -c.point.n_O});
        }
        valid = TestForceClosure(contacts, model, scale, &workspace).force_closure;
      }
      const double seconds = ThreadCpuSeconds() - start;
      times_ms.push_back(1e3 * seconds);
      total_s += seconds;
      iterations += result.iterations;
      if (result.status == SolverStatus::kSuccess) {
        ++successes;
        distance += result.distance;
      }
      if (result.newton) {
        ++newton;
        newton_iterations += result.newton_iterations;
        if (result.converged) ++newton_converged;
      }
      if (valid) ++force_closure;
    }
  }
  state.counters["median_ms"] = Median(times_ms);
  state.counters["p90_ms"] = Percentile(times_ms, 0.9);
  state.counters["success_rate"] = static_cast<double>(successes) / count;
  state.counters["force_closure_rate"] = static_cast<double>(force_closure) / count;
  state.counters["fc_samples_per_cpu_s"] = force_closure / total_s;
  state.counters["mean_iterations"] = iterations / count;
  state.counters["newton_rate"] = static_cast<double>(newton) / count;
  state.counters["newton_converged"] = newton > 0 ? static_cast<double>(newton_converged) / newton : 0.0;
  state.counters["newton_iterations"] = newton > 0 ? newton_iterations / newton : 0.0;
  state.counters["mean_distance"] = successes > 0 ? distance / successes : 0.0;
}
BENCHMARK(BM_ProjectGs4)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace dexplan
