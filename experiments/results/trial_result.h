// One Monte Carlo trial's row of results (/trials in docs/results.md): the truth,
// the nominal given to the estimator, its estimate and reported uncertainty, the error, and the
// drive's excitation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

#include "estimator/nhc_estimator.h"
#include "sim/drive.h"
#include "sim/imu_model.h"

namespace vfe::experiments {

struct TrialRow {
  std::int64_t point_index = 0, trial_index = 0, drive_index = 0;
  std::int8_t status = static_cast<std::int8_t>(Status::kBadInput);  // vfe::Status as an integer
  std::int8_t converged = 0;
  std::int64_t iterations = 0, samples_used = 0;
  Eigen::Matrix3d R_VB_true = Eigen::Matrix3d::Identity();
  // NaN when the nominal mode is "none"
  Eigen::Matrix3d R_VB_nominal = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_VB_est = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rpy_true = Eigen::Vector3d::Zero();  // rad, R_BV = euler312(roll, pitch, yaw)
  Eigen::Vector3d rpy_nominal = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_est = Eigen::Vector3d::Zero();
  Eigen::Vector3d l_B_true = Eigen::Vector3d::Zero();  // m, p_BoVo_B
  Eigen::Vector3d l_B_nominal = Eigen::Vector3d::Zero();
  Eigen::Vector3d l_B_est = Eigen::Vector3d::Zero();
  Vector6d error = Vector6d::Zero();  // e with R_VB_est = euler312(e) R_VB_true; l_B_est - l_B_true
  // The lever-arm error along the true vehicle axes, R_VB_true (l_B_est - l_B_true): a bias fixed
  // in V (from NHC violations) is the same in every trial here, while its B components change with
  // each trial's mounting.
  Eigen::Vector3d lever_arm_error_V = Eigen::Vector3d::Zero();
  Vector6d sigma = Vector6d::Zero();        // reported 1-sigma, inf where undetermined
  Matrix6d covariance = Matrix6d::Zero();   // reported covariance
  std::array<std::int8_t, 6> determined{};  // finite reported sigma (from the data or a prior)
  std::array<std::int8_t, 6> from_data{};   // determined by the data alone
  // error^T P^-1 error over the determined parameters (NaN when the solve is unusable)
  double nees = 0.0;
  double nees_dof = 0.0;  // number of determined parameters in the NEES
  double condition_number = 0.0;
  Vector6d info_eigenvalues = Vector6d::Zero();  // expected information, ascending
  double residual_rms_mps = 0.0;
  // nominal minus truth, as `error` (NaN for mode "none")
  Vector6d initial_error = Vector6d::Zero();
  double speed_mean_mps = 0.0, yaw_rate_rms_radps = 0.0, pitch_rate_rms_radps = 0.0,
         roll_rate_rms_radps = 0.0, nhc_violation_rms_mps = 0.0;
  // The vehicle-dynamics terms (K_y s^2/m, K_z s^2/m, x_pc m) as estimated or held, their 1 sigma,
  // and where each came from (vfe::VehicleTermSource as an integer).
  VehicleTerms vehicle_terms = VehicleTerms::Zero();
  VehicleTerms vehicle_terms_sigma = VehicleTerms::Zero();
  std::array<std::int8_t, kVehicleTermCount> vehicle_terms_source{};
  // The reported variance by source (vfe::SigmaBudgetAlong; rows: SigmaSourceName order, columns:
  // roll, pitch, yaw rad^2, lever arm along the true V axes m^2, as lever_arm_error_V); each
  // column sums to the reported variance.
  Eigen::Matrix<double, kSigmaSourceCount, 6> sigma_budget =
      Eigen::Matrix<double, kSigmaSourceCount, 6>::Zero();

  // The solve is usable (IsUsableStatus): the trial is in the sample of /points.
  bool Usable() const { return IsUsableStatus(static_cast<Status>(status)); }
};

// The row of one solved trial. `nominal` is empty when the estimator initialised itself (mode
// "none").
TrialRow MakeTrialRow(std::int64_t point_index, std::int64_t trial_index, std::int64_t drive_index,
                      const sim::Mounting& truth, const std::optional<sim::Mounting>& nominal,
                      const EstimatorSummary& summary, const sim::DriveExcitation& excitation);

}  // namespace vfe::experiments
