// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dexplan {

/// One run of a benchmark: which experiment, which repetition, and its seed.
struct RunSpec {
  std::string experiment;
  int run = 0;             ///< 0-based repetition index within the experiment
  std::uint64_t seed = 0;  ///< DeriveSeed(base_seed, run)
};

/// The runs of an experiment: `runs` repetitions, run i seeded with DeriveSeed(base_seed, i),
/// so a run's seed depends only on the base seed and its index.
std::vector<RunSpec> MakeRuns(const std::string& experiment, int runs, std::uint64_t base_seed);

/// The K-th of N slices of a run list (1 <= shard <= num_shards): run j belongs to shard
/// (j mod N) + 1, so the slices are disjoint, cover the list and are balanced to one run.
/// Throws InputError if the shard numbers are out of range.
std::vector<RunSpec> SelectShard(const std::vector<RunSpec>& runs, int shard, int num_shards);

}  // namespace dexplan
