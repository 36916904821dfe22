// The Gauss-Newton NHC estimator of the vehicle-frame extrinsics (docs/seed_derivation.txt,
// docs/CONVENTIONS.md).
//
// Model (seed): v_V = R_VB * (v_B + w_B x l_B). The non-holonomic constraints say rows y and z of
// v_V are zero. Parameters x = (e, l_B): e are small 3-1-2 Euler angles about the V axes with R_VB
// = euler312(e) * Rbar_VB, l_B is the lever arm p_BoVo_B. Measurement: z = rows 2-3 of euler312(e)
// * Rbar_VB * (v_B + w_B x l_B) = 0 + w. Jacobians at e = 0 with a = Rbar_VB (v_B + w_B x lbar_B):
// H1 = [[a3, 0, -a1], [-a2, a1, 0]], H2 = rows 2-3 of Rbar_VB [w_B x]. Each Gauss-Newton step
// solves the stacked weighted least squares and applies Rbar_VB <- euler312(e_hat) Rbar_VB, lbar_B
// <- l_hat_B.
//
// Options -> Solve -> Summary: a failed solve is a Summary with a Status and a message, never an
// exception.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "estimator/imu_sample.h"
#include "estimator/observability.h"

namespace vfe {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Parameter order everywhere (vectors, covariances, files): roll, pitch, yaw as rotations e about
// the V axes (rad), then lever arm l_B x, y, z (m).
inline constexpr const char* kParameterNames[6] = {"roll",        "pitch",       "yaw",
                                                   "lever_arm_x", "lever_arm_y", "lever_arm_z"};

struct NoiseModel {
  double velocity_sigma_mps = 0.05;  // white noise on each axis of v_B
  double gyro_sigma_radps =
      7.3e-4;                   // white noise on each axis of w_B (0.25 deg/sqrt(h) MEMS at 100 Hz)
  double nhc_sigma_mps = 0.05;  // NHC violations at Vo (tyre slip, suspension), each of y and z
};

// Gaussian priors on the parameters, centred on the nominal (R0_VB, l0_B): R_VB = R1(d1) R2(d2)
// R3(d3) R0_VB, the prior says d ~ N(0, diag(sigma^2)); l_B - l0_B ~ N(0, diag(sigma^2)). Infinity
// means no prior.
struct Prior {
  double roll_sigma_rad =
      0.0174532925199432957;  // 1 deg: roll is unobservable from the NHC (CONVENTIONS fact 1)
  double pitch_sigma_rad = std::numeric_limits<double>::infinity();
  double yaw_sigma_rad = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lever_arm_sigma_m =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
};

struct EstimatorOptions {
  NoiseModel noise;
  Prior prior;
  // Nominal mounting; also the centre of the priors. Without R_VB the estimator initialises from
  // the data.
  std::optional<Eigen::Matrix3d> nominal_R_VB;
  Eigen::Vector3d nominal_l_B = Eigen::Vector3d::Zero();
  double min_speed_mps =
      1.0;  // samples with |v_B| below this are not used (no angle information at standstill)
  bool robust = false;  // Huber loss by iteratively reweighted least squares
  double huber_threshold =
      2.0;  // Huber's k, in units of the residual's sigma (Mahalanobis norm of the y,z pair)
  int max_iterations = 50;
  // Converged when |delta e|_inf < angle_tolerance_rad and |delta l_B|_inf < lever_arm_tolerance_m.
  double angle_tolerance_rad = 1e-12;
  double lever_arm_tolerance_m = 1e-12;
  int min_samples = 20;  // fewer moving samples than this: Status::kNotEnoughMotion
  // A lever-arm direction is determined when its excitation (gyro second moment with the noise's
  // expected share removed) exceeds excitation_sigmas times the share's own statistical fluctuation
  // (CONVENTIONS fact 3).
  double excitation_sigmas = 5.0;
  // ... and when estimating it alongside pitch and yaw inflates its variance less than this factor
  // (more: it is confounded with them, e.g. by turns in one direction at constant speed, and
  // systematic NHC violations would map into it many times over).
  double max_variance_inflation = 100.0;
  // Directions reported weak (estimated, but poorly) when their sigma exceeds these.
  double weak_angle_sigma_rad = 0.0174532925199432957;
  double weak_lever_arm_sigma_m = 0.1;

  // Returns false and explains in *error when an option is out of range.
  bool IsValid(std::string* error) const;
};

enum class Status { kConverged, kMaxIterations, kNotEnoughMotion, kDiverged, kBadInput };
const char* StatusName(
    Status status);  // "converged", "max_iterations", "not_enough_motion", "diverged", "bad_input"

struct EstimatorSummary {
  Status status = Status::kBadInput;
  std::string message;  // human-readable: why it stopped, what is not determined

  Eigen::Matrix3d R_VB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d l_B = Eigen::Vector3d::Zero();               // m
  Eigen::Vector3d mounting_rpy_rad = Eigen::Vector3d::Zero();  // R_BV = euler312(roll, pitch, yaw)
  Matrix6d covariance =
      Matrix6d::Zero();  // of (e about V axes, l_B); +inf on the diagonal where undetermined
  Vector6d sigma = Vector6d::Zero();  // sqrt of the covariance's diagonal
  Observability observability;

  int iterations = 0;
  double final_cost = 0.0;  // 0.5 * sum of squared whitened residuals (robust-weighted if robust)
  double residual_rms_mps =
      0.0;  // RMS over used samples of the (y, z) residual pair, per component
  int samples_total = 0;
  int samples_used = 0;

  bool IsSolutionUsable() const {
    return status == Status::kConverged || status == Status::kMaxIterations;
  }
};

EstimatorSummary Solve(const EstimatorOptions& options, const ImuLog& log);

}  // namespace vfe
