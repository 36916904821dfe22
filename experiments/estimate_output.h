// Output of `vfe estimate`: a text report for a person and a JSON object for programs (keys
// documented in README.md). Angles in the output are degrees where the key or label says so
// ("rpy_deg"), radians elsewhere.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "estimator/nhc_estimator.h"
#include "experiments/estimate_run.h"

namespace vfe {

// d rpy / d e at e = 0: how the mounting angles (roll, pitch, yaw), R_BV = euler312(rpy), move with
// the rotation errors e about the V axes, R_VB = euler312(e) R_VB_est. Central differences with
// step 1e-6 rad.
Eigen::Matrix3d MountingRpyJacobian(const Eigen::Matrix3d& R_VB);

// 1-sigma of the mounting angles (roll, pitch, yaw), R_BV = euler312(rpy), by linear propagation of
// the covariance of the rotation errors e about the V axes (R_VB = euler312(e) R_VB_est): rpy
// depends on e through MountingRpyFromR_VB(euler312(e) R_VB_est), differentiated numerically at e =
// 0. An angle that depends on an undetermined e (infinite variance) gets +inf. Radians.
Eigen::Vector3d MountingRpySigma(const Eigen::Matrix3d& R_VB, const Eigen::Matrix3d& covariance_e);

// Per-component sigma of the (y, z) NHC residual that the noise model expects at lever arm l_B:
// sqrt(0.5 trace(rows/cols y,z of R_VB (S_v + [l_B x] S_w [l_B x]^T) R_VB^T) + nhc_sigma^2)
// (CONVENTIONS "Weights").
double ExpectedResidualSigma(const NoiseModel& noise, const Eigen::Matrix3d& R_VB,
                             const Eigen::Vector3d& l_B);

// The lever arm along the vehicle axes, l_V = R_VB l_B, and its 1 sigma from the covariance of (e,
// l_B): dl_V = [l_V x] e + R_VB dl_B. +inf where it depends on an undetermined parameter.
struct LeverArmV {
  Eigen::Vector3d l_V = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();
};
LeverArmV LeverArmInVehicleAxes(const EstimatorSummary& summary);

// The human-readable report (several lines, ends in '\n').
std::string FormatEstimateText(const EstimateRun& run);

// The JSON object of `--json`.
nlohmann::json EstimateToJson(const EstimateRun& run);

// Writes json.dump(2) and a newline to PATH; throws std::runtime_error if it cannot.
void WriteJsonFile(const std::string& path, const nlohmann::json& json);

}  // namespace vfe
