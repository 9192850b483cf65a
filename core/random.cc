// SPDX-License-Identifier: BSD-3-Clause
#include "core/random.h"

#include <cmath>

namespace dexplan {

double RandomGenerator::Uniform01() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

std::uint64_t RandomGenerator::UniformIndex(std::uint64_t n) {
  // Rejection sampling removes the modulo bias.
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return x % n;
}

double RandomGenerator::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = Uniform(-1.0, 1.0);
    v = Uniform(-1.0, 1.0);
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * factor;
  has_spare_normal_ = true;
  return u * factor;
}

Eigen::Vector3d RandomGenerator::UnitVector() {
  Eigen::Vector3d v;
  double norm = 0.0;
  do {
    v = Eigen::Vector3d(Normal(), Normal(), Normal());
    norm = v.norm();
  } while (norm < 1e-12);
  return v / norm;
}

Eigen::Vector3d RandomGenerator::InBall(double radius) {
  return UnitVector() * (radius * std::cbrt(Uniform01()));
}

std::uint64_t DeriveSeed(std::uint64_t base_seed, std::uint64_t index) {
  std::uint64_t z = base_seed + 0x9e3779b97f4a7c15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace dexplan
