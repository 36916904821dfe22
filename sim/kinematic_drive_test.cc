#include "sim/kinematic_drive.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "sim/drive.h"
#include "sim/drive_simulator.h"
#include "sim/imu_model.h"

namespace vfe::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Rates large enough that the rotations about different axes do not commute over a step, so an
// integrator that treated them as commuting would fail the reference comparison below.
DriveConfig AgileConfig(double duration_s) {
  DriveConfig config;
  config.backend = "kinematic";
  config.duration_s = duration_s;
  config.sample_period_s = 0.01;
  config.manoeuvre.speed_mps = 12.0;
  config.kinematic.yaw_rate_amplitude_radps = 0.5;
  config.kinematic.yaw_rate_period_s = 7.0;
  config.kinematic.pitch_rate_amplitude_radps = 0.2;
  config.kinematic.pitch_rate_period_s = 3.0;
  config.kinematic.roll_rate_amplitude_radps = 0.3;
  config.kinematic.roll_rate_period_s = 2.0;
  config.kinematic.speed_amplitude_mps = 3.0;
  config.kinematic.speed_period_s = 11.0;
  return config;
}

Eigen::Vector3d ExpectedRates(const KinematicConfig& k, double t) {
  return Eigen::Vector3d(
      k.roll_rate_amplitude_radps * std::sin(kTwoPi * t / k.roll_rate_period_s),
      k.pitch_rate_amplitude_radps * std::sin(kTwoPi * t / k.pitch_rate_period_s),
      k.yaw_rate_amplitude_radps * std::sin(kTwoPi * t / k.yaw_rate_period_s));
}

double ExpectedSpeed(const DriveConfig& c, double t) {
  return c.manoeuvre.speed_mps +
         c.kinematic.speed_amplitude_mps * std::sin(kTwoPi * t / c.kinematic.speed_period_s);
}

TEST(KinematicDrive, SamplesTimesAndExactNhc) {
  const DriveConfig config = AgileConfig(10.0);
  const Drive drive = SimulateKinematicDrive(config);
  ASSERT_EQ(drive.states.size(), 1001u);  // t = 0, 0.01, ..., 10 s
  EXPECT_DOUBLE_EQ(drive.sample_period_s, 0.01);
  EXPECT_NEAR(drive.states.back().t, 10.0, 1e-12);
  for (const VehicleState& s : drive.states) {
    // The point of the backend: the NHC hold exactly, not to round-off.
    EXPECT_EQ(s.v_V.y(), 0.0);
    EXPECT_EQ(s.v_V.z(), 0.0);
    EXPECT_NEAR(s.v_V.x(), ExpectedSpeed(config, s.t), 1e-12);
    EXPECT_LT((s.w_V - ExpectedRates(config.kinematic, s.t)).norm(), 1e-15);
    // R_WV stays a rotation (orthonormal, det +1) to round-off.
    EXPECT_LT((s.R_WV.transpose() * s.R_WV - Eigen::Matrix3d::Identity()).norm(), 1e-13);
    EXPECT_NEAR(s.R_WV.determinant(), 1.0, 1e-13);
  }
  EXPECT_NE(drive.description.find("kinematic"), std::string::npos);
}

// Independent reference: classical RK4 on the quaternion ODE q' = q (0, w_V) / 2 and p' = R(q) v_V
// with 50 substeps per sample. Its error (~h^4 with h = 2e-4 s) is far below the tolerance, so the
// comparison measures the backend's own integration error. The Magnus-4 + Simpson step has local
// error O(h^5); over 20 s with these rates it stays below 1e-9 rad and 1e-8 m (measured 3e-12 rad,
// 3e-10 m).
TEST(KinematicDrive, AttitudeAndPositionMatchAFineIndependentIntegration) {
  const DriveConfig config = AgileConfig(20.0);
  const Drive drive = SimulateKinematicDrive(config);
  const int substeps = 50;
  const double h = config.sample_period_s / substeps;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  auto derivative = [&](double t, const Eigen::Vector4d& qv, Eigen::Vector4d* dq,
                        Eigen::Vector3d* dp) {
    const Eigen::Quaterniond qq(qv(0), qv(1), qv(2), qv(3));
    const Eigen::Vector3d w = ExpectedRates(config.kinematic, t);
    const Eigen::Quaterniond qw = qq * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
    *dq = 0.5 * Eigen::Vector4d(qw.w(), qw.x(), qw.y(), qw.z());
    *dp = qq.normalized().toRotationMatrix() * Eigen::Vector3d(ExpectedSpeed(config, t), 0.0, 0.0);
  };
  double max_angle_error = 0.0, max_position_error = 0.0;
  for (std::size_t k = 0; k < drive.states.size(); ++k) {
    const VehicleState& s = drive.states[k];
    const Eigen::Matrix3d R_ref = q.normalized().toRotationMatrix();
    max_angle_error = std::max(
        max_angle_error, Eigen::AngleAxisd(Eigen::Matrix3d(R_ref.transpose() * s.R_WV)).angle());
    max_position_error = std::max(max_position_error, (s.p_WVo_W - p).norm());
    for (int i = 0; i < substeps; ++i) {
      const double t = s.t + i * h;
      Eigen::Vector4d qv(q.w(), q.x(), q.y(), q.z()), k1, k2, k3, k4;
      Eigen::Vector3d l1, l2, l3, l4;
      derivative(t, qv, &k1, &l1);
      derivative(t + h / 2, qv + h / 2 * k1, &k2, &l2);
      derivative(t + h / 2, qv + h / 2 * k2, &k3, &l3);
      derivative(t + h, qv + h * k3, &k4, &l4);
      qv += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      p += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
      q = Eigen::Quaterniond(qv(0), qv(1), qv(2), qv(3)).normalized();
    }
  }
  EXPECT_LT(max_angle_error, 1e-9);
  EXPECT_LT(max_position_error, 1e-8);
  // The drive really turned and tilted, so the comparison is not trivial.
  EXPECT_GT(drive.states.back().p_WVo_W.norm(), 50.0);
}

// Finite differences of the recorded pose reproduce the recorded velocities. A central difference
// has error h^2/6 |third derivative of the pose|: for p, |d3p/dt3| <= v |w'| + v |w|^2 + 2 |w| |v'|
// + |v''| ~ 20 m/s^3 with these rates, i.e. 3.4e-4 m/s at h = 0.01 s (measured 1.5e-4, falling as
// h^2); for R_WV the error is ~h^2/6 |w''| with |w''| <= 3.5 rad/s^3, i.e. 6e-5 rad/s
// (measured 5.3e-5).
TEST(KinematicDrive, RecordedPoseDifferencesGiveRecordedVelocities) {
  const Drive drive = SimulateKinematicDrive(AgileConfig(10.0));
  const double h = drive.sample_period_s;
  for (std::size_t k = 1; k + 1 < drive.states.size(); ++k) {
    const VehicleState& prev = drive.states[k - 1];
    const VehicleState& s = drive.states[k];
    const VehicleState& next = drive.states[k + 1];
    const Eigen::Vector3d v_W = (next.p_WVo_W - prev.p_WVo_W) / (2 * h);
    EXPECT_LT((s.R_WV.transpose() * v_W - s.v_V).norm(), 3.4e-4) << "t = " << s.t;
    const Eigen::AngleAxisd step(Eigen::Matrix3d(prev.R_WV.transpose() * next.R_WV));
    const Eigen::Vector3d w_prev = step.angle() * step.axis() / (2 * h);  // in the frame of prev
    // Rotate the half-way rate into V at sample k (R_prev^T R_k ~ exp(h w)).
    const Eigen::Vector3d w_V = (s.R_WV.transpose() * prev.R_WV) * w_prev;
    EXPECT_LT((w_V - s.w_V).norm(), 6e-5) << "t = " << s.t;
  }
}

TEST(KinematicDrive, ZeroRatesDriveAStraightLine) {
  DriveConfig config = AgileConfig(11.0);
  config.kinematic.yaw_rate_amplitude_radps = 0.0;
  config.kinematic.pitch_rate_amplitude_radps = 0.0;
  config.kinematic.roll_rate_amplitude_radps = 0.0;
  const Drive drive = SimulateKinematicDrive(config);
  const VehicleState& last = drive.states.back();
  // One whole speed period: distance = speed_mps * 11 s (the sinusoid integrates to 0; Simpson's
  // error ~1e-10 m).
  EXPECT_NEAR(last.p_WVo_W.x(), 12.0 * 11.0, 1e-8);
  EXPECT_EQ(last.p_WVo_W.y(), 0.0);
  EXPECT_EQ(last.p_WVo_W.z(), 0.0);
  EXPECT_TRUE(last.R_WV.isApprox(Eigen::Matrix3d::Identity(), 1e-15));
}

TEST(KinematicDrive, IdenticalConfigsGiveIdenticalDrives) {
  const Drive a = SimulateKinematicDrive(AgileConfig(5.0));
  const Drive b = SimulateKinematicDrive(AgileConfig(5.0));
  ASSERT_EQ(a.states.size(), b.states.size());
  for (std::size_t k = 0; k < a.states.size(); ++k) {
    EXPECT_EQ(a.states[k].p_WVo_W, b.states[k].p_WVo_W);
    EXPECT_EQ(a.states[k].R_WV, b.states[k].R_WV);
  }
}

// A mounted IMU on the control case: the seed's measurement rows, R_VB (v_B + w_B x l_B) rows y, z,
// are zero to round-off for the true mounting, so any estimator residual comes from the added
// sensor errors only.
TEST(KinematicDrive, TrueMountingGivesZeroNhcResidual) {
  const Drive drive = SimulateKinematicDrive(AgileConfig(10.0));
  Mounting mounting;
  mounting.R_VB = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(-2.5, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  mounting.l_B = Eigen::Vector3d(-1.2, 0.4, 0.7);
  const ImuLog log = IdealImuLog(drive, mounting);
  for (const ImuSample& s : log) {
    const Eigen::Vector3d v_V = mounting.R_VB * (s.v_B + s.w_B.cross(mounting.l_B));
    EXPECT_NEAR(v_V.y(), 0.0, 1e-13);
    EXPECT_NEAR(v_V.z(), 0.0, 1e-13);
  }
}

void ExpectConfigError(const DriveConfig& config, const std::string& field) {
  try {
    SimulateKinematicDrive(config);
    ADD_FAILURE() << "no DriveConfigError for " << field;
  } catch (const DriveConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(KinematicDrive, RejectsBadConfigNamingTheField) {
  DriveConfig c = AgileConfig(10.0);
  c.duration_s = 0.0;
  ExpectConfigError(c, "duration_s");
  c = AgileConfig(10.0);
  c.sample_period_s = -0.01;
  ExpectConfigError(c, "sample_period_s");
  c = AgileConfig(10.0);
  c.sample_period_s = 20.0;
  ExpectConfigError(c, "sample_period_s");
  c = AgileConfig(10.0);
  c.kinematic.roll_rate_period_s = 0.0;
  ExpectConfigError(c, "kinematic.roll_rate_period_s");
  c = AgileConfig(10.0);
  c.kinematic.yaw_rate_amplitude_radps = -0.1;
  ExpectConfigError(c, "kinematic.yaw_rate_amplitude_radps");
  c = AgileConfig(10.0);
  c.kinematic.pitch_rate_amplitude_radps = std::nan("");
  ExpectConfigError(c, "kinematic.pitch_rate_amplitude_radps");
  c = AgileConfig(10.0);
  c.manoeuvre.speed_mps = 2.0;  // below speed_amplitude_mps = 3: the vehicle would reverse
  ExpectConfigError(c, "manoeuvre.speed_mps");
}

// ComputeExcitation (sim/drive.h) on the kinematic drive, whose statistics are known in closed
// form: over whole periods the RMS of A sin(2 pi t / T) is A / sqrt(2) and the mean speed is
// speed_mps.
TEST(DriveExcitation, KinematicDriveStatisticsInClosedForm) {
  DriveConfig config = AgileConfig(0.0);
  config.duration_s = 462.0;  // a common multiple of the periods 7, 3, 2 and 11 s
  const Drive drive = SimulateKinematicDrive(config);
  const DriveExcitation e = ComputeExcitation(drive, 0.0);
  // Sampling a whole number of periods at 100 Hz with both end points: relative error ~1 / N.
  EXPECT_NEAR(e.speed_mean_mps, 12.0, 1e-3);
  EXPECT_NEAR(e.yaw_rate_rms_radps, 0.5 / std::sqrt(2.0), 1e-4);
  EXPECT_NEAR(e.pitch_rate_rms_radps, 0.2 / std::sqrt(2.0), 1e-4);
  EXPECT_NEAR(e.roll_rate_rms_radps, 0.3 / std::sqrt(2.0), 1e-4);
  EXPECT_EQ(e.nhc_violation_rms_mps, 0.0);
}

TEST(DriveExcitation, OnlySamplesAboveTheMinimumSpeedCount) {
  Drive drive;
  drive.sample_period_s = 1.0;
  VehicleState slow;  // standstill, turning on the spot: excluded
  slow.w_V = Eigen::Vector3d(0.0, 0.0, 1.0);
  VehicleState fast_a, fast_b;
  fast_a.v_V = Eigen::Vector3d(10.0, 0.3, -0.4);  // NHC violation 0.5 m/s
  fast_a.w_V = Eigen::Vector3d(0.1, 0.2, 0.3);
  fast_b.v_V = Eigen::Vector3d(20.0, 0.0, 0.0);
  fast_b.w_V = Eigen::Vector3d(-0.1, 0.0, 0.1);
  drive.states = {slow, fast_a, fast_b};
  const DriveExcitation e = ComputeExcitation(drive, 1.0);
  EXPECT_NEAR(e.speed_mean_mps, (std::hypot(10.0, 0.5) + 20.0) / 2, 1e-12);
  EXPECT_NEAR(e.yaw_rate_rms_radps, std::sqrt((0.09 + 0.01) / 2), 1e-12);
  EXPECT_NEAR(e.pitch_rate_rms_radps, std::sqrt(0.04 / 2), 1e-12);
  EXPECT_NEAR(e.roll_rate_rms_radps, 0.1, 1e-12);
  EXPECT_NEAR(e.nhc_violation_rms_mps, std::sqrt(0.25 / 2), 1e-12);
  const DriveExcitation none = ComputeExcitation(drive, 100.0);
  EXPECT_EQ(none.speed_mean_mps, 0.0);
  EXPECT_EQ(none.yaw_rate_rms_radps, 0.0);
}

}  // namespace
}  // namespace vfe::sim
