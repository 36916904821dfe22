#include "estimator/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vfe {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Exact trigonometry of the hand-worked examples leaves only rounding: a few ulp of 1.
constexpr double kTight = 1e-15;

TEST(RotationTest, ElementaryRotationsArePassive) {
  // R3(90 deg) maps components in the old frame to a frame turned +90 deg about z: the old x axis
  // is the new -y.
  const Eigen::Vector3d x_new = R3(90 * kDeg) * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(x_new.isApprox(Eigen::Vector3d(0, -1, 0), kTight)) << x_new.transpose();
  EXPECT_NEAR(R1(0.3)(1, 2), std::sin(0.3), kTight);
  EXPECT_NEAR(R2(0.3)(0, 2), -std::sin(0.3), kTight);
  EXPECT_NEAR(R3(0.3)(0, 1), std::sin(0.3), kTight);
}

TEST(RotationTest, Euler312IsR2R1R3AndSmallAngleIsIMinusSkew) {
  const Eigen::Vector3d e(0.1, -0.2, 0.3);
  EXPECT_TRUE(Euler312(e).isApprox(R2(e[1]) * R1(e[0]) * R3(e[2]), kTight));
  // The seed's small-angle matrix [[1, e3, -e2], [-e3, 1, e1], [e2, -e1, 1]]: error is O(e^2).
  const Eigen::Vector3d small(1e-6, -2e-6, 3e-6);
  Eigen::Matrix3d seed;
  seed << 1, small[2], -small[1], -small[2], 1, small[0], small[1], -small[0], 1;
  EXPECT_LT((Euler312(small) - seed).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_LT((Euler312(small) - (Eigen::Matrix3d::Identity() - Skew(small))).cwiseAbs().maxCoeff(),
            1e-11);
}

TEST(RotationTest, Euler312AnglesInvertsEuler312) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d e(u(rng) * 1.5, u(rng) * 3.1, u(rng) * 3.1);
    EXPECT_LT((Euler312Angles(Euler312(e)) - e).cwiseAbs().maxCoeff(), 1e-12) << e.transpose();
  }
}

TEST(RotationTest, MountingYawPlus90MeansImuXPointsLeft) {
  // CONVENTIONS: an IMU whose x axis points to the vehicle's left has yaw = +90 deg.
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0, 0, 90 * kDeg));
  EXPECT_TRUE((R_VB * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), kTight));
  EXPECT_TRUE(MountingRpyFromR_VB(R_VB).isApprox(Eigen::Vector3d(0, 0, 90 * kDeg), kTight));
}

TEST(RotationTest, MountingRoll180IsUpsideDownAboutX) {
  // CONVENTIONS: mounted upside down about its x axis has roll = 180 deg: IMU z points down, IMU x
  // still forward.
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(180 * kDeg, 0, 0));
  EXPECT_LT((R_VB * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), kTight * 4);
  EXPECT_LT((R_VB * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), kTight * 4);
  const Eigen::Vector3d rpy = MountingRpyFromR_VB(R_VB);
  EXPECT_NEAR(std::abs(rpy[0]), M_PI, 1e-14);
  EXPECT_NEAR(rpy[1], 0.0, 1e-14);
  EXPECT_NEAR(rpy[2], 0.0, 1e-14);
}

TEST(RotationTest, MountingAnglesRoundTripWithPitchWithin90Deg) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d rpy(u(rng) * 3.1, u(rng) * 1.5,
                              u(rng) * 3.1);  // roll beyond 90 deg: upside-down mounts
    const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(rpy);
    const Eigen::Vector3d back = MountingRpyFromR_VB(R_VB);
    EXPECT_LE(std::abs(back[1]), M_PI / 2 + 1e-12);
    EXPECT_LT((R_VB_FromMountingRpy(back) - R_VB).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((back - rpy).cwiseAbs().maxCoeff(), 1e-9) << rpy.transpose();
  }
}

TEST(RotationTest, MountingPitchPositiveTiltsImuXUp) {
  // R_BV = R2(p): the IMU x axis in V is R_VB e_x = first row of R2(p) = (cos p, 0, -sin p)...
  // written as a column.
  const double p = 10 * kDeg;
  const Eigen::Vector3d x_V =
      R_VB_FromMountingRpy(Eigen::Vector3d(0, p, 0)) * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(x_V.isApprox(Eigen::Vector3d(std::cos(p), 0, -std::sin(p)), kTight));
}

TEST(RotationTest, RotationErrorAnglesIsTheSeedsCorrection) {
  const Eigen::Matrix3d R_true = R_VB_FromMountingRpy(Eigen::Vector3d(0.2, -0.1, 1.0));
  const Eigen::Vector3d e(0.01, -0.02, 0.03);
  EXPECT_TRUE(RotationErrorAngles(Euler312(e) * R_true, R_true).isApprox(e, 1e-13));
}

// An estimate rolled 180 deg from the truth (upside down taken for upright), with small pitch and
// yaw errors: the error reads as the roll flip plus those errors, not as pitch and yaw 180 deg off.
TEST(RotationTest, RotationErrorAnglesReadARollFlipAsRoll) {
  const Eigen::Matrix3d R_true = R_VB_FromMountingRpy(Eigen::Vector3d(0.0, -5.0, 180.0) * kDeg);
  const Eigen::Vector3d small(0.0, 0.01 * kDeg, -0.02 * kDeg);
  const Eigen::Matrix3d R_est = Euler312(Eigen::Vector3d(M_PI, small[1], small[2])) * R_true;
  const Eigen::Vector3d e = RotationErrorAngles(R_est, R_true);
  EXPECT_NEAR(std::abs(e[0]), M_PI, 1e-12);
  EXPECT_NEAR(e[1], small[1], 1e-12);
  EXPECT_NEAR(e[2], small[2], 1e-12);
  // and small errors are as before: the seed's correction itself
  EXPECT_LT((RotationErrorAngles(Euler312(small) * R_true, R_true) - small).norm(), 1e-12);
}

TEST(RotationTest, MujocoQuaternionIsActiveWxyz) {
  // MuJoCo's (w, x, y, z) for +90 deg about z: a child whose x axis points along the parent's y
  // axis.
  const double q[4] = {std::cos(M_PI / 4), 0.0, 0.0, std::sin(M_PI / 4)};
  const Eigen::Matrix3d R_PC = RotationFromMujocoQuat(q);
  EXPECT_TRUE((R_PC * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  // Eigen's constructor takes (w, x, y, z) too, but coeffs() is (x, y, z, w).
  const Eigen::Quaterniond eq(q[0], q[1], q[2], q[3]);
  EXPECT_EQ(eq.coeffs()[3], q[0]);
  double back[4];
  MujocoQuatFromRotation(R_PC, back);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(back[k], q[k], 1e-15);
}

TEST(RotationTest, SkewIsCrossProduct) {
  const Eigen::Vector3d a(1, -2, 3), b(-0.5, 4, 2);
  EXPECT_TRUE((Skew(a) * b).isApprox(a.cross(b), kTight));
}

}  // namespace
}  // namespace vfe
