// vfe merge's completeness check (experiments/sweep/shard_coverage.h, MergeResults) and its virtual
// index (experiments/results/virtual_index.h), on real shard files written by the Monte Carlo
// engine.
#include "experiments/sweep/shard_coverage.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "experiments/sweep/monte_carlo.h"

namespace vfe::experiments {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/vfe_shards_" + std::to_string(getpid()) + "_" + name;
}

// 2 sweep points x 13 trials in drive groups of 5: groups (point, first trial) numbered globally
// G0 (0,0) G1 (0,5) G2 (0,10) G3 (1,0) G4 (1,5) G5 (1,10), sizes 5 5 3 5 5 3. Split 4 ways
// (G % 4): shard 1 = G0 + G4 = 10 trials, shard 2 = G1 + G5 = 8, shard 3 = G2 = 3, shard 4 = G3
// = 5.
Experiment SmallExperiment() {
  return ParseExperiment(R"(
trials = 13
seed = 5
trials_per_drive = 5
[drive]
backend = "kinematic"
duration_s = 20
[mounting]
yaw_deg = { distribution = "uniform", min = -180, max = 180 }
[sweep]
"imu.velocity_white_sigma_mps" = [0.02, 0.05]
)",
                         "small.toml");
}

RunSummary RunShard(const Experiment& e, const std::string& path, int k, int n,
                    std::int64_t limit = -1) {
  RunOptions o;
  o.output_path = path;
  o.threads = 1;
  o.shard_index = k;
  o.shard_count = n;
  o.max_new_trials = limit;
  return RunExperiment(e, o);
}

bool FileExists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

TEST(ShardCoverageTest, CountsEachShardsTrialsAsTheEngineSplitsThem) {
  const Experiment e = SmallExperiment();
  const ResultsHeader header = MakeResultsHeader(e, 1, 1);
  const std::vector<ShardGap> gaps = FindShardGaps(header, 4, {}, {});
  ASSERT_EQ(gaps.size(), 4u);
  const std::int64_t by_hand[4] = {10, 8, 3, 5};  // the split in the comment above
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(gaps[k].shard, k + 1);
    EXPECT_EQ(gaps[k].trials_expected, by_hand[k]);
    EXPECT_EQ(gaps[k].trials_present, 0);
    // The engine's own count of the shard's trials.
    EXPECT_EQ(RunShard(e, TempPath("count.h5"), k + 1, 4).trials_total, by_hand[k]);
  }
  std::remove(TempPath("count.h5").c_str());
}

TEST(ShardCoverageTest, MergeRefusesAMissingAndAPartialShardNamingThem) {
  const Experiment e = SmallExperiment();
  std::vector<std::string> paths;
  for (int k = 1; k <= 4; ++k) paths.push_back(TempPath("s" + std::to_string(k) + ".h5"));
  RunShard(e, paths[0], 1, 4);
  EXPECT_FALSE(RunShard(e, paths[1], 2, 4, 3).shard_complete);  // interrupted after 3 of 8 trials
  RunShard(e, paths[3], 4, 4);                                  // shard 3 never ran
  const std::string merged = TempPath("merged.h5");
  std::remove(merged.c_str());
  try {
    MergeResults(merged, {paths[0], paths[1], paths[3]});
    FAIL() << "an incomplete merge was accepted";
  } catch (const IncompleteMergeError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("18 of 26 trials"), std::string::npos) << message;
    EXPECT_NE(message.find("shard 2/4 (" + paths[1] + "): 3 of 8 trials"), std::string::npos)
        << message;
    EXPECT_NE(message.find("shard 3/4: no file"), std::string::npos) << message;
    EXPECT_EQ(message.find("shard 1/4"), std::string::npos) << message;
    EXPECT_EQ(message.find("shard 4/4"), std::string::npos) << message;
  }
  EXPECT_FALSE(FileExists(merged));

  MergeOptions partial;
  partial.allow_incomplete = true;
  const MergeSummary s = MergeResults(merged, {paths[0], paths[1], paths[3]}, partial);
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(s.trials, 18);
  EXPECT_FALSE(ReadResults(merged).complete);
  for (const std::string& p : paths) std::remove(p.c_str());
  std::remove(merged.c_str());
}

H5D_layout_t Layout(const std::string& path, const char* dataset) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(file, dataset, H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  const H5D_layout_t layout = H5Pget_layout(dcpl);
  H5Pclose(dcpl);
  H5Dclose(d);
  H5Fclose(file);
  return layout;
}

TEST(ShardCoverageTest, VirtualIndexReadsAsTheCopiedMergeFromAnyDirectory) {
  const Experiment e = SmallExperiment();
  std::vector<std::string> paths;
  for (int k = 1; k <= 4; ++k) {
    paths.push_back(TempPath("v" + std::to_string(k) + ".h5"));
    RunShard(e, paths.back(), k, 4);
  }
  const std::string copy = TempPath("copy.h5"), index = TempPath("index.h5");
  MergeOptions virtual_index;
  virtual_index.virtual_index = true;
  EXPECT_TRUE(MergeResults(copy, paths).complete);
  EXPECT_TRUE(MergeResults(index, paths, virtual_index).complete);
  EXPECT_EQ(Layout(copy, "/trials/error"), H5D_CHUNKED);
  EXPECT_EQ(Layout(index, "/trials/error"), H5D_VIRTUAL);

  // Sources are named relative to the index's directory: reading from elsewhere finds them.
  char cwd[4096];
  ASSERT_NE(getcwd(cwd, sizeof cwd), nullptr);
  ASSERT_EQ(chdir("/"), 0);
  ResultsContents v = ReadResults(index);
  ASSERT_EQ(chdir(cwd), 0);
  const ResultsContents c = ReadResults(copy);
  EXPECT_TRUE(v.complete);
  ASSERT_EQ(v.rows.size(), c.rows.size());
  // The index holds the rows in shard order; sorted, they are the copy's, bit for bit.
  EXPECT_NE(v.rows[5].point_index * 100 + v.rows[5].trial_index,
            c.rows[5].point_index * 100 + c.rows[5].trial_index);  // shard 1: (0,4) then (1,5)
  std::sort(v.rows.begin(), v.rows.end(), [](const TrialRow& a, const TrialRow& b) {
    return std::make_pair(a.point_index, a.trial_index) <
           std::make_pair(b.point_index, b.trial_index);
  });
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(v.rows[i].point_index, c.rows[i].point_index);
    EXPECT_EQ(v.rows[i].trial_index, c.rows[i].trial_index);
    EXPECT_EQ(v.rows[i].status, c.rows[i].status);
    EXPECT_EQ(std::memcmp(v.rows[i].error.data(), c.rows[i].error.data(), 6 * sizeof(double)), 0);
    EXPECT_EQ(
        std::memcmp(v.rows[i].covariance.data(), c.rows[i].covariance.data(), 36 * sizeof(double)),
        0);
    EXPECT_EQ(std::memcmp(v.rows[i].R_VB_est.data(), c.rows[i].R_VB_est.data(), 9 * sizeof(double)),
              0);
  }
  for (const std::string& p : paths) std::remove(p.c_str());
  std::remove(copy.c_str());
  std::remove(index.c_str());
}

}  // namespace
}  // namespace vfe::experiments
