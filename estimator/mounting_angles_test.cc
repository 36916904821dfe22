// The mounting angles' sigma (estimator/mounting_angles.h) for upright and sideways mountings.
#include "estimator/mounting_angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "estimator/rotation.h"

namespace vfe {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(MountingAngles, MountingRpySigmaFollowsTheAxes) {
  // Identity mounting: rpy ~ -e, so the sigmas are those of e.
  Eigen::Matrix3d cov = Eigen::Vector3d(1e-4, 4e-6, 9e-6).asDiagonal();
  EXPECT_TRUE(MountingRpySigma(Eigen::Matrix3d::Identity(), cov)
                  .isApprox(Eigen::Vector3d(1e-2, 2e-3, 3e-3), 1e-6));
  // Sideways (yaw 90 deg): R_BV_new = R3(90)(I + [e x]) gives (roll, pitch, d yaw) = (-e2, e1,
  // -e3), so the unobservable vehicle roll e1 lands on the mounting pitch.
  cov(0, 0) = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d sigma =
      MountingRpySigma(R_VB_FromMountingRpy(Eigen::Vector3d(0, 0, 90 * kDeg)), cov);
  EXPECT_NEAR(sigma[0], 2e-3, 1e-9);
  EXPECT_TRUE(std::isinf(sigma[1]));
  EXPECT_NEAR(sigma[2], 3e-3, 1e-9);
}

}  // namespace
}  // namespace vfe
