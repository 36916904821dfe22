#include "experiments/sweep/shard_coverage.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace vfe::experiments {

std::vector<ShardGap> FindShardGaps(const ResultsHeader& header, int shard_count,
                                    const std::set<std::pair<std::int64_t, std::int64_t>>& present,
                                    const std::map<int, std::string>& files) {
  const nlohmann::json points = nlohmann::json::parse(header.resolved_config);
  if (!points.is_array() || static_cast<std::int64_t>(points.size()) != header.n_points)
    throw std::runtime_error("resolved_config: expected one object per sweep point");
  std::vector<ShardGap> shards(static_cast<std::size_t>(shard_count));
  for (int k = 0; k < shard_count; ++k) {
    shards[k].shard = k + 1;
    if (const auto f = files.find(k + 1); f != files.end()) shards[k].path = f->second;
  }
  const std::int64_t trials = header.trials_per_point;
  std::int64_t first_group = 0;  // global index of this point's group 0
  for (std::int64_t p = 0; p < header.n_points; ++p) {
    const nlohmann::json& tpd = points[p]["trials_per_drive"];
    if (!tpd.is_number_integer() || tpd.get<std::int64_t>() < 1)
      throw std::runtime_error("resolved_config: point " + std::to_string(p) +
                               " has no trials_per_drive");
    const std::int64_t per_drive = tpd.get<std::int64_t>();
    for (std::int64_t t = 0; t < trials; ++t) {
      ShardGap& s = shards[(first_group + t / per_drive) % shard_count];
      ++s.trials_expected;
      if (present.count({p, t})) ++s.trials_present;
    }
    first_group += (trials + per_drive - 1) / per_drive;
  }
  std::vector<ShardGap> gaps;
  for (const ShardGap& s : shards) {
    if (s.trials_present < s.trials_expected) gaps.push_back(s);
  }
  return gaps;
}

std::string DescribeShardGaps(const std::vector<ShardGap>& gaps, int shard_count) {
  std::string text;
  for (const ShardGap& g : gaps) {
    text += "  shard " + std::to_string(g.shard) + "/" + std::to_string(shard_count);
    if (g.path.empty()) {
      text += ": no file";
    } else {
      text += " (" + g.path + "): " + std::to_string(g.trials_present) + " of " +
              std::to_string(g.trials_expected) + " trials";
    }
    text += "\n";
  }
  return text;
}

}  // namespace vfe::experiments
