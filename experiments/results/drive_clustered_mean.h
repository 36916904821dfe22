// The standard error of a mean over Monte Carlo trials that share drives.
//
// A sweep point's trials come in groups of `trials_per_drive` that share one simulated drive (the
// drive's own NHC violations, road and speed profile), and on a realistic drive the estimate's
// error has a part that the drive fixes: within a group the errors are correlated, and sd / sqrt(n)
// understates the bias's uncertainty (the manoeuvres experiment's bumpy turns: 3-5x). The
// cluster-robust (Liang-Zeger) variance of the mean treats the drives as the independent units:
//   SE^2 = G / (G - 1) * sum_g (sum_{i in g} (e_i - mean))^2 / n^2,
// G the drives with at least one trial, n the trials; a confidence interval uses Student's t with
// G - 1 degrees of freedom (exact for equal groups of normal errors: it is then the t interval of
// the G drive means). With one trial per drive it is sd / sqrt(n) with n - 1 degrees of freedom.
#pragma once

#include <cstdint>
#include <vector>

namespace vfe::experiments {

struct ClusteredMean {
  double mean = 0.0;
  double standard_error = 0.0;  // NaN when fewer than two drives (or two trials) hold the errors
  double dof = 0.0;             // G - 1 (NaN likewise)
  std::int64_t n = 0, drives = 0;
};

// errors[i] of the trial on drive drives[i] (the same size; any drive labels).
ClusteredMean DriveClusteredMean(const std::vector<double>& errors,
                                 const std::vector<std::int64_t>& drives);

// The 95% confidence interval's half width, t_{0.975, G-1} SE (NaN where the SE is).
double Ci95HalfWidth(const ClusteredMean& mean);

}  // namespace vfe::experiments
