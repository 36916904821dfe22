#include "estimator/prior_angles.h"

#include <gtest/gtest.h>

#include <random>

#include "estimator/rotation.h"

namespace vfe {
namespace {

TEST(PriorAnglesTest, RoundTripAndRollIsTheLeftRotationAboutX) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R0 = Euler312(Eigen::Vector3d(u(rng), 3 * u(rng), 3 * u(rng)));
    const Eigen::Vector3d d(2.5 * u(rng), 1.2 * u(rng), 3 * u(rng));
    const Eigen::Matrix3d R = R1(d[0]) * R2(d[1]) * R3(d[2]) * R0;
    EXPECT_LT((PriorAngles(R, R0) - d).cwiseAbs().maxCoeff(), 1e-12);
    // A rotation the NHC cannot see changes d1 only (CONVENTIONS fact 1).
    const double a = 0.3 * u(rng);
    const Eigen::Vector3d shifted = PriorAngles(R1(a) * R, R0);
    EXPECT_NEAR(std::remainder(shifted[0] - d[0] - a, 2 * M_PI), 0.0, 1e-12);
    EXPECT_LT((shifted.tail<2>() - d.tail<2>()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(PriorAnglesTest, JacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R0 = Euler312(Eigen::Vector3d(u(rng), 3 * u(rng), 3 * u(rng)));
    const Eigen::Matrix3d R = R1(2 * u(rng)) * R2(1.2 * u(rng)) * R3(3 * u(rng)) * R0;
    const Eigen::Matrix3d D = PriorAnglesJacobian(R, R0);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d dk = Eigen::Vector3d::Unit(k) * h;
      const Eigen::Vector3d fd =
          (PriorAngles(Euler312(dk) * R, R0) - PriorAngles(Euler312(-dk) * R, R0)) / (2 * h);
      // O(h^2) truncation and O(eps/h) rounding: 1e-8 is far above both for |d2| < 1.2 rad (K well
      // conditioned).
      EXPECT_LT((D.col(k) - fd).cwiseAbs().maxCoeff(), 1e-8) << "column " << k;
    }
  }
}

}  // namespace
}  // namespace vfe
