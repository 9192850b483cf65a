// SPDX-License-Identifier: BSD-3-Clause
// Planning primitives on the seed sphere task: validity of one GS_4 configuration, GS_4
// linear paths, regrasp plans, the final check of a whole plan.
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/problem.h"
#include "core/random.h"
#include "core/se3.h"
#include "planning/dmp_planner.h"
#include "planning/local_paths.h"
#include "planning/plan_validator.h"

namespace dexplan {
namespace {

struct SphereSetup {
  Problem problem = LoadProblem(DEXPLAN_SOURCE_DIR "/configs/problems/sphere_reorientation.yaml");
  ManipulationConfiguration start =
      MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
};

const SphereSetup& Setup() {
  static const SphereSetup setup;
  return setup;
}

// `start` moved by a random small pose change (up to `translation` m and `angle` rad), with
// every contact re-cast so that the fingertips keep near their world points, plus a random
// slide of up to `slide` rad on the sphere.
ManipulationConfiguration Perturbed(const SphereSetup& s, RandomGenerator* rng,
                                    double translation, double angle, double slide) {
  ManipulationConfiguration c = s.start;
  c.X_WO = RandomPoseNear(s.start.X_WO, translation, angle, rng);
  for (int f : c.GraspingFingers()) {
    const Eigen::Vector3d p_W = s.start.X_WO * s.start.contacts[f]->p_OS;
    Eigen::Vector3d u_O = c.X_WO.inverse() * p_W;
    u_O = u_O.normalized() + slide * rng->InBall(1.0);
    c.contacts[f] = s.problem.object.RadialRayCast(u_O);
  }
  return c;
}

// Valid perturbed configurations (IK solved), deterministic.
std::vector<ManipulationConfiguration> ValidConfigurations(ValidityChecker* checker, int n,
                                                           double translation, double angle,
                                                           double slide, std::uint64_t seed) {
  const SphereSetup& s = Setup();
  RandomGenerator rng(seed);
  std::vector<ManipulationConfiguration> out;
  while (static_cast<int>(out.size()) < n) {
    ManipulationConfiguration c = Perturbed(s, &rng, translation, angle, slide);
    if (checker->Check(&c).valid()) out.push_back(c);
  }
  return out;
}

void BM_ValidityGs4(benchmark::State& state) {
  const SphereSetup& s = Setup();
  ValidityChecker checker(s.problem.hand, s.problem.object);
  // Candidates as the planner meets them: a small step from a valid configuration, IK
  // warm-started from that configuration's joints.
  const auto base = ValidConfigurations(&checker, 64, 0.004, 0.1, 0.05, 1);
  RandomGenerator rng(2);
  std::vector<ManipulationConfiguration> candidates;
  for (int i = 0; i < 1024; ++i) {
    ManipulationConfiguration c = base[i % base.size()];
    const ManipulationConfiguration moved = Perturbed(s, &rng, 0.004, 0.1, 0.05);
    c.X_WO = moved.X_WO;
    c.contacts = moved.contacts;
    candidates.push_back(c);
  }
  std::size_t i = 0;
  std::int64_t valid = 0, total = 0;
  for (auto _ : state) {
    ManipulationConfiguration c = candidates[i++ % candidates.size()];
    const ValidityReport r = checker.Check(&c);
    valid += r.valid();
    ++total;
    benchmark::DoNotOptimize(r);
  }
  state.counters["valid_rate"] = static_cast<double>(valid) / static_cast<double>(total);
}
BENCHMARK(BM_ValidityGs4)->Unit(benchmark::kMicrosecond);

void BM_Gs4Path10cm(benchmark::State& state) {
  const SphereSetup& s = Setup();
  ValidityChecker checker(s.problem.hand, s.problem.object);
  SurfacePathFactory paths(s.problem.object);
  LocalPlanner planner(&checker, &paths);
  const auto configs = ValidConfigurations(&checker, 64, 0.006, 0.25, 0.1, 3);
  std::size_t i = 0;
  double travel = 0.0, seconds = 0.0;
  std::int64_t valid = 0, total = 0;
  for (auto _ : state) {
    const ManipulationConfiguration& a = configs[i % configs.size()];
    const ManipulationConfiguration& b = configs[(i + 1) % configs.size()];
    ++i;
    const auto t0 = std::chrono::steady_clock::now();
    const LocalPathResult r = planner.CheckLinearPath(a, b);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    valid += r.valid;
    ++total;
    // Object travel of the path: translation + rho * rotation (the fingertip-scale motion).
    travel += (a.X_WO.translation() - b.X_WO.translation()).norm() +
              s.problem.object.rho() * RotationAngle(a.X_WO.linear().transpose() * b.X_WO.linear());
    benchmark::DoNotOptimize(r);
  }
  state.counters["valid_rate"] = static_cast<double>(valid) / static_cast<double>(total);
  state.counters["mean_travel_mm"] = 1e3 * travel / static_cast<double>(total);
  state.counters["us_per_10cm"] = 1e6 * seconds * (0.1 / travel);
}
BENCHMARK(BM_Gs4Path10cm)->Unit(benchmark::kMicrosecond);

void BM_RegraspPlan(benchmark::State& state) {
  const SphereSetup& s = Setup();
  ValidityChecker checker(s.problem.hand, s.problem.object);
  SurfacePathFactory paths(s.problem.object);
  LocalPlanner planner(&checker, &paths);
  ManipulationConfiguration start = s.start;
  checker.Check(&start);
  // New contacts for the east finger: random directions within 40 degrees of its own.
  RandomGenerator rng(4);
  const int east = s.problem.hand.FindFinger("east");
  std::vector<SurfacePoint> targets;
  while (targets.size() < 64) {
    const Eigen::Vector3d u = start.contacts[east]->p_OS.normalized() + 0.7 * rng.InBall(1.0);
    if (auto p = s.problem.object.RadialRayCast(u)) targets.push_back(*p);
  }
  std::size_t i = 0;
  std::int64_t solved = 0, total = 0;
  for (auto _ : state) {
    const RegraspResult r = planner.PlanRegrasp(start, east, targets[i % targets.size()], i);
    ++i;
    solved += r.valid;
    ++total;
    benchmark::DoNotOptimize(r);
  }
  state.counters["success_rate"] = static_cast<double>(solved) / static_cast<double>(total);
}
BENCHMARK(BM_RegraspPlan)->Unit(benchmark::kMillisecond);

// The planner's final check (ValidatePlan with the planner's contact options) of the
// sphere plan of seed 1, which dexplan plan runs once per plan returned.
void BM_ValidateSpherePlan(benchmark::State& state) {
  const SphereSetup& s = Setup();
  const DmpPlannerOptions options;
  // Planned once: Google Benchmark calls this function several times.
  static const PlanResult result = DmpPlanner(s.problem, options, /*seed=*/1).Solve({});
  if (!result.plan) {
    state.SkipWithError("the sphere task did not plan");
    return;
  }
  const PlanValidationOptions validation = FinalCheckOptions(options);
  for (auto _ : state) {
    const PlanValidationReport report = ValidatePlan(s.problem, *result.plan, validation);
    if (!report.passed) state.SkipWithError("the plan failed its check");
    benchmark::DoNotOptimize(report);
  }
  state.counters["steps"] = static_cast<double>(result.plan->steps.size());
}
BENCHMARK(BM_ValidateSpherePlan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dexplan
