// The nominal lever arm's stated uncertainty (EstimatorOptions::nominal_lever_arm_sigma_m) in the
// sigma of pitch and yaw: on a one-way turn at one speed the lever arm's x is confounded with yaw
// (its lateral velocity x w_z is a constant, as is v psi), so it is held at the nominal, and the
// nominal's error moves yaw by x_error / R.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "estimator/nhc_estimator.h"
#include "estimator/rotation.h"
#include "estimator/testing/kinematic_log.h"

namespace vfe {
namespace {

struct Spread {
  double yaw_ratio = 0.0;      // RMS yaw error / RMS reported yaw sigma
  double nominal_share = 0.0;  // mean share of the yaw variance from the nominal lever arm
  bool lever_x_held = true, yaw_determined = true;
};

// 200 noisy drives of a 5 m/s circle of 25 m radius (the NHC exact but for the noise), each solved
// from a nominal whose lever arm is 0.3 m off per axis (normal), the nominal's sigma stated or not.
Spread CircleSpread(double stated_sigma_m) {
  testing::KinematicDrive drive;
  drive.speed_mps = 5.0;
  drive.speed_amplitude_mps = 0.0;
  drive.yaw_rate_amplitude_radps = 0.0;
  drive.yaw_rate_offset_radps = 0.2;
  drive.K_y = 0.005;  // at the prior mean, whose tiny sigma below leaves yaw to the nominal
  const testing::KinematicNoise noise{0.05, 7.3e-4, 0.0};
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0.01, 0.02, 0.7));
  const Eigen::Vector3d l_B(-1.2, 0.3, -0.8);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 0.3);
  double err2 = 0.0, sigma2 = 0.0, share = 0.0;
  Spread out;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    const ImuLog log = testing::MakeKinematicLog(drive, R_VB, l_B, noise, 100 + trial);
    EstimatorOptions options;
    options.vehicle.K_y_prior_sigma = 1e-5;
    options.nominal_R_VB = R_VB;
    options.nominal_l_B = l_B + Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    options.nominal_lever_arm_sigma_m.setConstant(stated_sigma_m);
    const EstimatorSummary s = Solve(options, log);
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    out.lever_x_held = out.lever_x_held && !s.observability.determined[3];
    out.yaw_determined = out.yaw_determined && s.observability.determined[2];
    const double yaw_error = Euler312Angles(s.R_VB * R_VB.transpose())[2];
    err2 += yaw_error * yaw_error;
    sigma2 += s.sigma[2] * s.sigma[2];
    share += s.sigma_budget.variance[kNominalLeverArmSource][2] / (s.sigma[2] * s.sigma[2]);
  }
  out.yaw_ratio = std::sqrt(err2 / sigma2);
  out.nominal_share = share / trials;
  return out;
}

TEST(NominalLeverArm, StatedUncertaintyIsInsideTheYawSigmaOnAOneWayCircle) {
  const Spread stated = CircleSpread(0.3);
  EXPECT_TRUE(stated.lever_x_held);
  EXPECT_TRUE(stated.yaw_determined);
  // 200 trials: the ratio's standard error is about 0.05.
  std::printf("stated: yaw ratio %.3f, nominal share %.3f\n", stated.yaw_ratio,
              stated.nominal_share);
  EXPECT_GT(stated.yaw_ratio, 0.85);
  EXPECT_LT(stated.yaw_ratio, 1.15);
  EXPECT_GT(stated.nominal_share, 0.9);
  // Not stated, yaw's sigma is conditional on the held lever arm and the spread far beyond it.
  const Spread unstated = CircleSpread(std::numeric_limits<double>::infinity());
  std::printf("unstated: yaw ratio %.3f\n", unstated.yaw_ratio);
  EXPECT_GT(unstated.yaw_ratio, 3.0);
  EXPECT_EQ(unstated.nominal_share, 0.0);
}

}  // namespace
}  // namespace vfe
