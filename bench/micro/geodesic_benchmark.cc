// SPDX-License-Identifier: BSD-3-Clause
// Surface paths: heat-method geodesics (factorisation, distance + path query) on a
// 10k-vertex icosphere, and radial paths (construction, evaluation) on the seed objects.
#include <vector>

#include <benchmark/benchmark.h>

#include "core/object_model.h"
#include "core/random.h"
#include "solvers/heat_geodesic.h"
#include "solvers/surface_path.h"

namespace dexplan {
namespace {

// MakeIcosphere(1.0, 5): 10242 vertices, 20480 triangles.
const ObjectModel& Icosphere10k() {
  static const ObjectModel sphere("sphere", MakeIcosphere(1.0, 5));
  return sphere;
}

// The seed problems' objects (configs/problems/*.yaml).
const ObjectModel& SeedObject(int which) {
  static const ObjectModel sphere("sphere", MakeIcosphere(0.035, 3));
  static const ObjectModel box("box", MakeBox(Eigen::Vector3d(0.05, 0.04, 0.03)));
  static const ObjectModel pencil("pencil", MakePencil(0.16, 0.012, 0.025));
  return which == 0 ? sphere : (which == 1 ? box : pencil);
}

std::vector<SurfacePoint> Samples(const ObjectModel& object, int n, std::uint64_t seed) {
  RandomGenerator rng(seed);
  std::vector<SurfacePoint> out;
  for (int i = 0; i < n; ++i) out.push_back(object.SampleSurface(&rng));
  return out;
}

// Cotangent Laplacian + mass matrix, CHOLMOD analyse + factorise of M + tL and pinned L.
void BM_GeodesicFactorise(benchmark::State& state) {
  const ObjectModel& sphere = Icosphere10k();
  for (auto _ : state) {
    HeatGeodesicSolver solver(sphere);
    benchmark::DoNotOptimize(solver.status());
  }
  state.counters["vertices"] = sphere.num_vertices();
}
BENCHMARK(BM_GeodesicFactorise)->Unit(benchmark::kMillisecond);

// One distance solve (heat + Poisson) from a new source, and the path trace to a target.
void BM_GeodesicDistanceAndPath(benchmark::State& state) {
  const ObjectModel& sphere = Icosphere10k();
  HeatGeodesicSolver solver(sphere);
  const auto points = Samples(sphere, 256, 31);
  std::size_t i = 0;
  double successes = 0.0;
  double queries = 0.0;
  for (auto _ : state) {
    const GeodesicPathResult path = solver.ComputePath(points[i & 255], points[(i + 1) & 255]);
    i += 2;
    successes += path.status == SolverStatus::kSuccess ? 1.0 : 0.0;
    queries += 1.0;
    benchmark::DoNotOptimize(path.length);
  }
  state.counters["success_rate"] = successes / queries;
}
BENCHMARK(BM_GeodesicDistanceAndPath)->Unit(benchmark::kMillisecond);

// The trace alone, on a fixed distance field.
void BM_GeodesicTrace(benchmark::State& state) {
  const ObjectModel& sphere = Icosphere10k();
  HeatGeodesicSolver solver(sphere);
  const auto points = Samples(sphere, 257, 32);
  const GeodesicDistanceField field = solver.ComputeDistance(points[256]);
  std::size_t i = 0;
  for (auto _ : state) {
    const GeodesicPathResult path = solver.TracePath(field, points[i++ & 255]);
    benchmark::DoNotOptimize(path.length);
  }
}
BENCHMARK(BM_GeodesicTrace)->Unit(benchmark::kMicrosecond);

// Radial path construction (the plane-cut face walk) on the seed sphere, box, pencil.
void BM_RadialPathMake(benchmark::State& state) {
  const ObjectModel& object = SeedObject(static_cast<int>(state.range(0)));
  SurfacePathFactory factory(object);
  const auto points = Samples(object, 256, 33);
  std::size_t i = 0;
  double segments = 0.0;
  for (auto _ : state) {
    const SurfacePathResult result = factory.MakePath(points[i & 255], points[(i + 1) & 255]);
    i += 2;
    segments += result.path.num_points() - 1;
    benchmark::DoNotOptimize(result.path.length());
  }
  state.counters["segments"] = benchmark::Counter(segments, benchmark::Counter::kAvgIterations);
  state.counters["triangles"] = object.num_triangles();
}
BENCHMARK(BM_RadialPathMake)->Arg(0)->Arg(1)->Arg(2);

// SurfacePath::Evaluate at random s (binary search + lerp) on a radial path of the sphere.
void BM_SurfacePathEvaluate(benchmark::State& state) {
  const ObjectModel& object = SeedObject(0);
  SurfacePathFactory factory(object);
  const auto points = Samples(object, 2, 34);
  const SurfacePath path = factory.MakePath(points[0], points[1]).path;
  RandomGenerator rng(35);
  std::vector<double> s(1024);
  for (double& v : s) v = rng.Uniform01();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(path.Evaluate(s[i++ & 1023]));
  state.counters["points"] = path.num_points();
}
BENCHMARK(BM_SurfacePathEvaluate);

}  // namespace
}  // namespace dexplan
