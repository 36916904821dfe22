// `vfe merge --virtual`: a results file whose /trials datasets are HDF5 virtual datasets (VDS) that
// map the shard files' rows instead of copying them, for merges of very many shards. Any HDF5
// reader (h5py, vfe report, vfe::experiments::ReadResults) reads it as an ordinary results file as
// long as the shard files stay where they are (docs/cluster.md).
//
// Rows [o_i, o_i + n_i) of every /trials/<column> are rows [0, n_i) of source i's /trials/<column>,
// o_i = n_0 + ... + n_{i-1}: the rows come in shard order (each shard sorted by (point, trial)),
// not sorted over the whole experiment as a copying merge writes them. Root attributes, /points
// (computed from all rows) and /drives/example are ordinary datasets. Sources inside the output's
// directory are named relative to it (HDF5 looks them up beside the virtual file, so the directory
// can be moved whole); others by their absolute path. A row whose shard file cannot be found reads
// as NaN, and -1 in the integer columns (point_index = -1).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "experiments/results/results_file.h"

namespace vfe::experiments {

struct VirtualSource {
  std::string path;       // a results file (a shard)
  std::int64_t rows = 0;  // the rows of its /trials datasets to map
};

// Writes path + ".tmp" and renames it over `path`. `rows` are every merged row (for /points).
// Throws std::runtime_error naming the file on HDF5 failures.
void WriteVirtualResultsFile(const std::string& path, const ResultsHeader& header,
                             const std::vector<VirtualSource>& sources,
                             const std::vector<TrialRow>& rows,
                             const std::optional<DriveExample>& example, bool complete);

}  // namespace vfe::experiments
