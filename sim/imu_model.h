// IMU data from a drive: a mounting (R_VB, l_B) applied by rigid-body kinematics, then sensor errors.
//   w_B = R_VB^T w_V,   v_B = R_VB^T v_V - w_B x l_B   (from v_V = R_VB (v_B + w_B x l_B), CONVENTIONS.md)
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "estimator/imu_sample.h"
#include "sim/drive.h"

namespace vfe::sim {

struct Mounting {
  Eigen::Matrix3d R_VB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d l_B = Eigen::Vector3d::Zero();  // p_BoVo_B, m
};

struct ImuErrorModel {
  double rate_hz = 100.0;                 // output rate; the drive is resampled (linear interpolation)
  double velocity_white_sigma_mps = 0.05;   // per axis, per sample
  double gyro_white_sigma_radps = 7.3e-4;   // per axis, per sample (0.25 deg/sqrt(h) at 100 Hz)
  double gyro_bias_sigma_radps = 0.0;       // constant bias, drawn once per trial, per axis
  double gyro_bias_walk_radps_per_sqrt_s = 0.0;  // bias random walk density
  double velocity_markov_sigma_mps = 0.0;   // first-order Gauss-Markov velocity error, steady-state sigma per axis
  double velocity_markov_tau_s = 10.0;      // its correlation time
  double time_offset_s = 0.0;               // gyro time stamp minus velocity time stamp
  bool enabled = true;                      // false: no error of any kind (--no-noise)
};

// Noise-free IMU samples of the drive at its own sample times.
ImuLog IdealImuLog(const Drive& drive, const Mounting& mounting);

// IMU samples with errors; each error source draws from its own stream of (master_seed, point, trial).
ImuLog MakeImuLog(const Drive& drive, const Mounting& mounting, const ImuErrorModel& errors,
                  std::uint64_t master_seed, std::uint64_t point, std::uint64_t trial);

}  // namespace vfe::sim
