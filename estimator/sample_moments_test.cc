// SampleSet (estimator/sample_moments.h): which samples it keeps, and its moments against direct
// sums over the samples.
#include "estimator/sample_moments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace vfe {
namespace {

ImuLog RandomLog(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  ImuLog log(n);
  for (int i = 0; i < n; ++i) {
    log[i].t = 0.01 * i;
    log[i].v_B = Eigen::Vector3d(10.0 + g(rng), g(rng), 0.1 * g(rng));
    log[i].w_B = 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  return log;
}

Eigen::Matrix<double, 6, 1> Z(const ImuSample& s) {
  Eigen::Matrix<double, 6, 1> z;
  z << s.v_B, s.w_B;
  return z;
}

TEST(SampleSet, KeepsOnlySamplesAtOrAboveTheMinimumSpeed) {
  ImuLog log = RandomLog(10, 1);
  log[3].v_B = Eigen::Vector3d(0.5, 0.0, 0.0);  // |v| = 0.5 < 1: dropped
  log[7].v_B = Eigen::Vector3d(0.0, 1.0, 0.0);  // |v| = 1: kept (>=)
  SampleSet set;
  std::string error;
  ASSERT_TRUE(set.Assign(log, 1.0, &error)) << error;
  EXPECT_EQ(set.size(), 9u);
  // Column order vx, vy, vz, wx, wy, wz, in the log's order with sample 3 left out.
  EXPECT_EQ(set.column(0)[3], log[4].v_B.x());
  EXPECT_EQ(set.column(5)[8], log[9].w_B.z());
}

TEST(SampleSet, NamesTheFirstNonFiniteSample) {
  ImuLog log = RandomLog(10, 2);
  log[6].w_B.y() = std::numeric_limits<double>::quiet_NaN();
  log[8].v_B.x() = std::numeric_limits<double>::infinity();
  SampleSet set;
  std::string error;
  EXPECT_FALSE(set.Assign(log, 1.0, &error));
  EXPECT_NE(error.find("6"), std::string::npos) << error;
}

TEST(SampleSet, SecondMomentEqualsTheDirectSum) {
  const ImuLog log = RandomLog(1000, 3);
  SampleSet set;
  std::string error;
  ASSERT_TRUE(set.Assign(log, 0.0, &error)) << error;
  Matrix6d S = Matrix6d::Zero();
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  for (const ImuSample& s : log) {
    S += Z(s) * Z(s).transpose();
    sum += Z(s);
  }
  Eigen::Matrix<double, 6, 1> sum_z;
  const Matrix6d moment = set.SecondMoment(&sum_z);
  EXPECT_LT((moment - S).norm(), 1e-12 * S.norm());
  EXPECT_LT((sum_z - sum).norm(), 1e-12 * sum.norm());
}

TEST(SampleSet, HuberMomentsWeightEachSampleByMinOfOneAndKOverItsMahalanobisNorm) {
  ImuLog log = RandomLog(501, 4);  // not a multiple of the 4 SIMD lanes: padding is excluded
  log[100].v_B.y() = 30.0;         // an outlier in the lateral residual
  SampleSet set;
  std::string error;
  ASSERT_TRUE(set.Assign(log, 0.0, &error)) << error;
  // Residual rows y, z of v_B (R_VB = I, l_B = 0): r = (vy, vz).
  Eigen::Matrix<double, 2, 6> Tyz = Eigen::Matrix<double, 2, 6>::Zero();
  Tyz(0, 1) = 1.0;
  Tyz(1, 2) = 1.0;
  const Eigen::Matrix2d W = Eigen::Vector2d(4.0, 25.0).asDiagonal();  // sigma 0.5 and 0.2 m/s
  const double k = 1.345;
  const WeightedMoments m = set.HuberMoments(Tyz, W, k, /*with_squared=*/true);

  WeightedMoments direct;
  for (const ImuSample& s : log) {
    const Eigen::Vector2d r = Tyz * Z(s);
    const double mahalanobis = std::sqrt(r.dot(W * r));
    const double rho = std::min(1.0, k / mahalanobis);
    direct.S += rho * Z(s) * Z(s).transpose();
    direct.n += rho;
    direct.S_squared += rho * rho * Z(s) * Z(s).transpose();
    direct.n_squared += rho * rho;
    direct.sum_rho_mahalanobis2 += rho * mahalanobis * mahalanobis;
  }
  EXPECT_LT((m.S - direct.S).norm(), 1e-10 * direct.S.norm());
  EXPECT_NEAR(m.n, direct.n, 1e-9 * direct.n);
  EXPECT_LT((m.S_squared - direct.S_squared).norm(), 1e-10 * direct.S_squared.norm());
  EXPECT_NEAR(m.n_squared, direct.n_squared, 1e-9 * direct.n_squared);
  EXPECT_NEAR(m.sum_rho_mahalanobis2, direct.sum_rho_mahalanobis2,
              1e-9 * direct.sum_rho_mahalanobis2);
  // The outlier is down-weighted: the weights sum to less than the sample count.
  EXPECT_LT(m.n, 501.0);
}

}  // namespace
}  // namespace vfe
