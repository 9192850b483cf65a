// SPDX-License-Identifier: BSD-3-Clause
#include "core/random.h"

#include <set>

#include <gtest/gtest.h>

namespace dexplan {
namespace {

TEST(RandomGeneratorTest, SameSeedSameSequence) {
  RandomGenerator a(123), b(123), c(124);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Uniform01();
    EXPECT_EQ(x, b.Uniform01());
    differs = differs || x != c.Uniform01();
  }
  EXPECT_TRUE(differs);
}

TEST(RandomGeneratorTest, Mt19937_64IsTheStandardOne) {
  // The C++ standard fixes the 10000th output of mt19937_64 default-seeded (5489).
  RandomGenerator rng(5489);
  std::uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = rng.NextU64();
  EXPECT_EQ(x, 9981545732273789042ULL);
}

TEST(RandomGeneratorTest, DistributionMoments) {
  RandomGenerator rng(9);
  const int n = 200000;
  double sum = 0, sum_sq = 0, normal_sum = 0, normal_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
    const double g = rng.Normal();
    normal_sum += g;
    normal_sq += g * g;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum_sq / n - 0.25, 1.0 / 12.0, 0.005);
  EXPECT_NEAR(normal_sum / n, 0.0, 0.01);
  EXPECT_NEAR(normal_sq / n, 1.0, 0.01);
}

TEST(RandomGeneratorTest, UnitVectorsAndBall) {
  RandomGenerator rng(5);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int inner = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d u = rng.UnitVector();
    EXPECT_NEAR(u.norm(), 1.0, 1e-12);
    mean += u / n;
    const Eigen::Vector3d b = rng.InBall(2.0);
    EXPECT_LE(b.norm(), 2.0);
    inner += b.norm() < 1.0;
  }
  EXPECT_LT(mean.norm(), 0.03);
  EXPECT_NEAR(static_cast<double>(inner) / n, 1.0 / 8.0, 0.01);  // volume ratio (1/2)^3
}

TEST(RandomGeneratorTest, UniformIndexCoversRange) {
  RandomGenerator rng(1);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t k = rng.UniformIndex(7);
    ASSERT_LT(k, 7u);
    seen.insert(k);
  }
  EXPECT_EQ(seen.size(), 7u);
}

TEST(DeriveSeedTest, DependsOnBaseAndIndexOnly) {
  EXPECT_EQ(DeriveSeed(1, 0), DeriveSeed(1, 0));
  std::set<std::uint64_t> seeds;
  for (std::uint64_t base : {0ULL, 1ULL, 2ULL}) {
    for (std::uint64_t i = 0; i < 100; ++i) seeds.insert(DeriveSeed(base, i));
  }
  EXPECT_EQ(seeds.size(), 300u);
}

}  // namespace
}  // namespace dexplan
