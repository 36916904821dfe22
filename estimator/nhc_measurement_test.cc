// The seed's analytic Jacobians H1, H2 against central finite differences, at random points (not at
// a solution), and the moment form of the normal equations against explicit stacking of the
// per-sample Jacobians.
#include "estimator/nhc_measurement.h"

#include <gtest/gtest.h>

#include <random>

#include "estimator/nhc_normal_equations.h"
#include "estimator/rotation.h"
#include "estimator/sample_moments.h"

namespace vfe {
namespace {

struct RandomPoint {
  Eigen::Matrix3d Rbar_VB;
  Eigen::Vector3d l_B, v_B, w_B;
};

RandomPoint Draw(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomPoint p;
  p.Rbar_VB = Euler312(Eigen::Vector3d(u(rng), 3 * u(rng), 3 * u(rng)));
  p.l_B = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 2.0;
  p.v_B = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 15.0;
  p.w_B = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.8;
  return p;
}

TEST(NhcMeasurementTest, JacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(42);
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const RandomPoint p = Draw(rng);
    const NhcJacobians J = NhcJacobiansAt(p.Rbar_VB, p.l_B, p.v_B, p.w_B);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d dk = Eigen::Vector3d::Unit(k) * h;
      const Eigen::Vector2d de = (NhcResidual(dk, p.Rbar_VB, p.l_B, p.v_B, p.w_B) -
                                  NhcResidual(-dk, p.Rbar_VB, p.l_B, p.v_B, p.w_B)) /
                                 (2 * h);
      const Eigen::Vector2d dl =
          (NhcResidual(Eigen::Vector3d::Zero(), p.Rbar_VB, p.l_B + dk, p.v_B, p.w_B) -
           NhcResidual(Eigen::Vector3d::Zero(), p.Rbar_VB, p.l_B - dk, p.v_B, p.w_B)) /
          (2 * h);
      // Central differences: truncation O(h^2 |a|) ~ 1e-11, rounding O(eps |a| / h) ~ 3e-9 for |a|
      // ~ 20 m/s.
      EXPECT_LT((J.H1.col(k) - de).cwiseAbs().maxCoeff(), 1e-7) << "H1 col " << k;
      EXPECT_LT((J.H2.col(k) - dl).cwiseAbs().maxCoeff(), 1e-7) << "H2 col " << k;
    }
  }
}

TEST(NhcMeasurementTest, MomentNormalEquationsEqualStackedJacobians) {
  std::mt19937_64 rng(3);
  const RandomPoint at = Draw(rng);
  ImuLog log;
  for (int i = 0; i < 257; ++i) {  // not a multiple of the accumulator lanes
    const RandomPoint p = Draw(rng);
    log.push_back({0.01 * i, p.v_B, p.w_B});
  }
  Eigen::Matrix2d W;
  W << 3.0, 0.4, 0.4, 2.0;
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double cost = 0.0;
  for (const ImuSample& s : log) {
    const NhcJacobians J = NhcJacobiansAt(at.Rbar_VB, at.l_B, s.v_B, s.w_B);
    Eigen::Matrix<double, 2, 6> Jfull;
    Jfull << J.H1, J.H2;
    const Eigen::Vector2d r =
        NhcResidual(Eigen::Vector3d::Zero(), at.Rbar_VB, at.l_B, s.v_B, s.w_B);
    H += Jfull.transpose() * W * Jfull;
    g += Jfull.transpose() * W * r;
    cost += 0.5 * r.dot(W * r);
  }
  SampleSet samples;
  ASSERT_TRUE(samples.Assign(log, 0.0, nullptr));
  const NormalEquations ne =
      BuildNormalEquations(samples.SecondMoment(), at.Rbar_VB, at.l_B, W, false);
  // Same sums in a different order: relative agreement to ~1e-13 of their magnitude.
  EXPECT_LT((ne.H - H).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
  EXPECT_LT((ne.g - g).cwiseAbs().maxCoeff(), 1e-12 * g.cwiseAbs().maxCoeff());
  EXPECT_NEAR(ne.cost, cost, 1e-12 * cost);

  // The expected-information form differs only in the roll column: zero.
  const NormalEquations expected =
      BuildNormalEquations(samples.SecondMoment(), at.Rbar_VB, at.l_B, W, true);
  EXPECT_EQ(expected.H.row(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(
      (expected.H.bottomRightCorner<5, 5>() - H.bottomRightCorner<5, 5>()).cwiseAbs().maxCoeff(),
      1e-12 * H.cwiseAbs().maxCoeff());
}

TEST(NhcMeasurementTest, HuberMomentsWeightEachSample) {
  std::mt19937_64 rng(5);
  const RandomPoint at = Draw(rng);
  ImuLog log;
  for (int i = 0; i < 101; ++i) {
    const RandomPoint p = Draw(rng);
    log.push_back({0.01 * i, p.v_B, p.w_B});
  }
  const Eigen::Matrix2d W = Eigen::Matrix2d::Identity() * 4.0;
  const double k = 2.0;
  SampleSet samples;
  ASSERT_TRUE(samples.Assign(log, 0.0, nullptr));
  Matrix6d S = Matrix6d::Zero();
  double n = 0.0;
  for (const ImuSample& s : log) {
    const Eigen::Vector2d r =
        NhcResidual(Eigen::Vector3d::Zero(), at.Rbar_VB, at.l_B, s.v_B, s.w_B);
    const double m = std::sqrt(r.dot(W * r));
    const double rho = m <= k ? 1.0 : k / m;
    Eigen::Matrix<double, 6, 1> z;
    z << s.v_B, s.w_B;
    S += rho * z * z.transpose();
    n += rho;
  }
  const WeightedMoments m = samples.HuberMoments(ResidualMap(at.Rbar_VB, at.l_B), W, k, false);
  EXPECT_LT((m.S - S).cwiseAbs().maxCoeff(), 1e-12 * S.cwiseAbs().maxCoeff());
  EXPECT_NEAR(m.n, n, 1e-12 * n);
}

TEST(NhcMeasurementTest, GatingDropsSlowSamplesAndRejectsNonFinite) {
  ImuLog log = {{0.0, Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d::Zero()},
                {0.1, Eigen::Vector3d(5.0, 0, 0), Eigen::Vector3d::Zero()}};
  SampleSet samples;
  ASSERT_TRUE(samples.Assign(log, 1.0, nullptr));
  EXPECT_EQ(samples.size(), 1u);
  log[1].w_B.x() = std::nan("");
  std::string error;
  EXPECT_FALSE(samples.Assign(log, 1.0, &error));
  EXPECT_NE(error.find("sample 1"), std::string::npos) << error;
}

}  // namespace
}  // namespace vfe
