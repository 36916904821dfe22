// The observability analysis (estimator/observability.h): the spectrum of the expected information
// and which lever-arm directions a drive determines (CONVENTIONS fact 3).
#include "estimator/observability.h"

#include <gtest/gtest.h>

#include <cmath>

#include "estimator/rotation.h"

namespace vfe {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

TEST(FillSpectrum, EigenvaluesAscendingConditionOverPitchYawAndLeverArmRank) {
  // Roll carries no data information (zero row and column), the rest a rotated diagonal.
  const Eigen::Matrix<double, 5, 5> Q =
      Eigen::Matrix<double, 5, 5>(Eigen::Matrix<double, 5, 5>::Random())
          .householderQr()
          .householderQ();
  Eigen::Matrix<double, 5, 1> d;
  d << 4.0, 100.0, 0.5, 8.0, 2.0;
  Matrix6d H = Matrix6d::Zero();
  H.bottomRightCorner<5, 5>() = Q * d.asDiagonal() * Q.transpose();
  Observability o;
  FillSpectrum(H, &o);
  Vector6d expected;
  expected << 0.0, 0.5, 2.0, 4.0, 8.0, 100.0;
  EXPECT_LT((o.eigenvalues - expected).norm(), 1e-10);
  EXPECT_NEAR(o.condition_number, 200.0, 1e-9);  // 100 / 0.5: roll's zero is left out
  EXPECT_EQ(o.rank, 5);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR((H * o.eigenvectors.col(k) - o.eigenvalues[k] * o.eigenvectors.col(k)).norm(), 0.0,
                1e-10);
  }
  // A singular data part: an infinite (or, by round-off, astronomically large) condition number.
  H.row(5).setZero();
  H.col(5).setZero();
  FillSpectrum(H, &o);
  EXPECT_TRUE(std::isinf(o.condition_number) || o.condition_number > 1e12) << o.condition_number;
  EXPECT_EQ(o.rank, 4);
}

// Expected information with lever-arm information `lever_V` along the vehicle axes (diagonal in V)
// for a mounting R_VB, pitch and yaw information 1e4, and lever-yaw coupling `coupling`.
Matrix6d Information(const Eigen::Vector3d& lever_V, const Eigen::Matrix3d& R_VB, double coupling) {
  Matrix6d H = Matrix6d::Zero();
  H(1, 1) = H(2, 2) = 1e4;
  H.block<3, 3>(3, 3) = R_VB.transpose() * lever_V.asDiagonal() * R_VB;
  // Coupling of yaw with the lever arm along V's x axis (in B components).
  const Eigen::Vector3d x_B = R_VB.transpose().col(0);
  H.block<3, 1>(3, 2) = coupling * x_B;
  H.block<1, 3>(2, 3) = coupling * x_B.transpose();
  return H;
}

TEST(AnalyzeLeverArmExcitation, NamesTheVehicleAxisWithoutRollRateExcitation) {
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0.1, -0.05, 2.0));
  const Matrix6d H = Information(Eigen::Vector3d(50.0, 1e-6, 30.0), R_VB, 0.0);
  const Matrix6d threshold = Matrix6d::Identity();
  const LeverArmExcitation e = AnalyzeLeverArmExcitation(H, threshold, R_VB, 100.0);
  ASSERT_EQ(e.determined_B.cols(), 2);
  ASSERT_EQ(e.undetermined_B.cols(), 1);
  // The undetermined direction is V's y axis, seen in B.
  EXPECT_NEAR(std::abs((R_VB * e.undetermined_B.col(0)).y()), 1.0, 1e-9);
  ASSERT_EQ(e.reasons.size(), 1u);
  EXPECT_EQ(e.reasons[0], "lever arm y (vehicle axis): no roll-rate excitation");
  // The determined columns are orthonormal and orthogonal to the undetermined one.
  EXPECT_LT((e.determined_B.transpose() * e.determined_B - Eigen::Matrix2d::Identity()).norm(),
            1e-9);
  EXPECT_LT((e.determined_B.transpose() * e.undetermined_B).norm(), 1e-9);
}

TEST(AnalyzeLeverArmExcitation, LeverArmXConfoundedWithYawIsHeld) {
  const Eigen::Matrix3d R_VB = Eigen::Matrix3d::Identity();
  // Lever-x information 50 alone, but almost all of it shared with yaw: the Schur complement keeps
  // 50 - 707^2 / 1e4 = 0.0151, less than 1/100 of 50, so x is confounded (variance inflation >
  // 100).
  const Matrix6d H = Information(Eigen::Vector3d(50.0, 40.0, 30.0), R_VB, 707.0);
  const LeverArmExcitation e =
      AnalyzeLeverArmExcitation(H, 1e-3 * Matrix6d::Identity(), R_VB, 100.0);
  ASSERT_EQ(e.undetermined_B.cols(), 1);
  EXPECT_NEAR(std::abs(e.undetermined_B(0, 0)), 1.0, 1e-9);
  ASSERT_EQ(e.reasons.size(), 1u);
  EXPECT_EQ(e.reasons[0],
            "lever arm x (vehicle axis): confounded with pitch/yaw (turns in one direction at "
            "constant speed?)");
  // With less coupling the same information determines x.
  const LeverArmExcitation weakly_coupled =
      AnalyzeLeverArmExcitation(Information(Eigen::Vector3d(50.0, 40.0, 30.0), R_VB, 100.0),
                                1e-3 * Matrix6d::Identity(), R_VB, 100.0);
  EXPECT_EQ(weakly_coupled.undetermined_B.cols(), 0);
  EXPECT_TRUE(weakly_coupled.reasons.empty());
}

}  // namespace
}  // namespace vfe
