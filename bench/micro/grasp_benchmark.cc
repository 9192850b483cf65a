// SPDX-License-Identifier: BSD-3-Clause
// Inner-loop cost of grasp analysis: the force-closure test (wrenches + rank + dense LP), as
// the planner calls it at every sampled path step, and the qhull-based eps_L1.
#include <cmath>
#include <span>
#include <vector>

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include "core/random.h"
#include "grasp/force_closure.h"
#include "grasp/quality.h"

namespace dexplan {
namespace {

constexpr int kGrasps = 256;

// Force-closure grasps of k contacts on a 3.5 cm sphere (the seed's ball), inward normals
// tilted by up to 0.3 rad, mu = 0.8; fixed seed. Rejection-sampled with the test itself.
std::vector<std::vector<PointContact>> ForceClosureGrasps(int k, int edges) {
  RandomGenerator rng(100 + k * 37 + edges);
  ContactModelOptions model;
  model.cone_edges = edges;
  WrenchScale scale;
  scale.rho = 0.035;
  ForceClosureWorkspace workspace;
  std::vector<std::vector<PointContact>> grasps;
  while (static_cast<int>(grasps.size()) < kGrasps) {
    std::vector<PointContact> contacts;
    for (int i = 0; i < k; ++i) {
      const Eigen::Vector3d u = rng.UnitVector();
      const Eigen::Vector3d axis = u.cross(rng.UnitVector()).normalized();
      const double tilt = rng.Uniform(0.0, 0.3);
      PointContact c;
      c.p_OC = 0.035 * u;
      c.n_O = (-std::cos(tilt) * u + std::sin(tilt) * axis).normalized();
      contacts.push_back(c);
    }
    if (TestForceClosure(contacts, model, scale, &workspace).force_closure) {
      grasps.push_back(contacts);
    }
  }
  return grasps;
}

using ForceClosureFunction = ForceClosureResult (*)(std::span<const PointContact>,
                                                    const ContactModelOptions&,
                                                    const WrenchScale&, ForceClosureWorkspace*);

void BM_ForceClosure(benchmark::State& state, int k, int edges,
                     ForceClosureFunction test = &TestForceClosure) {
  const auto grasps = ForceClosureGrasps(k, edges);
  ContactModelOptions model;
  model.cone_edges = edges;
  WrenchScale scale;
  scale.rho = 0.035;
  ForceClosureWorkspace workspace;
  std::size_t i = 0;
  long iterations = 0;
  for (auto _ : state) {
    const ForceClosureResult r = test(grasps[i++ % kGrasps], model, scale, &workspace);
    iterations += r.lp_iterations;
    benchmark::DoNotOptimize(r.d_star);
  }
  state.counters["wrenches"] = k * edges;
  state.counters["pivots"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}

void BM_ForceClosure_3x8(benchmark::State& state) { BM_ForceClosure(state, 3, 8); }
void BM_ForceClosure_4x8(benchmark::State& state) { BM_ForceClosure(state, 4, 8); }
void BM_ForceClosure_5x8(benchmark::State& state) { BM_ForceClosure(state, 5, 8); }
void BM_ForceClosure_4x16(benchmark::State& state) { BM_ForceClosure(state, 4, 16); }
BENCHMARK(BM_ForceClosure_3x8);
BENCHMARK(BM_ForceClosure_4x8);
BENCHMARK(BM_ForceClosure_5x8);
BENCHMARK(BM_ForceClosure_4x16);

// The implementation TestForceClosure() replaced (DenseLpSolver, lazy-product Gram), on the
// same grasps: old and new timed in one run, under the same machine load.
void BM_ForceClosureReference_4x8(benchmark::State& state) {
  BM_ForceClosure(state, 4, 8, &TestForceClosureReference);
}
BENCHMARK(BM_ForceClosureReference_4x8);

// The rank part alone (W W^T and its eigenvalues), to see its share of the test.
void BM_WrenchRank_4x8(benchmark::State& state) {
  const auto grasps = ForceClosureGrasps(4, 8);
  ContactModelOptions model;
  WrenchScale scale;
  scale.rho = 0.035;
  std::vector<WrenchMatrix> matrices;
  for (const auto& g : grasps) matrices.push_back(GraspWrenchMatrix(g, model, scale));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(WrenchRank(matrices[i++ % kGrasps], 1e-6));
}
BENCHMARK(BM_WrenchRank_4x8);

// eps_L1: the qhull hull of the 32 primitive wrenches (facets and the minimum facet distance).
void BM_EpsL1_4x8(benchmark::State& state) {
  const auto grasps = ForceClosureGrasps(4, 8);
  ContactModelOptions model;
  WrenchScale scale;
  scale.rho = 0.035;
  std::vector<WrenchMatrix> matrices;
  for (const auto& g : grasps) matrices.push_back(GraspWrenchMatrix(g, model, scale));
  std::size_t i = 0;
  for (auto _ : state) {
    const HullSummary hull = ComputeHull(matrices[i++ % kGrasps], /*compute_volume=*/false);
    benchmark::DoNotOptimize(hull.min_facet_distance);
  }
}
BENCHMARK(BM_EpsL1_4x8)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dexplan
