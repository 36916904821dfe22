// SampleSet (estimator/sample_moments.h): which samples it keeps, and its moments against direct
// sums over the samples.
#include "estimator/sample_moments.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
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

// Half window of the a_x difference: with the logs' 0.01 s spacing, samples i-2 and i+2 (half-way
// between samples, so rounding of the times cannot move the window's ends).
constexpr double kHalfWindowS = 0.025;

// The augmented data vector z of kept sample i, read back from the set's columns.
DataVector Z(const SampleSet& set, std::size_t i) {
  DataVector z;
  for (int k = 0; k < kDataDim; ++k) z[k] = set.column(k)[i];
  return z;
}

// Everything a set holds, exactly: kept samples, their columns (padding included) and noise sums.
void ExpectSameSet(const SampleSet& a, const SampleSet& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.log_index(i), b.log_index(i));
    ASSERT_EQ(a.time(i), b.time(i));
  }
  const std::size_t padded = (a.size() + 3) / 4 * 4;
  for (int k = 0; k < kDataDim; ++k)
    for (std::size_t i = 0; i < padded; ++i)
      ASSERT_EQ(a.column(k)[i], b.column(k)[i]) << k << " " << i;
  EXPECT_EQ(a.noise_sums().sum_s2, b.noise_sums().sum_s2);
  EXPECT_EQ(a.noise_sums().sum_s4, b.noise_sums().sum_s4);
  EXPECT_EQ(a.noise_sums().sum_s2_accel, b.noise_sums().sum_s2_accel);
}

// The estimator's feature rounds: Rebuild at a new lever arm and drop mask is Assign with them, bit
// for bit, whether every sample is kept, some are dropped, or the samples are those Keep left.
TEST(SampleSet, RebuildIsAssignAtTheNewLeverArm) {
  ImuLog log = RandomLog(1003, 5);
  log[17].v_B = Eigen::Vector3d(0.2, 0.0, 0.0);  // not moving
  const Eigen::Vector3d l1(0.3, -0.2, 0.5), l2(1.1, 0.4, -0.7);
  std::vector<char> drop(log.size(), 0);
  drop[100] = drop[101] = drop[640] = 1;
  for (double relaxation_m : {0.0, 0.6}) {
    SCOPED_TRACE(relaxation_m);
    for (const std::vector<char>& mask : {std::vector<char>{}, drop}) {
      SampleSet rebuilt, fresh;
      ASSERT_TRUE(rebuilt.Assign(log, 1.0, kHalfWindowS, nullptr, l1, {}, relaxation_m));
      rebuilt.Rebuild(l2, mask);
      ASSERT_TRUE(fresh.Assign(log, 1.0, kHalfWindowS, nullptr, l2, mask, relaxation_m));
      ExpectSameSet(rebuilt, fresh);
    }
    // Keep removes the dropped samples; a Rebuild with the same mask keeps the same ones.
    SampleSet kept, fresh;
    ASSERT_TRUE(kept.Assign(log, 1.0, kHalfWindowS, nullptr, l1, {}, relaxation_m));
    std::vector<char> keep(kept.size(), 1);
    for (std::size_t i = 0; i < kept.size(); ++i) keep[i] = !drop[kept.log_index(i)];
    kept.Keep(keep);
    kept.Rebuild(l2, drop);
    ASSERT_TRUE(fresh.Assign(log, 1.0, kHalfWindowS, nullptr, l2, drop, relaxation_m));
    ExpectSameSet(kept, fresh);
  }
}

// The saturation consider's rebuild (same samples, lever arm and axes, a new kappa) rebuilds only
// the slip regressor and keeps the rest; it must still be Assign at the new kappa, bit for bit, and
// so must features deferred by Assign (build_features false) and built by the next Rebuild.
TEST(SampleSet, RebuildAtANewSaturationIsAssignWithIt) {
  const ImuLog log = RandomLog(1003, 6);
  const Eigen::Vector3d l_B(0.3, -0.2, 0.5);
  const Eigen::Vector3d z_B = Eigen::Vector3d(0.1, -0.2, 1.0).normalized();
  const Eigen::Vector3d x_B = Eigen::Vector3d(1.0, 0.1, -0.1).normalized();
  std::vector<char> drop(log.size(), 0);
  drop[100] = drop[101] = drop[640] = 1;
  constexpr double kWindowS = 0.6;
  for (double relaxation_m : {0.0, 0.6}) {
    for (const std::vector<char>& mask : {std::vector<char>{}, drop}) {
      SCOPED_TRACE(relaxation_m);
      SCOPED_TRACE(mask.size());
      SampleSet rebuilt, fresh, deferred;
      ASSERT_TRUE(rebuilt.Assign(log, 1.0, kHalfWindowS, nullptr, l_B, mask, relaxation_m, z_B, x_B,
                                 0.45, kWindowS));
      rebuilt.SetTyreSaturation(0.6);
      rebuilt.Rebuild(l_B, mask, z_B, x_B);
      ASSERT_TRUE(fresh.Assign(log, 1.0, kHalfWindowS, nullptr, l_B, mask, relaxation_m, z_B, x_B,
                               0.6, kWindowS));
      ExpectSameSet(rebuilt, fresh);
      ASSERT_TRUE(deferred.Assign(log, 1.0, kHalfWindowS, nullptr, Eigen::Vector3d::Zero(), mask,
                                  relaxation_m, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                  0.6, kWindowS, /*build_features=*/false));
      EXPECT_TRUE(deferred.RateMoment() == fresh.SecondMoment().block(0, 0, 6, 6));
      DataVector sum_z;
      fresh.SecondMoment(&sum_z);
      EXPECT_TRUE(deferred.SumVelocity() == sum_z.head(3));
      deferred.Rebuild(l_B, mask, z_B, x_B);
      ExpectSameSet(deferred, fresh);
    }
    // After Keep (the outlier screen) the kept columns still hold the features of the last build:
    // a rebuild there at a new kappa redoes only the slip regressor.
    SampleSet kept, fresh;
    ASSERT_TRUE(kept.Assign(log, 1.0, kHalfWindowS, nullptr, l_B, {}, relaxation_m, z_B, x_B, 0.45,
                            kWindowS));
    std::vector<char> keep(kept.size(), 1);
    for (std::size_t i = 0; i < kept.size(); ++i) keep[i] = !drop[kept.log_index(i)];
    kept.Keep(keep);
    kept.SetTyreSaturation(0.6);
    kept.Rebuild(l_B, drop, z_B, x_B);
    ASSERT_TRUE(fresh.Assign(log, 1.0, kHalfWindowS, nullptr, l_B, drop, relaxation_m, z_B, x_B,
                             0.6, kWindowS));
    ExpectSameSet(kept, fresh);
  }
}
// A rebuild of the slip regressor alone (a new saturation, load transfer or relaxation length: the
// consider rebuilds) is Assign with it, and SlipMoment of the moment before it is SecondMoment
// after it, bit for bit; a rebuild at a new lever arm is not slip-only.
TEST(SampleSet, SlipMomentIsTheSecondMomentAfterASlipRebuild) {
  const ImuLog log = RandomLog(1003, 7);
  const Eigen::Vector3d l_B(0.3, -0.2, 0.5);
  const Eigen::Vector3d z_B = Eigen::Vector3d(0.1, -0.2, 1.0).normalized();
  const Eigen::Vector3d x_B = Eigen::Vector3d(1.0, 0.1, -0.1).normalized();
  SampleSet set;
  set.SetRearLoadTransfer(0.05);
  ASSERT_TRUE(set.Assign(log, 1.0, kHalfWindowS, nullptr, l_B, {}, 0.5, z_B, x_B, 0.45, 0.6));
  EXPECT_FALSE(set.LastBuildWasSlipOnly());
  const auto change = [&](const char* what, const auto& set_it) {
    SCOPED_TRACE(what);
    const DataMatrix before = set.SecondMoment();
    set_it();
    set.Rebuild(l_B, {}, z_B, x_B);
    EXPECT_TRUE(set.LastBuildWasSlipOnly());
    EXPECT_TRUE(set.SlipMoment(before) == set.SecondMoment());
  };
  change("kappa", [&] { set.SetTyreSaturation(0.6); });
  change("eps", [&] { set.SetRearLoadTransfer(0.07); });
  change("relaxation", [&] { set.SetRelaxationLength(0.8); });
  SampleSet fresh;
  fresh.SetRearLoadTransfer(0.07);
  ASSERT_TRUE(fresh.Assign(log, 1.0, kHalfWindowS, nullptr, l_B, {}, 0.8, z_B, x_B, 0.6, 0.6));
  ExpectSameSet(set, fresh);
  set.Rebuild(Eigen::Vector3d(0.3, -0.2, 0.6), {}, z_B, x_B);
  EXPECT_FALSE(set.LastBuildWasSlipOnly());
}

TEST(SampleSet, KeepsOnlySamplesAtOrAboveTheMinimumSpeed) {
  ImuLog log = RandomLog(10, 1);
  log[3].v_B = Eigen::Vector3d(0.5, 0.0, 0.0);  // |v| = 0.5 < 1: dropped
  log[7].v_B = Eigen::Vector3d(0.0, 1.0, 0.0);  // |v| = 1: kept (>=)
  SampleSet set;
  std::string error;
  ASSERT_TRUE(set.Assign(log, 1.0, kHalfWindowS, &error)) << error;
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
  EXPECT_FALSE(set.Assign(log, 1.0, kHalfWindowS, &error));
  EXPECT_NE(error.find("6"), std::string::npos) << error;
}

TEST(SampleSet, VehicleTermFeaturesAreSpeedSquaredRateAndSpeedTimesAcceleration) {
  const ImuLog log = RandomLog(200, 5);
  SampleSet set;
  std::string error;
  ASSERT_TRUE(set.Assign(log, 0.0, kHalfWindowS, &error)) << error;
  ASSERT_EQ(set.size(), log.size());
  // lbar_B = 0: s = |v_B|. Interior samples: a_x = (s_{i+2} - s_{i-2}) / (t_{i+2} - t_{i-2}).
  for (std::size_t i = 2; i + 2 < log.size(); ++i) {
    const double s_i = log[i].v_B.norm();
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(set.column(6 + k)[i], s_i * s_i * log[i].w_B[k], 1e-12) << i;
    }
    const double a_x =
        (log[i + 2].v_B.norm() - log[i - 2].v_B.norm()) / (log[i + 2].t - log[i - 2].t);
    EXPECT_NEAR(set.column(9)[i], s_i * a_x, 1e-9 * std::abs(s_i * a_x) + 1e-12) << i;
  }
}

// The cornering features about the given vertical axis zbar_B: s w_z^2 and s^3 w_z^2, w_z = zbar_B
// . w_B, s the speed of Vo at the feature lever arm; a Rebuild at another axis is an Assign there.
TEST(SampleSet, CorneringFeaturesAreAboutTheFeatureAxis) {
  const ImuLog log = RandomLog(301, 7);
  const Eigen::Vector3d l_B(-1.2, 0.3, -0.8);
  const Eigen::Vector3d z1 = Eigen::Vector3d(0.1, -0.2, 1.0).normalized(),
                        z2 = Eigen::Vector3d(0.0, 1.0, 0.1).normalized();
  SampleSet set, fresh;
  ASSERT_TRUE(set.Assign(log, 0.0, kHalfWindowS, nullptr, l_B, {}, 0.0, z1));
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double s_i = (log[i].v_B + log[i].w_B.cross(l_B)).norm(), w_z = z1.dot(log[i].w_B);
    EXPECT_NEAR(set.column(10)[i], s_i * w_z * w_z, 1e-12 * (1.0 + s_i)) << i;
    EXPECT_NEAR(set.column(11)[i], s_i * s_i * s_i * w_z * w_z, 1e-12 * (1.0 + s_i * s_i * s_i))
        << i;
  }
  set.Rebuild(l_B, {}, z2);
  ASSERT_TRUE(fresh.Assign(log, 0.0, kHalfWindowS, nullptr, l_B, {}, 0.0, z2));
  ExpectSameSet(set, fresh);
}

// sum z z^T and sum z over the set's samples, one by one.
std::pair<DataMatrix, DataVector> DirectMoment(const SampleSet& set) {
  DataMatrix S = DataMatrix::Zero();
  DataVector sum = DataVector::Zero();
  for (std::size_t i = 0; i < set.size(); ++i) {
    S += Z(set, i) * Z(set, i).transpose();
    sum += Z(set, i);
  }
  return {S, sum};
}

// The cornering features' yaw rate is its local quadratic fit over +-cornering_half_window_s: a
// yaw rate quadratic in time passes exactly (the sliding sums, summed afresh every 1024 samples,
// included), and a 1.5 Hz ride-mode wobble on it is cut to 7 % at +-0.6 s and 100 Hz (the filter's
// response there).
TEST(SampleSet, CorneringYawRateIsItsLocalQuadraticFit) {
  const int n = 3000;
  ImuLog quadratic(n), wobbling(n);
  const auto w_z = [](double t) { return 0.3 + 0.01 * t - 0.0005 * t * t; };
  const double kWobble = 0.1, kWobbleHz = 1.5;
  for (int i = 0; i < n; ++i) {
    const double t = 0.01 * i;
    for (ImuLog* log : {&quadratic, &wobbling}) (*log)[i].t = t, (*log)[i].v_B = {10.0, 0.0, 0.0};
    quadratic[i].w_B = {0.0, 0.0, w_z(t)};
    wobbling[i].w_B = {0.0, 0.0, w_z(t) + kWobble * std::sin(2.0 * M_PI * kWobbleHz * t)};
  }
  SampleSet a, b;
  ASSERT_TRUE(a.Assign(quadratic, 0.0, kHalfWindowS, nullptr, Eigen::Vector3d::Zero(), {}, 0.0,
                       Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), 0.0, 0.6));
  ASSERT_TRUE(b.Assign(wobbling, 0.0, kHalfWindowS, nullptr, Eigen::Vector3d::Zero(), {}, 0.0,
                       Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), 0.0, 0.6));
  for (int i = 0; i < n; ++i) {
    const double speed = 10.0, w = w_z(0.01 * i);
    // column 10: s w_z(V)^2 at the fitted yaw rate; column 11: s a_y^2 = s^3 w_z^2
    ASSERT_NEAR(a.column(10)[i], speed * w * w, 1e-9) << i;
    ASSERT_NEAR(a.column(11)[i], speed * speed * speed * w * w, 1e-7) << i;
    if (i < 60 || i >= n - 60) continue;  // one-sided windows at the ends
    const double fitted = std::sqrt(b.column(10)[i] / speed);
    EXPECT_LT(std::abs(fitted - w), 0.08 * kWobble) << i;
  }
}

TEST(SampleSet, SecondMomentEqualsTheDirectSum) {
  const ImuLog log = RandomLog(1000, 3);
  SampleSet set;
  std::string error;
  ASSERT_TRUE(set.Assign(log, 0.0, kHalfWindowS, &error)) << error;
  const auto [S, sum] = DirectMoment(set);
  DataVector sum_z;
  const DataMatrix moment = set.SecondMoment(&sum_z);
  EXPECT_LT((moment - S).norm(), 1e-12 * S.norm());
  EXPECT_LT((sum_z - sum).norm(), 1e-12 * sum.norm());
}

TEST(SampleSet, SecondMomentFollowsRebuildsAndKeep) {
  // The v_B, w_B block is kept from when the samples last changed: a rebuild at the same samples,
  // one that drops samples and Keep must each leave the moment equal to the direct sum.
  const ImuLog log = RandomLog(1001, 8);
  SampleSet set;
  ASSERT_TRUE(set.Assign(log, 0.0, kHalfWindowS, nullptr));
  const auto expect_direct = [&set](const char* after) {
    const DataMatrix S = DirectMoment(set).first;
    EXPECT_LT((set.SecondMoment() - S).norm(), 1e-12 * S.norm()) << after;
  };
  set.Rebuild(Eigen::Vector3d(0.8, -0.2, 0.5), {});
  expect_direct("rebuild at the same samples");
  std::vector<char> drop(log.size(), 0);
  for (std::size_t i = 0; i < drop.size(); i += 7) drop[i] = 1;
  set.Rebuild(Eigen::Vector3d(0.8, -0.2, 0.5), drop);
  ASSERT_LT(set.size(), log.size());
  expect_direct("rebuild with dropped samples");
  std::vector<char> keep(set.size(), 1);
  for (std::size_t i = 0; i < keep.size(); i += 5) keep[i] = 0;
  set.Keep(keep);
  expect_direct("keep");
  set.Rebuild(Eigen::Vector3d::Zero(), {});
  ASSERT_EQ(set.size(), log.size());
  expect_direct("rebuild with every sample back");
}

TEST(SampleSet, SlipSeparationBySpeedIsOneMinusTheSpeedCorrelationOfTheTurns) {
  // 1 - (sum s^2 w_z^2)^2 / (sum w_z^2 sum s^4 w_z^2), s = |v_B + w_B x lbar_B|, over the kept
  // samples: every sample kept, and some dropped (the speeds then gathered), 1001 samples (not a
  // multiple of the SIMD lanes).
  const ImuLog log = RandomLog(1001, 12);
  const Eigen::Vector3d l_B(0.4, 0.1, -0.3), z_B = Eigen::Vector3d(0.1, -0.2, 1.0).normalized();
  SampleSet set;
  ASSERT_TRUE(set.Assign(log, 0.0, kHalfWindowS, nullptr, l_B));
  const auto direct = [&] {
    double w2 = 0.0, s2w2 = 0.0, s4w2 = 0.0;
    for (std::size_t q = 0; q < set.size(); ++q) {
      const ImuSample& s = log[set.log_index(q)];
      const double v2 = (s.v_B + s.w_B.cross(l_B)).squaredNorm(), a = std::pow(z_B.dot(s.w_B), 2);
      w2 += a, s2w2 += v2 * a, s4w2 += v2 * v2 * a;
    }
    return 1.0 - s2w2 * s2w2 / (w2 * s4w2);
  };
  const double all = set.SlipSeparationBySpeed(z_B);
  EXPECT_GT(all, 1e-3);  // the random speeds vary by 10 %
  EXPECT_NEAR(all, direct(), 1e-9 * all);
  std::vector<char> drop(log.size(), 0);
  for (std::size_t i = 0; i < drop.size(); i += 3) drop[i] = 1;
  set.Rebuild(l_B, drop);
  ASSERT_LT(set.size(), log.size());
  EXPECT_NEAR(set.SlipSeparationBySpeed(z_B), direct(), 1e-9 * all);
}

// 1 - (sum a w_x^2)^2 / (sum w_x^2 sum a^2 w_x^2), a = s w_z_mean, over the kept samples; a
// one-way turn on a rough road leaves K_r nothing beside the lever arm's y, however its ride-mode
// yaw wobble follows the roll rate, and left and right turns leave most of it.
TEST(SampleSet, RollAxisSeparationByTurnsIsOneMinusTheTurnsCorrelationOfTheRollRate) {
  const int n = 6001;  // not a multiple of the SIMD lanes
  const double kSpeed = 10.0, kRideHz = 1.5;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  ImuLog quadratic(n), one_way(n), both_ways(n);
  const auto w_z = [](double t) { return 0.2 + 0.01 * t - 0.0002 * t * t; };
  for (int i = 0; i < n; ++i) {
    const double t = 0.01 * i, ride = std::sin(2.0 * M_PI * kRideHz * t);
    for (ImuLog* log : {&quadratic, &one_way, &both_ways})
      (*log)[i].t = t, (*log)[i].v_B = {kSpeed, 0.0, 0.0};
    quadratic[i].w_B = {noise(rng), 0.0, w_z(t)};
    one_way[i].w_B = {0.05 * ride, 0.0, 0.4 + 0.1 * ride};
    both_ways[i].w_B = {0.05 * ride, 0.0, 0.4 * std::sin(2.0 * M_PI * t / 20.0) + 0.1 * ride};
  }
  const auto assign = [](const ImuLog& log, SampleSet* set) {
    ASSERT_TRUE(set->Assign(log, 0.0, kHalfWindowS, nullptr, Eigen::Vector3d::Zero(), {}, 0.0,
                            Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), 0.0, 0.6));
  };
  SampleSet set;
  assign(quadratic, &set);
  const auto direct = [&] {  // the quadratic yaw rate is its own fit
    double w2 = 0.0, aw2 = 0.0, a2w2 = 0.0;
    for (std::size_t q = 0; q < set.size(); ++q) {
      const ImuSample& s = quadratic[set.log_index(q)];
      const double a = kSpeed * w_z(s.t), b = s.w_B.x() * s.w_B.x();
      w2 += b, aw2 += a * b, a2w2 += a * a * b;
    }
    return 1.0 - aw2 * aw2 / (w2 * a2w2);
  };
  const double all = set.RollAxisSeparationByTurns();
  EXPECT_GT(all, 1e-3);
  EXPECT_NEAR(all, direct(), 1e-8 * all);
  std::vector<char> drop(quadratic.size(), 0);
  for (std::size_t i = 0; i < drop.size(); i += 3) drop[i] = 1;
  set.Rebuild(Eigen::Vector3d::Zero(), drop);
  ASSERT_LT(set.size(), quadratic.size());
  EXPECT_NEAR(set.RollAxisSeparationByTurns(), direct(), 1e-8 * all);

  // With each sample's own yaw rate the wobble would give the one-way turn a share of 0.045
  // (w_x^2 ~ sin^2 weights a ~ 0.4 + 0.1 sin: 1 - 0.2^2 / (0.5 x 0.08375)), 4.5 times the
  // 1 / max_variance_inflation that lets the data decide.
  assign(one_way, &set);
  EXPECT_LT(set.RollAxisSeparationByTurns(), 1e-3);
  assign(both_ways, &set);
  EXPECT_GT(set.RollAxisSeparationByTurns(), 0.5);
}

TEST(SampleSet, HuberMomentsWeightEachSampleByMinOfOneAndKOverItsMahalanobisNorm) {
  ImuLog log = RandomLog(501, 4);  // not a multiple of the 4 SIMD lanes: padding is excluded
  log[100].v_B.y() = 30.0;         // an outlier in the lateral residual
  SampleSet set;
  std::string error;
  ASSERT_TRUE(set.Assign(log, 0.0, kHalfWindowS, &error)) << error;
  // Residual rows y, z of v_B (R_VB = I, l_B = 0): r = (vy, vz).
  ResidualMatrix Tyz = ResidualMatrix::Zero();
  Tyz(0, 1) = 1.0;
  Tyz(1, 2) = 1.0;
  const Eigen::Matrix2d W = Eigen::Vector2d(4.0, 25.0).asDiagonal();  // sigma 0.5 and 0.2 m/s
  const double k = 1.345;
  const WeightedMoments m = set.HuberMoments(Tyz, W, k, /*with_squared=*/true);

  WeightedMoments direct;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const DataVector z = Z(set, i);
    const Eigen::Vector2d r = Tyz * z;
    const double mahalanobis = std::sqrt(r.dot(W * r));
    const double rho = std::min(1.0, k / mahalanobis);
    direct.S += rho * z * z.transpose();
    direct.n += rho;
    direct.S_squared += rho * rho * z * z.transpose();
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
