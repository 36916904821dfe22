#include "experiments/results/drive_clustered_mean.h"

#include <cmath>
#include <limits>
#include <map>

#include "experiments/results/quantiles.h"

namespace vfe::experiments {

ClusteredMean DriveClusteredMean(const std::vector<double>& errors,
                                 const std::vector<std::int64_t>& drives) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ClusteredMean out;
  out.n = static_cast<std::int64_t>(errors.size());
  if (out.n == 0) {
    out.mean = out.standard_error = out.dof = kNaN;
    return out;
  }
  double sum = 0.0;
  for (const double e : errors) sum += e;
  out.mean = sum / static_cast<double>(out.n);
  std::map<std::int64_t, double> residual_sum;  // per drive: sum of e_i - mean
  for (std::size_t i = 0; i < errors.size(); ++i) residual_sum[drives[i]] += errors[i] - out.mean;
  out.drives = static_cast<std::int64_t>(residual_sum.size());
  if (out.drives < 2) {
    out.standard_error = out.dof = kNaN;
    return out;
  }
  double ss = 0.0;
  for (const auto& [drive, s] : residual_sum) ss += s * s;
  const double g = static_cast<double>(out.drives);
  out.standard_error = std::sqrt(g / (g - 1.0) * ss) / static_cast<double>(out.n);
  out.dof = g - 1.0;
  return out;
}

double Ci95HalfWidth(const ClusteredMean& mean) {
  return std::isfinite(mean.standard_error)
             ? StudentTQuantile(0.975, mean.dof) * mean.standard_error
             : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace vfe::experiments
