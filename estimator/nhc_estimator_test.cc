// The estimator's contract (issue 2): exact recovery on noise-free kinematic drives, any mounting
// from an identity start, roll held at its prior, straight driving reported lever-arm unobservable,
// and Monte Carlo consistency.
#include "estimator/nhc_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "estimator/mounting_angles.h"
#include "estimator/prior_angles.h"
#include "estimator/rotation.h"
#include "estimator/testing/kinematic_log.h"

namespace vfe {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Options for noise-free data: no sensor noise (so no errors-in-variables correction), weights from
// the NHC sigma. The kinematic drive is a rigid body without tyre slip, pitch compliance or roll
// centre, so the vehicle-dynamics priors are centred on the truth, K = 0, x_pc = 0 (the default
// centres, real-car values, would pull the noise-free estimate by prior information / data
// information ~ 1e-7 relative) and the roll-centre correction is off.
EstimatorOptions NoiseFreeOptions() {
  EstimatorOptions options;
  options.noise = {0.0, 0.0, 0.05};
  options.vehicle.K_y_prior_mean = options.vehicle.K_z_prior_mean = 0.0;
  options.vehicle.pitch_centre_x_prior_mean_m = options.vehicle.K_c_prior_mean = 0.0;
  options.vehicle.roll_centre_height_prior_mean_m = 0.0;
  options.vehicle.roll_centre_height_prior_sigma_m = 0.0;
  return options;
}

// NoiseFreeOptions with the nominal at the truth (R_VB, l_B).
EstimatorOptions NoiseFreeOptionsAt(const Eigen::Matrix3d& R_VB, const Eigen::Vector3d& l_B) {
  EstimatorOptions options = NoiseFreeOptions();
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  return options;
}

bool Contains(const std::vector<std::string>& list, const std::string& text) {
  for (const auto& s : list)
    if (s.find(text) != std::string::npos) return true;
  return false;
}

TEST(NhcEstimatorTest, NoiseFreeRecoversPitchYawLeverArmFromLargeStartErrors) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(u(rng), u(rng), 3 * u(rng)));
    const Eigen::Vector3d l_B(u(rng), u(rng), u(rng));
    const ImuLog log = testing::MakeKinematicLog({}, R_VB, l_B);
    EstimatorOptions options = NoiseFreeOptions();
    // Start errors: up to 30 deg about each V axis (roll included) and 1 m on each lever-arm axis.
    const Eigen::Vector3d start_error(30 * kDeg * u(rng), 30 * kDeg * u(rng), 30 * kDeg * u(rng));
    options.nominal_R_VB = Euler312(start_error) * R_VB;
    options.nominal_l_B = l_B + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const EstimatorSummary s = Solve(options, log);
    ASSERT_EQ(s.status, Status::kConverged) << s.message;
    // The estimate differs from the truth only by a rotation about V's x axis (roll, held at the
    // prior).
    const Eigen::Matrix3d E = s.R_VB * R_VB.transpose();
    EXPECT_LT((E * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 1e-9)
        << "trial " << trial;
    EXPECT_LT((s.l_B - l_B).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    // Roll equals the prior mean; its sigma is the prior sigma. With the estimate 30 deg from the
    // prior centre, roll about the estimate's x axis mixes in the prior frame's pitch/yaw by g =
    // dd1/de (|g| < 1): sigma^2 = prior^2
    // + g^T C g, and the data's C (~(1e-4 rad)^2) adds < 1e-4 relative.
    EXPECT_NEAR(PriorAngles(s.R_VB, *options.nominal_R_VB)[0], 0.0, 1e-12);
    EXPECT_NEAR(s.sigma[0], options.prior.roll_sigma_rad, 1e-4 * options.prior.roll_sigma_rad);
    EXPECT_TRUE(s.observability.from_data[3] && s.observability.from_data[4] &&
                s.observability.from_data[5]);
  }
}

TEST(NhcEstimatorTest, AnyMountingFromIdentityStart) {
  const Eigen::Vector3d mountings_deg[] = {
      {0, 0, 0},  {0, 0, 90}, {0, 0, -90},  {0, 0, 180},    {180, 0, 0},     {180, 0, 90},
      {90, 0, 0}, {0, 60, 0}, {-90, 0, 90}, {30, -40, 135}, {170, 20, -100}, {0, 89, 0}};
  for (const Eigen::Vector3d& rpy_deg : mountings_deg) {
    const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(rpy_deg * kDeg);
    const Eigen::Vector3d l_B(0.8, -0.3, 0.5);
    const ImuLog log = testing::MakeKinematicLog({}, R_VB, l_B);
    const EstimatorSummary s =
        Solve(NoiseFreeOptions(), log);  // no nominal: identity start, data initialise
    ASSERT_EQ(s.status, Status::kConverged) << rpy_deg.transpose() << ": " << s.message;
    const Eigen::Matrix3d E = s.R_VB * R_VB.transpose();
    EXPECT_LT((E * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 1e-9)
        << rpy_deg.transpose();
    EXPECT_LT((s.l_B - l_B).cwiseAbs().maxCoeff(), 1e-9) << rpy_deg.transpose();
  }
}

TEST(NhcEstimatorTest, RollRecoveredWhenTheGyroAxisIsUpright) {
  // Without a nominal, V's z axis comes from the gyro's yaw axis (sign: IMU upright); a 25 deg roll
  // mount is found.
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(25, 5, -10) * kDeg);
  testing::KinematicDrive drive;
  drive.roll_rate_amplitude_radps = 0.0;
  drive.pitch_rate_amplitude_radps = 0.0;
  const ImuLog log = testing::MakeKinematicLog(drive, R_VB, Eigen::Vector3d(0.5, 0, 0));
  EstimatorOptions options = NoiseFreeOptions();
  // A weak lever-arm prior holds the unexcited directions (no roll rate). 100 m, not 1 m: with
  // K_y estimated alongside, l_x along V is determined less strongly (the speed varies by only
  // +-20 %), and a 1 m prior centred 0.5 m from the truth pulls it by 1 cm and the rotation by
  // 2e-8 rad (measured); the pull scales with 1 / sigma^2.
  options.prior.lever_arm_sigma_m.setConstant(100.0);
  const EstimatorSummary s = Solve(options, log);
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_LT(RotationErrorAngles(s.R_VB, R_VB).norm(), 1e-9);
}

TEST(NhcEstimatorTest, StraightDrivingReportsLeverArmUnobservable) {
  testing::KinematicDrive drive;
  drive.yaw_rate_amplitude_radps = drive.pitch_rate_amplitude_radps =
      drive.roll_rate_amplitude_radps = 0.0;
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, 2, 3) * kDeg);
  const Eigen::Vector3d l_B(1.0, 0.2, -0.4);
  EstimatorOptions options = NoiseFreeOptions();
  options.nominal_R_VB = Eigen::Matrix3d::Identity();
  options.nominal_l_B = Eigen::Vector3d(0.7, 0.0, 0.0);
  const EstimatorSummary s = Solve(options, testing::MakeKinematicLog(drive, R_VB, l_B));
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  for (int k = 3; k < 6; ++k) {
    EXPECT_FALSE(s.observability.determined[k]);
    EXPECT_TRUE(std::isinf(s.sigma[k]));
  }
  EXPECT_TRUE(s.l_B.isApprox(options.nominal_l_B, 1e-15))
      << "held at nominal, not a garbage number";
  EXPECT_TRUE(Contains(s.observability.unobservable, "lever arm x")) << s.message;
  EXPECT_TRUE(Contains(s.observability.unobservable, "no roll-rate excitation"));
  // Pitch and yaw still come from forward motion (CONVENTIONS fact 2).
  const Eigen::Matrix3d E = s.R_VB * R_VB.transpose();
  EXPECT_LT((E * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 1e-9);
  EXPECT_TRUE(std::isinf(s.observability.condition_number));
}

TEST(NhcEstimatorTest, NoRollRateLeavesLateralAndVerticalLeverArmUndetermined) {
  testing::KinematicDrive drive;
  drive.roll_rate_amplitude_radps = 0.0;
  const Eigen::Vector3d l_B(0.9, 0.1, -0.3);
  EstimatorOptions options = NoiseFreeOptions();
  options.nominal_R_VB = Eigen::Matrix3d::Identity();
  const EstimatorSummary s =
      Solve(options, testing::MakeKinematicLog(drive, Eigen::Matrix3d::Identity(), l_B));
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  EXPECT_TRUE(s.observability.determined[3]);
  EXPECT_NEAR(s.l_B.x(), l_B.x(), 1e-9);
  EXPECT_FALSE(s.observability.determined[4]);
  EXPECT_FALSE(s.observability.determined[5]);
  EXPECT_TRUE(Contains(s.observability.unobservable,
                       "lever arm y (vehicle axis): no roll-rate excitation"));
}

TEST(NhcEstimatorTest, GyroNoiseAloneDoesNotCountAsExcitation) {
  // CONVENTIONS fact 3 trap: noisy gyro, no roll at all; l_y, l_z must be undetermined, not pulled
  // to zero.
  testing::KinematicDrive drive;
  drive.roll_rate_amplitude_radps = 0.0;
  drive.duration_s = 300.0;
  testing::KinematicNoise noise{0.05, 0.01, 0.05};
  EstimatorOptions options;
  options.noise = {noise.velocity_sigma_mps, noise.gyro_sigma_radps, noise.nhc_sigma_mps};
  options.nominal_R_VB = Eigen::Matrix3d::Identity();
  const EstimatorSummary s =
      Solve(options, testing::MakeKinematicLog(drive, Eigen::Matrix3d::Identity(),
                                               Eigen::Vector3d(0.9, 0.4, -0.5), noise, 3));
  ASSERT_TRUE(s.IsSolutionUsable()) << s.message;
  EXPECT_FALSE(s.observability.determined[4]);
  EXPECT_FALSE(s.observability.determined[5]);
}

TEST(NhcEstimatorTest, ConstantOneWayCircleConfoundsYawAndLeverArmX) {
  testing::KinematicDrive drive;
  drive.speed_amplitude_mps = drive.yaw_rate_amplitude_radps = 0.0;
  drive.pitch_rate_amplitude_radps = drive.roll_rate_amplitude_radps = 0.0;
  drive.yaw_rate_offset_radps = 0.4;
  EstimatorOptions options = NoiseFreeOptions();
  options.nominal_R_VB = Eigen::Matrix3d::Identity();
  const EstimatorSummary s = Solve(
      options,
      testing::MakeKinematicLog(drive, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.9, 0, 0)));
  EXPECT_FALSE(s.observability.determined[3]);
  EXPECT_TRUE(Contains(s.observability.unobservable, "lever arm x (vehicle axis): confounded"))
      << s.message;
  EXPECT_TRUE(Contains(s.observability.weak, "conditional on the confounded lever arm"));
  EXPECT_EQ(s.status, Status::kConverged);
}

TEST(NhcEstimatorTest, FailuresAreResults) {
  EstimatorOptions options;
  EXPECT_EQ(Solve(options, {}).status, Status::kNotEnoughMotion);
  ImuLog log = testing::MakeKinematicLog({}, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  log[10].v_B.y() = std::numeric_limits<double>::infinity();
  const EstimatorSummary bad = Solve(options, log);
  EXPECT_EQ(bad.status, Status::kBadInput);
  EXPECT_NE(bad.message.find("sample 10"), std::string::npos) << bad.message;
  options.noise.velocity_sigma_mps = -1.0;
  EXPECT_EQ(Solve(options, log).status, Status::kBadInput);
  EXPECT_FALSE(Solve(options, log).IsSolutionUsable());
}

// 2 % wild samples (v_B off by 3.6 m/s every 50th sample) move the Huber estimate by a few sigma
// from the clean log's, the plain one by hundreds (measured: yaw 1.1e-4 rad against 5.8e-3, sigma
// 3e-5).
TEST(NhcEstimatorTest, HuberResistsOutliers) {
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0, 2, -3) * kDeg);
  const Eigen::Vector3d l_B(0.6, 0.1, -0.2);
  testing::KinematicNoise noise{0.02, 1e-3, 0.02};
  const ImuLog clean_log = testing::MakeKinematicLog({}, R_VB, l_B, noise, 9);
  ImuLog log = clean_log;
  for (std::size_t i = 0; i < log.size(); i += 50) log[i].v_B += Eigen::Vector3d(0, 3.0, -2.0);
  EstimatorOptions options;
  options.noise = {0.02, 1e-3, 0.02};
  options.nominal_R_VB = Eigen::Matrix3d::Identity();
  options.outliers.reject = false;  // Huber alone against the plain fit
  options.robust = true;
  const EstimatorSummary clean = Solve(options, clean_log);
  const EstimatorSummary robust = Solve(options, log);
  options.robust = false;
  const EstimatorSummary plain = Solve(options, log);
  ASSERT_TRUE(clean.IsSolutionUsable()) << clean.message;
  ASSERT_TRUE(robust.IsSolutionUsable()) << robust.message;
  const double clean_yaw = RotationErrorAngles(clean.R_VB, R_VB)[2];
  const double robust_moved = std::abs(RotationErrorAngles(robust.R_VB, R_VB)[2] - clean_yaw);
  const double plain_moved = std::abs(RotationErrorAngles(plain.R_VB, R_VB)[2] - clean_yaw);
  EXPECT_LT(robust_moved, 5 * robust.sigma[2]);
  EXPECT_GT(plain_moved, 20 * robust_moved);
}

// Monte Carlo consistency (GTSAM-style): the scatter of seeded trials equals the reported
// covariance, for every parameter (e, l_B, K_y, K_z) the data determine.
struct MonteCarloCase {
  int trials = 500;
  testing::KinematicDrive drive;
  testing::KinematicNoise noise{0.05, 2e-3, 0.05};
  bool check_roll = true;
  // Each trial's car draws its slip K_y and squat K_z from the estimator's priors (a fleet, not one
  // car), and the check requires them held: what the held terms' prior sigmas put into the
  // others' reported sigma (the consider covariance) is then a spread the trials sample.
  bool held_terms_from_prior = false;
  // The share of trials allowed outside 3 sigma: Gaussian errors have 0.27 %; allow 1 % for the
  // tails of finite samples. A fleet's errors carry the product of two independent normals (its
  // held K_z times the drive resistance), whose tails are heavier.
  double max_outside_3_sigma = 0.01;
  // |spread / reported sigma - 1| allowed: N trials estimate a sigma to 1/sqrt(2N) (3.2 % at 500,
  // 4.1 % at 300, 2.2 % at 1000), so 10 % is 2.5-3 standard errors.
  double spread_tolerance = 0.10;
};

void ExpectConsistent(const MonteCarloCase& c) {
  EstimatorOptions options;
  options.noise = {c.noise.velocity_sigma_mps, c.noise.gyro_sigma_radps, c.noise.nhc_sigma_mps};
  const Eigen::Matrix3d R_nominal = R_VB_FromMountingRpy(Eigen::Vector3d(2, -1, 3) * kDeg);
  const Eigen::Vector3d l_nominal(0.5, -0.2, 0.3);
  options.nominal_R_VB = R_nominal;
  options.nominal_l_B = l_nominal;
  // The drives are on a level road, known to be level (the cross slope's consider: its own test,
  // road_crossfall_test.cc; the grade's is the drive resistance's, checked here).
  options.vehicle.road_crossfall_sigma = 0.0;
  options.vehicle.road_grade_sigma = 0.0;
  std::mt19937_64 rng(2026);
  // the aerodynamic drag's draws, a stream of their own (the others' as before it was drawn)
  std::mt19937_64 aero_rng(2027);
  std::normal_distribution<double> gauss(0.0, 1.0);
  using ParamErrors = Eigen::Matrix<double, kParamDim, 1>;
  ParamErrors sum = ParamErrors::Zero(), sum2 = ParamErrors::Zero(),
              var_reported = ParamErrors::Zero();
  ParamErrors outside3 = ParamErrors::Zero();
  // A vehicle term held at its prior in any trial is checked through the others' sigmas only (its
  // error is the prior's, the same in every trial).
  std::array<bool, kVehicleTermCount> held{};
  for (int trial = 0; trial < c.trials; ++trial) {
    // True roll drawn from the prior about V's x axis; pitch, yaw and lever arm off the nominal by
    // a few deg / cm.
    const Eigen::Matrix3d R_VB =
        R1(options.prior.roll_sigma_rad * gauss(rng)) *
        Euler312(Eigen::Vector3d(0, 2 * kDeg * gauss(rng), 2 * kDeg * gauss(rng))) * R_nominal;
    const Eigen::Vector3d l_B =
        l_nominal + 0.05 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    // The roll centre, which the NHC cannot tell from the lever arm along V's z axis, drawn from
    // the prior the estimator corrects by (its sigma is then inside the reported lever-arm sigma).
    testing::KinematicDrive drive = c.drive;
    drive.roll_centre_height_m = options.vehicle.roll_centre_height_prior_mean_m +
                                 options.vehicle.roll_centre_height_prior_sigma_m * gauss(rng);
    // Likewise the drive resistance of the squat term, its rolling and aerodynamic parts
    // (considered: their sigma is inside the reported pitch sigma wherever K_z is not zero).
    drive.drive_resistance_mps2 = options.vehicle.drive_resistance_prior_mean_mps2 +
                                  options.vehicle.drive_resistance_prior_sigma_mps2 * gauss(rng);
    drive.aero_drag_per_m = options.vehicle.aero_drag_prior_mean_per_m +
                            options.vehicle.aero_drag_prior_sigma_per_m * gauss(aero_rng);
    // And the tyres' saturation kappa where the drive's slip saturates (considered: its sigma is
    // inside the reported lever-arm and slip sigmas where the turns span lateral accelerations).
    if (c.drive.tyre_saturation > 0.0)
      drive.tyre_saturation =
          options.vehicle.tyre_saturation + options.vehicle.tyre_saturation_sigma * gauss(rng);
    // And the rear load transfer, where the slip changes with the speed.
    if (c.drive.rear_load_transfer_s2pm > 0.0)
      drive.rear_load_transfer_s2pm =
          std::max(0.0, options.vehicle.rear_load_transfer_s2pm +
                            options.vehicle.rear_load_transfer_sigma_s2pm * gauss(rng));
    // The cornering rise drawn from its prior (the data carry about 20 times the prior's
    // information: a fixed truth 1.5 prior sigmas off would show the prior's pull, 0.2 sigma, as
    // a bias), within 2 prior sigmas: further out the data's value is screened as implausible
    // and held at the prior (VehicleDynamicsOptions::max_prior_sigmas), a real-car rule. The
    // cornering dive likewise, within 3 prior sigmas: the data separate it from K_c only by the
    // speed's variation, so its prior carries a good share of its information and a truth drawn
    // from a narrower law than the prior would scatter less than the reported sigma (a normal cut
    // at 2 sigmas has a spread of 0.88 sigma).
    double z_c = gauss(rng);
    while (std::abs(z_c) > 2.0) z_c = gauss(rng);
    drive.K_c = options.vehicle.K_c_prior_mean + options.vehicle.K_c_prior_sigma * z_c;
    double z_d = gauss(rng);
    while (std::abs(z_d) > 3.0) z_d = gauss(rng);
    drive.K_d = options.vehicle.K_d_prior_mean_m + options.vehicle.K_d_prior_sigma_m * z_d;
    double z_r = gauss(rng);
    while (std::abs(z_r) > 3.0) z_r = gauss(rng);
    drive.K_r = options.vehicle.K_r_prior_mean_s2 + options.vehicle.K_r_prior_sigma_s2 * z_r;
    if (c.held_terms_from_prior) {
      drive.K_y = options.vehicle.K_y_prior_mean + options.vehicle.K_y_prior_sigma * gauss(rng);
      drive.K_z = options.vehicle.K_z_prior_mean + options.vehicle.K_z_prior_sigma * gauss(rng);
    }
    const EstimatorSummary s =
        Solve(options, testing::MakeKinematicLog(drive, R_VB, l_B, c.noise, 1000 + trial));
    ASSERT_EQ(s.status, Status::kConverged) << s.message;
    if (c.held_terms_from_prior) {
      ASSERT_NE(s.vehicle.source[0], VehicleTermSource::kFromData) << "trial " << trial;
      ASSERT_NE(s.vehicle.source[1], VehicleTermSource::kFromData) << "trial " << trial;
    }
    for (int t = 0; t < kVehicleTermCount; ++t)
      held[t] = held[t] || s.vehicle.source[t] != VehicleTermSource::kFromData;
    ParamErrors err, sigma;
    err << RotationErrorAngles(s.R_VB, R_VB), s.l_B - l_B, s.vehicle.terms[0] - drive.K_y,
        s.vehicle.terms[1] - drive.K_z, s.vehicle.terms[2] - drive.pitch_centre_x_m,
        s.vehicle.terms[3] - drive.K_c, s.vehicle.terms[4] - drive.K_d,
        s.vehicle.terms[5] - drive.K_r;
    sigma << s.sigma, s.vehicle.sigma;
    sum += err;
    sum2 += err.cwiseProduct(err);
    var_reported += sigma.cwiseProduct(sigma);
    for (int k = 0; k < kParamDim; ++k) outside3[k] += std::abs(err[k]) > 3.0 * sigma[k];
  }
  static const char* kNames[kParamDim] = {"roll",        "pitch",       "yaw", "lever_arm_x",
                                          "lever_arm_y", "lever_arm_z", "K_y", "K_z",
                                          "x_pc",        "K_c",         "K_d", "K_r"};
  for (int k = c.check_roll ? 0 : 1; k < kParamDim; ++k) {
    if (k >= 6 && held[k - 6]) {
      std::printf("%-12s held at its prior in some trials: not checked\n", kNames[k]);
      continue;
    }
    const double mean = sum[k] / c.trials;
    const double spread = std::sqrt((sum2[k] - c.trials * mean * mean) / (c.trials - 1));
    const double reported = std::sqrt(var_reported[k] / c.trials);
    std::printf("%-12s spread/reported %.3f  mean/SE %+.2f  outside 3 sigma %.0f of %d\n",
                kNames[k], spread / reported, mean / (spread / std::sqrt(c.trials)), outside3[k],
                c.trials);
    EXPECT_NEAR(spread / reported, 1.0, c.spread_tolerance) << kNames[k];
    EXPECT_LT(std::abs(mean), 3.0 * spread / std::sqrt(c.trials)) << kNames[k];
    EXPECT_LE(outside3[k], c.max_outside_3_sigma * c.trials) << kNames[k];
  }
}

TEST(NhcEstimatorTest, MonteCarloSpreadMatchesReportedSigma) { ExpectConsistent({}); }

// The kinematic backend with the truth violating the NHC as a real car does (rear-tyre slip K_y,
// squat/dive pitch K_z, pitch centre, cornering rise K_c and the body's roll in turns,
// docs/vehicle_terms_derivation.txt), at speeds spanning two levels (7 and 17 m/s, so that K_y
// separates from the lever arm): the terms and the lever arm recovered. The tyres saturate, each
// trial's kappa drawn from the estimator's 0.45 +- 0.15 (measured: lever arm x and K_y scatter
// 0.98 and 1.01 times the reported sigma; with every trial's kappa at 0.45, 0.78 and 0.35: the
// consider's share is then a spread the trials do not sample).
TEST(NhcEstimatorTest, MonteCarloRecoversSlipAndPitchCompliance) {
  MonteCarloCase c;
  c.trials = 300;
  c.drive.speed_mps = 12.0;
  c.drive.speed_amplitude_mps = 5.0;
  c.drive.yaw_rate_amplitude_radps = 0.25;  // a_y up to 4 m/s^2 at 17 m/s
  c.drive.K_y = 0.006;
  c.drive.K_z = -0.004;
  c.drive.relaxation_length_m = VehicleDynamicsOptions().tyre_relaxation_length_m;
  c.drive.tyre_saturation = VehicleDynamicsOptions().tyre_saturation;
  c.drive.rear_load_transfer_s2pm = VehicleDynamicsOptions().rear_load_transfer_s2pm;
  // the body's squat/dive follows the acceleration averaged as the estimator's regressor does
  c.drive.accel_half_window_s = VehicleDynamicsOptions().accel_half_window_s;
  c.drive.pitch_centre_x_m = 1.2;
  // the body rolls 5.7 deg/g in the turns: its yaw rate's share in the gyro's pitch rate is not
  // pitching (ModelConstants' gamma)
  c.drive.roll_gradient_radpmps2 = 0.01;
  ExpectConsistent(c);
}

// An NHC violation that oscillates (a lightly damped body mode at 1.5 Hz, as bumps excite the
// body's roll and pitch) beside white noise: batches shorter than a few of its periods count the
// oscillation, which cancels over the drive, as variance. The batch length doubles while
// consecutive batch sums are anti-correlated (score_covariance.h), and the reported sigma is the
// trials' scatter (measured: 0.91-1.04; with the AR(1) plug-in's batches alone 0.61-0.83). The
// sigmas then rest on fewer batches, whose t-like tails put up to 1.3 % of the trials beyond 3
// sigma.
TEST(NhcEstimatorTest, AnOscillatingViolationIsNotCountedAsVariance) {
  MonteCarloCase c;
  c.trials = 300;
  c.noise.nhc_oscillation_sigma_mps = 0.1;
  c.noise.nhc_oscillation_damping = 0.1;
  c.drive.duration_s = 120.0;
  c.max_outside_3_sigma = 0.02;
  ExpectConsistent(c);
}

// Laps of a circle with a vertical NHC violation tied to the place on the lap (the road's bumps):
// the covariance counts the laps' correlation (estimator/revisit_clusters.h), so the data's part of
// pitch's sigma is wider than the time batches alone give (measured: 0.0238 against 0.0096 deg);
// with revisit_cell_m = 0 no cell is made.
TEST(NhcEstimatorTest, LapsOverTheSameGroundWidenTheSigma) {
  testing::KinematicDrive drive;
  drive.speed_amplitude_mps = 0.0;
  // turning 0.4 rad/s on average (a lap in 15.7 s, 3.8 laps) with a yaw-rate swing twice a lap,
  // so that the path closes on every lap and the turns are not all of one rate
  drive.yaw_rate_offset_radps = 0.4;
  drive.yaw_rate_amplitude_radps = 0.2;
  drive.yaw_rate_period_s = M_PI / 0.4;
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, 2, 30) * kDeg);
  const Eigen::Vector3d l_B(-1.2, 0.3, -0.8);
  ImuLog log = testing::MakeKinematicLog(drive, R_VB, l_B, {0.05, 7.3e-4, 0.0}, 5);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> gauss;
  std::vector<double> a(12), phase(12);
  for (int k = 0; k < 12; ++k) a[k] = 0.02 * gauss(rng), phase[k] = 2.0 * M_PI * gauss(rng);
  for (ImuSample& sample : log) {
    const double theta = drive.yaw_rate_offset_radps * sample.t;  // the place on the lap
    double v_z = 0.0;
    for (int k = 0; k < 12; ++k) v_z += a[k] * std::sin((k + 4) * theta + phase[k]);
    sample.v_B += R_VB.transpose() * Eigen::Vector3d(0.0, 0.0, v_z);
  }
  EstimatorOptions options;
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  const EstimatorSummary laps = Solve(options, log);
  options.revisit_cell_m = 0.0;
  const EstimatorSummary batches = Solve(options, log);
  ASSERT_TRUE(laps.IsSolutionUsable()) << laps.message;
  ASSERT_TRUE(batches.IsSolutionUsable()) << batches.message;
  EXPECT_GT(laps.covariance_report.revisited_cells, 10);
  EXPECT_EQ(batches.covariance_report.revisit_cells, 0);
  // the data's share of pitch's variance (the held squat's share does not depend on it)
  const double with_laps = std::sqrt(laps.sigma_budget.variance[0][1]),
               without = std::sqrt(batches.sigma_budget.variance[0][1]);
  std::printf("pitch sigma from the data %.3g deg with the laps' correlation, %.3g without\n",
              with_laps / kDeg, without / kDeg);
  EXPECT_GT(with_laps, 1.3 * without);
}

// One car's held terms are a bias the same in every trial, so one car cannot check what their
// priors put into the reported sigma (the MuJoCo car's pitch ratios 0.23-0.60 where K_z is held
// near its prior mean, README). A fleet can: at one constant speed the squat K_z is not excited
// (only its share of the cruise's drive resistance, a pitch-like K_z a_r, reaches the data) and
// the slip K_y is not told from the lever arm's x, so both are held, and each trial's car draws
// them from the priors. The scatter of pitch and of the lever arm's x, which their held sigmas
// dominate, then equals the reported sigma (measured over 1500 trials: pitch 1.037, x 1.036; the
// linear consider analysis alone, without the product of the held K_z and the drive resistance,
// gave pitch 1.083).
TEST(NhcEstimatorTest, HeldTermsPriorsAreInsideTheReportedSigmaOverAFleet) {
  MonteCarloCase c;
  c.trials = 1000;
  c.max_outside_3_sigma = 0.02;
  // 2.7 standard errors: without the squat's product term pitch scattered 1.083 times its sigma
  // here
  c.spread_tolerance = 0.06;
  c.drive.speed_amplitude_mps = 0.0;
  c.held_terms_from_prior = true;
  ExpectConsistent(c);
}

// A roll error delta (roll rests on its prior) turns delta w_z into the pitch-centre term's pitch
// rate and delta K_y s^2 w_z of the slip into the vertical; on turns both ways the term would fit
// x_pc to their ratio (-K_y s^2) whatever delta's sign, and pitch, which x_pc confounds through the
// mean pitch rate, with it. With the yaw rate's share removed (ModelConstants' beta) the estimate
// is the same at a nominal roll off by +-2 prior sigmas as at the true roll.
TEST(NhcEstimatorTest, PitchCentreAndPitchDoNotFollowTheRollError) {
  testing::KinematicDrive drive;
  drive.K_y = 0.006;
  drive.pitch_centre_x_m = 2.0;
  drive.pitch_rate_amplitude_radps = 0.005;  // little pitching of its own: x_pc rests on it
  drive.speed_amplitude_mps = 0.0;
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, 2, 30) * kDeg);
  const Eigen::Vector3d l_B(-1.2, 0.3, -0.8);
  const ImuLog log = testing::MakeKinematicLog(drive, R_VB, l_B, {0.05, 7.3e-4, 0.0}, 7);
  EstimatorOptions options;
  options.nominal_l_B = l_B;
  const auto solve = [&](double roll_error_rad) {
    options.nominal_R_VB = R1(roll_error_rad) * R_VB;
    const EstimatorSummary s = Solve(options, log);
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    return s;
  };
  const EstimatorSummary at_truth = solve(0.0);
  ASSERT_EQ(at_truth.vehicle.source[2], VehicleTermSource::kFromData);
  for (const double delta : {2.0, -2.0}) {
    const EstimatorSummary s = solve(delta * options.prior.roll_sigma_rad);
    EXPECT_NEAR(s.vehicle.terms[2], at_truth.vehicle.terms[2], 0.5 * at_truth.vehicle.sigma[2])
        << "x_pc at a roll error of " << delta << " prior sigmas";
    const Eigen::Vector3d e = RotationErrorAngles(s.R_VB, R_VB),
                          e0 = RotationErrorAngles(at_truth.R_VB, R_VB);
    EXPECT_NEAR(e[1], e0[1], 0.5 * at_truth.sigma[1]) << "pitch at " << delta << " prior sigmas";
  }
}

// The body rolls in turns by phi = gamma a_y, so the gyro's pitch rate carries phi w_z = gamma s
// w_z^2, positive in left and right turns alike; it is not pitching. Taken as pitch rate, the
// pitch-centre term turns its mean into a vertical velocity that the pitch and the cornering rise
// then take up. With the body roll's share removed (ModelConstants' gamma) a noise-free drive with
// a pitch centre, body roll and cornering rise gives the truth (measured: pitch 1.8e-6 rad off
// with gamma; 9.4e-5 rad and gamma 0 without it).
TEST(NhcEstimatorTest, BodyRollInTurnsIsNotPitching) {
  testing::KinematicDrive drive;
  drive.pitch_centre_x_m = 1.5;
  drive.roll_gradient_radpmps2 = 0.01;  // 5.7 deg/g
  drive.K_c = 2e-4;
  drive.drive_resistance_mps2 = 0.0;
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, 2, 30) * kDeg);
  const Eigen::Vector3d l_B(-1.2, 0.3, -0.8);
  EstimatorOptions options = NoiseFreeOptionsAt(R_VB, l_B);
  const EstimatorSummary s = Solve(options, testing::MakeKinematicLog(drive, R_VB, l_B));
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  // gamma is a regression of the pitch rate on s w_z^2, which the drive's own pitching (3 s
  // period) does not quite average out of in 60 s: not exact, but its error is the cornering
  // dive's regressor, which K_d takes up.
  EXPECT_NEAR(s.vehicle.pitch_rate_roll_share, drive.roll_gradient_radpmps2, 1e-3);
  EXPECT_NEAR(RotationErrorAngles(s.R_VB, R_VB)[1], 0.0, 1e-5);
  EXPECT_NEAR(s.vehicle.terms[2], drive.pitch_centre_x_m, 0.01);
  // K_c and the cornering dive K_d (truth 0) are told apart only by the speed's +-2 m/s: the
  // priors pull them along K_c + K_d / v^2 = const (measured: K_c 1.75e-4, 1.2 sigma off, K_d
  // 0.0028 m), and it is that combination at the drive's speed that the data fix (measured: 1.5 %
  // high).
  const double v2 = drive.speed_mps * drive.speed_mps;
  EXPECT_NEAR(s.vehicle.terms[3] + s.vehicle.terms[4] / v2, drive.K_c, 0.02 * drive.K_c);
  EXPECT_NEAR(s.vehicle.terms[3], drive.K_c, 2.0 * s.vehicle.sigma[3]);
}

// On turns at one speed the cornering rise K_c and dive K_d are not separable: K_c, classified
// first, is held beside K_d (kConfoundedTerms) and K_d takes the cornering. When K_d is then held
// for its own reason (here the value it takes, 4 of its prior sigmas out), K_c is released and
// carries the cornering itself.
TEST(NhcEstimatorTest, TermHeldBesideAnotherIsReleasedWhenThatOneIsHeld) {
  testing::KinematicDrive drive;
  drive.speed_amplitude_mps = 0.0;  // one speed
  drive.K_c = 1.2e-3;
  drive.drive_resistance_mps2 = 0.0;
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, 2, 30) * kDeg);
  const Eigen::Vector3d l_B(-1.2, 0.3, -0.8);
  EstimatorOptions options = NoiseFreeOptionsAt(R_VB, l_B);
  options.vehicle.K_c_prior_sigma = 1e-3;  // the truth 1.2 sigmas out
  // K_d would have to be K_c v^2 = 0.12 m with K_c at its prior mean 0: 4 sigmas of its prior
  options.vehicle.K_d_prior_sigma_m = 0.03;
  const EstimatorSummary s = Solve(options, testing::MakeKinematicLog(drive, R_VB, l_B));
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  EXPECT_EQ(s.vehicle.source[4], VehicleTermSource::kImplausible);
  EXPECT_EQ(s.vehicle.source[3], VehicleTermSource::kFromData);
  EXPECT_NEAR(s.vehicle.terms[3], drive.K_c, 0.05 * drive.K_c);
  EXPECT_NEAR(RotationErrorAngles(s.R_VB, R_VB)[1], 0.0, 2.0 * s.sigma[1]);
}

// At one speed the slip K_y s L[s w_z] and the lever arm's x w_z differ only through the slip
// regressor's lag; a car whose slip lags by more than the tyres' relaxation (here 2 m against the
// estimator's 0.5 m) would have K_y and x fitted to that difference (measured without the rule:
// K_y 0.0158 +- 0.0002 s^2/m "from the data", truth 0.006). Without speed variation in the turns
// the slip is held at its prior, and the lever arm's x with it carries the prior's sigma.
TEST(NhcEstimatorTest, SlipIsNotToldFromTheLeverArmByTheLagAlone) {
  testing::KinematicDrive drive;
  drive.speed_amplitude_mps = 0.0;  // one speed
  drive.K_y = 0.006;
  drive.relaxation_length_m = 2.0;
  drive.yaw_rate_period_s = 1.5;  // quick turns: the lag matters
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, 2, 30) * kDeg);
  const Eigen::Vector3d l_B(-1.2, 0.3, -0.8);
  EstimatorOptions options;
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  const ImuLog log = testing::MakeKinematicLog(drive, R_VB, l_B, {0.05, 7.3e-4, 0.05}, 3);
  const EstimatorSummary s = Solve(options, log);
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  EXPECT_EQ(s.vehicle.source[0], VehicleTermSource::kConfoundedLeverArm);
  // x along V: the truth's slip differs from the prior mean by 0.001 s^2/m, 0.1 m at 10 m/s
  const Eigen::Vector3d x_V = s.R_VB * (s.l_B - l_B);
  const Eigen::Matrix3d C_V = s.R_VB * s.covariance.bottomRightCorner<3, 3>() * s.R_VB.transpose();
  EXPECT_LT(std::abs(x_V[0]), 3.0 * std::sqrt(C_V(0, 0)));
  // with the speed varying +-2 m/s the slip is from the data
  drive.speed_amplitude_mps = 2.0;
  drive.relaxation_length_m = options.vehicle.tyre_relaxation_length_m;
  const EstimatorSummary varied =
      Solve(options, testing::MakeKinematicLog(drive, R_VB, l_B, {0.05, 7.3e-4, 0.05}, 3));
  ASSERT_EQ(varied.status, Status::kConverged) << varied.message;
  EXPECT_EQ(varied.vehicle.source[0], VehicleTermSource::kFromData);
}

// A kinematic drive with turns at two lateral accelerations (7 to 17 m/s at a yaw rate up to 0.4
// rad/s: up to 0.7 g) on tyres that saturate, the truth's slip -K_y v L[a_y (1 + kappa (a_y /
// g)^2)] with kappa 0.45 (derivation item 12), and the mounting it was logged with.
struct SaturatingDrive {
  Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, 2, 30) * kDeg);
  Eigen::Vector3d l_B = Eigen::Vector3d(-1.2, 0.3, -0.8);
  ImuLog log;
};

SaturatingDrive MakeSaturatingDrive() {
  testing::KinematicDrive drive;
  drive.speed_mps = 12.0;
  drive.speed_amplitude_mps = 5.0;
  drive.yaw_rate_amplitude_radps = 0.4;
  drive.K_y = 0.006;
  drive.relaxation_length_m = VehicleDynamicsOptions().tyre_relaxation_length_m;
  drive.tyre_saturation = 0.45;
  drive.rear_load_transfer_s2pm = VehicleDynamicsOptions().rear_load_transfer_s2pm;
  SaturatingDrive d;
  d.log = testing::MakeKinematicLog(drive, d.R_VB, d.l_B, {0.05, 7.3e-4, 0.05}, 3);
  return d;
}

// On MakeSaturatingDrive's turns at two lateral accelerations: with the saturating regressor (kappa
// taken as exact, its uncertainty not considered) the lever arm along V's x is within 3 sigma; a
// linear tyre's regressor (kappa 0) reads the slip's rise with a_y as a rise with speed, which K_y
// v^2 and x w_z share, and puts x more than 3 sigma off (as on plan_example.toml's MuJoCo car;
// measured: -0.18 and -11.1 sigma).
TEST(NhcEstimatorTest, SaturatingTyresKeepTheLeverArmAtTwoLateralAccelerations) {
  const SaturatingDrive d = MakeSaturatingDrive();
  const Eigen::Matrix3d& R_VB = d.R_VB;
  const Eigen::Vector3d& l_B = d.l_B;
  const ImuLog& log = d.log;
  const auto x_error_in_sigmas = [&](double kappa) {
    EstimatorOptions options;
    options.nominal_R_VB = R_VB;
    options.nominal_l_B = l_B;
    options.vehicle.tyre_saturation = kappa;
    options.vehicle.tyre_saturation_sigma = 0.0;  // the regressor alone, kappa taken as exact
    options.vehicle.rear_load_transfer_sigma_s2pm = 0.0;
    const EstimatorSummary s = Solve(options, log);
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    EXPECT_EQ(s.vehicle.source[0], VehicleTermSource::kFromData);
    const Eigen::Vector3d error_V = s.R_VB * (s.l_B - l_B);
    const Eigen::Matrix3d C_V =
        s.R_VB * s.covariance.bottomRightCorner<3, 3>() * s.R_VB.transpose();
    return error_V[0] / std::sqrt(C_V(0, 0));
  };
  const double saturating = x_error_in_sigmas(0.45), linear = x_error_in_sigmas(0.0);
  std::printf("lever arm x_V error: %+.2f sigma (kappa 0.45), %+.2f sigma (kappa 0)\n", saturating,
              linear);
  EXPECT_LT(std::abs(saturating), 3.0);
  EXPECT_GT(std::abs(linear), 3.0);
}

// The tyres' saturation kappa is considered: its share of the reported variance is the square of
// the estimate's response to a one-sigma change of kappa (on the same log, solved again).
TEST(NhcEstimatorTest, TyreSaturationShareIsTheResponseToItsSigma) {
  const SaturatingDrive d = MakeSaturatingDrive();
  const Eigen::Matrix3d& R_VB = d.R_VB;
  const Eigen::Vector3d& l_B = d.l_B;
  const ImuLog& log = d.log;
  EstimatorOptions options;
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  options.vehicle.rear_load_transfer_sigma_s2pm = 0.0;  // the source's kappa part alone
  const EstimatorSummary at = Solve(options, log);
  options.vehicle.tyre_saturation += options.vehicle.tyre_saturation_sigma;
  const EstimatorSummary moved = Solve(options, log);
  ASSERT_EQ(at.status, Status::kConverged) << at.message;
  ASSERT_EQ(moved.status, Status::kConverged) << moved.message;
  const Eigen::Vector3d response_V = R_VB * (moved.l_B - at.l_B);
  const Vector6d share = at.sigma_budget.variance[kTyreSaturationSource];
  std::printf("x_V response %.4f m, share's sigma %.4f m; yaw %.5f, %.5f deg\n", response_V[0],
              std::sqrt(share[3]), (moved.mounting_rpy_rad[2] - at.mounting_rpy_rad[2]) / kDeg,
              std::sqrt(share[2]) / kDeg);
  EXPECT_NEAR(std::abs(response_V[0]), std::sqrt(share[3]), 0.1 * std::sqrt(share[3]));
}

// The rear load transfer's share (VehicleDynamicsOptions::rear_load_transfer_sigma_s2pm, in the
// tyres' source with the saturation's) is the estimate's response to eps one sigma larger, on
// MakeSaturatingDrive's turns at varying speed.
TEST(NhcEstimatorTest, RearLoadTransferShareIsTheResponseToItsSigma) {
  const SaturatingDrive d = MakeSaturatingDrive();
  EstimatorOptions options;
  options.nominal_R_VB = d.R_VB;
  options.nominal_l_B = d.l_B;
  options.vehicle.tyre_saturation_sigma = 0.0;  // the source's load part alone
  const EstimatorSummary at = Solve(options, d.log);
  options.vehicle.rear_load_transfer_s2pm += options.vehicle.rear_load_transfer_sigma_s2pm;
  const EstimatorSummary moved = Solve(options, d.log);
  ASSERT_EQ(at.status, Status::kConverged) << at.message;
  ASSERT_EQ(moved.status, Status::kConverged) << moved.message;
  const Eigen::Vector3d response_V = d.R_VB * (moved.l_B - at.l_B);
  const Vector6d share = at.sigma_budget.variance[kTyreSaturationSource];
  std::printf("x_V response %.4f m, share's sigma %.4f m\n", response_V[0], std::sqrt(share[3]));
  EXPECT_GT(std::sqrt(share[3]), 1e-4);  // the drive's speed varies in its turns
  EXPECT_NEAR(std::abs(response_V[0]), std::sqrt(share[3]), 0.1 * std::sqrt(share[3]));
}

// The slip lag's share (VehicleDynamicsOptions::tyre_relaxation_sigma_m) is, like the saturation's,
// the estimate's response to a relaxation length one sigma longer: along the lever-arm direction
// it moves most, the share's sigma and the re-solved move agree.
TEST(NhcEstimatorTest, SlipLagShareIsTheResponseToItsSigma) {
  const SaturatingDrive d = MakeSaturatingDrive();
  EstimatorOptions options;
  options.nominal_R_VB = d.R_VB;
  options.nominal_l_B = d.l_B;
  const EstimatorSummary at = Solve(options, d.log);
  options.vehicle.tyre_relaxation_length_m += options.vehicle.tyre_relaxation_sigma_m;
  const EstimatorSummary moved = Solve(options, d.log);
  ASSERT_EQ(at.status, Status::kConverged) << at.message;
  ASSERT_EQ(moved.status, Status::kConverged) << moved.message;
  const Eigen::Vector3d response_V = d.R_VB * (moved.l_B - at.l_B);
  const Eigen::Vector3d share_sigma_V =
      at.sigma_budget.variance[kSlipLagSource].tail<3>().cwiseSqrt();
  Eigen::Index k = 0;
  share_sigma_V.maxCoeff(&k);
  std::printf("lever arm V response %.4f %.4f %.4f m, share's sigma %.4f %.4f %.4f m\n",
              response_V[0], response_V[1], response_V[2], share_sigma_V[0], share_sigma_V[1],
              share_sigma_V[2]);
  EXPECT_GT(share_sigma_V[k], 2e-4);  // the drive's turns respond to the lag (measured 0.8 mm)
  EXPECT_NEAR(std::abs(response_V[k]), share_sigma_V[k], 0.1 * share_sigma_V[k]);
}

// The feature rounds are a fixed-point iteration (the features at the lever arm and axes they were
// built at): wherever they start, they end at the same estimate, within the rounds' tolerances
// (1e-4 m, 1e-4 rad). The nominal lever arm here is at the truth or 1 m off; the stopping rule
// stops once the rounds' own contraction puts the estimate that close to the fixed point (measured:
// 1.6 um and 3e-9 apart; stopping after the first build, 1.5 mm and 4e-4).
TEST(NhcEstimatorTest, FeatureRoundsEndAtTheSameEstimateFromAnyNominalLeverArm) {
  testing::KinematicDrive drive;
  drive.K_y = 0.005;
  drive.K_z = -0.004;
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, -2, 4) * kDeg);
  const Eigen::Vector3d l_B(0.9, -0.3, 0.6);
  const ImuLog log = testing::MakeKinematicLog(drive, R_VB, l_B, {0.05, 1e-3, 0.05}, 77);
  EstimatorOptions options;
  options.nominal_R_VB = Eigen::Matrix3d::Identity();
  options.nominal_l_B = l_B;
  const EstimatorSummary at_truth = Solve(options, log);
  options.nominal_l_B = l_B + Eigen::Vector3d(1.0, -1.0, 1.0) / std::sqrt(3.0);
  const EstimatorSummary off = Solve(options, log);
  ASSERT_EQ(at_truth.status, Status::kConverged) << at_truth.message;
  ASSERT_EQ(off.status, Status::kConverged) << off.message;
  EXPECT_LT((at_truth.l_B - off.l_B).norm(), 1e-4);
  EXPECT_LT((at_truth.R_VB - off.R_VB).norm(), 1e-4);
  EXPECT_LT((at_truth.vehicle.terms - off.vehicle.terms).cwiseAbs().maxCoeff(), 1e-5);
}

// Roll rests on its prior, whose centre may be off by its sigma: the reported covariance considers
// the roll error, so the lever arm's covariance with roll over roll's variance is the estimate's
// response to the roll prior's centre. That response includes the roll-centre shift (the lever
// arm moved down by h along V's z axis, which a roll error tilts: h per rad into the lever arm's
// y along V), which the consider analysis once left out (default figure-eight: the lever arm's y
// spread 1.2 times its reported sigma; 8.6 mm per deg of roll error, 2.6 of them the shift's).
TEST(NhcEstimatorTest, RollErrorMovesTheLeverArmAsItsCovarianceWithRollSays) {
  testing::KinematicDrive drive;
  drive.K_y = 0.005;
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, -2, 40) * kDeg);
  const Eigen::Vector3d l_B(-1.2, 0.3, -0.8);
  const ImuLog log = testing::MakeKinematicLog(drive, R_VB, l_B, {0.05, 7.3e-4, 0.0}, 11);
  EstimatorOptions options;
  options.nominal_l_B = l_B;
  const double delta = options.prior.roll_sigma_rad;
  const auto solve = [&](double roll_error_rad) {
    options.nominal_R_VB = Euler312(Eigen::Vector3d(roll_error_rad, 0.0, 0.0)) * R_VB;
    const EstimatorSummary s = Solve(options, log);
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    return s;
  };
  const EstimatorSummary at_truth = solve(0.0), plus = solve(delta), minus = solve(-delta);
  ASSERT_GT(options.vehicle.roll_centre_height_prior_mean_m, 0.0);
  const ParamMatrix& C = at_truth.covariance_full;
  const Eigen::Vector3d reported_V = R_VB * C.block<3, 1>(3, 0) / C(0, 0);
  const Eigen::Vector3d response_V = R_VB * (plus.l_B - minus.l_B) / (2.0 * delta);
  EXPECT_LT((reported_V - response_V).norm(), 0.1 * response_V.norm())
      << "per rad of roll error: reported " << reported_V.transpose() << " m, re-solved "
      << response_V.transpose() << " m";
}

// The sigma budget splits the reported variance by source: the shares add up to the reported
// variances (angles about V's axes, the lever arm along V's axes as `vfe estimate` prints it), none
// is negative, and a held term's share is its prior sigma times the estimate's response to it: on
// a drive at one speed the squat K_z is held at its prior, and moving the prior's mean by one sigma
// moves the pitch by the square root of K_z's share.
TEST(NhcEstimatorTest, SigmaBudgetAddsUpAndAHeldTermsShareIsTheResponseToItsPrior) {
  testing::KinematicDrive drive;
  drive.K_y = 0.005;
  drive.K_z = -0.004;
  drive.speed_amplitude_mps = 0.0;  // one speed: K_z not excited
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1, -2, 40) * kDeg);
  const Eigen::Vector3d l_B(-1.2, 0.3, -0.8);
  const ImuLog log = testing::MakeKinematicLog(drive, R_VB, l_B, {0.05, 7.3e-4, 0.02}, 5);
  EstimatorOptions options;
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  const EstimatorSummary s = Solve(options, log);
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  ASSERT_EQ(s.vehicle.source[1], VehicleTermSource::kPriorNoExcitation);
  const Eigen::Vector3d lever_sigma_V = LeverArmInVehicleAxes(s).sigma;
  for (int k = 0; k < 6; ++k) {
    const double reported =
        k < 3 ? s.sigma[k] * s.sigma[k] : lever_sigma_V[k - 3] * lever_sigma_V[k - 3];
    double sum = 0.0;
    for (int i = 0; i < kSigmaSourceCount; ++i) {
      const double v = s.sigma_budget.variance[static_cast<std::size_t>(i)][k];
      EXPECT_GE(v, -1e-12 * reported) << kParameterNames[k] << ", " << SigmaSourceName(i);
      sum += v;
    }
    if (std::isfinite(reported)) EXPECT_NEAR(sum, reported, 1e-9 * reported) << kParameterNames[k];
  }
  const double kz_share = s.sigma_budget.variance[4][1];  // source 3 + 1: K_z held
  ASSERT_STREQ(SigmaSourceName(4), "K_z");
  EXPECT_GT(kz_share, 0.25 * s.sigma[1] * s.sigma[1]) << "K_z held should carry pitch's sigma";
  EstimatorOptions shifted = options;
  shifted.vehicle.K_z_prior_mean += options.vehicle.K_z_prior_sigma;
  const EstimatorSummary moved = Solve(shifted, log);
  ASSERT_EQ(moved.status, Status::kConverged) << moved.message;
  const double response =
      RotationErrorAngles(moved.R_VB, R_VB)[1] - RotationErrorAngles(s.R_VB, R_VB)[1];
  EXPECT_NEAR(std::abs(response), std::sqrt(kz_share), 0.01 * std::sqrt(kz_share));
}

}  // namespace
}  // namespace vfe
