// The coefficient fit (sim/nhc_coefficients.h) recovers K, the roll lever and K_z that a synthetic
// log was built with, with and without the mounting terms, and refuses a drive that cannot
// determine them.
#include "sim/nhc_coefficients.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vfe::sim {
namespace {

// 10 Hz, speed 5-15 m/s varying over 40 s, yaw rate +-0.2 rad/s over 25 s, roll rate over 3 s.
ImuLog SyntheticLog(double k, double h_roll, double kz, double yaw_offset, double lever_x) {
  ImuLog log;
  for (int i = 0; i < 3000; ++i) {
    ImuSample s;
    s.t = 0.1 * i;
    const double v = 10.0 + 5.0 * std::sin(2.0 * M_PI * s.t / 40.0);
    const double ax = 5.0 * 2.0 * M_PI / 40.0 * std::cos(2.0 * M_PI * s.t / 40.0);
    s.w_B = Eigen::Vector3d(0.05 * std::sin(2.0 * M_PI * s.t / 3.0), 0.01 * std::cos(s.t),
                            0.2 * std::sin(2.0 * M_PI * s.t / 25.0));
    const double ay = v * s.w_B.z();
    s.v_B = Eigen::Vector3d(
        v, -k * v * ay + h_roll * s.w_B.x() + yaw_offset * v + lever_x * s.w_B.z(), kz * v * ax);
    log.push_back(s);
  }
  return log;
}

TEST(NhcCoefficientsTest, RecoversTheCoefficientsOfASyntheticDrive) {
  NhcCoefficientOptions truth;
  truth.mounting_terms = false;
  const NhcCoefficients a = FitNhcCoefficients(SyntheticLog(0.0055, 0.12, -0.005, 0.0, 0.0), truth);
  EXPECT_NEAR(a.k_lateral_s2pm, 0.0055, 1e-9);
  EXPECT_NEAR(a.roll_lever_m, 0.12, 1e-9);
  // a_x from the local straight-line fit of a sinusoid over +-0.5 s: relative error ~ (w T)^2 / 6.
  EXPECT_NEAR(a.k_vertical_s2pm, -0.005, 1e-5);
  // A misaligned sensor ahead of Vo: the mounting terms take the yaw offset and the lever arm.
  const NhcCoefficients b = FitNhcCoefficients(SyntheticLog(0.0055, 0.12, -0.005, 0.01, 0.8));
  EXPECT_NEAR(b.k_lateral_s2pm, 0.0055, 1e-9);
  EXPECT_NEAR(b.roll_lever_m, 0.12, 1e-9);
  EXPECT_NEAR(b.k_vertical_s2pm, -0.005, 1e-5);
  EXPECT_EQ(b.samples, 3000u);
}

TEST(NhcCoefficientsTest, ConstantSpeedWithMountingTermsIsDegenerate) {
  ImuLog log = SyntheticLog(0.005, 0.1, -0.005, 0.0, 0.0);
  for (ImuSample& s : log) s.v_B.x() = 10.0;
  EXPECT_THROW(FitNhcCoefficients(log), std::invalid_argument);
  EXPECT_THROW(FitNhcCoefficients(ImuLog(5)), std::invalid_argument);
}

}  // namespace
}  // namespace vfe::sim
