// SPDX-License-Identifier: BSD-3-Clause
// Inner-loop costs of the core models: finger FK + Jacobian, object queries.
#include <memory>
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

// Mesh queries on icospheres of radius 35 mm, subdivision level range(0): 320, 1,280, 5,120,
// 20,480 and 81,920 faces. Each query has a brute-force twin (the reference loop over all
// faces that the tree must reproduce bit for bit), so one run gives the ratio.
const ObjectModel& Sphere(int level) {
  static std::vector<std::unique_ptr<ObjectModel>> spheres(8);
  if (!spheres[level]) {
    spheres[level] = std::make_unique<ObjectModel>("sphere", MakeIcosphere(0.035, level));
  }
  return *spheres[level];
}

std::vector<Eigen::Vector3d> RayDirections() {
  RandomGenerator rng(2);
  std::vector<Eigen::Vector3d> dirs;
  for (int i = 0; i < 1024; ++i) dirs.push_back(rng.UnitVector());
  return dirs;
}

std::vector<Eigen::Vector3d> NearSurfacePoints() {
  RandomGenerator rng(3);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 1024; ++i) points.push_back(rng.UnitVector() * rng.Uniform(0.03, 0.04));
  return points;
}

// Lines of the tangent-plane chart: through a point of the tangent plane at a surface point,
// within 5 mm of it, along the inward normal there.
struct ChartLine {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;
};
std::vector<ChartLine> ChartLines() {
  RandomGenerator rng(4);
  std::vector<ChartLine> lines;
  for (int i = 0; i < 1024; ++i) {
    const Eigen::Vector3d n = rng.UnitVector();
    const Eigen::Vector3d t = n.unitOrthogonal();
    const Eigen::Vector3d origin = 0.035 * n + rng.Uniform(-0.005, 0.005) * t +
                                   rng.Uniform(-0.005, 0.005) * n.cross(t);
    lines.push_back({origin, -n});
  }
  return lines;
}

void BM_RadialRayCast(benchmark::State& state) {
  const ObjectModel& sphere = Sphere(static_cast<int>(state.range(0)));
  const std::vector<Eigen::Vector3d> dirs = RayDirections();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sphere.RadialRayCast(dirs[i++ & 1023]));
  state.counters["triangles"] = sphere.num_triangles();
}
BENCHMARK(BM_RadialRayCast)->DenseRange(2, 6);

void BM_RadialRayCastBruteForce(benchmark::State& state) {
  const ObjectModel& sphere = Sphere(static_cast<int>(state.range(0)));
  const std::vector<Eigen::Vector3d> dirs = RayDirections();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(internal::RadialRayCastBruteForce(sphere, dirs[i++ & 1023]));
  }
  state.counters["triangles"] = sphere.num_triangles();
}
BENCHMARK(BM_RadialRayCastBruteForce)->DenseRange(2, 6);

void BM_FindClosestPoint(benchmark::State& state) {
  const ObjectModel& sphere = Sphere(static_cast<int>(state.range(0)));
  const std::vector<Eigen::Vector3d> points = NearSurfacePoints();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sphere.FindClosestPoint(points[i++ & 1023]));
  state.counters["triangles"] = sphere.num_triangles();
}
BENCHMARK(BM_FindClosestPoint)->DenseRange(2, 6);

void BM_FindClosestPointBruteForce(benchmark::State& state) {
  const ObjectModel& sphere = Sphere(static_cast<int>(state.range(0)));
  const std::vector<Eigen::Vector3d> points = NearSurfacePoints();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(internal::FindClosestPointBruteForce(sphere, points[i++ & 1023]));
  }
  state.counters["triangles"] = sphere.num_triangles();
}
BENCHMARK(BM_FindClosestPointBruteForce)->DenseRange(2, 6);

void BM_NearestLineCrossing(benchmark::State& state) {
  const ObjectModel& sphere = Sphere(static_cast<int>(state.range(0)));
  const std::vector<ChartLine> lines = ChartLines();
  std::size_t i = 0;
  for (auto _ : state) {
    const ChartLine& line = lines[i++ & 1023];
    benchmark::DoNotOptimize(sphere.NearestLineCrossing(line.origin, line.direction, 1e-12));
  }
  state.counters["triangles"] = sphere.num_triangles();
}
BENCHMARK(BM_NearestLineCrossing)->DenseRange(2, 6);

void BM_NearestLineCrossingBruteForce(benchmark::State& state) {
  const ObjectModel& sphere = Sphere(static_cast<int>(state.range(0)));
  const std::vector<ChartLine> lines = ChartLines();
  std::size_t i = 0;
  for (auto _ : state) {
    const ChartLine& line = lines[i++ & 1023];
    benchmark::DoNotOptimize(
        internal::NearestLineCrossingBruteForce(sphere, line.origin, line.direction, 1e-12));
  }
  state.counters["triangles"] = sphere.num_triangles();
}
BENCHMARK(BM_NearestLineCrossingBruteForce)->DenseRange(2, 6);

}  // namespace
}  // namespace dexplan

BENCHMARK_MAIN();
