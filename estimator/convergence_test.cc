// ConvergenceCurve on analytic drives with white noise: the last prefix is the whole log's solve,
// sigma falls as 1 / sqrt(drive time), a drive without roll rate never determines the lever arm
// along V's y and z axes, and the CSV and sentences say so.
#include "estimator/convergence.h"

#include <gtest/gtest.h>

#include <cmath>

#include "estimator/mounting_angles.h"
#include "estimator/rotation.h"
#include "estimator/testing/kinematic_log.h"

namespace vfe {
namespace {

constexpr double kDeg = M_PI / 180.0;

EstimatorOptions Options() {
  EstimatorOptions o;
  o.noise = {0.05, 2e-3, 0.05};
  // The analytic drive is a rigid body: no roll centre.
  o.vehicle.roll_centre_height_prior_mean_m = 0.0;
  o.vehicle.roll_centre_height_prior_sigma_m = 0.0;
  // on a level road, known to be level (the slopes' shares would not fall with time)
  o.vehicle.road_crossfall_sigma = 0.0;
  o.vehicle.road_grade_sigma = 0.0;
  return o;
}

ImuLog Drive(double roll_rate_amplitude_radps) {
  testing::KinematicDrive d;
  d.duration_s = 120.0;
  d.roll_rate_amplitude_radps = roll_rate_amplitude_radps;
  return testing::MakeKinematicLog(d, R_VB_FromMountingRpy(Eigen::Vector3d(1, -2, 30) * kDeg),
                                   Eigen::Vector3d(-1.0, 0.3, -0.7), {0.05, 2e-3, 0.05}, 7);
}

TEST(Convergence, LastPrefixIsTheWholeSolveAndSigmaFallsAsOneOverRootTime) {
  const ImuLog log = Drive(0.05);
  const std::vector<ConvergencePoint> curve = ConvergenceCurve(log, Options(), 10.0);
  ASSERT_EQ(curve.size(), 12u);  // 10, 20, ..., 110 s and the last sample at 119.99 s
  EXPECT_NEAR(curve.back().drive_time_s, log.back().t - log.front().t, 1e-12);
  const EstimatorSummary whole = Solve(Options(), log);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(curve.back().sigma_V[k], whole.sigma[k]) << k;
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(curve.back().sigma_V[3 + k], LeverArmInVehicleAxes(whole).sigma[k]) << k;
  // White noise: a quarter of the drive (30 s) has twice the final sigma, within what the drive's
  // unequal excitation over time allows.
  for (int k : {1, 2, 3}) {
    const double ratio = curve[2].sigma_V[k] / curve.back().sigma_V[k];
    EXPECT_GT(ratio, 1.4) << kParameterNames[k];
    EXPECT_LT(ratio, 2.8) << kParameterNames[k];
  }
}

TEST(Convergence, WithoutRollRateTheLateralAndVerticalLeverArmAreNeverDetermined) {
  const std::vector<ConvergencePoint> curve = ConvergenceCurve(Drive(0.0), Options(), 20.0);
  ASSERT_FALSE(curve.empty());
  for (const ConvergencePoint& p : curve) {
    EXPECT_TRUE(std::isinf(p.sigma_V[4])) << p.drive_time_s;
    EXPECT_TRUE(std::isinf(p.sigma_V[5])) << p.drive_time_s;
  }
  const std::vector<std::string> lines = ConvergenceSentences(curve);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[3], "lever arm y_V: never determined");
  EXPECT_EQ(lines[4], "lever arm z_V: never determined");
  EXPECT_EQ(lines[0].rfind("pitch: determined after 20 s; sigma ", 0), 0u) << lines[0];
  const std::string csv = ConvergenceCsv(curve);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "drive_time_s,status,roll_sigma_deg,pitch_sigma_deg,yaw_sigma_deg,"
            "lever_arm_x_V_sigma_m,lever_arm_y_V_sigma_m,lever_arm_z_V_sigma_m");
  // Undetermined: empty fields at the end of every row.
  EXPECT_NE(csv.find(",converged,"), std::string::npos);
  EXPECT_NE(csv.find(",,\n"), std::string::npos);
}

TEST(Convergence, DefaultStepGivesAtMostFiftyPrefixes) {
  EXPECT_DOUBLE_EQ(DefaultConvergenceStep(120.0), 5.0);
  EXPECT_DOUBLE_EQ(DefaultConvergenceStep(288.0), 10.0);
  EXPECT_DOUBLE_EQ(DefaultConvergenceStep(50.0), 1.0);
  EXPECT_DOUBLE_EQ(DefaultConvergenceStep(1.0), 0.1);
  for (double d : {3.0, 77.0, 1234.0}) EXPECT_LE(d / DefaultConvergenceStep(d), 50.0) << d;
}

}  // namespace
}  // namespace vfe
