// IMU data from a drive: a mounting (R_VB, l_B) applied by rigid-body kinematics, then errors.
//   w_B = R_VB^T w_V,   v_B = R_VB^T v_V - w_B x l_B
// from v_V = R_VB (v_B + w_B x l_B) (CONVENTIONS.md). The IMU is massless, so trials that differ
// only in mounting or sensor errors reuse one simulated drive.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "estimator/imu_sample.h"
#include "sim/drive.h"

namespace vfe::sim {

struct Mounting {
  Eigen::Matrix3d R_VB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d l_B = Eigen::Vector3d::Zero();  // p_BoVo_B, m
};

// Sensor errors. Each source draws from its own random stream (sim/random_stream.h) of
// (master_seed, point, trial, purpose); all draws are per axis. With t_j = t_first + j / rate_hz:
//   v_B(t_j) = ideal v_B(t_j) + white_v_j + m_j                  (kVelocityWhite, kVelocityMarkov)
//   w_B(t_j) = ideal w_B(t_j - time_offset_s) + white_w_j + b0 + b_j
//                                                    (kGyroWhite, kGyroBias, kGyroBiasWalk)
// m is a first-order Gauss-Markov process, discretised exactly (autocorrelation exp(-lag / tau)
// at any rate), from a stationary start:
//   m_0 ~ N(0, sigma^2),  m_{j+1} = phi m_j + sigma sqrt(1 - phi^2) n_j,  phi = exp(-dt / tau).
// b0 ~ N(0, gyro_bias_sigma^2) is constant per trial; the random walk starts at 0:
//   b_0 = 0,  b_{j+1} = b_j + q sqrt(dt) n_j  (variance q^2 t after time t).
struct ImuErrorModel {
  double rate_hz = 100.0;                  // output rate; the drive is resampled linearly
  double velocity_white_sigma_mps = 0.05;  // per axis, per sample
  double gyro_white_sigma_radps = 7.3e-4;  // per axis, per sample (0.25 deg/sqrt(h) at 100 Hz)
  double gyro_bias_sigma_radps = 0.0;      // constant bias, drawn once per trial, per axis
  double gyro_bias_walk_radps_per_sqrt_s = 0.0;  // bias random walk density q
  double velocity_markov_sigma_mps = 0.0;        // Gauss-Markov velocity error: steady-state sigma
  double velocity_markov_tau_s = 10.0;           // its correlation time
  double time_offset_s = 0.0;                    // gyro time stamp minus velocity time stamp
  // false: no error of any kind (--no-noise); rate_hz still applies, time_offset_s does not.
  bool enabled = true;
};

// Thrown by MakeImuLog for an error model with out-of-range values; the message names the field.
struct ImuErrorModelError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};
void ValidateImuErrorModel(const ImuErrorModel& errors);

// The noise-free IMU sample of one vehicle state: w_B = R_VB^T w_V, v_B = R_VB^T v_V - w_B x l_B.
ImuSample IdealImuSample(const VehicleState& state, const Mounting& mounting);

// Noise-free IMU samples of the drive at its own sample times.
ImuLog IdealImuLog(const Drive& drive, const Mounting& mounting);

// The output (velocity) time stamps of MakeImuLog: t_j = t_first + j / rate_hz over the span where
// both the velocity at t_j and the gyro at t_j - time_offset_s lie inside the drive (no
// extrapolation).
std::vector<double> ImuOutputTimes(const Drive& drive, const ImuErrorModel& errors);

// The drive's state at time t inside its span: v_V, w_V, p_WVo_W interpolated linearly between the
// two samples around t, R_WV along the geodesic (R_k exp(alpha log(R_k^T R_k+1))). Throws
// std::out_of_range outside the span. O(log N): the drive's times must increase.
VehicleState InterpolateDriveState(const Drive& drive, double t);

// IMU samples with errors; each error source draws from its own stream of (master_seed, point,
// trial), so a trial's log depends only on its key, never on which trials were made before, and a
// source with zero sigma changes no other source. Throws ImuErrorModelError for a bad error model.
ImuLog MakeImuLog(const Drive& drive, const Mounting& mounting, const ImuErrorModel& errors,
                  std::uint64_t master_seed, std::uint64_t point, std::uint64_t trial);

}  // namespace vfe::sim
