// Per-sweep-point statistics of the trial errors (/points in docs/results.md): is
// the estimator unbiased, does its reported sigma match the scatter, and is its NEES chi-square?
//
// For parameter i the sample is the trials whose solve is usable (converged, TrialRow::Usable) and
// whose reported sigma is finite (determined[i]: from the data or from a prior); n = n_used[i]:
//   bias = mean(e_i), 95% CI = bias -/+ t_{0.975, n-1} s / sqrt(n), s = std_empirical (n-1
//   denominator), rmse = sqrt(mean(e_i^2)), sigma_reported_mean = sqrt(mean(sigma_i^2)),
//   spread_ratio = s / sigma_reported_mean.
// NEES: over the usable trials with at least one determined parameter (m of them), mean NEES and
// the chi-square 95% bounds of that mean for a consistent estimator: chi2.ppf(0.025 / 0.975, D) / m
// with D = the sum of the trials' NEES dof (= m * dof when dof is the same in every trial).
// Lever-arm error along the true V axes: the same mean and std over the trials with all of l_B
// determined.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "experiments/results/results_file.h"
#include "experiments/results/trial_result.h"

namespace vfe::experiments {

struct PointStatistics {
  std::int64_t n_trials = 0;
  std::int64_t n_converged = 0;
  double convergence_rate = 0.0;  // NaN without trials
  std::array<std::int64_t, 6> n_used{};
  // bias_ci95_*: over the drives, the independent units (drive_clustered_mean.h)
  Vector6d bias, bias_ci95_low, bias_ci95_high, std_empirical, rmse, sigma_reported_mean,
      spread_ratio;
  // fraction of the trials with the parameter not determined by the data alone
  Vector6d unobservable_fraction;
  double nees_mean = 0.0, nees_dof = 0.0, nees_ci95_low = 0.0, nees_ci95_high = 0.0;
  // The lever-arm error along the true V axes (TrialRow::lever_arm_error_V) over the usable trials
  // with all three lever-arm components determined: its mean and sample std (a bias fixed in V
  // shows here, not in the B stats).
  std::int64_t lever_arm_n_used_V = 0;
  Eigen::Vector3d lever_arm_bias_V, lever_arm_std_V;
  // the bias's 95% CI over the drives, as bias_ci95_* (drive_clustered_mean.h)
  Eigen::Vector3d lever_arm_bias_ci95_low_V, lever_arm_bias_ci95_high_V;
};

// Statistics of every point 0..n_points-1 from the rows (any order). Undefined values (too few
// trials) are NaN.
std::vector<PointStatistics> ComputePointStatistics(const std::vector<TrialRow>& rows,
                                                    std::int64_t n_points);

// Writes the statistics (one per point) as the /points datasets of docs/results.md.
void WritePointStatistics(ResultsWriter& writer, const std::vector<PointStatistics>& statistics);

}  // namespace vfe::experiments
