#include "experiments/results/point_statistics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "experiments/results/quantiles.h"
#include "sim/random_stream.h"

namespace vfe::experiments {
namespace {

// A trial row; drive < 0: a drive of its own.
TrialRow Row(std::int64_t point, double e0, double sigma0, bool usable = true,
             std::int64_t drive = -1) {
  static std::int64_t next_drive = 1000000;
  TrialRow r;
  r.point_index = point;
  r.drive_index = drive >= 0 ? drive : next_drive++;
  r.status = usable ? 0 : 3;
  r.converged = usable;
  r.error = Vector6d::Constant(0.5);
  r.error[0] = e0;
  r.sigma = Vector6d::Constant(1.0);
  r.sigma[0] = sigma0;
  r.determined = {1, 1, 1, 1, 1, 0};  // lever_arm_z undetermined
  r.from_data = {0, 1, 1, 1, 1, 0};
  r.sigma[5] = INFINITY;
  r.nees = 2.0 * e0;
  r.nees_dof = 5;
  r.lever_arm_error_V = Eigen::Vector3d(e0, 0, 0);
  return r;
}

// Hand-computed statistics of three errors 1, 2, 3 (mean 2, sample std 1) plus one unusable trial.
TEST(PointStatisticsTest, MatchesHandComputedValues) {
  const std::vector<TrialRow> rows = {Row(0, 1.0, 1.0), Row(0, 2.0, 2.0), Row(1, 7.0, 1.0),
                                      Row(0, 3.0, 2.0), Row(0, 100.0, 1.0, false)};
  const std::vector<PointStatistics> s = ComputePointStatistics(rows, 3);
  ASSERT_EQ(s.size(), 3u);
  const PointStatistics& p = s[0];
  EXPECT_EQ(p.n_trials, 4);
  EXPECT_EQ(p.n_converged, 3);
  EXPECT_DOUBLE_EQ(p.convergence_rate, 0.75);
  EXPECT_EQ(p.n_used[0], 3);
  EXPECT_EQ(p.n_used[5], 0);  // undetermined: excluded
  EXPECT_DOUBLE_EQ(p.bias[0], 2.0);
  EXPECT_DOUBLE_EQ(p.std_empirical[0], 1.0);
  EXPECT_DOUBLE_EQ(p.rmse[0], std::sqrt(14.0 / 3.0));
  EXPECT_DOUBLE_EQ(p.sigma_reported_mean[0], std::sqrt(3.0));  // sqrt(mean(1, 4, 4))
  EXPECT_DOUBLE_EQ(p.spread_ratio[0], 1.0 / std::sqrt(3.0));
  // t_{0.975, 2} = 4.302653 (Student t table).
  EXPECT_NEAR(p.bias_ci95_high[0] - 2.0, 4.302653 / std::sqrt(3.0), 1e-6);
  EXPECT_NEAR(p.bias_ci95_low[0] - 2.0, -4.302653 / std::sqrt(3.0), 1e-6);
  EXPECT_DOUBLE_EQ(p.unobservable_fraction[0], 1.0);
  EXPECT_DOUBLE_EQ(p.unobservable_fraction[1], 0.0);
  EXPECT_TRUE(std::isnan(p.bias[5]));
  EXPECT_DOUBLE_EQ(p.nees_mean, 4.0);
  EXPECT_DOUBLE_EQ(p.nees_dof, 5.0);
  EXPECT_DOUBLE_EQ(p.nees_ci95_low, ChiSquareQuantile(0.025, 15.0) / 3.0);
  EXPECT_DOUBLE_EQ(p.nees_ci95_high, ChiSquareQuantile(0.975, 15.0) / 3.0);
  EXPECT_EQ(p.lever_arm_n_used_V, 0);  // lever_arm_z undetermined in every trial
  // One trial: mean defined, spread not.
  EXPECT_DOUBLE_EQ(s[1].bias[0], 7.0);
  EXPECT_TRUE(std::isnan(s[1].std_empirical[0]));
  // No trial at all.
  EXPECT_EQ(s[2].n_trials, 0);
  EXPECT_TRUE(std::isnan(s[2].convergence_rate));
  EXPECT_TRUE(std::isnan(s[2].nees_mean));
}

// Errors drawn with the reported sigma: the spread ratio is 1 within sampling error.
TEST(PointStatisticsTest, ConsistentErrorsGiveUnitSpreadRatio) {
  sim::NormalStream normal(3, 0, 0, sim::RandomPurpose::kMounting);
  std::vector<TrialRow> rows;
  for (int i = 0; i < 20000; ++i) {
    const double sigma = 0.5 + (i % 3);  // sigmas 0.5, 1.5, 2.5: the ratio uses the RMS sigma
    rows.push_back(Row(0, sigma * normal.Next(), sigma));
  }
  const PointStatistics p = ComputePointStatistics(rows, 1)[0];
  // Relative standard error of the sample std of N draws is about 1/sqrt(2N) = 0.5%; 5 of them
  // allowed.
  EXPECT_NEAR(p.spread_ratio[0], 1.0, 0.025);
}

// The bias CI is a 95% interval: over 4000 points of 5 unbiased trials each (Student t with 4 dof,
// where a normal quantile would give only 88% coverage) it covers 0 in 95% of them, within 3
// binomial standard errors (sqrt(0.95 * 0.05 / 4000) = 0.34%); the NEES bounds likewise for
// chi-square NEES.
TEST(PointStatisticsTest, ConfidenceIntervalsHaveTheirCoverage) {
  sim::NormalStream normal(5, 0, 0, sim::RandomPurpose::kMounting);
  constexpr int kPoints = 4000;
  std::vector<TrialRow> rows;
  for (int p = 0; p < kPoints; ++p) {
    for (int t = 0; t < 5; ++t) {
      TrialRow r = Row(p, 0.3 * normal.Next(), 0.3);
      double chi2 = 0.0;  // NEES of a consistent estimator: chi-square with 5 dof
      for (int k = 0; k < 5; ++k) chi2 += std::pow(normal.Next(), 2);
      r.nees = chi2;
      rows.push_back(r);
    }
  }
  const std::vector<PointStatistics> stats = ComputePointStatistics(rows, kPoints);
  int bias_covered = 0, nees_covered = 0;
  for (const PointStatistics& s : stats) {
    bias_covered += s.bias_ci95_low[0] <= 0.0 && 0.0 <= s.bias_ci95_high[0];
    nees_covered += s.nees_ci95_low <= s.nees_mean && s.nees_mean <= s.nees_ci95_high;
  }
  EXPECT_NEAR(bias_covered / double(kPoints), 0.95, 3 * 0.0034);
  EXPECT_NEAR(nees_covered / double(kPoints), 0.95, 3 * 0.0034);
}

// Trials that share a drive: hand-computed errors 1, 3 on drive 0 and 2, 6 on drive 1 (mean 3;
// residual sums -2 and +2), SE^2 = 2 / 1 * (4 + 4) / 16 = 1, t_{0.975, 1} = 12.7062.
TEST(PointStatisticsTest, BiasIntervalTreatsTheDrivesAsTheIndependentUnits) {
  std::vector<TrialRow> rows = {Row(0, 1.0, 1.0, true, 0), Row(0, 3.0, 1.0, true, 0),
                                Row(0, 2.0, 1.0, true, 1), Row(0, 6.0, 1.0, true, 1)};
  for (TrialRow& r : rows) r.determined[5] = 1, r.sigma[5] = 1.0;  // the lever arm in V too
  const PointStatistics p = ComputePointStatistics(rows, 1)[0];
  EXPECT_DOUBLE_EQ(p.bias[0], 3.0);
  EXPECT_NEAR(p.bias_ci95_high[0] - 3.0, 12.7062047, 1e-6);
  EXPECT_NEAR(p.bias_ci95_low[0] - 3.0, -12.7062047, 1e-6);
  ASSERT_EQ(p.lever_arm_n_used_V, 4);  // its x component is e0 (Row)
  EXPECT_NEAR(p.lever_arm_bias_ci95_high_V[0] - 3.0, 12.7062047, 1e-6);
  EXPECT_NEAR(p.lever_arm_bias_ci95_low_V[0] - 3.0, -12.7062047, 1e-6);
  // One drive: the spread between drives is unknown, and so is the interval.
  const PointStatistics one =
      ComputePointStatistics({Row(0, 1.0, 1.0, true, 4), Row(0, 2.0, 1.0, true, 4)}, 1)[0];
  EXPECT_TRUE(std::isnan(one.bias_ci95_high[0]));
  EXPECT_DOUBLE_EQ(one.std_empirical[0], std::sqrt(0.5));
}

// Errors with a part each drive fixes (sd 0.3) and a part of their own (sd 0.1), 4 drives of 10
// trials per point: the interval over the drives covers the true bias 0 in 95% of 4000 points
// (within 3 binomial standard errors); sd / sqrt(n) with n - 1 dof would cover it in about 42%.
TEST(PointStatisticsTest, BiasIntervalKeepsItsCoverageWhenTrialsShareDrives) {
  sim::NormalStream normal(9, 0, 0, sim::RandomPurpose::kMounting);
  constexpr int kPoints = 4000, kDrives = 4, kTrialsPerDrive = 10;
  std::vector<TrialRow> rows;
  for (int p = 0; p < kPoints; ++p) {
    for (int d = 0; d < kDrives; ++d) {
      const double drive_error = 0.3 * normal.Next();
      for (int t = 0; t < kTrialsPerDrive; ++t)
        rows.push_back(Row(p, drive_error + 0.1 * normal.Next(), 0.3, true, p * kDrives + d));
    }
  }
  const std::vector<PointStatistics> stats = ComputePointStatistics(rows, kPoints);
  int covered = 0, covered_iid = 0;
  const double n = kDrives * kTrialsPerDrive, t_iid = StudentTQuantile(0.975, n - 1.0);
  for (const PointStatistics& s : stats) {
    covered += s.bias_ci95_low[0] <= 0.0 && 0.0 <= s.bias_ci95_high[0];
    covered_iid += std::abs(s.bias[0]) <= t_iid * s.std_empirical[0] / std::sqrt(n);
  }
  EXPECT_NEAR(covered / double(kPoints), 0.95, 3 * 0.0034);
  EXPECT_LT(covered_iid / double(kPoints), 0.6);
}

}  // namespace
}  // namespace vfe::experiments
