#include "experiments/results/results_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

#include "experiments/results/whole_results_file.h"

namespace vfe::experiments {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/vfe_results_" + std::to_string(getpid()) + "_" + name;
}

ResultsHeader Header() {
  ResultsHeader h;
  h.vfe_version = "0.1.0";
  h.git_revision = "unknown";
  h.created_utc = "2026-01-01T00:00:00Z";
  h.experiment_name = "test";
  h.experiment_toml = "trials = 3\n[sweep]\n\"imu.rate_hz\" = [50, 100]\n";
  h.resolved_config = "[{},{}]";
  h.master_seed = 0xfedcba9876543210ULL;
  h.trials_per_point = 3;
  h.n_points = 2;
  h.swept_keys = {"imu.rate_hz", "drive.manoeuvre.name"};
  h.swept_numbers = {{50, 100}, {}};
  h.swept_texts = {{}, {"circle", "slalom"}};
  h.labels = {"imu.rate_hz=50", "imu.rate_hz=100"};
  return h;
}

// A row whose every field holds a value derived from `k`, so a swapped or dropped column shows up.
TrialRow Row(int k) {
  TrialRow r;
  r.point_index = k % 2;
  r.trial_index = k / 2;
  r.drive_index = k / 4;
  r.status = static_cast<std::int8_t>(k % 5);
  r.converged = r.status == 0;
  r.iterations = 3 + k;
  r.samples_used = 1000 + k;
  r.R_VB_true = Eigen::Matrix3d::Random();
  r.R_VB_nominal = Eigen::Matrix3d::Random();
  r.R_VB_est = Eigen::Matrix3d::Random();
  r.rpy_true = Eigen::Vector3d::Random();
  r.rpy_nominal = Eigen::Vector3d::Random();
  r.rpy_est = Eigen::Vector3d::Random();
  r.l_B_true = Eigen::Vector3d::Random();
  r.l_B_nominal = Eigen::Vector3d::Random();
  r.l_B_est = Eigen::Vector3d::Random();
  r.error = Vector6d::Random();
  r.lever_arm_error_V = Eigen::Vector3d::Random();
  r.sigma = Vector6d::Random().cwiseAbs();
  r.sigma[0] = std::numeric_limits<double>::infinity();
  r.covariance = Matrix6d::Random();
  for (int i = 0; i < 6; ++i) {
    r.determined[i] = (k + i) % 2;
    r.from_data[i] = (k + i) % 3 == 0;
  }
  r.nees = 1.5 * k;
  r.nees_dof = 5;
  r.condition_number = 1e3 + k;
  r.info_eigenvalues = Vector6d::Random();
  r.residual_rms_mps = 0.05 * k;
  r.initial_error = Vector6d::Random();
  r.initial_error[2] = std::numeric_limits<double>::quiet_NaN();
  r.speed_mean_mps = 10 + k;
  r.yaw_rate_rms_radps = 0.1 * k;
  r.pitch_rate_rms_radps = 0.01 * k;
  r.roll_rate_rms_radps = 0.02 * k;
  r.nhc_violation_rms_mps = 0.03 * k;
  r.vehicle_terms = VehicleTerms::Random();
  r.vehicle_terms_sigma = VehicleTerms::Random().cwiseAbs();
  r.vehicle_terms_source = {static_cast<std::int8_t>(k % 6), 1, 4, 3};
  r.sigma_budget.setRandom();
  r.sigma_budget(2, 4) = std::numeric_limits<double>::quiet_NaN();
  return r;
}

template <typename M>
bool SameBits(const M& a, const M& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

void ExpectSameRow(const TrialRow& a, const TrialRow& b) {
  EXPECT_EQ(a.point_index, b.point_index);
  EXPECT_EQ(a.trial_index, b.trial_index);
  EXPECT_EQ(a.drive_index, b.drive_index);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.converged, b.converged);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.samples_used, b.samples_used);
  EXPECT_TRUE(SameBits(a.R_VB_true, b.R_VB_true) && SameBits(a.R_VB_nominal, b.R_VB_nominal) &&
              SameBits(a.R_VB_est, b.R_VB_est));
  EXPECT_TRUE(SameBits(a.rpy_true, b.rpy_true) && SameBits(a.rpy_nominal, b.rpy_nominal) &&
              SameBits(a.rpy_est, b.rpy_est));
  EXPECT_TRUE(SameBits(a.l_B_true, b.l_B_true) && SameBits(a.l_B_nominal, b.l_B_nominal) &&
              SameBits(a.l_B_est, b.l_B_est));
  EXPECT_TRUE(SameBits(a.error, b.error) && SameBits(a.sigma, b.sigma) &&
              SameBits(a.covariance, b.covariance));
  EXPECT_TRUE(SameBits(a.lever_arm_error_V, b.lever_arm_error_V));
  EXPECT_EQ(a.determined, b.determined);
  EXPECT_EQ(a.from_data, b.from_data);
  EXPECT_EQ(a.nees, b.nees);
  EXPECT_EQ(a.nees_dof, b.nees_dof);
  EXPECT_EQ(a.condition_number, b.condition_number);
  EXPECT_TRUE(SameBits(a.info_eigenvalues, b.info_eigenvalues));
  EXPECT_EQ(a.residual_rms_mps, b.residual_rms_mps);
  EXPECT_TRUE(SameBits(a.initial_error, b.initial_error));
  EXPECT_EQ(a.speed_mean_mps, b.speed_mean_mps);
  EXPECT_EQ(a.yaw_rate_rms_radps, b.yaw_rate_rms_radps);
  EXPECT_EQ(a.pitch_rate_rms_radps, b.pitch_rate_rms_radps);
  EXPECT_EQ(a.roll_rate_rms_radps, b.roll_rate_rms_radps);
  EXPECT_EQ(a.nhc_violation_rms_mps, b.nhc_violation_rms_mps);
  EXPECT_TRUE(SameBits(a.vehicle_terms, b.vehicle_terms));
  EXPECT_TRUE(SameBits(a.vehicle_terms_sigma, b.vehicle_terms_sigma));
  EXPECT_EQ(a.vehicle_terms_source, b.vehicle_terms_source);
  EXPECT_TRUE(SameBits(a.sigma_budget, b.sigma_budget));
}

TEST(ResultsFileTest, RowsAndHeaderRoundTripThroughAppends) {
  const std::string path = TempPath("roundtrip.h5");
  std::vector<TrialRow> rows;
  for (int k = 0; k < 600; ++k) rows.push_back(Row(k));
  {
    ResultsWriter w = ResultsWriter::Create(path, Header());
    w.Append({rows.begin(), rows.begin() + 250});  // batches crossing the 256-row chunks
    w.Append({rows.begin() + 250, rows.begin() + 251});
    EXPECT_EQ(w.rows_written(), 251);
  }
  // A file is valid between batches: read it, then append the rest through a reopened writer.
  EXPECT_EQ(ReadResults(path).rows.size(), 251u);
  {
    ResultsWriter w = ResultsWriter::OpenForAppend(path);
    EXPECT_EQ(w.rows_written(), 251);
    w.Append({rows.begin() + 251, rows.end()});
    DriveExample ex;
    ex.description = "test drive";
    ex.t = {0.0, 0.01};
    ex.speed_mps = {1.0, 2.0};
    ex.w_V = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)};
    ex.nhc_violation_mps = {Eigen::Vector2d(7, 8), Eigen::Vector2d(9, 10)};
    w.WriteDriveExample(ex);
    w.SetComplete(true);
  }
  const ResultsContents c = ReadResults(path);
  ASSERT_EQ(c.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) ExpectSameRow(c.rows[i], rows[i]);
  EXPECT_TRUE(c.complete);
  const ResultsHeader& h = c.header;
  EXPECT_EQ(h.master_seed, 0xfedcba9876543210ULL);
  EXPECT_EQ(h.experiment_toml, Header().experiment_toml);
  EXPECT_EQ(h.swept_keys, Header().swept_keys);
  EXPECT_EQ(h.swept_numbers[0], (std::vector<double>{50, 100}));
  EXPECT_EQ(h.swept_texts[1], (std::vector<std::string>{"circle", "slalom"}));
  EXPECT_EQ(h.labels, Header().labels);
  EXPECT_EQ(h.n_points, 2);
  std::string why;
  EXPECT_TRUE(h.SameExperimentAs(Header(), &why)) << why;
  ResultsHeader other = Header();
  other.master_seed = 1;
  EXPECT_FALSE(h.SameExperimentAs(other, &why));
  ASSERT_TRUE(c.example.has_value());
  EXPECT_EQ(c.example->description, "test drive");
  EXPECT_EQ(c.example->w_V[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(c.example->nhc_violation_mps[1], Eigen::Vector2d(9, 10));
  std::remove(path.c_str());
}

// The engine writes each trial into its final row as it completes: out of order, in batches that
// leave rows unwritten for a while. Unwritten rows read as absent, the others in row order.
TEST(ResultsFileTest, RowsWrittenIntoTheirSlotsOutOfOrderSkipTheUnwrittenOnes) {
  const std::string path = TempPath("slots.h5");
  std::vector<TrialRow> rows;
  for (int k = 0; k < 10; ++k) rows.push_back(Row(k));
  {
    ResultsWriter w = ResultsWriter::Create(path, Header());
    w.WriteRows({7, 3, 4}, {rows[7], rows[3], rows[4]});
    EXPECT_EQ(w.rows_written(), 8);  // rows 0-2, 5, 6 not written yet
  }
  ResultsContents c = ReadResults(path);
  EXPECT_EQ(c.slots_in_file, 8);
  EXPECT_EQ(c.slots, (std::vector<std::int64_t>{3, 4, 7}));
  ASSERT_EQ(c.rows.size(), 3u);
  ExpectSameRow(c.rows[0], rows[3]);
  ExpectSameRow(c.rows[2], rows[7]);
  {
    ResultsWriter w = ResultsWriter::OpenForAppend(path);
    w.WriteRows({9, 0, 1, 2, 8, 6, 5},
                {rows[9], rows[0], rows[1], rows[2], rows[8], rows[6], rows[5]});
  }
  c = ReadResults(path);
  ASSERT_EQ(c.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) ExpectSameRow(c.rows[i], rows[i]);
  std::remove(path.c_str());
}

TEST(ResultsFileTest, WholeFileIsSortedAndReadableByH5pyWithUnitsEverywhere) {
  const std::string path = TempPath("whole.h5");
  std::vector<TrialRow> rows;
  for (int k = 5; k >= 0; --k) rows.push_back(Row(k));
  WriteResultsFile(path, Header(), rows, std::nullopt, true);
  const ResultsContents c = ReadResults(path);
  ASSERT_EQ(c.rows.size(), 6u);
  for (std::size_t i = 1; i < c.rows.size(); ++i) {
    const auto key = [](const TrialRow& r) { return std::make_pair(r.point_index, r.trial_index); };
    EXPECT_LT(key(c.rows[i - 1]), key(c.rows[i]));
  }
  if (std::system("/usr/bin/python3 -c 'import h5py' 2>/dev/null") != 0)
    GTEST_SKIP() << "no python3 h5py";
  const std::string script = TempPath("check.py");
  std::ofstream(script) << R"(import sys, h5py
f = h5py.File(sys.argv[1], "r")
missing = []
def visit(name, obj):
    if isinstance(obj, h5py.Dataset) and "units" not in obj.attrs:
        missing.append(name)
f.visititems(visit)
assert not missing, missing
T = f["trials/point_index"].shape[0]
assert T == 6, T
assert f["trials/R_VB_true"].shape == (T, 3, 3)
assert f["trials/covariance"].shape == (T, 6, 6)
assert f["trials/error"].attrs["units"] == "rad,rad,rad,m,m,m"
assert list(f["trials"].attrs["parameters"]) == ["roll", "pitch", "yaw", "lever_arm_x", "lever_arm_y", "lever_arm_z"]
assert f["trials/R_VB_true"].compression == "gzip"
assert f.attrs["master_seed"] == 0xfedcba9876543210
assert f.attrs["complete"] == 1
assert f.attrs["experiment_name"] == "test"
assert f["points/bias"].shape == (2, 6)
assert list(f["points/values/imu.rate_hz"][:]) == [50, 100]
assert [s.decode() if isinstance(s, bytes) else s for s in f["points/label"][:]] == ["imu.rate_hz=50", "imu.rate_hz=100"]
print("ok")
)";
  EXPECT_EQ(std::system(("/usr/bin/python3 " + script + " " + path).c_str()), 0);
  std::remove(script.c_str());
  std::remove(path.c_str());
}

TEST(ResultsFileTest, NonResultsFilesGiveClearErrors) {
  const std::string path = TempPath("not_hdf5.h5");
  std::ofstream(path) << "not an HDF5 file";
  try {
    ReadResults(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace vfe::experiments
