#include "sim/imu_model.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "estimator/rotation.h"
#include "sim/drive_config.h"
#include "sim/kinematic_drive.h"

namespace vfe::sim {
namespace {

// ------------------------------------------------------------------------------------------------
// Rigid-body kinematics against MuJoCo's own sensors.

using ModelPtr = std::unique_ptr<mjModel, decltype(&mj_deleteModel)>;
using DataPtr = std::unique_ptr<mjData, decltype(&mj_deleteData)>;

ModelPtr LoadModel(const std::string& xml) {
  const std::string path =
      ::testing::TempDir() + "imu_model_test_" + std::to_string(::getpid()) + ".xml";
  std::ofstream(path) << xml;
  char error[1000] = "";
  ModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof error), mj_deleteModel);
  std::remove(path.c_str());
  EXPECT_NE(model, nullptr) << error;
  return model;
}

Eigen::Vector3d SensorVector(const mjModel* m, const mjData* d, const char* name) {
  const int id = mj_name2id(m, mjOBJ_SENSOR, name);
  EXPECT_GE(id, 0) << name;
  const mjtNum* x = d->sensordata + m->sensor_adr[id];
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

Eigen::Matrix3d SiteRotation(const mjModel* m, const mjData* d, const char* name) {
  const int id = mj_name2id(m, mjOBJ_SITE, name);
  EXPECT_GE(id, 0) << name;
  // site_xmat is row-major and maps site-frame components to world components.
  return Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * id);
}

void ExpectNoWarnings(const mjData* d) {
  for (int i = 0; i < mjNWARNING; ++i) EXPECT_EQ(d->warning[i].number, 0) << "MuJoCo warning " << i;
}

// A free, tumbling rigid body (no gravity, no contacts) carrying the vehicle frame V as a site at
// Vo and the IMU as a site at Bo with orientation R_VB: MuJoCo's velocimeter and gyro at each site
// measure v_WVo_V, w_WV_V and v_WBo_B, w_WB_B, the quantities IdealImuLog derives from the first
// pair.
TEST(IdealImuLog, MatchesMujocoVelocimeterAndGyroAtTheMountingSite) {
  Mounting mounting;
  mounting.R_VB =
      R_VB_FromMountingRpy(Eigen::Vector3d(2.9, -0.35, 1.2));  // upside down-ish, yawed, pitched
  mounting.l_B = Eigen::Vector3d(-1.1, 0.45, 0.8);
  const Eigen::Vector3d p_BodyVo_V(-1.3, 0.1,
                                   -0.5);  // Vo site in the body, axes = V (identity quat)
  const Eigen::Vector3d p_BodyBo_V =
      p_BodyVo_V - mounting.R_VB * mounting.l_B;  // p_VoBo_V = -R_VB l_B
  double q_VB[4];
  MujocoQuatFromRotation(mounting.R_VB,
                         q_VB);  // site quat: site (B) components -> body (V) components

  char xml[4096];
  std::snprintf(xml, sizeof xml, R"(
<mujoco model="imu_kinematics">
  <option gravity="0 0 0" timestep="0.001" integrator="RK4"/>
  <worldbody>
    <body name="vehicle" pos="3 -2 0.7" quat="0.9 0.1 -0.3 0.2">
      <freejoint/>
      <geom type="box" size="2.2 0.9 0.6" mass="1500" contype="0" conaffinity="0"/>
      <geom type="sphere" pos="1.2 0.5 -0.3" size="0.3" mass="300" contype="0" conaffinity="0"/>
      <site name="Vo" pos="%.17g %.17g %.17g"/>
      <site name="imu" pos="%.17g %.17g %.17g" quat="%.17g %.17g %.17g %.17g"/>
    </body>
  </worldbody>
  <sensor>
    <velocimeter name="v_Vo" site="Vo"/>
    <gyro name="w_Vo" site="Vo"/>
    <velocimeter name="v_imu" site="imu"/>
    <gyro name="w_imu" site="imu"/>
  </sensor>
</mujoco>)",
                p_BodyVo_V.x(), p_BodyVo_V.y(), p_BodyVo_V.z(), p_BodyBo_V.x(), p_BodyBo_V.y(),
                p_BodyBo_V.z(), q_VB[0], q_VB[1], q_VB[2], q_VB[3]);
  ModelPtr model = LoadModel(xml);
  ASSERT_NE(model, nullptr);
  DataPtr data(mj_makeData(model.get()), mj_deleteData);
  const mjModel* m = model.get();
  mjData* d = data.get();
  // Free joint: linear velocity in W, angular velocity in the body frame. The asymmetric inertia
  // makes the body tumble, so w_V changes direction and the lever-arm term w_B x l_B varies.
  const double qvel[6] = {8.0, -1.5, 0.6, 0.9, -1.4, 2.1};
  for (int i = 0; i < 6; ++i) d->qvel[i] = qvel[i];

  Drive drive;
  drive.sample_period_s = m->opt.timestep;
  std::vector<Eigen::Vector3d> v_imu, w_imu;
  std::vector<Eigen::Matrix3d> R_WB;
  for (int step = 0; step < 400; ++step) {
    mj_forward(m, d);  // sensors and site poses of the current state
    VehicleState state;
    state.t = d->time;
    state.R_WV = SiteRotation(m, d, "Vo");
    state.v_V = SensorVector(m, d, "v_Vo");
    state.w_V = SensorVector(m, d, "w_Vo");
    drive.states.push_back(state);
    v_imu.push_back(SensorVector(m, d, "v_imu"));
    w_imu.push_back(SensorVector(m, d, "w_imu"));
    R_WB.push_back(SiteRotation(m, d, "imu"));
    mj_step(m, d);
  }
  ExpectNoWarnings(d);

  const ImuLog log = IdealImuLog(drive, mounting);
  ASSERT_EQ(log.size(), drive.states.size());
  double w_change = 0.0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    // The issue's requirement: agreement to 1e-6 m/s and rad/s (it is round-off, ~1e-15, since both
    // are exact).
    EXPECT_LT((log[k].v_B - v_imu[k]).norm(), 1e-6) << "step " << k;
    EXPECT_LT((log[k].w_B - w_imu[k]).norm(), 1e-6) << "step " << k;
    // The site orientation confirms the quaternion convention of the mounting: R_WB = R_WV R_VB.
    EXPECT_LT((R_WB[k] - drive.states[k].R_WV * mounting.R_VB).norm(), 1e-9) << "step " << k;
    EXPECT_EQ(log[k].t, drive.states[k].t);
    w_change = std::max(w_change, (drive.states[k].w_V - drive.states[0].w_V).norm());
  }
  EXPECT_GT(w_change, 0.1);  // the body really tumbled
  EXPECT_GT(v_imu[0].norm(), 1.0);
}

// Pins the MuJoCo quaternion convention: (w, x, y, z), active, mju_quat2Mat(q) = R_PC
// (CONVENTIONS.md).
TEST(MujocoQuaternion, ConversionMatchesMujoco) {
  const Eigen::Matrix3d R_PC =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized())).toRotationMatrix();
  double q[4];
  MujocoQuatFromRotation(R_PC, q);
  mjtNum mat[9];
  mju_quat2Mat(mat, q);
  const Eigen::Matrix3d R_mujoco =
      Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(mat);
  EXPECT_LT((R_mujoco - R_PC).norm(), 1e-14);
  EXPECT_LT((RotationFromMujocoQuat(q) - R_PC).norm(), 1e-14);
  // A rotation of +90 deg about z: MuJoCo quat (cos 45, 0, 0, sin 45) maps the child's x axis to
  // the parent's y.
  const double q_z90[4] = {std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)};
  EXPECT_LT(
      (RotationFromMujocoQuat(q_z90) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(),
      1e-15);
  mjtNum q_back[4];
  mju_mat2Quat(q_back, mat);
  const double sign = q_back[0] * q[0] < 0 ? -1.0 : 1.0;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(sign * q_back[i], q[i], 1e-14);
}

// ------------------------------------------------------------------------------------------------
// Resampling, time offset, and the ideal case.

Drive TestDrive(double duration_s) {
  DriveConfig config;
  config.duration_s = duration_s;
  config.sample_period_s = 0.01;
  config.manoeuvre.speed_mps = 10.0;
  config.kinematic.yaw_rate_amplitude_radps = 0.4;
  config.kinematic.yaw_rate_period_s = 5.0;
  config.kinematic.roll_rate_amplitude_radps = 0.3;
  config.kinematic.roll_rate_period_s = 1.5;
  return SimulateKinematicDrive(config);
}

Mounting TestMounting() {
  Mounting mounting;
  mounting.R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0.3, -0.1, 1.9));
  mounting.l_B = Eigen::Vector3d(0.8, -0.3, 0.5);
  return mounting;
}

ImuErrorModel NoErrors() {
  ImuErrorModel e;
  e.velocity_white_sigma_mps = 0.0;
  e.gyro_white_sigma_radps = 0.0;
  e.gyro_bias_sigma_radps = 0.0;
  e.gyro_bias_walk_radps_per_sqrt_s = 0.0;
  e.velocity_markov_sigma_mps = 0.0;
  e.time_offset_s = 0.0;
  return e;
}

// Ideal v_B or w_B at time t, interpolated linearly in the ideal log by the test itself.
Eigen::Vector3d Interpolate(const ImuLog& ideal, double h, double t, bool gyro) {
  const double u = (t - ideal.front().t) / h;
  auto k = static_cast<std::size_t>(std::floor(u + 1e-9));
  if (k + 1 >= ideal.size()) return gyro ? ideal.back().w_B : ideal.back().v_B;
  const double a = std::max(0.0, u - static_cast<double>(k));
  const Eigen::Vector3d x0 = gyro ? ideal[k].w_B : ideal[k].v_B;
  const Eigen::Vector3d x1 = gyro ? ideal[k + 1].w_B : ideal[k + 1].v_B;
  return (1 - a) * x0 + a * x1;
}

TEST(MakeImuLog, DisabledErrorsGiveTheIdealLog) {
  const Drive drive = TestDrive(10.0);
  const ImuLog ideal = IdealImuLog(drive, TestMounting());
  ImuErrorModel errors;  // defaults: noise on ...
  errors.gyro_bias_sigma_radps = 0.01;
  errors.time_offset_s = 0.03;
  errors.velocity_markov_sigma_mps = 0.1;
  errors.enabled = false;  // ... but all off
  const ImuLog log = MakeImuLog(drive, TestMounting(), errors, 7, 0, 0);
  ASSERT_EQ(log.size(), ideal.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_NEAR(log[k].t, ideal[k].t, 1e-12);
    EXPECT_EQ(log[k].v_B, ideal[k].v_B);
    EXPECT_EQ(log[k].w_B, ideal[k].w_B);
  }
}

TEST(MakeImuLog, OutputRateResamplesByLinearInterpolation) {
  const Drive drive = TestDrive(10.0);
  const ImuLog ideal = IdealImuLog(drive, TestMounting());
  ImuErrorModel errors = NoErrors();
  errors.rate_hz = 50.0;  // every other drive sample, exactly
  ImuLog log = MakeImuLog(drive, TestMounting(), errors, 1, 0, 0);
  ASSERT_EQ(log.size(), 501u);
  for (std::size_t j = 0; j < log.size(); ++j) {
    EXPECT_NEAR(log[j].t, 0.02 * j, 1e-12);
    EXPECT_EQ(log[j].v_B, ideal[2 * j].v_B);
    EXPECT_EQ(log[j].w_B, ideal[2 * j].w_B);
  }
  errors.rate_hz = 30.0;  // between drive samples
  log = MakeImuLog(drive, TestMounting(), errors, 1, 0, 0);
  ASSERT_EQ(log.size(), 301u);  // t = 0 .. 10 s
  for (std::size_t j = 0; j < log.size(); ++j) {
    EXPECT_NEAR(log[j].t, j / 30.0, 1e-12);
    EXPECT_LT((log[j].v_B - Interpolate(ideal, 0.01, log[j].t, false)).norm(), 1e-12);
    EXPECT_LT((log[j].w_B - Interpolate(ideal, 0.01, log[j].t, true)).norm(), 1e-12);
  }
}

// time_offset_s = gyro stamp - velocity stamp: the gyro sample stamped t holds the rate at
// t - offset.
TEST(MakeImuLog, TimeOffsetDelaysTheGyroAgainstTheVelocity) {
  const Drive drive = TestDrive(10.0);
  const ImuLog ideal = IdealImuLog(drive, TestMounting());
  ImuErrorModel errors = NoErrors();
  for (const double offset : {0.05, -0.05, 0.013}) {
    errors.time_offset_s = offset;
    const ImuLog log = MakeImuLog(drive, TestMounting(), errors, 1, 0, 0);
    ASSERT_FALSE(log.empty());
    // No extrapolation: both streams stay inside the drive.
    EXPECT_NEAR(log.front().t, std::max(0.0, offset), 1e-12);
    EXPECT_LE(log.back().t, 10.0 + std::min(0.0, offset) + 1e-12);
    EXPECT_GT(log.back().t, 10.0 + std::min(0.0, offset) - 0.01);
    for (const ImuSample& s : log) {
      EXPECT_LT((s.v_B - Interpolate(ideal, 0.01, s.t, false)).norm(), 1e-12) << offset;
      EXPECT_LT((s.w_B - Interpolate(ideal, 0.01, s.t - offset, true)).norm(), 1e-12) << offset;
    }
  }
  // A whole-sample offset picks the drive's samples exactly: 5 samples of delay.
  errors.time_offset_s = 0.05;
  const ImuLog log = MakeImuLog(drive, TestMounting(), errors, 1, 0, 0);
  EXPECT_EQ(log[0].w_B, ideal[0].w_B);
  EXPECT_EQ(log[0].v_B, ideal[5].v_B);
  EXPECT_EQ(log[10].w_B, ideal[10].w_B);
  EXPECT_EQ(log[10].v_B, ideal[15].v_B);
}

TEST(InterpolateDriveState, InterpolatesLinearlyAndAlongTheRotationGeodesic) {
  const Drive drive = TestDrive(2.0);
  const VehicleState& a = drive.states[100];
  const VehicleState& b = drive.states[101];
  const VehicleState mid = InterpolateDriveState(drive, 0.5 * (a.t + b.t));
  EXPECT_LT((mid.v_V - 0.5 * (a.v_V + b.v_V)).norm(), 1e-12);
  EXPECT_LT((mid.w_V - 0.5 * (a.w_V + b.w_V)).norm(), 1e-12);
  // Half-way on the geodesic: equal angles to both ends.
  const double to_a = Eigen::AngleAxisd(Eigen::Matrix3d(mid.R_WV.transpose() * a.R_WV)).angle();
  const double to_b = Eigen::AngleAxisd(Eigen::Matrix3d(mid.R_WV.transpose() * b.R_WV)).angle();
  EXPECT_NEAR(to_a, to_b, 1e-12);
  EXPECT_GT(to_a, 1e-4);
  EXPECT_EQ(InterpolateDriveState(drive, a.t).R_WV, a.R_WV);
  EXPECT_THROW(InterpolateDriveState(drive, 2.5), std::out_of_range);
}

TEST(MakeImuLog, RejectsBadErrorModelNamingTheField) {
  const Drive drive = TestDrive(1.0);
  const auto expect_error = [&](ImuErrorModel e, const std::string& field) {
    try {
      MakeImuLog(drive, TestMounting(), e, 1, 0, 0);
      ADD_FAILURE() << "no ImuErrorModelError for " << field;
    } catch (const ImuErrorModelError& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  };
  ImuErrorModel e;
  e.rate_hz = 0.0;
  expect_error(e, "rate_hz");
  e = ImuErrorModel();
  e.velocity_white_sigma_mps = -0.1;
  expect_error(e, "velocity_white_sigma_mps");
  e = ImuErrorModel();
  e.velocity_markov_tau_s = 0.0;
  expect_error(e, "velocity_markov_tau_s");
  e = ImuErrorModel();
  e.gyro_bias_walk_radps_per_sqrt_s = std::nan("");
  expect_error(e, "gyro_bias_walk_radps_per_sqrt_s");
}

// ------------------------------------------------------------------------------------------------
// Statistics of the error model. A motionless drive makes the log equal to the errors alone.

Drive StillDrive(double duration_s, double sample_period_s) {
  Drive drive;
  drive.sample_period_s = sample_period_s;
  const auto n = static_cast<std::size_t>(std::llround(duration_s / sample_period_s)) + 1;
  drive.states.resize(n);
  for (std::size_t k = 0; k < n; ++k) drive.states[k].t = static_cast<double>(k) * sample_period_s;
  return drive;
}

// All 3 axes of v_B (or w_B) pooled.
std::vector<double> Pool(const ImuLog& log, bool gyro) {
  std::vector<double> x;
  for (int axis = 0; axis < 3; ++axis) {
    for (const ImuSample& s : log) x.push_back(gyro ? s.w_B(axis) : s.v_B(axis));
  }
  return x;
}

double Mean(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

double Std(const std::vector<double>& x) {
  const double mean = Mean(x);
  double sum = 0.0;
  for (double v : x) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(x.size() - 1));
}

// Autocorrelation at `lag` samples, per axis of the log and averaged over the 3 axes.
double Autocorrelation(const ImuLog& log, bool gyro, std::size_t lag) {
  double r = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> x;
    for (const ImuSample& s : log) x.push_back(gyro ? s.w_B(axis) : s.v_B(axis));
    const double mean = Mean(x);
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      den += (x[i] - mean) * (x[i] - mean);
      if (i + lag < x.size()) num += (x[i] - mean) * (x[i + lag] - mean);
    }
    r += num / den / 3.0;
  }
  return r;
}

TEST(ImuErrorStatistics, WhiteNoiseHasTheConfiguredSigmaAndNoMemory) {
  const Drive drive = StillDrive(1000.0, 0.01);  // 100,001 samples x 3 axes
  ImuErrorModel errors = NoErrors();
  errors.velocity_white_sigma_mps = 0.05;
  errors.gyro_white_sigma_radps = 7e-4;
  const ImuLog log = MakeImuLog(drive, Mounting(), errors, 42, 3, 9);
  const std::vector<double> v = Pool(log, false), w = Pool(log, true);
  const double n = static_cast<double>(v.size());
  // Sample std of 3e5 normal draws: relative standard error 1 / sqrt(2n) = 0.13%; 1% is > 7
  // standard errors.
  EXPECT_NEAR(Std(v) / 0.05, 1.0, 0.01);
  EXPECT_NEAR(Std(w) / 7e-4, 1.0, 0.01);
  // Mean within 5 standard errors sigma / sqrt(n).
  EXPECT_NEAR(Mean(v), 0.0, 5 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(Mean(w), 0.0, 5 * 7e-4 / std::sqrt(n));
  // White: lag-1 autocorrelation within 5 / sqrt(n_per_axis * 3).
  EXPECT_NEAR(Autocorrelation(log, false, 1), 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(Autocorrelation(log, true, 1), 0.0, 5 / std::sqrt(n));
  // Gaussian tails: P(|x| > 2 sigma) = 4.55%, binomial standard error 0.04%.
  double outside = 0;
  for (double x : v) outside += std::abs(x) > 2 * 0.05;
  EXPECT_NEAR(outside / n, 0.0455, 0.002);
}

TEST(ImuErrorStatistics, GaussMarkovSteadyStateSigmaAndCorrelationTime) {
  const double sigma = 0.1, tau = 2.0;
  const Drive drive = StillDrive(4000.0, 0.01);
  ImuErrorModel errors = NoErrors();
  errors.velocity_markov_sigma_mps = sigma;
  errors.velocity_markov_tau_s = tau;
  const ImuLog log = MakeImuLog(drive, Mounting(), errors, 42, 0, 1);
  // T / tau = 2000 correlation times per axis, 3 axes: the relative error of the sample variance is
  // about sqrt(2 tau / (3 T)) = 1.8%, of the std 0.9%; 5% is > 5 standard errors.
  EXPECT_NEAR(Std(Pool(log, false)) / sigma, 1.0, 0.05);
  // Autocorrelation exp(-lag / tau): e^-1 at lag tau (standard error ~0.015), e^-0.5 at tau / 2.
  EXPECT_NEAR(Autocorrelation(log, false, 200), std::exp(-1.0), 0.05);
  EXPECT_NEAR(Autocorrelation(log, false, 100), std::exp(-0.5), 0.05);
  for (const ImuSample& s : log) EXPECT_EQ(s.w_B, Eigen::Vector3d::Zero());
}

// The exact discretisation holds at a coarse rate: at dt = tau / 2 the lag-1 autocorrelation is
// e^-0.5 = 0.607 (an Euler step 1 - dt / tau would give 0.5), and the variance stays sigma^2.
TEST(ImuErrorStatistics, GaussMarkovDiscretisationIsExactAtACoarseRate) {
  const double sigma = 0.2, tau = 2.0;
  const Drive drive = StillDrive(200000.0, 1.0);
  ImuErrorModel errors = NoErrors();
  errors.rate_hz = 1.0;
  errors.velocity_markov_sigma_mps = sigma;
  errors.velocity_markov_tau_s = tau;
  const ImuLog log = MakeImuLog(drive, Mounting(), errors, 5, 0, 0);
  // 200,000 samples x 3 axes, correlation 0.6 per step: standard errors ~0.0015 (correlation),
  // ~0.2% (std).
  EXPECT_NEAR(Autocorrelation(log, false, 1), std::exp(-0.5), 0.01);
  EXPECT_NEAR(Std(Pool(log, false)) / sigma, 1.0, 0.02);
}

// Stationary start: the first sample already has variance sigma^2, across trials.
TEST(ImuErrorStatistics, GaussMarkovStartsStationary) {
  const Drive drive = StillDrive(0.05, 0.01);
  ImuErrorModel errors = NoErrors();
  errors.velocity_markov_sigma_mps = 0.1;
  std::vector<double> first;
  for (std::uint64_t trial = 0; trial < 3000; ++trial) {
    const ImuLog log = MakeImuLog(drive, Mounting(), errors, 11, 0, trial);
    for (int axis = 0; axis < 3; ++axis) first.push_back(log.front().v_B(axis));
  }
  // 9000 draws: relative standard error of the std 0.75%; 4% > 5 standard errors.
  EXPECT_NEAR(Std(first) / 0.1, 1.0, 0.04);
}

TEST(ImuErrorStatistics, GyroBiasIsConstantPerTrialWithTheConfiguredSpread) {
  const Drive drive = StillDrive(5.0, 0.01);
  ImuErrorModel errors = NoErrors();
  errors.gyro_bias_sigma_radps = 0.002;
  std::vector<double> biases;
  for (std::uint64_t trial = 0; trial < 2000; ++trial) {
    const ImuLog log = MakeImuLog(drive, Mounting(), errors, 3, 1, trial);
    for (const ImuSample& s : log) ASSERT_EQ(s.w_B, log.front().w_B);  // constant within the trial
    for (int axis = 0; axis < 3; ++axis) biases.push_back(log.front().w_B(axis));
  }
  // 6000 draws: relative standard error of the std 0.9%; 5% > 5 standard errors.
  EXPECT_NEAR(Std(biases) / 0.002, 1.0, 0.05);
}

// Random walk: b(t) - b(0) has variance q^2 t, growing linearly in t.
TEST(ImuErrorStatistics, GyroBiasWalkVarianceGrowsLinearly) {
  const double q = 0.01;  // rad/s/sqrt(s)
  const Drive drive = StillDrive(100.0, 0.1);
  ImuErrorModel errors = NoErrors();
  errors.rate_hz = 10.0;
  errors.gyro_bias_walk_radps_per_sqrt_s = q;
  const std::vector<std::size_t> indices = {100, 400, 1000};  // t = 10, 40, 100 s
  std::vector<std::vector<double>> at(indices.size());
  for (std::uint64_t trial = 0; trial < 1500; ++trial) {
    const ImuLog log = MakeImuLog(drive, Mounting(), errors, 8, 2, trial);
    EXPECT_EQ(log.front().w_B, Eigen::Vector3d::Zero());  // the walk starts at 0
    for (std::size_t i = 0; i < indices.size(); ++i) {
      for (int axis = 0; axis < 3; ++axis) at[i].push_back(log[indices[i]].w_B(axis));
    }
  }
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const double t = 0.1 * static_cast<double>(indices[i]);
    const double variance = Std(at[i]) * Std(at[i]);
    // 4500 draws: relative standard error of the variance sqrt(2 / 4500) = 2.1%; 10% is ~5 standard
    // errors.
    EXPECT_NEAR(variance / (q * q * t), 1.0, 0.10) << "t = " << t;
  }
}

// ------------------------------------------------------------------------------------------------
// Streams: reproducible, independent per source and per trial, order-free.

ImuErrorModel AllErrors() {
  ImuErrorModel e;
  e.velocity_white_sigma_mps = 0.05;
  e.gyro_white_sigma_radps = 1e-3;
  e.gyro_bias_sigma_radps = 1e-3;
  e.gyro_bias_walk_radps_per_sqrt_s = 1e-4;
  e.velocity_markov_sigma_mps = 0.03;
  e.velocity_markov_tau_s = 5.0;
  e.time_offset_s = 0.0;
  return e;
}

void ExpectIdentical(const ImuLog& a, const ImuLog& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].t, b[k].t);
    ASSERT_EQ(a[k].v_B, b[k].v_B);
    ASSERT_EQ(a[k].w_B, b[k].w_B);
  }
}

bool Differ(const ImuLog& a, const ImuLog& b) {
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    if (a[k].v_B != b[k].v_B || a[k].w_B != b[k].w_B) return true;
  }
  return false;
}

TEST(ImuErrorStreams, SameKeyGivesIdenticalLogsAndAnyOtherKeyDifferentOnes) {
  const Drive drive = TestDrive(5.0);
  const Mounting mounting = TestMounting();
  const ImuLog base = MakeImuLog(drive, mounting, AllErrors(), 100, 2, 7);
  ExpectIdentical(base, MakeImuLog(drive, mounting, AllErrors(), 100, 2, 7));
  EXPECT_TRUE(Differ(base, MakeImuLog(drive, mounting, AllErrors(), 100, 2, 8)));  // trial
  EXPECT_TRUE(Differ(base, MakeImuLog(drive, mounting, AllErrors(), 100, 3, 7)));  // point
  EXPECT_TRUE(Differ(base, MakeImuLog(drive, mounting, AllErrors(), 101, 2, 7)));  // master seed
}

TEST(ImuErrorStreams, ResultsDoNotDependOnCallOrder) {
  const Drive drive = TestDrive(3.0);
  const Mounting mounting = TestMounting();
  std::vector<ImuLog> forward, backward(6);
  for (std::uint64_t trial = 0; trial < 6; ++trial) {
    forward.push_back(MakeImuLog(drive, mounting, AllErrors(), 9, 0, trial));
  }
  for (std::uint64_t trial = 6; trial-- > 0;) {
    backward[trial] = MakeImuLog(drive, mounting, AllErrors(), 9, 0, trial);
  }
  for (std::size_t trial = 0; trial < 6; ++trial) ExpectIdentical(forward[trial], backward[trial]);
}

// Trials made concurrently (a sweep's worker threads) equal the same trials made serially.
TEST(ImuErrorStreams, ThreadsGiveTheSerialResults) {
  const Drive drive = TestDrive(3.0);
  const Mounting mounting = TestMounting();
  std::vector<ImuLog> serial, parallel(8);
  for (std::uint64_t trial = 0; trial < 8; ++trial) {
    serial.push_back(MakeImuLog(drive, mounting, AllErrors(), 4, 1, trial));
  }
  std::vector<std::thread> workers;
  for (std::uint64_t worker = 0; worker < 4; ++worker) {
    workers.emplace_back([&, worker] {
      for (std::uint64_t trial = worker; trial < 8; trial += 4) {
        parallel[trial] = MakeImuLog(drive, mounting, AllErrors(), 4, 1, trial);
      }
    });
  }
  for (std::thread& w : workers) w.join();
  for (std::size_t trial = 0; trial < 8; ++trial) ExpectIdentical(serial[trial], parallel[trial]);
}

// Each source has its own stream: switching one source off leaves every other source's realisation
// unchanged.
TEST(ImuErrorStreams, EachSourceIsIndependentOfTheOthers) {
  const Drive drive = StillDrive(200.0, 0.01);
  ImuErrorModel velocity_only = NoErrors();
  velocity_only.velocity_white_sigma_mps = 0.05;
  ImuErrorModel gyro_only = NoErrors();
  gyro_only.gyro_white_sigma_radps = 1e-3;
  ImuErrorModel both = velocity_only;
  both.gyro_white_sigma_radps = 1e-3;
  both.velocity_markov_sigma_mps = 0.0;
  const ImuLog v = MakeImuLog(drive, Mounting(), velocity_only, 77, 0, 0);
  const ImuLog w = MakeImuLog(drive, Mounting(), gyro_only, 77, 0, 0);
  const ImuLog vw = MakeImuLog(drive, Mounting(), both, 77, 0, 0);
  ASSERT_EQ(v.size(), vw.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    ASSERT_EQ(vw[k].v_B, v[k].v_B);
    ASSERT_EQ(vw[k].w_B, w[k].w_B);
  }
  // And the streams are uncorrelated: |r| within 5 / sqrt(n) between velocity and gyro noise on
  // each axis pair.
  const std::vector<double> x = Pool(vw, false), y = Pool(vw, true);
  const double mx = Mean(x), my = Mean(y);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  EXPECT_NEAR(sxy / std::sqrt(sxx * syy), 0.0, 5 / std::sqrt(static_cast<double>(x.size())));
}

// Trials are independent: the noise of trial k and k + 1 are uncorrelated.
TEST(ImuErrorStreams, NeighbouringTrialsAreUncorrelated) {
  const Drive drive = StillDrive(200.0, 0.01);
  ImuErrorModel errors = NoErrors();
  errors.velocity_white_sigma_mps = 0.05;
  const std::vector<double> a = Pool(MakeImuLog(drive, Mounting(), errors, 1, 0, 0), false);
  const std::vector<double> b = Pool(MakeImuLog(drive, Mounting(), errors, 1, 0, 1), false);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += a[i] * b[i];
    saa += a[i] * a[i];
    sbb += b[i] * b[i];
  }
  EXPECT_NEAR(sab / std::sqrt(saa * sbb), 0.0, 5 / std::sqrt(static_cast<double>(a.size())));
}

}  // namespace
}  // namespace vfe::sim
