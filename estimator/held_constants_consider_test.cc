// Model constants held, not estimated, whose uncertainty is in the reported sigma: the road's
// slopes (VehicleDynamicsOptions::road_crossfall_sigma, road_grade_sigma) and the drive resistance
// (drive_resistance_prior_*, aero_drag_prior_*). Across the road, the rear tyres hold the car
// against gravity's share g c as against a lateral acceleration, so the rear slip has a part
// -K_y g c v, a lateral velocity proportional to the speed, which is the yaw's own (v psi): yaw is
// off by K_y g c. Along it, the tyres push against g grade and against the drive resistance a_0 +
// c_d v^2, a squat K_z (a_0 + c_d v^2 + g grade) v, the pitch's own. No drive separates either.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "estimator/nhc_estimator.h"
#include "estimator/rotation.h"
#include "estimator/testing/kinematic_log.h"

namespace vfe {
namespace {

// The fleets' sensor noise and mounting (the nominal is the truth).
const testing::KinematicNoise noise{0.05, 2e-3, 0.05};
const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0.02, -0.01, 0.4));
const Eigen::Vector3d l_B(-1.0, 0.3, -0.6);

struct AngleSpreadResult {
  double ratio = 0.0;      // RMS error / RMS reported sigma of the angle
  double share = 0.0;      // mean share of its variance from the constant's source
  double mean_sigmas = 0;  // mean error / RMS reported sigma
};

// 400 noisy kinematic drives at one speed (so K_y and K_z are held at their priors, the truth's
// K_y and K_z their means and their priors tight: the angle's sigma is the constant's and the
// noise's), each with a constant that `set_constant` sets from a standard normal draw; `angle` 1
// (pitch) or 2 (yaw), `source` the constant's sigma-budget source, `options` with its stated
// sigma.
AngleSpreadResult AngleSpread(
    EstimatorOptions options, int angle, int source,
    const std::function<void(double, testing::KinematicDrive*)>& set_constant) {
  testing::KinematicDrive drive;
  drive.speed_amplitude_mps = 0.0;
  drive.K_y = options.vehicle.K_y_prior_mean;
  drive.K_z = options.vehicle.K_z_prior_mean;
  options.vehicle.K_y_prior_sigma = 1e-6;
  options.vehicle.K_z_prior_sigma = 1e-7;
  options.vehicle.roll_centre_height_prior_mean_m = 0.0;  // a rigid body
  options.vehicle.roll_centre_height_prior_sigma_m = 0.0;
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double err = 0.0, err2 = 0.0, sigma2 = 0.0, share = 0.0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    set_constant(gauss(rng), &drive);
    const EstimatorSummary s =
        Solve(options, testing::MakeKinematicLog(drive, R_VB, l_B, noise, 500 + trial));
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    EXPECT_NE(s.vehicle.source[angle - 1], VehicleTermSource::kFromData) << "trial " << trial;
    const double error = RotationErrorAngles(s.R_VB, R_VB)[angle];
    err += error;
    err2 += error * error;
    sigma2 += s.sigma[angle] * s.sigma[angle];
    share += s.sigma_budget.variance[source][angle] / (s.sigma[angle] * s.sigma[angle]);
  }
  return {std::sqrt(err2 / sigma2), share / trials, err / trials / std::sqrt(sigma2 / trials)};
}

// The drive resistance known (the slopes' tests).
EstimatorOptions ResistanceKnown() {
  EstimatorOptions options;
  options.vehicle.drive_resistance_prior_sigma_mps2 = 0.0;
  options.vehicle.aero_drag_prior_sigma_per_m = 0.0;
  return options;
}

// Cross slopes ~ N(0, 2 %): yaw (K_y held).
AngleSpreadResult YawOnCrossfall(double stated) {
  EstimatorOptions options = ResistanceKnown();
  options.vehicle.road_crossfall_sigma = stated;
  options.vehicle.road_grade_sigma = 0.0;
  return AngleSpread(options, 2, kRoadCrossfallSource,
                     [](double z, testing::KinematicDrive* d) { d->road_crossfall = 0.02 * z; });
}

// Grades ~ N(0, 1 %): pitch (K_z held); a grade's force is the resistance's, a_r + g grade.
AngleSpreadResult PitchOnGrade(double stated) {
  EstimatorOptions options = ResistanceKnown();
  options.vehicle.road_crossfall_sigma = 0.0;
  options.vehicle.road_grade_sigma = stated;
  const VehicleDynamicsOptions& v = options.vehicle;
  return AngleSpread(options, 1, kRoadGradeSource, [v](double z, testing::KinematicDrive* d) {
    d->drive_resistance_mps2 = v.drive_resistance_prior_mean_mps2 + kGravityMps2 * 0.01 * z;
    d->aero_drag_per_m = v.aero_drag_prior_mean_per_m;
  });
}

// A highway drive at 30 m/s, a_y up to 1.5 m/s^2, on cars whose aerodynamic drag c_d is drawn from
// the prior (the rolling part a_0 known): pitch (K_z held). `speed_independent`: the estimator
// takes the drive resistance as the constant 0.15 +- 0.05 m/s^2 (before 2026-12-25).
AngleSpreadResult PitchOnHighway(bool speed_independent) {
  EstimatorOptions options;
  options.vehicle.road_crossfall_sigma = 0.0;
  options.vehicle.road_grade_sigma = 0.0;
  const VehicleDynamicsOptions cars = options.vehicle;
  options.vehicle.drive_resistance_prior_sigma_mps2 = 0.0;
  if (speed_independent) {
    options.vehicle.drive_resistance_prior_mean_mps2 = 0.15;
    options.vehicle.drive_resistance_prior_sigma_mps2 = 0.05;
    options.vehicle.aero_drag_prior_mean_per_m = 0.0;
    options.vehicle.aero_drag_prior_sigma_per_m = 0.0;
  }
  return AngleSpread(
      options, 1, kDriveResistanceSource, [cars](double z, testing::KinematicDrive* d) {
        d->speed_mps = 30.0;
        d->yaw_rate_amplitude_radps = 0.05;
        d->drive_resistance_mps2 = cars.drive_resistance_prior_mean_mps2;
        d->aero_drag_per_m = cars.aero_drag_prior_mean_per_m + cars.aero_drag_prior_sigma_per_m * z;
      });
}

// 400 trials estimate a sigma to 3.5 %.
TEST(RoadCrossfall, ItsShareIsInsideTheYawSigma) {
  const AngleSpreadResult stated = YawOnCrossfall(0.02);
  std::printf("stated 2 %%: yaw ratio %.3f, road crossfall share %.3f\n", stated.ratio,
              stated.share);
  EXPECT_NEAR(stated.ratio, 1.0, 0.10);
  EXPECT_GT(stated.share, 0.9);
  const AngleSpreadResult level = YawOnCrossfall(0.0);
  std::printf("taken as level: yaw ratio %.3f\n", level.ratio);
  EXPECT_GT(level.ratio, 3.0);
}

// The cross slope shifts the roll axis as a lateral acceleration does, by K_r g c: a vertical
// velocity K_r g c w_x(V), the lever arm's y regressor's. 200 drives with turns both ways (K_r from
// the data, truth 0.1 s^2) on cross slopes ~ N(0, 5 %): the lever arm's y along V scatters about
// its sigma with the slope stated, and beyond it with the roll axis's share left out (measured:
// 0.904 with it, 1.869 taken as level).
double LeverArmYOnCrossfall(double stated) {
  EstimatorOptions options = ResistanceKnown();
  options.vehicle.road_crossfall_sigma = stated;
  options.vehicle.road_grade_sigma = 0.0;
  testing::KinematicDrive drive;
  drive.K_y = options.vehicle.K_y_prior_mean;
  drive.K_r = 0.1;
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  std::mt19937_64 rng(12);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double err2 = 0.0, sigma2 = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    drive.road_crossfall = 0.05 * gauss(rng);
    const EstimatorSummary s =
        Solve(options, testing::MakeKinematicLog(drive, R_VB, l_B, noise, 900 + trial));
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    EXPECT_EQ(s.vehicle.source[5], VehicleTermSource::kFromData) << "trial " << trial;
    const double error = (R_VB * (s.l_B - l_B)).y();
    err2 += error * error;
    double variance = 0.0;
    for (const auto& v : s.sigma_budget.variance) variance += v[4];
    sigma2 += variance;
  }
  return std::sqrt(err2 / sigma2);
}

TEST(RoadCrossfall, TheRollAxisShareIsInsideTheLeverArmYSigma) {
  const double stated = LeverArmYOnCrossfall(0.05);
  std::printf("stated 5 %%: y_V ratio %.3f\n", stated);
  EXPECT_NEAR(stated, 1.0, 0.15);
  const double level = LeverArmYOnCrossfall(0.0);
  std::printf("taken as level: y_V ratio %.3f\n", level);
  EXPECT_GT(level, 1.5);
}

TEST(RoadGrade, ItsShareIsInsideThePitchSigma) {
  const AngleSpreadResult stated = PitchOnGrade(0.01);
  std::printf("stated 1 %%: pitch ratio %.3f, road grade share %.3f\n", stated.ratio, stated.share);
  EXPECT_NEAR(stated.ratio, 1.0, 0.10);
  EXPECT_GT(stated.share, 0.7);
  const AngleSpreadResult level = PitchOnGrade(0.0);
  std::printf("taken as level: pitch ratio %.3f\n", level.ratio);
  EXPECT_GT(level.ratio, 1.5);
}

TEST(DriveResistance, TheAerodynamicDragIsInsideThePitchSigmaAtHighwaySpeed) {
  const AngleSpreadResult stated = PitchOnHighway(false);
  std::printf("a_0 + c_d v^2: pitch ratio %.3f, mean %.2f sigma, drive resistance share %.3f\n",
              stated.ratio, stated.mean_sigmas, stated.share);
  EXPECT_NEAR(stated.ratio, 1.0, 0.10);
  EXPECT_LT(std::abs(stated.mean_sigmas), 0.2);  // 3 standard errors of the mean over 400
  EXPECT_GT(stated.share, 0.7);
  const AngleSpreadResult constant = PitchOnHighway(true);
  std::printf("a constant 0.15 +- 0.05 m/s^2: pitch ratio %.3f, mean %.2f sigma\n", constant.ratio,
              constant.mean_sigmas);
  EXPECT_GT(constant.ratio, 1.5);
}

}  // namespace
}  // namespace vfe
