// Tests of NoiseShareScale (noise_share.h) and of the estimator's use of it: a log less noisy than
// its stated noise model still gives a positive semidefinite corrected moment and a usable solve.
#include "estimator/noise_share.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "estimator/nhc_estimator.h"
#include "estimator/rotation.h"
#include "estimator/testing/kinematic_log.h"

namespace vfe {
namespace {

double MinEigenvalue(const DataMatrix& M) {
  return Eigen::SelfAdjointEigenSolver<DataMatrix>(M, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

// A moment of rank 9 (four directions the drive does not excite) and a diagonal noise share.
struct Moments {
  DataMatrix signal, N;
};
Moments RandomMoments(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  Eigen::Matrix<double, kDataDim, 9> A;
  for (int i = 0; i < kDataDim; ++i)
    for (int j = 0; j < 9; ++j) A(i, j) = gauss(rng);
  Moments m;
  m.signal = A * A.transpose();
  m.N = DataMatrix::Zero();
  for (int i = 0; i < kDataDim; ++i) m.N(i, i) = 0.1 + std::abs(gauss(rng));
  return m;
}

TEST(NoiseShare, FullShareWhereTheLogIsAsNoisyAsStated) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Moments m = RandomMoments(seed);
    EXPECT_EQ(NoiseShareScale(m.signal + m.N, m.N), 1.0) << seed;
  }
}

TEST(NoiseShare, HalfTheLargestSemidefiniteScaleWhereTheLogIsLessNoisy) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Moments m = RandomMoments(seed);
    // The log carries 30 % of the stated noise: along the four unexcited directions the moment
    // holds 0.3 N, so S - c N is semidefinite up to c = 0.3 there.
    const DataMatrix S = m.signal + 0.3 * m.N;
    const double c = NoiseShareScale(S, m.N);
    const double scale = S.diagonal().maxCoeff();
    EXPECT_GT(c, 0.0) << seed;
    EXPECT_LE(c, 0.15 * (1 + 1e-9)) << seed;
    EXPECT_GE(MinEigenvalue(S - 2.0 * c * m.N), -1e-9 * scale) << seed;
    EXPECT_LT(MinEigenvalue(S - 2.0 * c * (1.0 + 2e-3) * m.N), 0.0) << seed;
  }
}

// A noise-free circle at constant speed, solved with the default noise model (0.05 m/s velocity,
// 7.3e-4 rad/s gyro): the full noise share leaves the corrected normal equations indefinite (the
// constant speed's a_x and the unexcited pitch and roll rates hold no noise), and the solve failed
// with "not positive definite" before the share was scaled. It now converges with a scale below 1,
// and the estimate equals the one that knows the input is noise-free within 0.05 of its sigma.
TEST(NoiseShare, NoiseFreeLogWithTheDefaultNoiseModelIsUsable) {
  testing::KinematicDrive drive;
  drive.speed_amplitude_mps = 0.0;
  drive.yaw_rate_amplitude_radps = 0.0;
  drive.yaw_rate_offset_radps = 0.4;
  drive.pitch_rate_amplitude_radps = 0.0;
  drive.roll_rate_amplitude_radps = 0.0;
  const Eigen::Matrix3d R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(0.02, -0.03, 1.2));
  const Eigen::Vector3d l_B(-1.1, 0.3, -0.7);
  const ImuLog log = testing::MakeKinematicLog(drive, R_VB, l_B);
  EstimatorOptions options;
  options.nominal_R_VB = R_VB;
  options.nominal_l_B = l_B;
  const EstimatorSummary s = Solve(options, log);
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  EXPECT_LT(s.covariance_report.noise_share_scale, 1.0);
  EstimatorOptions noise_free = options;
  noise_free.noise_free_input = true;
  const EstimatorSummary t = Solve(noise_free, log);
  ASSERT_EQ(t.status, Status::kConverged) << t.message;
  for (int k = 1; k < 3; ++k) {
    if (!s.observability.determined[k]) continue;
    EXPECT_NEAR(s.mounting_rpy_rad[k], t.mounting_rpy_rad[k], 0.05 * s.sigma[k]) << k;
  }
}

}  // namespace
}  // namespace vfe
