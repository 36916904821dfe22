// End-to-end tests of `vfe estimate` and `vfe import` through the built executable (build/bin/vfe,
// beside this test): exit status 2 and a message naming file, line and column on bad input; exit
// status 0, the report and a JSON file on a shipped real log.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/testing/run_vfe.h"
#include "experiments/testing/source_tree.h"

namespace {

std::string DataDir() { return vfe::testing::SourceDir() + "/data"; }

std::string Temp(const std::string& name) {
  return ::testing::TempDir() + "estimate_command_test_" + std::to_string(::getpid()) + "_" + name;
}

using Result = vfe::testing::VfeResult;
using vfe::testing::VfeBinary;

// Runs `vfe ARGS`, capturing stdout and stderr (in a scratch directory of this process: ctest runs
// the cases in parallel).
Result RunVfe(const std::string& args) {
  static const std::string scratch = [] {
    const std::string dir = Temp("scratch");
    ::mkdir(dir.c_str(), 0755);
    return dir;
  }();
  return vfe::testing::RunVfe(args, scratch);
}

class VfeCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::access(VfeBinary().c_str(), X_OK), 0)
        << VfeBinary() << " not built: build the vfe target first";
  }
};

// Every bad-input case of issue 3 exits with status 2 and names the file (and line and column where
// they exist).
TEST_F(VfeCommand, BadInputExitsWithStatus2AndNamesFileLineColumn) {
  struct Case {
    const char* name;
    std::string contents;
    std::string expected;  // in stderr after the file name
  };
  const std::string h = "t,vx,vy,vz,wx,wy,wz\n";
  const Case cases[] = {
      {"missing_column", "t,vx,vy,vz,wx,wz\n0,1,0,0,0,0\n", ":1: missing column(s) wy"},
      {"non_numeric", h + "0,1,0,0,0,0,0\n0.1,1,0,zero,0,0,0\n",
       ":3: column 4 (vz): non-numeric value 'zero'"},
      {"nan", h + "0,1,0,0,0,0,0\n0.1,1,0,0,0,0,NaN\n",
       ":3: column 7 (wz): value 'NaN' is NaN or Inf"},
      {"inf", h + "0,inf,0,0,0,0,0\n", ":2: column 2 (vx): value 'inf' is NaN or Inf"},
      {"time", h + "1,1,0,0,0,0,0\n0.5,1,0,0,0,0,0\n", ":3: column 1 (t): time 0.5 s is not after"},
      {"empty", "", ": empty file"},
      {"header_only", h, ": no data rows"},
  };
  for (const Case& c : cases) {
    const std::string path = Temp(std::string(c.name) + ".csv");
    std::ofstream(path) << c.contents;
    const Result r = RunVfe("estimate '" + path + "'");
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find("vfe: error: " + path + c.expected), std::string::npos)
        << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
    std::remove(path.c_str());
  }
  EXPECT_EQ(RunVfe("estimate /nonexistent/log.csv").status, 2);
  EXPECT_EQ(RunVfe("estimate '" + DataDir() +
                   "/kitti_raw_oxts/2011_09_30_drive_0018.csv' --nominal-rpy-deg 1,2")
                .status,
            2);
  EXPECT_EQ(RunVfe("estimate '" + DataDir() +
                   "/kitti_raw_oxts/2011_09_30_drive_0018.csv' --nhc-sigma-mps -1")
                .status,
            2);
}

// A result that is not usable is not bad input (issue 11): its report and JSON are written with the
// status, and vfe exits with status 3. Too few moving samples is such a result.
TEST_F(VfeCommand, UnusableResultExitsWithStatus3AndWritesJson) {
  const std::string path = Temp("too_few_moving.csv"), json = Temp("too_few_moving.json");
  std::ofstream(path)
      << "t,vx,vy,vz,wx,wy,wz\n0,0.1,0,0,0,0,0\n0.1,5,0,0,0,0,0\n0.2,0.1,0,0,0,0,0\n";
  const Result r = RunVfe("estimate '" + path + "' --json '" + json + "'");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("not usable (not_enough_motion): too few moving samples: 1 of 3"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("NOT USABLE (not_enough_motion)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("every parameter is determined"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
  EXPECT_EQ(j["status"], "not_enough_motion");
  EXPECT_EQ(j["usable"], false);
  EXPECT_EQ(j["exit_status"], 3);
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(j["std"][k].is_null()) << k;
  std::remove(path.c_str());
  std::remove(json.c_str());
}

TEST_F(VfeCommand, SkipBadRowsCountsThemInTheOutput) {
  // A real drive with two bad rows spliced in.
  std::ifstream in(DataDir() + "/kitti_raw_oxts/2011_09_30_drive_0018.csv");
  const std::string path = Temp("spliced.csv");
  std::ofstream out(path);
  std::string line;
  for (int k = 0; std::getline(in, line); ++k) {
    out << line << "\n";
    if (k == 100) out << "oops,1,2,3,4,5,6\n";
    if (k == 200) out << "0.0,1,2,3,4,5,6\n";  // time going back
  }
  out.close();
  EXPECT_EQ(RunVfe("estimate '" + path + "'").status, 2);
  const std::string json = Temp("spliced.json");
  const Result r = RunVfe("estimate --skip-bad-rows '" + path + "' --json '" + json + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 bad rows skipped"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
  EXPECT_EQ(j["rows_skipped"], 2);
  EXPECT_EQ(j["input"]["skip_messages"].size(), 2u);
  std::remove(path.c_str());
  std::remove(json.c_str());
}

TEST_F(VfeCommand, EstimatesAShippedLogAndWritesJson) {
  const std::string json = Temp("kitti.json");
  const Result r = RunVfe("estimate '" + DataDir() +
                          "/kitti_raw_oxts/2011_09_30_drive_0018.csv' --robust --json '" + json +
                          "' --min-speed-mps 2 --roll-prior-deg 2");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* text :
       {"Mounting of the IMU", "Lever arm l_B", "R_VB", "roll: unobservable from NHC",
        "Residual RMS", "Samples:", "status: converged"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  }
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["options"]["robust"], true);
  EXPECT_EQ(j["options"]["min_speed_mps"], 2.0);
  EXPECT_NEAR(j["options"]["roll_prior_rad"].get<double>(), 2.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(j["samples_total"], 2762);
  std::remove(json.c_str());
  // --quiet prints nothing.
  EXPECT_TRUE(RunVfe("estimate -q '" + DataDir() + "/kitti_raw_oxts/2011_09_30_drive_0018.csv'")
                  .out.empty());
}

TEST_F(VfeCommand, ImportWritesCsvAndHdf5ThatEstimateReads) {
  const std::string csv = Temp("k27.csv"), h5 = Temp("k27.h5");
  const std::string dir = DataDir() + "/kitti_raw_oxts/2011_09_30_drive_0027";
  ASSERT_EQ(RunVfe("import kitti-oxts '" + dir + "' -o '" + csv + "'").status, 0);
  ASSERT_EQ(RunVfe("import kitti-oxts '" + dir + "' -o '" + h5 + "'").status, 0);
  const std::string jc = Temp("c.json"), jh = Temp("h.json");
  ASSERT_EQ(RunVfe("estimate -q '" + csv + "' --json '" + jc + "'").status, 0);
  ASSERT_EQ(RunVfe("estimate -q '" + h5 + "' --json '" + jh + "'").status, 0);
  const nlohmann::json a = nlohmann::json::parse(std::ifstream(jc)),
                       b = nlohmann::json::parse(std::ifstream(jh));
  EXPECT_EQ(b["input"]["format"], "hdf5");
  // 12-digit CSV vs lossless HDF5: the same estimate to far below its sigma.
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(a["rpy_deg"][k].get<double>(), b["rpy_deg"][k].get<double>(), 1e-6);
  EXPECT_EQ(RunVfe("import kitti-oxts /nonexistent -o '" + csv + "'").status, 2);
  for (const std::string& f : {csv, h5, jc, jh}) std::remove(f.c_str());
}

}  // namespace
