// Tests of the ImuLog CSV and HDF5 readers and writers (imu_log_io.h): every bad-input case of
// issue 3 names the file, line and column; the formats round-trip; a 1-hour 100 Hz log parses well
// under a second.
#include "experiments/io/imu_log_io.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace vfe {
namespace {

// A temporary file removed when the test ends.
class TempFile {
 public:
  explicit TempFile(const std::string& suffix) {
    path_ = ::testing::TempDir() + "imu_log_io_test_" + std::to_string(::getpid()) + "_" +
            std::to_string(counter_++) + suffix;
  }
  TempFile(const std::string& suffix, const std::string& contents) : TempFile(suffix) {
    std::ofstream(path_, std::ios::binary) << contents;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

const char* kHeader = "t,vx,vy,vz,wx,wy,wz\n";

// Reads `contents` as CSV and returns the error it must raise.
ImuLogError CsvError(const std::string& contents, const ImuLogReadOptions& options = {}) {
  TempFile file(".csv", contents);
  try {
    ReadImuLogCsv(file.path(), options);
  } catch (const ImuLogError& e) {
    EXPECT_EQ(e.file(), file.path());
    EXPECT_NE(std::string(e.what()).find(file.path()), std::string::npos) << e.what();
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << contents;
  return ImuLogError("", -1, 0, "", "");
}

TEST(ImuLogCsv, ReadsColumnsInAnyOrderAndIgnoresExtraColumns) {
  TempFile file(".csv",
                "# a comment line\n"
                "wz, speed ,t,vx,vy,vz,wx,wy,note\r\n"
                "0.3,9,0.00,1.5,-2,3e-1,0.01,+0.02,a\r\n"
                "\r\n"
                "-0.3,9,0.01,1.6,-2.1,0.4,-0.01,0.03,b\r\n");
  ImuLogReadReport report;
  const ImuLog log = ReadImuLogCsv(file.path(), {}, &report);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(report.rows_total, 2u);
  EXPECT_EQ(report.rows_skipped, 0u);
  EXPECT_EQ(report.format, "csv");
  EXPECT_EQ(log[0].t, 0.0);
  EXPECT_EQ(log[0].v_B, Eigen::Vector3d(1.5, -2.0, 0.3));
  EXPECT_EQ(log[0].w_B, Eigen::Vector3d(0.01, 0.02, 0.3));
  EXPECT_EQ(log[1].t, 0.01);
  EXPECT_EQ(log[1].w_B, Eigen::Vector3d(-0.01, 0.03, -0.3));
}

TEST(ImuLogCsv, MissingColumnNamesTheColumnAndTheHeaderLine) {
  const ImuLogError e = CsvError("\nt,vx,vy,vz,wx,wy\n0,1,0,0,0,0\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.problem().find("missing column(s) wz"), std::string::npos) << e.what();
}

TEST(ImuLogCsv, DuplicateColumnIsAnError) {
  const ImuLogError e = CsvError("t,vx,vy,vz,wx,wy,wz,vx\n0,1,0,0,0,0,0,1\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.column(), 8);
  EXPECT_EQ(e.column_name(), "vx");
}

TEST(ImuLogCsv, NonNumericFieldNamesLineAndColumn) {
  const ImuLogError e = CsvError(std::string(kHeader) + "0,1,0,0,0,0,0\n0.1,1,abc,0,0,0,0\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 3);
  EXPECT_EQ(e.column_name(), "vy");
  EXPECT_NE(e.problem().find("non-numeric value 'abc'"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find(":3: column 3 (vy): "), std::string::npos) << e.what();
}

TEST(ImuLogCsv, TrailingGarbageAndEmptyFieldsAreNonNumeric) {
  EXPECT_EQ(CsvError(std::string(kHeader) + "0,1.5x,0,0,0,0,0\n").column_name(), "vx");
  const ImuLogError e = CsvError(std::string(kHeader) + "0,1,0,0,,0,0\n");
  EXPECT_EQ(e.column_name(), "wx");
  EXPECT_NE(e.problem().find("empty field"), std::string::npos);
}

TEST(ImuLogCsv, NanAndInfAreErrors) {
  for (const char* bad : {"nan", "NaN", "inf", "-Infinity", "1e999"}) {
    const ImuLogError e =
        CsvError(std::string(kHeader) + "0,1,0,0,0,0,0\n0.1,1,0,0,0," + bad + ",0\n");
    EXPECT_EQ(e.line(), 3) << bad;
    EXPECT_EQ(e.column_name(), "wy") << bad;
    EXPECT_TRUE(e.problem().find("NaN or Inf") != std::string::npos ||
                e.problem().find("out of range") != std::string::npos)
        << e.what();
  }
}

TEST(ImuLogCsv, TimeNotIncreasingNamesBothLines) {
  const ImuLogError equal = CsvError(std::string(kHeader) + "0,1,0,0,0,0,0\n0,1,0,0,0,0,0\n");
  EXPECT_EQ(equal.line(), 3);
  EXPECT_EQ(equal.column_name(), "t");
  EXPECT_NE(equal.problem().find("not after the previous sample's 0 s (line 2)"), std::string::npos)
      << equal.what();
  const ImuLogError back =
      CsvError("vx,vy,vz,wx,wy,wz,t\n1,0,0,0,0,0,0.2\n1,0,0,0,0,0,0.3\n1,0,0,0,0,0,0.1\n");
  EXPECT_EQ(back.line(), 4);
  EXPECT_EQ(back.column(), 7);
}

TEST(ImuLogCsv, EmptyFileAndHeaderOnlyAreErrors) {
  EXPECT_NE(CsvError("").problem().find("empty file"), std::string::npos);
  EXPECT_NE(CsvError("\n# only a comment\n\n").problem().find("empty file"), std::string::npos);
  EXPECT_NE(CsvError(kHeader).problem().find("no data rows"), std::string::npos);
}

TEST(ImuLogCsv, WrongFieldCountIsAnError) {
  const ImuLogError e = CsvError(std::string(kHeader) + "0,1,0,0,0,0,0,9\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.problem().find("expected 7 fields"), std::string::npos) << e.what();
  EXPECT_EQ(CsvError(std::string(kHeader) + "0,1,0,0\n").line(), 2);
}

TEST(ImuLogCsv, MissingFileIsAnError) {
  EXPECT_THROW(ReadImuLogCsv("/nonexistent/dir/log.csv"), ImuLogError);
}

TEST(ImuLogCsv, SkipBadRowsSkipsAndCountsEveryKind) {
  TempFile file(".csv", std::string(kHeader) +
                            "0.0,1,0,0,0,0,0\n"
                            "0.1,1,x,0,0,0,0\n"    // non-numeric
                            "0.2,1,0,nan,0,0,0\n"  // NaN
                            "0.3,1,0,0,0,0\n"      // too few fields
                            "0.0,1,0,0,0,0,0\n"    // time going back
                            "0.4,2,0,0,0,0,0\n");
  ImuLogReadOptions options;
  options.skip_bad_rows = true;
  options.max_skip_messages = 3;
  ImuLogReadReport report;
  const ImuLog log = ReadImuLogCsv(file.path(), options, &report);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[1].t, 0.4);
  EXPECT_EQ(log[1].v_B.x(), 2.0);
  EXPECT_EQ(report.rows_total, 6u);
  EXPECT_EQ(report.rows_skipped, 4u);
  ASSERT_EQ(report.skip_messages.size(), 3u);  // capped
  EXPECT_NE(report.skip_messages[0].find(":3: column 3 (vy)"), std::string::npos)
      << report.skip_messages[0];
  EXPECT_NE(report.skip_messages[1].find(":4: column 4 (vz)"), std::string::npos)
      << report.skip_messages[1];
}

TEST(ImuLogCsv, SkipBadRowsStillFailsOnAMissingColumnOrAllBadRows) {
  ImuLogReadOptions options;
  options.skip_bad_rows = true;
  CsvError("t,vx,vy,vz,wx,wy\n0,1,0,0,0,0\n", options);
  const ImuLogError e = CsvError(std::string(kHeader) + "0,a,0,0,0,0,0\n1,b,0,0,0,0,0\n", options);
  EXPECT_NE(e.problem().find("every one of the 2 data rows is bad"), std::string::npos) << e.what();
}

ImuLog MakeLog(std::size_t n) {
  ImuLog log(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    log[k].t = t;
    log[k].v_B = Eigen::Vector3d(12.0 + std::sin(0.1 * t), 0.03 * std::cos(t), -0.0123456789 * t);
    log[k].w_B =
        Eigen::Vector3d(1e-5 * std::sin(3.0 * t), -0.02, 0.3 * std::sin(0.05 * t) + 1.0 / 3.0);
  }
  return log;
}

TEST(ImuLogCsv, WriteThenReadIsExactWithShortestDigits) {
  const ImuLog log = MakeLog(1000);
  TempFile file(".csv");
  WriteImuLogCsv(file.path(), log);
  const ImuLog back = ReadImuLog(file.path());
  ASSERT_EQ(back.size(), log.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_EQ(back[k].t, log[k].t);
    EXPECT_EQ(back[k].v_B, log[k].v_B);
    EXPECT_EQ(back[k].w_B, log[k].w_B);
  }
}

TEST(ImuLogCsv, WriteWithSignificantDigitsRoundsToThatPrecision) {
  const ImuLog log = MakeLog(100);
  TempFile file(".csv");
  WriteImuLogCsv(file.path(), log, 6);
  const ImuLog back = ReadImuLog(file.path());
  ASSERT_EQ(back.size(), log.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    // 6 significant digits: relative error at most 5e-6 per value.
    EXPECT_LE(std::abs(back[k].w_B.z() - log[k].w_B.z()), 5e-6 * std::abs(log[k].w_B.z()));
    EXPECT_LE(std::abs(back[k].v_B.x() - log[k].v_B.x()), 5e-6 * std::abs(log[k].v_B.x()));
  }
}

// Issue 3: reading a 1-hour 100 Hz log (360,000 rows) must take well under a second.
TEST(ImuLogCsv, ParsesAnHourAt100HzWellUnderASecond) {
  const ImuLog log = MakeLog(360000);
  TempFile file(".csv");
  WriteImuLogCsv(file.path(), log);
  const auto start = std::chrono::steady_clock::now();
  const ImuLog back = ReadImuLog(file.path());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(back.size(), 360000u);
  EXPECT_EQ(back.back().w_B, log.back().w_B);
  std::ifstream in(file.path(), std::ios::binary | std::ios::ate);
  std::printf("read 360000 rows (%.1f MB) in %.3f s\n", static_cast<double>(in.tellg()) / 1e6,
              seconds);
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
  // Release build: issue 3 asks for well under a second; measured 0.1-0.4 s on the shared 2-core
  // build machine.
  EXPECT_LT(seconds, 1.0);
#endif
}

TEST(ImuLogHdf5, WriteThenReadIsExact) {
  const ImuLog log = MakeLog(1234);
  TempFile file(".h5");
  WriteImuLogHdf5(file.path(), log, "unit test");
  EXPECT_TRUE(IsHdf5File(file.path()));
  ImuLogReadReport report;
  const ImuLog back = ReadImuLog(file.path(), {}, &report);
  EXPECT_EQ(report.format, "hdf5");
  EXPECT_EQ(report.rows_total, 1234u);
  ASSERT_EQ(back.size(), log.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_EQ(back[k].t, log[k].t);
    EXPECT_EQ(back[k].v_B, log[k].v_B);
    EXPECT_EQ(back[k].w_B, log[k].w_B);
  }
}

ImuLogError Hdf5Error(const ImuLog& log, const ImuLogReadOptions& options = {}) {
  TempFile file(".h5");
  WriteImuLogHdf5(file.path(), log);
  try {
    ReadImuLogHdf5(file.path(), options);
  } catch (const ImuLogError& e) {
    EXPECT_NE(std::string(e.what()).find(file.path()), std::string::npos) << e.what();
    return e;
  }
  ADD_FAILURE() << "no error";
  return ImuLogError("", -1, 0, "", "");
}

TEST(ImuLogHdf5, NanAndNonIncreasingTimeNameTheSampleAndDataset) {
  ImuLog log = MakeLog(10);
  log[4].w_B.y() = std::nan("");
  const ImuLogError nan = Hdf5Error(log);
  EXPECT_EQ(nan.line(), 4);
  EXPECT_EQ(nan.column_name(), "/imu/w_B");
  EXPECT_NE(std::string(nan.what()).find("/imu/w_B[4][1]: value nan is NaN or Inf"),
            std::string::npos)
      << nan.what();

  log = MakeLog(10);
  log[7].t = log[6].t;
  const ImuLogError time = Hdf5Error(log);
  EXPECT_EQ(time.line(), 7);
  EXPECT_EQ(time.column_name(), "/imu/t");

  ImuLogReadOptions skip;
  skip.skip_bad_rows = true;
  TempFile file(".h5");
  log[2].v_B.x() = INFINITY;
  WriteImuLogHdf5(file.path(), log);
  ImuLogReadReport report;
  EXPECT_EQ(ReadImuLogHdf5(file.path(), skip, &report).size(), 8u);
  EXPECT_EQ(report.rows_skipped, 2u);
}

TEST(ImuLogHdf5, EmptyLogAndMissingDatasetAreErrors) {
  EXPECT_NE(Hdf5Error(ImuLog{}).problem().find("empty log"), std::string::npos);

  TempFile file(".h5");
  const hid_t f = H5Fcreate(file.path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t g = H5Gcreate2(f, "/imu", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t dims[1] = {3};
  const double t[3] = {0, 1, 2};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t d = H5Dcreate2(g, "t", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t);
  // v_B with the wrong shape (3,) instead of (3,3).
  const hid_t v =
      H5Dcreate2(g, "v_B", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dclose(v);
  H5Dclose(d);
  H5Sclose(space);
  H5Gclose(g);
  H5Fclose(f);
  try {
    ReadImuLog(file.path());
    ADD_FAILURE() << "no error";
  } catch (const ImuLogError& e) {
    EXPECT_NE(e.problem().find("/imu/v_B must have shape (N,3)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfe
