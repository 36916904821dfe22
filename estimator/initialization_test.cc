// InitialR_VB (estimator/initialization.h): the start of the Gauss-Newton iteration from a drive's
// moments, for mountings in any yaw, with and without a nominal (CONVENTIONS fact 4).
#include "estimator/initialization.h"

#include <gtest/gtest.h>

#include <cmath>

#include "estimator/rotation.h"
#include "estimator/sample_moments.h"

namespace vfe {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A drive seen by an IMU mounted with R_VB at l_B = 0: mostly forward at 10 m/s with a reversing
// stretch (the last 1000 samples, a sixth of the distance), yaw rate 0.2 sin(t / 5) rad/s and a
// little roll rate.
struct Moments {
  double n = 0.0;
  Matrix6d S = Matrix6d::Zero();
  Eigen::Vector3d sum_v_B = Eigen::Vector3d::Zero();
};
Moments Drive(const Eigen::Matrix3d& R_VB, double yaw_rate_amplitude_radps) {
  ImuLog log(6000);
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double t = 0.01 * static_cast<double>(i);
    const double speed = i < 5000 ? 10.0 : -10.0;
    const Eigen::Vector3d v_V(speed, 0.0, 0.0);
    const Eigen::Vector3d w_V(0.02 * std::sin(t), 0.0,
                              yaw_rate_amplitude_radps * std::sin(t / 5.0));
    log[i].t = t;
    log[i].v_B = R_VB.transpose() * v_V;
    log[i].w_B = R_VB.transpose() * w_V;
  }
  SampleSet set;
  std::string error;
  EXPECT_TRUE(set.Assign(log, 1.0, /*accel_half_window_s=*/0.25, &error)) << error;
  Moments m;
  DataVector sum_z;
  // The rigid-body block (v_B, w_B) of the moment is what the initialisation reads.
  m.S = set.SecondMoment(&sum_z).topLeftCorner<6, 6>();
  m.n = static_cast<double>(set.size());
  m.sum_v_B = sum_z.head<3>();
  return m;
}

double AngleBetween(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return RotationVector(A.transpose() * B).norm();
}

// Yaw 180 deg included: there the upright and the upside-down candidates are equally close to the
// identity (trace -1 each), and "closest to R_VB = I" started it upside down (a degree of tilt
// decided); the start now puts V's z axis closest to B's.
TEST(InitialR_VB, FindsAnUprightMountingInAnyYawFromTheTurns) {
  for (double yaw_deg : {0.0, 90.0, -135.0, 170.0, 180.0}) {
    const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(1.0, -2.0, yaw_deg) * kDeg);
    const Moments m = Drive(R_VB, 0.2);
    const InitialAttitude init = InitialR_VB(m.n, m.S, m.sum_v_B, std::nullopt);
    // Forward is signed by the distance driven: the reversing stretch does not flip it.
    EXPECT_LT((init.forward_B - R_VB.transpose().col(0)).norm(), 1e-9) << yaw_deg;
    EXPECT_LT(AngleBetween(init.R_VB, R_VB), 0.05 * kDeg) << yaw_deg;
    EXPECT_NE(init.roll_source.find("gyro"), std::string::npos) << init.roll_source;
  }
}

TEST(InitialR_VB, WithoutTurnsAssumesTheImuUpright) {
  for (double yaw_deg : {60.0, 180.0}) {
    const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0.0, 0.0, yaw_deg) * kDeg);
    const Moments m = Drive(R_VB, 0.0);
    const InitialAttitude init = InitialR_VB(m.n, m.S, m.sum_v_B, std::nullopt);
    EXPECT_LT((init.R_VB * init.forward_B - Eigen::Vector3d::UnitX()).norm(), 1e-9) << yaw_deg;
    EXPECT_LT(AngleBetween(init.R_VB, R_VB), 1e-6) << yaw_deg;
    EXPECT_NE(init.roll_source.find("upright"), std::string::npos) << init.roll_source;
  }
}

TEST(InitialR_VB, UpsideDownNeedsTheNominalAndKeepsItsRoll) {
  // Roll 180 deg: the NHC cannot tell it from roll 0, so without a nominal the start is upright.
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(180.0, 1.0, -45.0) * kDeg);
  const Moments m = Drive(R_VB, 0.2);
  const InitialAttitude self = InitialR_VB(m.n, m.S, m.sum_v_B, std::nullopt);
  EXPECT_GT(AngleBetween(self.R_VB, R_VB), 170.0 * kDeg);
  // A nominal 3 deg off in yaw: the start turns it by the smallest rotation that puts the data's
  // forward axis on V's x axis, so it lands on the truth (the error was all about V's z axis).
  const Eigen::Matrix3d nominal = R3(3.0 * kDeg).transpose() * R_VB;
  const InitialAttitude init = InitialR_VB(m.n, m.S, m.sum_v_B, nominal);
  EXPECT_EQ(init.roll_source, "nominal");
  EXPECT_LT((init.R_VB * init.forward_B - Eigen::Vector3d::UnitX()).norm(), 1e-9);
  EXPECT_LT(AngleBetween(init.R_VB, R_VB), 1e-6);
}

}  // namespace
}  // namespace vfe
