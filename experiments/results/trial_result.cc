#include "experiments/results/trial_result.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <vector>

#include "estimator/rotation.h"

namespace vfe::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Error of (R_VB, l_B) against the truth: rotation as the seed's correction e (R = euler312(e)
// R_true, small angles about the true V axes; estimator/rotation.h RotationErrorAngles), lever arm
// as a plain difference in B.
Vector6d MountingError(const Eigen::Matrix3d& R_VB, const Eigen::Vector3d& l_B,
                       const sim::Mounting& truth) {
  Vector6d e;
  e.head<3>() = RotationErrorAngles(R_VB, truth.R_VB);
  e.tail<3>() = l_B - truth.l_B;
  return e;
}

}  // namespace

TrialRow MakeTrialRow(std::int64_t point_index, std::int64_t trial_index, std::int64_t drive_index,
                      const sim::Mounting& truth, const std::optional<sim::Mounting>& nominal,
                      const EstimatorSummary& summary, const sim::DriveExcitation& excitation) {
  TrialRow row;
  row.point_index = point_index;
  row.trial_index = trial_index;
  row.drive_index = drive_index;
  row.status = static_cast<std::int8_t>(summary.status);
  row.converged = summary.status == Status::kConverged;
  row.iterations = summary.iterations;
  row.samples_used = summary.samples_used;
  row.R_VB_true = truth.R_VB;
  row.rpy_true = MountingRpyFromR_VB(truth.R_VB);
  row.l_B_true = truth.l_B;
  if (nominal) {
    row.R_VB_nominal = nominal->R_VB;
    row.rpy_nominal = MountingRpyFromR_VB(nominal->R_VB);
    row.l_B_nominal = nominal->l_B;
    row.initial_error = MountingError(nominal->R_VB, nominal->l_B, truth);
  } else {
    row.R_VB_nominal.setConstant(kNaN);
    row.rpy_nominal.setConstant(kNaN);
    row.l_B_nominal.setZero();  // the estimator starts the lever arm at 0
    row.initial_error.setConstant(kNaN);
  }
  row.R_VB_est = summary.R_VB;
  row.rpy_est = summary.mounting_rpy_rad;
  row.l_B_est = summary.l_B;
  row.error = MountingError(summary.R_VB, summary.l_B, truth);
  row.lever_arm_error_V = truth.R_VB * row.error.tail<3>();
  row.sigma = summary.sigma;
  row.covariance = summary.covariance;
  for (int i = 0; i < 6; ++i) {
    row.determined[i] = summary.observability.determined[i];
    row.from_data[i] = summary.observability.from_data[i];
  }
  row.condition_number = summary.observability.condition_number;
  row.info_eigenvalues = summary.observability.eigenvalues;
  row.residual_rms_mps = summary.residual_rms_mps;
  row.vehicle_terms = summary.vehicle.terms;
  row.vehicle_terms_sigma = summary.vehicle.sigma;
  for (int t = 0; t < kVehicleTermCount; ++t)
    row.vehicle_terms_source[t] = static_cast<std::int8_t>(summary.vehicle.source[t]);
  for (int i = 0; i < kSigmaSourceCount; ++i)
    row.sigma_budget.row(i) = SigmaBudgetAlong(summary, i, truth.R_VB).transpose();

  // NEES over the determined parameters: e_d^T P_dd^-1 e_d, chi-square with |d| dof for a
  // consistent estimator.
  std::vector<int> d;
  for (int i = 0; i < 6; ++i) {
    if (row.determined[i] && std::isfinite(summary.sigma[i]) && summary.sigma[i] > 0.0)
      d.push_back(i);
  }
  if (summary.IsSolutionUsable() && !d.empty()) {
    const int n = static_cast<int>(d.size());
    Eigen::MatrixXd P(n, n);
    Eigen::VectorXd e(n);
    for (int a = 0; a < n; ++a) {
      e[a] = row.error[d[a]];
      for (int b = 0; b < n; ++b) P(a, b) = summary.covariance(d[a], d[b]);
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(P);
    row.nees = ldlt.info() == Eigen::Success ? e.dot(ldlt.solve(e)) : kNaN;
    row.nees_dof = n;
  } else {
    row.nees = kNaN;
    row.nees_dof = 0.0;
  }
  row.speed_mean_mps = excitation.speed_mean_mps;
  row.yaw_rate_rms_radps = excitation.yaw_rate_rms_radps;
  row.pitch_rate_rms_radps = excitation.pitch_rate_rms_radps;
  row.roll_rate_rms_radps = excitation.roll_rate_rms_radps;
  row.nhc_violation_rms_mps = excitation.nhc_violation_rms_mps;
  return row;
}

}  // namespace vfe::experiments
