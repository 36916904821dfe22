// The analytic Jacobians (the seed's H1, H2 and the vehicle-dynamics terms') against central finite
// differences, at random points (not at a solution); the moment form of the normal equations, of
// the HAC scores and of the drive resistance's cross information against explicit stacking of the
// per-sample Jacobians; the smoothed a_x.
#include "estimator/nhc_measurement.h"

#include <gtest/gtest.h>

#include <random>

#include "estimator/nhc_normal_equations.h"
#include "estimator/rotation.h"
#include "estimator/sample_moments.h"
#include "estimator/score_covariance.h"

namespace vfe {
namespace {

struct RandomPoint {
  Eigen::Matrix3d Rbar_VB;
  Eigen::Vector3d l_B;
  VehicleTerms k;
  ModelConstants model;  // drive resistance (m/s^2) and the pitch rate's yaw share
  NhcSample sample;
};

RandomPoint Draw(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomPoint p;
  p.Rbar_VB = Euler312(Eigen::Vector3d(u(rng), 3 * u(rng), 3 * u(rng)));
  p.l_B = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 2.0;
  p.k << 0.01 * u(rng), 0.01 * u(rng), 2.0 * u(rng), 3e-4 * u(rng);
  p.model = {0.3 * (1.0 + u(rng)), 0.1 * u(rng), 0.02 * u(rng)};
  p.sample.v_B = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 15.0;
  p.sample.w_B = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.8;
  p.sample.a_x = 3.0 * u(rng);
  p.sample.u_B = p.sample.v_B.squaredNorm() * p.sample.w_B;
  p.sample.s_w_z2 = 10.0 * u(rng);
  p.sample.s_a_y2 = 300.0 * u(rng);
  p.sample.a_y_w_x = 0.5 * u(rng);
  return p;
}

using Jacobian = Eigen::Matrix<double, 2, kParamDim>;

// NhcSample with the unlagged slip regressor u_B = s^2 w_B and the cornering features about B's z
// and x axes (SampleSet's default feature axes).
NhcSample Unlagged(const ImuSample& s, double a_x) {
  const double v = s.v_B.norm(), w_z = s.w_B.z();
  return {
      s.v_B, s.w_B, a_x, v * v * s.w_B, v * w_z * w_z, v * v * v * w_z * w_z, v * w_z * s.w_B.x()};
}

Jacobian FullJacobian(const NhcJacobians& J) {
  Jacobian out;
  out << J.H1, J.H2, J.H3;
  return out;
}

TEST(NhcMeasurementTest, JacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(42);
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const RandomPoint p = Draw(rng);
    const Jacobian J = FullJacobian(NhcJacobiansAt(p.Rbar_VB, p.l_B, p.k, p.model, p.sample));
    const Eigen::Vector3d e0 = Eigen::Vector3d::Zero();
    for (int k = 0; k < kParamDim; ++k) {
      const ParamVector d = ParamVector::Unit(k) * h;
      auto r = [&](double sign) {
        return NhcResidual(e0 + sign * d.head<3>(), p.Rbar_VB, p.l_B + sign * d.segment<3>(3),
                           p.k + sign * d.tail<kVehicleTermCount>(), p.model, p.sample);
      };
      const Eigen::Vector2d numeric = (r(1.0) - r(-1.0)) / (2 * h);
      // Central differences: truncation O(h^2 |r|) ~ 1e-10, rounding O(eps |r| / h) ~ 3e-8 for
      // |r| ~ 100 m/s (the slip term s^2 w reaches 10^2).
      EXPECT_LT((J.col(k) - numeric).cwiseAbs().maxCoeff(), 2e-7) << "column " << k;
    }
  }
}

// a_x of SampleSet: the speed difference between the samples nearest t - h and t + h inside the
// window, found by brute force.
double WindowAccel(const ImuLog& log, std::size_t i, double h) {
  std::size_t lo = i, hi = i;
  for (std::size_t j = 0; j < log.size(); ++j) {
    if (log[j].t >= log[i].t - h && j < lo) lo = j;
    if (log[j].t <= log[i].t + h && j > hi) hi = j;
  }
  const double dt = log[hi].t - log[lo].t;
  return dt > 0 ? (log[hi].v_B.norm() - log[lo].v_B.norm()) / dt : 0.0;
}

TEST(NhcMeasurementTest, MomentNormalEquationsEqualStackedJacobians) {
  std::mt19937_64 rng(3);
  const RandomPoint at = Draw(rng);
  ImuLog log;
  for (int i = 0; i < 257; ++i) {  // not a multiple of the accumulator lanes
    const RandomPoint p = Draw(rng);
    log.push_back({0.01 * i, p.sample.v_B, p.sample.w_B});
  }
  const double half_window = 0.05;
  Eigen::Matrix2d W;
  W << 3.0, 0.4, 0.4, 2.0;
  ParamMatrix H = ParamMatrix::Zero();
  ParamVector g = ParamVector::Zero();
  ParamVector h_a = ParamVector::Zero();
  double cost = 0.0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const NhcSample s = Unlagged(log[i], WindowAccel(log, i, half_window));
    const Jacobian J = FullJacobian(NhcJacobiansAt(at.Rbar_VB, at.l_B, at.k, at.model, s));
    const Eigen::Vector2d r =
        NhcResidual(Eigen::Vector3d::Zero(), at.Rbar_VB, at.l_B, at.k, at.model, s);
    H += J.transpose() * W * J;
    g += J.transpose() * W * r;
    cost += 0.5 * r.dot(W * r);
    // The drive resistance's cross information: J (expected, zero roll column) against dr/da_r.
    Jacobian J_expected = J;
    J_expected.col(0).setZero();
    const Eigen::Vector2d dr_da =
        NhcResidual(Eigen::Vector3d::Zero(), at.Rbar_VB, at.l_B, at.k,
                    {at.model.drive_resistance_mps2 + 1.0, at.model.pitch_rate_yaw_share,
                     at.model.pitch_rate_roll_share},
                    s) -
        r;
    h_a += J_expected.transpose() * W * dr_da;
  }
  SampleSet samples;
  ASSERT_TRUE(samples.Assign(log, 0.0, half_window, nullptr));
  const NormalEquations ne =
      BuildNormalEquations(samples.SecondMoment(), at.Rbar_VB, at.l_B, at.k, at.model, W, false);
  // Same sums in a different order: relative agreement to ~1e-13 of their magnitude.
  EXPECT_LT((ne.H - H).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
  EXPECT_LT((ne.g - g).cwiseAbs().maxCoeff(), 1e-12 * g.cwiseAbs().maxCoeff());
  EXPECT_NEAR(ne.cost, cost, 1e-12 * cost);
  const ParamVector h_a_moment = DriveResistanceCrossInformation(
      samples.SecondMoment(), at.Rbar_VB, at.l_B, at.k, at.model, W, at.k[1]);
  EXPECT_LT((h_a_moment - h_a).cwiseAbs().maxCoeff(), 1e-9 * h_a.cwiseAbs().maxCoeff());

  // The expected-information form differs only in the roll column: zero.
  const NormalEquations expected =
      BuildNormalEquations(samples.SecondMoment(), at.Rbar_VB, at.l_B, at.k, at.model, W, true);
  EXPECT_EQ(expected.H.row(0).cwiseAbs().maxCoeff(), 0.0);
  constexpr int kRest = kParamDim - 1;
  EXPECT_LT((expected.H.bottomRightCorner<kRest, kRest>() - H.bottomRightCorner<kRest, kRest>())
                .cwiseAbs()
                .maxCoeff(),
            1e-12 * H.cwiseAbs().maxCoeff());

  // The HAC scores: sums over batches of b samples (b as the estimator chose it) of the scores
  // J^T W r (roll entry 0), their sum of outer products times the degrees-of-freedom correction
  // n_b / (n_b - 1).
  const Eigen::MatrixXd basis = ParamMatrix::Identity().rightCols<kRest>();
  const ScoreCovariance hac =
      HacScoreCovariance(samples, at.Rbar_VB, at.l_B, at.k, at.model, W, 0.0, basis, 0.0);
  const std::size_t b = static_cast<std::size_t>(hac.batch_samples);
  ParamMatrix outer = ParamMatrix::Zero();
  ParamVector batch = ParamVector::Zero();
  int batches = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const NhcSample s = Unlagged(log[i], WindowAccel(log, i, half_window));
    Jacobian J = FullJacobian(NhcJacobiansAt(at.Rbar_VB, at.l_B, at.k, at.model, s));
    J.col(0).setZero();
    batch += J.transpose() * W *
             NhcResidual(Eigen::Vector3d::Zero(), at.Rbar_VB, at.l_B, at.k, at.model, s);
    if ((i + 1) % b == 0 || i + 1 == log.size()) {
      outer += batch * batch.transpose();
      batch.setZero();
      ++batches;
    }
  }
  ASSERT_EQ(hac.batches, batches);
  const Eigen::MatrixXd want = outer.bottomRightCorner<kRest, kRest>() * batches / (batches - 1.0);
  EXPECT_LT((hac.B - want).cwiseAbs().maxCoeff(), 1e-12 * want.cwiseAbs().maxCoeff());
}

TEST(NhcMeasurementTest, HacBatchesCorrelatedScores) {
  // A residual that is constant over runs of 50 samples: the scores are correlated, Andrews'
  // plug-in chooses batches longer than one sample, and the variance is larger than sum s s^T.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  ImuLog log;
  double lateral = 0.0;
  for (int i = 0; i < 20000; ++i) {
    if (i % 50 == 0) lateral = 0.1 * gauss(rng);
    const double t = 0.01 * i;
    log.push_back({t, Eigen::Vector3d(10.0, lateral, 0.01 * gauss(rng)),
                   Eigen::Vector3d(0.0, 0.0, 0.2 * std::sin(0.3 * t))});
  }
  SampleSet samples;
  ASSERT_TRUE(samples.Assign(log, 1.0, 0.5, nullptr));
  const Eigen::MatrixXd basis = ParamMatrix::Identity().middleCols<2>(1);  // pitch, yaw
  const ScoreCovariance hac = HacScoreCovariance(
      samples, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), VehicleTerms::Zero(),
      ModelConstants{}, Eigen::Matrix2d::Identity(), 0.0, basis, 0.0);
  EXPECT_GT(hac.batch_samples, 10);
  EXPECT_GT(hac.lag1_correlation, 0.9);
  // Yaw score -r_y a1 = -10 lateral: batch sums of ~50 equal values give ~50x sum s s^T.
  double white = 0.0;
  for (const ImuSample& s : log) white += 100.0 * s.v_B.y() * s.v_B.y();
  EXPECT_GT(hac.B(1, 1), 10.0 * white);
}

TEST(NhcMeasurementTest, HuberMomentsWeightEachSample) {
  std::mt19937_64 rng(5);
  const RandomPoint at = Draw(rng);
  ImuLog log;
  for (int i = 0; i < 101; ++i) {
    const RandomPoint p = Draw(rng);
    log.push_back({0.01 * i, p.sample.v_B, p.sample.w_B});
  }
  const Eigen::Matrix2d W = Eigen::Matrix2d::Identity() * 4.0;
  const double k = 2.0, half_window = 0.02;
  SampleSet samples;
  ASSERT_TRUE(samples.Assign(log, 0.0, half_window, nullptr));
  DataMatrix S = DataMatrix::Zero();
  double n = 0.0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const ImuSample& s = log[i];
    const double a_x = WindowAccel(log, i, half_window);
    const Eigen::Vector2d r =
        NhcResidual(Eigen::Vector3d::Zero(), at.Rbar_VB, at.l_B, at.k, at.model, Unlagged(s, a_x));
    const double m = std::sqrt(r.dot(W * r));
    const double rho = m <= k ? 1.0 : k / m;
    const double v = s.v_B.norm();
    DataVector z;
    z << s.v_B, s.w_B, v * v * s.w_B, v * a_x, v * s.w_B.z() * s.w_B.z(),
        v * v * v * s.w_B.z() * s.w_B.z(), v * s.w_B.z() * s.w_B.x();
    S += rho * z * z.transpose();
    n += rho;
  }
  const WeightedMoments m =
      samples.HuberMoments(ResidualMap(at.Rbar_VB, at.l_B, at.k, at.model), W, k, false);
  EXPECT_LT((m.S - S).cwiseAbs().maxCoeff(), 1e-12 * S.cwiseAbs().maxCoeff());
  EXPECT_NEAR(m.n, n, 1e-12 * n);
}

TEST(NhcMeasurementTest, AccelerationIsTheSmoothedRateOfChangeOfSpeed) {
  // Speed 10 + 0.5 t (a_x = 0.5 m/s^2 exactly) along a direction that turns in B: the central
  // difference of |v_B| is exact for a linear speed, one-sided at the ends.
  ImuLog log;
  for (int i = 0; i < 300; ++i) {
    const double t = 0.02 * i, speed = 10.0 + 0.5 * t;
    log.push_back({t, speed * Eigen::Vector3d(std::cos(0.1 * t), std::sin(0.1 * t), 0.0),
                   Eigen::Vector3d::Zero()});
  }
  SampleSet samples;
  ASSERT_TRUE(samples.Assign(log, 1.0, 0.5, nullptr));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double speed = 10.0 + 0.5 * log[i].t;
    EXPECT_NEAR(samples.column(9)[i], speed * 0.5, 1e-9) << i;
  }
}

// The slip regressor with the tyres' relaxation: u_i = s_i y_i, y_i = y_{i-1} + g_i (s_i w_i -
// y_{i-1}), g_i = 1 - exp(-s_i dt / sigma), recomputed by brute force over an uneven time grid;
// and its step response: after a step of s w the lag has closed 1 - 1/e of the gap one relaxation
// length later.
TEST(NhcMeasurementTest, SlipRegressorLagsByTheRelaxationLength) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ImuLog log;
  double t = 0.0;
  for (int i = 0; i < 400; ++i) {
    t += 0.01 * (1.0 + 0.5 * u(rng));
    log.push_back({t, Eigen::Vector3d(12.0 + u(rng), u(rng), 0.1 * u(rng)),
                   Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), i < 200 ? 0.0 : 0.3)});
  }
  const double sigma = 0.6;
  SampleSet samples;
  ASSERT_TRUE(samples.Assign(log, 1.0, 0.05, nullptr, Eigen::Vector3d::Zero(), {}, sigma));
  Eigen::Vector3d y = log[0].v_B.norm() * log[0].w_B;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double s = log[i].v_B.norm();
    if (i > 0) y += (1.0 - std::exp(-s * (log[i].t - log[i - 1].t) / sigma)) * (s * log[i].w_B - y);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(samples.column(6 + j)[i], s * y[j], 1e-9) << i;
  }
  // Yaw-rate step at sample 200: u_z / (s^2 w_z) after one relaxation length travelled.
  double travelled = 0.0;
  std::size_t i = 200;
  while (travelled < sigma) {
    ++i;
    travelled += log[i].v_B.norm() * (log[i].t - log[i - 1].t);
  }
  const double s = log[i].v_B.norm();
  EXPECT_NEAR(samples.column(8)[i] / (s * s * 0.3), 1.0 - std::exp(-1.0), 0.08);
}

TEST(NhcMeasurementTest, GatingDropsSlowSamplesAndRejectsNonFinite) {
  ImuLog log = {{0.0, Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d::Zero()},
                {0.1, Eigen::Vector3d(5.0, 0, 0), Eigen::Vector3d::Zero()}};
  SampleSet samples;
  ASSERT_TRUE(samples.Assign(log, 1.0, 0.5, nullptr));
  EXPECT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples.log_index(0), 1u);
  std::string error;
  log[1].t = 0.0;
  EXPECT_FALSE(samples.Assign(log, 1.0, 0.5, &error));
  EXPECT_NE(error.find("time does not increase"), std::string::npos) << error;
  log[1].t = 0.1;
  log[1].w_B.x() = std::nan("");
  EXPECT_FALSE(samples.Assign(log, 1.0, 0.5, &error));
  EXPECT_NE(error.find("sample 1"), std::string::npos) << error;
}

}  // namespace
}  // namespace vfe
