// Tests of the real-log importers (log_import_*.h): frame conversions on hand-worked cases, the
// strict .npy reader, and each shipped log in data/ against the checks its README states.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "experiments/import/log_import_comma2k19.h"
#include "experiments/import/log_import_frames.h"
#include "experiments/import/log_import_kitti.h"
#include "experiments/import/log_import_novatel.h"
#include "experiments/import/log_import_npy.h"
#include "experiments/io/imu_log_io.h"
#include "experiments/testing/source_tree.h"

namespace vfe {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string DataDir() { return testing::SourceDir() + "/data"; }

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "log_import_test_" + std::to_string(::getpid()) + "_" + name;
}

// ---- frame helpers, hand-worked ----

TEST(Frames, ActiveRotationsTurnVectorsPositively) {
  // A +90 deg active turn about z takes x to y; about x takes y to z; about y takes z to x.
  EXPECT_TRUE(
      (ActiveRz(M_PI / 2) * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  EXPECT_TRUE(
      (ActiveRx(M_PI / 2) * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
  EXPECT_TRUE(
      (ActiveRy(M_PI / 2) * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-15));
}

TEST(Frames, HamiltonQuaternionToMatrix) {
  // q = (cos 45, 0, 0, sin 45): +90 deg about z, so R maps x to y and y to -x.
  const double h = std::sqrt(0.5);
  const Eigen::Matrix3d R = RotationFromHamiltonQuatWxyz(Eigen::Vector4d(h, 0, 0, h));
  Eigen::Matrix3d expected;
  expected << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_TRUE(R.isApprox(expected, 1e-15)) << R;
  // 180 deg about x: q = (0, 1, 0, 0) -> diag(1, -1, -1); scale does not matter (normalised).
  EXPECT_TRUE(RotationFromHamiltonQuatWxyz(Eigen::Vector4d(0, 2, 0, 0))
                  .isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-15));
  // Composition: R(q1 q2) = R(q1) R(q2), with the Hamilton product done by hand for q1 = 90 deg
  // about z and q2 = 90 deg about x: q1 q2 = (h*h, h*h, h*h, h*h) = (1/2)(1, 1, 1, 1), 120 deg
  // about (1,1,1)/sqrt(3), which cycles the axes x -> y -> z -> x.
  const Eigen::Matrix3d R12 = RotationFromHamiltonQuatWxyz(Eigen::Vector4d(0.5, 0.5, 0.5, 0.5));
  EXPECT_TRUE(R12.isApprox(RotationFromHamiltonQuatWxyz(Eigen::Vector4d(h, 0, 0, h)) *
                               RotationFromHamiltonQuatWxyz(Eigen::Vector4d(h, h, 0, 0)),
                           1e-15));
  EXPECT_TRUE((R12 * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  // Eigen's Quaterniond(w, x, y, z) is Hamilton too (CONVENTIONS: pin the conversion).
  const Eigen::Vector4d q(0.3, -0.5, 0.2, 0.78);
  EXPECT_TRUE(RotationFromHamiltonQuatWxyz(q).isApprox(
      Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix(), 1e-14));
}

TEST(Frames, BodyRatesFromAttitudesRecoverAConstantBodyRate) {
  // R_WB(t) = R0 exp([w t]): the body rate is w in B at all times, whatever R0; the central
  // difference on SO(3) is exact for a constant rate (up to rounding).
  const Eigen::Matrix3d R0 = (ActiveRz(2.0) * ActiveRy(-0.3) * ActiveRx(0.7));
  const Eigen::Vector3d w(0.05, -0.2, 0.6);
  std::vector<double> t;
  std::vector<Eigen::Matrix3d> R;
  for (int k = 0; k < 50; ++k) {
    t.push_back(0.01 * k + 0.001 * (k % 3));  // uneven steps
    R.push_back(R0 * Eigen::AngleAxisd(w.norm() * t.back(), w.normalized()).toRotationMatrix());
  }
  const std::vector<Eigen::Vector3d> w_B = BodyRatesFromAttitudes(t, R);
  for (const Eigen::Vector3d& x : w_B) EXPECT_LT((x - w).norm(), 1e-12) << x.transpose();
}

TEST(Frames, DaysFromCivilAndInterpolation) {
  EXPECT_EQ(DaysFromCivil(1970, 1, 1), 0);
  EXPECT_EQ(DaysFromCivil(2000, 3, 1),
            11017);  // 30 years incl. 7 leap days + Jan + Feb 2000 (29 days)
  EXPECT_EQ(DaysFromCivil(2011, 10, 3) - DaysFromCivil(2011, 9, 30), 3);
  const std::vector<double> t = {0.0, 1.0, 3.0};
  const std::vector<Eigen::Vector3d> y = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3),
                                          Eigen::Vector3d(3, 2, 1)};
  Eigen::Vector3d v;
  ASSERT_TRUE(InterpolateLinear(t, y, 2.0, 5.0, &v));
  EXPECT_TRUE(v.isApprox(Eigen::Vector3d(2, 2, 2)));
  EXPECT_FALSE(InterpolateLinear(t, y, 3.5, 5.0, &v));  // outside
  EXPECT_FALSE(InterpolateLinear(t, y, 2.0, 1.5, &v));  // gap of 2 s > 1.5 s
}

// ---- KITTI ----

TEST(Kitti, BodyVelocityHandWorked) {
  // Heading north (yaw +90 deg from east), level: northward motion is body forward.
  EXPECT_TRUE(
      KittiBodyVelocity(0, 0, M_PI / 2, 0, 10, 0).isApprox(Eigen::Vector3d(10, 0, 0), 1e-14));
  // Heading east, pitch +0.1 rad = front down: the body x axis is (cos 0.1, 0, -sin 0.1) in ENU.
  EXPECT_TRUE(KittiBodyVelocity(0, 0.1, 0, 5 * std::cos(0.1), 0, -5 * std::sin(0.1))
                  .isApprox(Eigen::Vector3d(5, 0, 0), 1e-14));
  // Heading east, roll +0.2 rad = left side up: body y (left) is (0, cos 0.2, sin 0.2) in ENU.
  EXPECT_TRUE(KittiBodyVelocity(0.2, 0, 0, 0, std::cos(0.2), std::sin(0.2))
                  .isApprox(Eigen::Vector3d(0, 1, 0), 1e-14));
  // Heading north and rolled 90 deg left side up: body y points up and body z points east.
  EXPECT_TRUE(
      KittiBodyVelocity(M_PI / 2, 0, M_PI / 2, 0, 0, 2).isApprox(Eigen::Vector3d(0, 2, 0), 1e-14));
  EXPECT_TRUE(
      KittiBodyVelocity(M_PI / 2, 0, M_PI / 2, 3, 0, 0).isApprox(Eigen::Vector3d(0, 0, 3), 1e-14));
}

TEST(Kitti, TimestampParsing) {
  const std::int64_t a = ParseKittiTimestampNs("2011-09-30 11:54:39.239671138", "x");
  const std::int64_t b = ParseKittiTimestampNs("2011-09-30 11:54:39.339674871", "x");
  EXPECT_EQ(b - a, 100003733);
  // Across midnight and a month end.
  EXPECT_EQ(ParseKittiTimestampNs("2011-10-01 00:00:00.5", "x") -
                ParseKittiTimestampNs("2011-09-30 23:59:59.0", "x"),
            1500000000);
  EXPECT_THROW(ParseKittiTimestampNs("2011-09-30T11:54:39.2", "x"), std::runtime_error);
  EXPECT_THROW(ParseKittiTimestampNs("2011-09-30 11:54:39.2x", "x"), std::runtime_error);
}

// README: body x agrees with the OXTS forward speed vf to <= 0.015 m/s except in the interpolated
// sync frames of 2011_10_03_drive_0027 (we measure 0.0153 m/s at worst in 09_30_0018: the README's
// 0.015 is rounded).
TEST(Kitti, RealDrivesBodyForwardSpeedMatchesVf) {
  struct Case {
    const char* drive;
    std::size_t frames;
    double max_error_mps;  // over all frames, or over the ok_fraction best frames
    double ok_fraction;
  };
  for (const Case& c : {Case{"2011_09_30_drive_0018", 2762, 0.016, 1.0},
                        Case{"2011_09_30_drive_0027", 1106, 0.016, 1.0},
                        Case{"2011_10_03_drive_0027", 4544, 0.016, 0.98}}) {
    const std::string dir = DataDir() + "/kitti_raw_oxts/" + c.drive;
    ImportReport report;
    const ImuLog log = ImportKittiOxts(dir, {}, &report);
    ASSERT_EQ(log.size(), c.frames) << c.drive;
    EXPECT_EQ(log.front().t, 0.0);
    // Independent check of v_B against the source's vf column, read here with a plain stream.
    std::ifstream in(dir + "/oxts.txt");
    std::size_t ok = 0;
    for (std::size_t k = 0; k < log.size(); ++k) {
      double x[30];
      for (double& xi : x) in >> xi;
      ok += std::abs(log[k].v_B.x() - x[8]) <= c.max_error_mps;
      EXPECT_EQ(log[k].w_B, Eigen::Vector3d(x[17], x[18], x[19]));  // gyro columns 17-19 unchanged
    }
    EXPECT_GE(static_cast<double>(ok), c.ok_fraction * static_cast<double>(log.size())) << c.drive;
  }
}

TEST(Kitti, RealDriveMatchesReadmeStatistics) {
  // README "Checked when collected", 09_30_0018, over the samples faster than 3 m/s: vy mean
  // +0.014, vz mean +0.093 m/s, forward mean 8.1 m/s.
  const ImuLog log = ImportKittiOxts(DataDir() + "/kitti_raw_oxts/2011_09_30_drive_0018");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (const ImuSample& s : log) {
    if (s.v_B.norm() <= 3.0) continue;
    mean += s.v_B;
    ++n;
  }
  mean /= n;
  EXPECT_NEAR(mean.x(), 8.1, 0.05);
  EXPECT_NEAR(mean.y(), 0.014, 0.0005);
  EXPECT_NEAR(mean.z(), 0.093, 0.0005);
  // Duration 287.6 s (README table).
  EXPECT_NEAR(log.back().t, 287.6, 0.05);
}

TEST(Kitti, MalformedDriveIsAnErrorNamingTheLine) {
  const std::string dir = TempPath("kitti_bad");
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  std::string line = "49 8 113 0 0 0 1 1 1 0 0";
  for (int c = 11; c < 30; ++c) line += " 0";
  std::ofstream(dir + "/oxts.txt") << line << "\n"
                                   << line << "\n"
                                   << "49 8 113 0 0 0 1 1 1 0 0 0\n";
  std::ofstream(dir + "/timestamps.txt")
      << "2011-09-30 11:54:39.1\n2011-09-30 11:54:39.2\n2011-09-30 11:54:39.3\n";
  try {
    ImportKittiOxts(dir);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("oxts.txt:3: expected 30"), std::string::npos) << e.what();
  }
  std::system(("rm -rf " + dir).c_str());
}

// ---- .npy ----

std::string NpyBytes(const std::string& dict, const std::vector<double>& data) {
  std::string header = dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
  bytes += static_cast<char>(header.size() & 0xff);
  bytes += static_cast<char>(header.size() >> 8);
  bytes += header;
  bytes.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(double));
  return bytes;
}

TEST(Npy, ReadsCAndFortranOrder) {
  const NpyArray c = ParseNpyFloat64(
      NpyBytes("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", {1, 2, 3, 4, 5, 6}),
      "c");
  ASSERT_EQ(c.shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(c(0, 2), 3.0);
  EXPECT_EQ(c(1, 0), 4.0);
  // The same matrix [[1,2,3],[4,5,6]] stored column by column.
  const NpyArray f = ParseNpyFloat64(
      NpyBytes("{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }", {1, 4, 2, 5, 3, 6}),
      "f");
  EXPECT_EQ(f.data, c.data);
  const NpyArray v = ParseNpyFloat64(
      NpyBytes("{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }", {1, 2, 3, 4}), "v");
  EXPECT_EQ(v.shape, (std::vector<std::size_t>{4}));
}

TEST(Npy, RejectsOtherDtypesShapesAndTruncation) {
  const std::vector<double> six = {1, 2, 3, 4, 5, 6};
  EXPECT_THROW(ParseNpyFloat64(
                   NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (6,), }", six), "x"),
               std::runtime_error);
  EXPECT_THROW(ParseNpyFloat64(
                   NpyBytes("{'descr': '>f8', 'fortran_order': False, 'shape': (6,), }", six), "x"),
               std::runtime_error);
  EXPECT_THROW(ParseNpyFloat64(
                   NpyBytes("{'descr': '|O', 'fortran_order': False, 'shape': (6,), }", six), "x"),
               std::runtime_error);
  EXPECT_THROW(ParseNpyFloat64(
                   NpyBytes("{'descr': '<f8', 'fortran_order': False, 'shape': (7,), }", six), "x"),
               std::runtime_error);
  EXPECT_THROW(
      ParseNpyFloat64(
          NpyBytes("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 2, 3), }", six), "x"),
      std::runtime_error);
  EXPECT_THROW(ParseNpyFloat64("not numpy at all", "x"), std::runtime_error);
  try {
    ParseNpyFloat64(NpyBytes("{'descr': '<i8', 'fortran_order': False, 'shape': (6,), }", six),
                    "some/file");
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("some/file: "), std::string::npos);
  }
}

TEST(Npy, ReadsTheRealFortranOrderGyroArray) {
  // processed_log/IMU/gyro/value is stored Fortran-order; numpy prints its first row as
  // [-0.01832581, 0.0058136, 0.00372314].
  const NpyArray a = ReadNpyFloat64(DataDir() + "/comma2k19_example1/processed_log/IMU/gyro/value");
  ASSERT_EQ(a.shape, (std::vector<std::size_t>{6256, 3}));
  EXPECT_NEAR(a(0, 0), -0.01832581, 5e-9);
  EXPECT_NEAR(a(0, 1), 0.0058136, 5e-8);
  EXPECT_NEAR(a(0, 2), 0.00372314, 5e-9);
}

// ---- comma2k19 ----

TEST(Comma2k19, RealSegmentMatchesReadme) {
  ImportReport report;
  const ImuLog log = ImportComma2k19(DataDir() + "/comma2k19_example1", {}, &report);
  // 1200 poses; the first lies before the first gyro sample and is dropped.
  EXPECT_EQ(report.records_read, 1200u);
  ASSERT_EQ(log.size(), 1199u);
  EXPECT_NEAR(log.back().t, 59.9, 0.05);
  // README: forward mean 16.8, lateral mean +0.24, vertical mean -1.11 m/s in the device FRD frame.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const ImuSample& s : log) mean += s.v_B;
  mean /= static_cast<double>(log.size());
  EXPECT_NEAR(mean.x(), 16.8, 0.05);
  EXPECT_NEAR(mean.y(), 0.24, 0.005);
  EXPECT_NEAR(mean.z(), -1.11, 0.005);
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// The quaternion convention checked on the real data: the body rate differenced from R =
// ecef_from_device (Earth's 7.3e-5 rad/s rotation is negligible here) follows the gyro on each
// device axis (README: correlation 0.93 / 0.91 / 0.83). With R transposed the differenced rate
// would be in the wrong frame and the correlation would collapse.
TEST(Comma2k19, GyroAgreesWithTheAttitudeDifferencedRate) {
  const std::string pose = DataDir() + "/comma2k19_example1/global_pose/";
  const NpyArray t = ReadNpyFloat64(pose + "frame_times");
  const NpyArray q = ReadNpyFloat64(pose + "frame_orientations");
  std::vector<double> times(t.data);
  std::vector<Eigen::Matrix3d> R;
  for (std::size_t k = 0; k < q.rows(); ++k) {
    R.push_back(RotationFromHamiltonQuatWxyz(Eigen::Vector4d(q(k, 0), q(k, 1), q(k, 2), q(k, 3))));
  }
  const std::vector<Eigen::Vector3d> w_pose = BodyRatesFromAttitudes(times, R);
  const ImuLog log = ImportComma2k19(DataDir() + "/comma2k19_example1");
  ASSERT_EQ(log.size() + 1, w_pose.size());  // the first pose was dropped
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> a, b;
    for (std::size_t k = 0; k < log.size(); ++k) {
      a.push_back(log[k].w_B[axis]);
      b.push_back(w_pose[k + 1][axis]);
    }
    EXPECT_GT(Correlation(a, b), 0.8) << "axis " << axis;
  }
}

// ---- NovAtel ----

TEST(Novatel, BodyVelocityHandWorked) {
  // Azimuth 90 deg = heading east, pitch +0.1 rad = nose up: body x is (cos 0.1, 0, sin 0.1) in
  // ENU.
  EXPECT_TRUE((NovatelR_WB(0, 0.1, M_PI / 2).transpose() *
               Eigen::Vector3d(5 * std::cos(0.1), 0, 5 * std::sin(0.1)))
                  .isApprox(Eigen::Vector3d(5, 0, 0), 1e-14));
  // Azimuth 180 deg = heading south.
  EXPECT_TRUE((NovatelR_WB(0, 0, M_PI).transpose() * Eigen::Vector3d(0, -3, 0))
                  .isApprox(Eigen::Vector3d(3, 0, 0), 1e-14));
  // Azimuth 0 = heading north, roll +0.2 rad = right side down: body y (left, = west when level)
  // tilts up,
  // (-cos 0.2, 0, sin 0.2) in ENU.
  EXPECT_TRUE(
      (NovatelR_WB(0.2, 0, 0).transpose() * Eigen::Vector3d(-std::cos(0.2), 0, std::sin(0.2)))
          .isApprox(Eigen::Vector3d(0, 1, 0), 1e-14));
}

TEST(Novatel, ClockwiseAzimuthRateIsANegativeBodyYawRate) {
  // A synthetic file: level, azimuth growing at 0.1 rad/s (turning right), 5 m/s along the heading.
  // FLU body rate is then (0, 0, -0.1) rad/s and the body velocity (5, 0, 0).
  const std::string path = TempPath("novatel.csv");
  {
    std::ofstream out(path);
    out << "gps_time,x,y,z,ve(m/3),vn(m/s),vu(m/s),roll(rad),pitch(rad),yaw(rad)\n";
    for (int k = 0; k < 100; ++k) {
      const double yaw = 0.3 + 0.1 * 0.01 * k;
      char line[256];
      std::snprintf(line, sizeof line, "2020-10-13-23-59-59-%03d,0,0,0,%.9f,%.9f,0,0,0,%.9f",
                    k * 10 % 1000, 5 * std::sin(yaw), 5 * std::cos(yaw), yaw);
      out << (k < 100 ? line : "") << "\n";
    }
  }
  const ImuLog log = ImportNovatelEnu(path);
  ASSERT_EQ(log.size(), 100u);
  EXPECT_NEAR(log[99].t, 0.99, 1e-12);
  for (const ImuSample& s : log) {
    EXPECT_LT((s.w_B - Eigen::Vector3d(0, 0, -0.1)).norm(), 1e-6) << s.w_B.transpose();
    EXPECT_LT((s.v_B - Eigen::Vector3d(5, 0, 0)).norm(), 1e-8) << s.v_B.transpose();
  }
  std::remove(path.c_str());
}

TEST(Novatel, RealStraightDriveMatchesReadme) {
  ImportReport report;
  const ImuLog log =
      ImportNovatelEnu(DataDir() + "/pjlab_novatel_straight/novatel-enu.csv", &report);
  ASSERT_EQ(log.size(), 18965u);
  EXPECT_NEAR(log.back().t, 189.641, 1e-9);  // 16:03:08.029 -> 16:06:17.670
  // README, while |v| > 3 m/s: lateral mean -0.058 m/s, vertical mean +0.023 m/s; no turns (|yaw
  // rate| < 0.015).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  double max_yaw_rate = 0.0;
  for (const ImuSample& s : log) {
    max_yaw_rate = std::max(max_yaw_rate, std::abs(s.w_B.z()));
    if (s.v_B.norm() <= 3.0) continue;
    mean += s.v_B;
    ++n;
  }
  mean /= n;
  EXPECT_NEAR(mean.y(), -0.058, 0.001);
  EXPECT_NEAR(mean.z(), 0.023, 0.001);
  EXPECT_LT(max_yaw_rate, 0.02);
}

// ---- the shipped converted CSVs are the importers' output ----

TEST(ShippedCsv, EqualsAFreshImportTo12SignificantDigits) {
  struct Case {
    std::string csv;
    ImuLog fresh;
  };
  const std::string d = DataDir();
  const Case cases[] = {
      {d + "/kitti_raw_oxts/2011_09_30_drive_0018.csv",
       ImportKittiOxts(d + "/kitti_raw_oxts/2011_09_30_drive_0018")},
      {d + "/kitti_raw_oxts/2011_09_30_drive_0027.csv",
       ImportKittiOxts(d + "/kitti_raw_oxts/2011_09_30_drive_0027")},
      {d + "/kitti_raw_oxts/2011_10_03_drive_0027.csv",
       ImportKittiOxts(d + "/kitti_raw_oxts/2011_10_03_drive_0027")},
      {d + "/comma2k19_example1/imu_log.csv", ImportComma2k19(d + "/comma2k19_example1")},
      {d + "/pjlab_novatel_straight/imu_log.csv",
       ImportNovatelEnu(d + "/pjlab_novatel_straight/novatel-enu.csv")},
  };
  for (const Case& c : cases) {
    const ImuLog shipped = ReadImuLog(c.csv);
    ASSERT_EQ(shipped.size(), c.fresh.size()) << c.csv;
    for (std::size_t k = 0; k < shipped.size(); ++k) {
      // 12 significant digits (vfe import's default): relative 5e-12, plus an absolute floor for
      // values near 0.
      auto close = [](double a, double b) {
        return std::abs(a - b) <= 5e-12 * std::abs(b) + 1e-15;
      };
      ASSERT_TRUE(close(shipped[k].t, c.fresh[k].t)) << c.csv << " row " << k;
      for (int i = 0; i < 3; ++i) {
        ASSERT_TRUE(close(shipped[k].v_B[i], c.fresh[k].v_B[i])) << c.csv << " row " << k;
        ASSERT_TRUE(close(shipped[k].w_B[i], c.fresh[k].w_B[i])) << c.csv << " row " << k;
      }
    }
  }
}

}  // namespace
}  // namespace vfe
