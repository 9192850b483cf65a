// SPDX-License-Identifier: BSD-3-Clause
// Inner-loop costs of the core models: finger FK + Jacobian, object queries.
#include <vector>

#include <benchmark/benchmark.h>

#include "core/hand_loader.h"
#include "core/hand_model.h"
#include "core/object_model.h"
#include "core/random.h"

namespace dexplan {
namespace {

const HandModel& Hand() {
  static const HandModel hand =
      LoadHandFile(DEXPLAN_SOURCE_DIR "/configs/hands/four_finger_hand.yaml");
  return hand;
}

std::vector<FingerJointVector> RandomConfigurations(int finger, int n) {
  RandomGenerator rng(1);
  const HandModel& hand = Hand();
  std::vector<FingerJointVector> out;
  for (int i = 0; i < n; ++i) {
    FingerJointVector q(hand.num_joints(finger));
    for (int k = 0; k < q.size(); ++k) {
      q[k] = rng.Uniform(hand.finger(finger).joints[k].lower, hand.finger(finger).joints[k].upper);
    }
    out.push_back(q);
  }
  return out;
}

void BM_FingerKinematicsAndJacobian(benchmark::State& state) {
  const HandModel& hand = Hand();
  const auto qs = RandomConfigurations(0, 1024);
  FingerData data;
  FingerJacobian J(3, hand.num_joints(0));
  std::size_t i = 0;
  for (auto _ : state) {
    UpdateFingerKinematics(hand, 0, qs[i++ & 1023], &data);
    FingertipJacobian(data, &J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_FingerKinematicsAndJacobian);

void BM_RadialRayCast(benchmark::State& state) {
  const ObjectModel sphere("sphere", MakeIcosphere(0.035, static_cast<int>(state.range(0))));
  RandomGenerator rng(2);
  std::vector<Eigen::Vector3d> dirs;
  for (int i = 0; i < 1024; ++i) dirs.push_back(rng.UnitVector());
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sphere.RadialRayCast(dirs[i++ & 1023]));
  state.counters["triangles"] = sphere.num_triangles();
}
BENCHMARK(BM_RadialRayCast)->Arg(2)->Arg(3)->Arg(4);

void BM_FindClosestPoint(benchmark::State& state) {
  const ObjectModel sphere("sphere", MakeIcosphere(0.035, static_cast<int>(state.range(0))));
  RandomGenerator rng(3);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 1024; ++i) points.push_back(rng.UnitVector() * rng.Uniform(0.03, 0.04));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sphere.FindClosestPoint(points[i++ & 1023]));
  state.counters["triangles"] = sphere.num_triangles();
}
BENCHMARK(BM_FindClosestPoint)->Arg(2)->Arg(3)->Arg(4);

}  // namespace
}  // namespace dexplan

BENCHMARK_MAIN();
