#include "experiments/results/point_statistics.h"

#include <cmath>
#include <limits>
#include <type_traits>

#include "experiments/results/drive_clustered_mean.h"
#include "experiments/results/quantiles.h"

namespace vfe::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Accumulator {
  std::int64_t n_trials = 0, n_converged = 0;
  std::array<std::int64_t, 6> n_used{}, n_not_from_data{};
  std::array<double, 6> sum{}, sum_sq{}, sum_var{};
  std::vector<std::array<double, 6>> errors;  // for the two-pass variance
  std::vector<std::int64_t> drives;           // each row's drive_index, for the bias's CI
  std::int64_t nees_n = 0;
  double nees_sum = 0.0, nees_dof_sum = 0.0;
  std::vector<Eigen::Vector3d> lever_V;
  std::vector<std::int64_t> lever_V_drives;
};

}  // namespace

std::vector<PointStatistics> ComputePointStatistics(const std::vector<TrialRow>& rows,
                                                    std::int64_t n_points) {
  std::vector<Accumulator> acc(static_cast<std::size_t>(n_points));
  for (const TrialRow& r : rows) {
    if (r.point_index < 0 || r.point_index >= n_points) continue;
    Accumulator& a = acc[static_cast<std::size_t>(r.point_index)];
    ++a.n_trials;
    a.n_converged += r.converged != 0;
    std::array<double, 6> e;
    for (int i = 0; i < 6; ++i) {
      e[i] = kNaN;
      a.n_not_from_data[i] += r.from_data[i] == 0;
      if (!r.Usable() || !r.determined[i] || !std::isfinite(r.sigma[i]) ||
          !std::isfinite(r.error[i]))
        continue;
      e[i] = r.error[i];
      ++a.n_used[i];
      a.sum[i] += e[i];
      a.sum_sq[i] += e[i] * e[i];
      a.sum_var[i] += r.sigma[i] * r.sigma[i];
    }
    a.errors.push_back(e);
    a.drives.push_back(r.drive_index);
    if (r.Usable() && r.determined[3] && r.determined[4] && r.determined[5] &&
        r.lever_arm_error_V.allFinite()) {
      a.lever_V.push_back(r.lever_arm_error_V);
      a.lever_V_drives.push_back(r.drive_index);
    }
    if (r.Usable() && r.nees_dof > 0 && std::isfinite(r.nees)) {
      ++a.nees_n;
      a.nees_sum += r.nees;
      a.nees_dof_sum += r.nees_dof;
    }
  }
  std::vector<PointStatistics> out(acc.size());
  for (std::size_t p = 0; p < acc.size(); ++p) {
    const Accumulator& a = acc[p];
    PointStatistics& s = out[p];
    s.n_trials = a.n_trials;
    s.n_converged = a.n_converged;
    s.convergence_rate = a.n_trials > 0 ? static_cast<double>(a.n_converged) / a.n_trials : kNaN;
    s.n_used = a.n_used;
    for (int i = 0; i < 6; ++i) {
      const std::int64_t n = a.n_used[i];
      s.unobservable_fraction[i] =
          a.n_trials > 0 ? static_cast<double>(a.n_not_from_data[i]) / a.n_trials : kNaN;
      s.bias[i] = n > 0 ? a.sum[i] / n : kNaN;
      s.rmse[i] = n > 0 ? std::sqrt(a.sum_sq[i] / n) : kNaN;
      s.sigma_reported_mean[i] = n > 0 ? std::sqrt(a.sum_var[i] / n) : kNaN;
      double ss = 0.0;
      for (const auto& e : a.errors) {
        if (!std::isnan(e[i])) ss += (e[i] - s.bias[i]) * (e[i] - s.bias[i]);
      }
      s.std_empirical[i] = n > 1 ? std::sqrt(ss / (n - 1)) : kNaN;
      s.spread_ratio[i] = n > 1 && s.sigma_reported_mean[i] > 0
                              ? s.std_empirical[i] / s.sigma_reported_mean[i]
                              : kNaN;
      // The bias's CI over the drives, the independent units (drive_clustered_mean.h).
      std::vector<double> used;
      std::vector<std::int64_t> used_drives;
      for (std::size_t j = 0; j < a.errors.size(); ++j) {
        if (!std::isnan(a.errors[j][i]))
          used.push_back(a.errors[j][i]), used_drives.push_back(a.drives[j]);
      }
      const double half = Ci95HalfWidth(DriveClusteredMean(used, used_drives));
      s.bias_ci95_low[i] = s.bias[i] - half;
      s.bias_ci95_high[i] = s.bias[i] + half;
    }
    const std::size_t nv = a.lever_V.size();
    s.lever_arm_n_used_V = static_cast<std::int64_t>(nv);
    s.lever_arm_bias_V.setConstant(kNaN);
    s.lever_arm_std_V.setConstant(kNaN);
    s.lever_arm_bias_ci95_low_V.setConstant(kNaN);
    s.lever_arm_bias_ci95_high_V.setConstant(kNaN);
    if (nv > 0) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& v : a.lever_V) sum += v;
      s.lever_arm_bias_V = sum / static_cast<double>(nv);
    }
    if (nv > 1) {
      Eigen::Vector3d ss = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& v : a.lever_V) ss += (v - s.lever_arm_bias_V).cwiseAbs2();
      s.lever_arm_std_V = (ss / static_cast<double>(nv - 1)).cwiseSqrt();
      for (int i = 0; i < 3; ++i) {
        std::vector<double> component;
        for (const Eigen::Vector3d& v : a.lever_V) component.push_back(v[i]);
        const double half = Ci95HalfWidth(DriveClusteredMean(component, a.lever_V_drives));
        s.lever_arm_bias_ci95_low_V[i] = s.lever_arm_bias_V[i] - half;
        s.lever_arm_bias_ci95_high_V[i] = s.lever_arm_bias_V[i] + half;
      }
    }
    if (a.nees_n > 0) {
      s.nees_mean = a.nees_sum / a.nees_n;
      s.nees_dof = a.nees_dof_sum / a.nees_n;
      s.nees_ci95_low = ChiSquareQuantile(0.025, a.nees_dof_sum) / a.nees_n;
      s.nees_ci95_high = ChiSquareQuantile(0.975, a.nees_dof_sum) / a.nees_n;
    } else {
      s.nees_mean = s.nees_dof = s.nees_ci95_low = s.nees_ci95_high = kNaN;
    }
  }
  return out;
}

void WritePointStatistics(ResultsWriter& writer, const std::vector<PointStatistics>& stats) {
  constexpr const char* kParameterUnits = "rad,rad,rad,m,m,m";
  const std::size_t P = stats.size();
  auto scalar = [&](const char* name, auto field) {
    std::vector<double> v(P);
    for (std::size_t p = 0; p < P; ++p) v[p] = field(stats[p]);
    writer.WritePointsColumn(name, v, {P}, "1");
  };
  auto count = [&](const char* name, auto field) {
    std::vector<std::int64_t> v(P);
    for (std::size_t p = 0; p < P; ++p) v[p] = field(stats[p]);
    writer.WritePointsColumn(name, v, {P}, "1");
  };
  // A per-point vector (6 parameters or 3 lever-arm components in V), row-major (P, N).
  auto rows = [&](const char* name, const char* units, auto member, std::size_t n) {
    using Value = std::decay_t<decltype((stats[0].*member)[0])>;
    std::vector<Value> v(n * P);
    for (std::size_t p = 0; p < P; ++p) {
      for (std::size_t i = 0; i < n; ++i) v[n * p + i] = (stats[p].*member)[i];
    }
    writer.WritePointsColumn(name, v, {P, n}, units);
  };
  count("n_trials", [](const PointStatistics& s) { return s.n_trials; });
  count("n_converged", [](const PointStatistics& s) { return s.n_converged; });
  scalar("convergence_rate", [](const PointStatistics& s) { return s.convergence_rate; });
  rows("n_used", "1", &PointStatistics::n_used, 6);
  rows("bias", kParameterUnits, &PointStatistics::bias, 6);
  rows("bias_ci95_low", kParameterUnits, &PointStatistics::bias_ci95_low, 6);
  rows("bias_ci95_high", kParameterUnits, &PointStatistics::bias_ci95_high, 6);
  rows("std_empirical", kParameterUnits, &PointStatistics::std_empirical, 6);
  rows("rmse", kParameterUnits, &PointStatistics::rmse, 6);
  rows("sigma_reported_mean", kParameterUnits, &PointStatistics::sigma_reported_mean, 6);
  rows("spread_ratio", "1", &PointStatistics::spread_ratio, 6);
  rows("unobservable_fraction", "1", &PointStatistics::unobservable_fraction, 6);
  count("lever_arm_n_used_V", [](const PointStatistics& s) { return s.lever_arm_n_used_V; });
  rows("lever_arm_bias_V", "m", &PointStatistics::lever_arm_bias_V, 3);
  rows("lever_arm_std_V", "m", &PointStatistics::lever_arm_std_V, 3);
  rows("lever_arm_bias_ci95_low_V", "m", &PointStatistics::lever_arm_bias_ci95_low_V, 3);
  rows("lever_arm_bias_ci95_high_V", "m", &PointStatistics::lever_arm_bias_ci95_high_V, 3);
  scalar("nees_mean", [](const PointStatistics& s) { return s.nees_mean; });
  scalar("nees_dof", [](const PointStatistics& s) { return s.nees_dof; });
  scalar("nees_ci95_low", [](const PointStatistics& s) { return s.nees_ci95_low; });
  scalar("nees_ci95_high", [](const PointStatistics& s) { return s.nees_ci95_high; });
}

}  // namespace vfe::experiments
