// The road's slopes in the reported sigma (VehicleDynamicsOptions::road_crossfall_sigma,
// road_grade_sigma). Across the road, the rear tyres hold the car against gravity's share g c as
// against a lateral acceleration, so the rear slip has a part -K_y g c v, a lateral velocity
// proportional to the speed, which is the yaw's own (v psi): yaw is off by K_y g c. Along it, the
// tyres push against g grade as against the drive resistance, a squat K_z g grade v, the pitch's
// own. No drive separates either.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "estimator/nhc_estimator.h"
#include "estimator/rotation.h"
#include "estimator/testing/kinematic_log.h"

namespace vfe {
namespace {

// RMS yaw error / RMS reported yaw sigma over 400 noisy kinematic drives at one speed (K_y held at
// its prior, the truth's K_y its mean), each on a road whose cross slope is drawn from N(0, 2 %),
// solved with the cross slope's sigma `stated`.
double YawRatio(double stated, double* crossfall_share) {
  const double sigma_c = 0.02;
  testing::KinematicDrive drive;
  drive.speed_amplitude_mps = 0.0;  // one speed: K_y held at its prior
  EstimatorOptions options;
  drive.K_y = options.vehicle.K_y_prior_mean;
  options.vehicle.K_y_prior_sigma = 1e-6;  // the slip known: yaw's sigma is the road's and noise's
  options.vehicle.roll_centre_height_prior_mean_m = 0.0;  // a rigid body
  options.vehicle.roll_centre_height_prior_sigma_m = 0.0;
  options.vehicle.road_crossfall_sigma = stated;
  options.vehicle.road_grade_sigma = 0.0;
  const testing::KinematicNoise noise{0.05, 2e-3, 0.05};
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0.02, -0.01, 0.4));
  const Eigen::Vector3d l_B(-1.0, 0.3, -0.6);
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double err2 = 0.0, sigma2 = 0.0, share = 0.0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    drive.road_crossfall = sigma_c * gauss(rng);
    const EstimatorSummary s =
        Solve(options, testing::MakeKinematicLog(drive, R_VB, l_B, noise, 500 + trial));
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    EXPECT_NE(s.vehicle.source[0], VehicleTermSource::kFromData) << "trial " << trial;
    const double yaw_error = RotationErrorAngles(s.R_VB, R_VB)[2];
    err2 += yaw_error * yaw_error;
    sigma2 += s.sigma[2] * s.sigma[2];
    share += s.sigma_budget.variance[kRoadCrossfallSource][2] / (s.sigma[2] * s.sigma[2]);
  }
  *crossfall_share = share / trials;
  return std::sqrt(err2 / sigma2);
}

TEST(RoadCrossfall, ItsShareIsInsideTheYawSigma) {
  double share = 0.0;
  const double ratio = YawRatio(0.02, &share);
  std::printf("stated 2 %%: yaw ratio %.3f, road crossfall share %.3f\n", ratio, share);
  // 400 trials estimate a sigma to 3.5 %.
  EXPECT_NEAR(ratio, 1.0, 0.10);
  EXPECT_GT(share, 0.9);
  const double level = YawRatio(0.0, &share);
  std::printf("taken as level: yaw ratio %.3f\n", level);
  EXPECT_GT(level, 3.0);
}

// RMS pitch error / RMS reported pitch sigma over 400 noisy kinematic drives at one speed (K_z held
// at its prior, the truth's K_z its mean, the drive resistance known), each on a road whose grade
// is drawn from N(0, 1 %), solved with the grade's sigma `stated`.
double PitchRatio(double stated, double* grade_share) {
  const double sigma_grade = 0.01;
  testing::KinematicDrive drive;
  drive.speed_amplitude_mps = 0.0;  // one speed: K_z held at its prior
  EstimatorOptions options;
  drive.K_z = options.vehicle.K_z_prior_mean;
  options.vehicle.K_z_prior_sigma =
      1e-7;  // the squat known: pitch's sigma is the road's and noise's
  options.vehicle.drive_resistance_prior_sigma_mps2 = 0.0;
  options.vehicle.roll_centre_height_prior_mean_m = 0.0;  // a rigid body
  options.vehicle.roll_centre_height_prior_sigma_m = 0.0;
  options.vehicle.road_crossfall_sigma = 0.0;
  options.vehicle.road_grade_sigma = stated;
  const testing::KinematicNoise noise{0.05, 2e-3, 0.05};
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0.02, -0.01, 0.4));
  const Eigen::Vector3d l_B(-1.0, 0.3, -0.6);
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  std::mt19937_64 rng(12);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double err2 = 0.0, sigma2 = 0.0, share = 0.0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    // the grade's force is the resistance's: a_r + g grade
    drive.drive_resistance_mps2 =
        options.vehicle.drive_resistance_prior_mean_mps2 + kGravityMps2 * sigma_grade * gauss(rng);
    const EstimatorSummary s =
        Solve(options, testing::MakeKinematicLog(drive, R_VB, l_B, noise, 900 + trial));
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    EXPECT_NE(s.vehicle.source[1], VehicleTermSource::kFromData) << "trial " << trial;
    const double pitch_error = RotationErrorAngles(s.R_VB, R_VB)[1];
    err2 += pitch_error * pitch_error;
    sigma2 += s.sigma[1] * s.sigma[1];
    share += s.sigma_budget.variance[kRoadGradeSource][1] / (s.sigma[1] * s.sigma[1]);
  }
  *grade_share = share / trials;
  return std::sqrt(err2 / sigma2);
}

TEST(RoadGrade, ItsShareIsInsideThePitchSigma) {
  double share = 0.0;
  const double ratio = PitchRatio(0.01, &share);
  std::printf("stated 1 %%: pitch ratio %.3f, road grade share %.3f\n", ratio, share);
  EXPECT_NEAR(ratio, 1.0, 0.10);
  EXPECT_GT(share, 0.7);
  const double level = PitchRatio(0.0, &share);
  std::printf("taken as level: pitch ratio %.3f\n", level);
  EXPECT_GT(level, 1.5);
}

}  // namespace
}  // namespace vfe
