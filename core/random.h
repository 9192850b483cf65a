// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace dexplan {

/// The random source of every stochastic choice in dexplan: one seed fixes a whole run.
///
/// Wraps std::mt19937_64, whose output sequence the C++ standard fixes. The distributions
/// are written here instead of using <random>'s, whose output the standard leaves to each
/// library implementation: a seed must give the same run with any standard library.
class RandomGenerator {
 public:
  /// Creates a generator whose whole output is fixed by `seed`.
  explicit RandomGenerator(std::uint64_t seed) : engine_(seed) {}

  /// Next raw 64-bit value.
  std::uint64_t NextU64() { return engine_(); }
  /// Uniform in [0, 1), 53 bits of resolution.
  double Uniform01();
  /// Uniform in [lo, hi). Precondition: lo <= hi.
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  /// Uniform integer in [0, n). Precondition: n > 0.
  std::uint64_t UniformIndex(std::uint64_t n);
  /// Standard normal sample (Marsaglia polar method).
  double Normal();
  /// Uniformly distributed unit vector in R^3.
  Eigen::Vector3d UnitVector();
  /// Uniform sample in the ball of the given radius in R^3.
  Eigen::Vector3d InBall(double radius);

 private:
  std::mt19937_64 engine_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

/// Derives a well-mixed seed for stream `index` from `base_seed` (SplitMix64 finaliser), so
/// that run i of a benchmark has a seed that depends only on the base seed and i.
std::uint64_t DeriveSeed(std::uint64_t base_seed, std::uint64_t index);

}  // namespace dexplan
