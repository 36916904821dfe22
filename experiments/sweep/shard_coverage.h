// Which shards of a K/N split (`vfe sweep --shard K/N`, experiments/monte_carlo.h) a set of merged
// trials lacks, so that `vfe merge` can refuse an incomplete merge and say what to rerun.
//
// Trial t of sweep point p belongs to drive group g = t / trials_per_drive(p); groups are numbered
// globally over the points in order (G = sum of the earlier points' ceil(trials / trials_per_drive)
// + g), and shard K of N holds the groups with G % N == K - 1.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "experiments/results/results_file.h"

namespace vfe::experiments {

struct ShardGap {
  int shard = 0;                     // K (1-based)
  std::int64_t trials_expected = 0;  // trials of shard K
  std::int64_t trials_present = 0;   // of them, in the merged set
  std::string path;                  // the input file that claimed to be shard K/N; empty: none
};

// The shards of an N-way split (N >= 1) that miss trials, in order of K. `header` gives the trial
// count per point and, through its resolved config, trials_per_drive; `present` holds the (point,
// trial) keys of the merged rows; `files` maps K to the input file of shard K/N. Throws
// std::runtime_error if the resolved config lacks trials_per_drive.
std::vector<ShardGap> FindShardGaps(const ResultsHeader& header, int shard_count,
                                    const std::set<std::pair<std::int64_t, std::int64_t>>& present,
                                    const std::map<int, std::string>& files);

// One line per gap: "shard 3/4: no file" or "shard 2/4 (PATH): 120 of 250 trials".
std::string DescribeShardGaps(const std::vector<ShardGap>& gaps, int shard_count);

}  // namespace vfe::experiments
