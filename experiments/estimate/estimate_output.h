// Output of `vfe estimate`: a text report for a person and a JSON object for programs (keys
// documented in docs/real_logs.md). Angles in the output are degrees where the key or label says so
// ("rpy_deg"), radians elsewhere.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "estimator/mounting_angles.h"
#include "estimator/nhc_estimator.h"
#include "experiments/estimate/estimate_run.h"
#include "experiments/io/json_numbers.h"

namespace vfe {

// Per-component sigma of the (y, z) NHC residual that the noise model expects at lever arm l_B:
// sqrt(0.5 trace(ResidualCovariance)) (estimator/nhc_normal_equations.h, CONVENTIONS "Weights").
double ExpectedResidualSigma(const NoiseModel& noise, const Eigen::Matrix3d& R_VB,
                             const Eigen::Vector3d& l_B);

// The human-readable report (several lines, ends in '\n').
std::string FormatEstimateText(const EstimateRun& run);

// {"sources": [names], "sigma": [[6] per source]}: a sigma budget's shares of the variance (per
// source, roll, pitch, yaw, lever arm x, y, z) as sigmas (SigmaOfShare; null where not determined).
nlohmann::json SigmaBudgetJson(const std::array<Vector6d, kSigmaSourceCount>& variance);

// The JSON object of `--json`.
nlohmann::json EstimateToJson(const EstimateRun& run);

// Writes json.dump(2) and a newline to PATH; throws std::runtime_error if it cannot.
void WriteJsonFile(const std::string& path, const nlohmann::json& json);

}  // namespace vfe
