// SPDX-License-Identifier: BSD-3-Clause
#include "bench/run_list.h"

#include <fmt/format.h>

#include "core/errors.h"
#include "core/random.h"

namespace dexplan {

std::vector<RunSpec> MakeRuns(const std::string& experiment, int runs, std::uint64_t base_seed) {
  std::vector<RunSpec> out;
  out.reserve(runs > 0 ? runs : 0);
  for (int i = 0; i < runs; ++i) {
    out.push_back({experiment, i, DeriveSeed(base_seed, static_cast<std::uint64_t>(i))});
  }
  return out;
}

std::vector<RunSpec> SelectShard(const std::vector<RunSpec>& runs, int shard, int num_shards) {
  if (num_shards < 1 || shard < 1 || shard > num_shards) {
    throw InputError(fmt::format("--shard: expected K/N with 1 <= K <= N, got {}/{}", shard,
                                 num_shards));
  }
  std::vector<RunSpec> out;
  for (std::size_t j = 0; j < runs.size(); ++j) {
    if (static_cast<int>(j % num_shards) + 1 == shard) out.push_back(runs[j]);
  }
  return out;
}

}  // namespace dexplan
