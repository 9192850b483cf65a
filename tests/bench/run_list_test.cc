// SPDX-License-Identifier: BSD-3-Clause
#include "bench/run_list.h"

#include <set>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/random.h"

namespace dexplan {
namespace {

TEST(RunListTest, SeedsDependOnBaseSeedAndIndex) {
  const auto runs = MakeRuns("sphere", 5, 42);
  ASSERT_EQ(runs.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(runs[i].run, i);
    EXPECT_EQ(runs[i].seed, DeriveSeed(42, i));
    EXPECT_EQ(runs[i].experiment, "sphere");
  }
  EXPECT_EQ(MakeRuns("other", 3, 42)[2].seed, runs[2].seed);
}

TEST(RunListTest, ShardsAreDisjointCoveringAndBalanced) {
  const auto runs = MakeRuns("x", 23, 1);
  std::multiset<int> covered;
  for (int k = 1; k <= 4; ++k) {
    const auto shard = SelectShard(runs, k, 4);
    EXPECT_GE(shard.size(), 5u);
    EXPECT_LE(shard.size(), 6u);
    for (const RunSpec& r : shard) covered.insert(r.run);
  }
  EXPECT_EQ(covered.size(), 23u);
  EXPECT_EQ(std::set<int>(covered.begin(), covered.end()).size(), 23u);
}

TEST(RunListTest, BadShardIsAnInputError) {
  const auto runs = MakeRuns("x", 3, 1);
  EXPECT_THROW(SelectShard(runs, 0, 2), InputError);
  EXPECT_THROW(SelectShard(runs, 3, 2), InputError);
  EXPECT_THROW(SelectShard(runs, 1, 0), InputError);
}

}  // namespace
}  // namespace dexplan
