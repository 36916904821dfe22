#include "sim/imu_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "estimator/rotation.h"
#include "sim/random_stream.h"

namespace vfe::sim {
namespace {

// Interpolation weights closer than this (relative to the sample interval) to a sample snap to it,
// so a time stamp that equals a drive sample up to round-off returns that sample exactly.
constexpr double kSnap = 1e-9;

void Require(bool ok, const char* field, const char* what, double value) {
  if (!ok) {
    char text[64];
    std::snprintf(text, sizeof text, "%.9g", value);
    throw ImuErrorModelError(std::string("IMU error model: ") + field + " = " + text + ": " + what);
  }
}

// Linear interpolation in increasing times, for non-decreasing query times (a forward cursor).
class Cursor {
 public:
  explicit Cursor(const std::vector<double>& times) : times_(times) {}

  // k and alpha in [0, 1) with t = (1 - alpha) t_k + alpha t_{k+1}; t_{k+1} exists if alpha > 0.
  void Locate(double t, std::size_t* k, double* alpha) {
    const std::size_t last = times_.size() - 1;
    while (k_ + 1 < last && times_[k_ + 1] <= t) ++k_;
    if (last == 0) {
      *k = 0;
      *alpha = 0.0;
      return;
    }
    double a = (t - times_[k_]) / (times_[k_ + 1] - times_[k_]);
    a = std::clamp(a, 0.0, 1.0);
    if (a < kSnap) a = 0.0;
    if (a > 1.0 - kSnap) {
      *k = k_ + 1;
      *alpha = 0.0;
      return;
    }
    *k = k_;
    *alpha = a;
  }

 private:
  const std::vector<double>& times_;
  std::size_t k_ = 0;
};

Eigen::Vector3d Lerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double alpha) {
  return alpha == 0.0 ? a : Eigen::Vector3d((1.0 - alpha) * a + alpha * b);
}

std::vector<double> DriveTimes(const Drive& drive) {
  std::vector<double> times(drive.states.size());
  for (std::size_t i = 0; i < times.size(); ++i) times[i] = drive.states[i].t;
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      throw std::invalid_argument("drive: sample times must increase strictly (sample " +
                                  std::to_string(i) + ")");
    }
  }
  return times;
}

// Three independent N(0, sigma^2) draws.
Eigen::Vector3d Draw3(NormalStream& stream, double sigma) {
  const double x = stream.Next();
  const double y = stream.Next();
  const double z = stream.Next();
  return sigma * Eigen::Vector3d(x, y, z);
}

}  // namespace

void ValidateImuErrorModel(const ImuErrorModel& e) {
  Require(std::isfinite(e.rate_hz) && e.rate_hz > 0.0, "rate_hz", "must be > 0", e.rate_hz);
  Require(std::isfinite(e.velocity_white_sigma_mps) && e.velocity_white_sigma_mps >= 0.0,
          "velocity_white_sigma_mps", "must be finite and >= 0", e.velocity_white_sigma_mps);
  Require(std::isfinite(e.gyro_white_sigma_radps) && e.gyro_white_sigma_radps >= 0.0,
          "gyro_white_sigma_radps", "must be finite and >= 0", e.gyro_white_sigma_radps);
  Require(std::isfinite(e.gyro_bias_sigma_radps) && e.gyro_bias_sigma_radps >= 0.0,
          "gyro_bias_sigma_radps", "must be finite and >= 0", e.gyro_bias_sigma_radps);
  Require(
      std::isfinite(e.gyro_bias_walk_radps_per_sqrt_s) && e.gyro_bias_walk_radps_per_sqrt_s >= 0.0,
      "gyro_bias_walk_radps_per_sqrt_s", "must be finite and >= 0",
      e.gyro_bias_walk_radps_per_sqrt_s);
  Require(std::isfinite(e.velocity_markov_sigma_mps) && e.velocity_markov_sigma_mps >= 0.0,
          "velocity_markov_sigma_mps", "must be finite and >= 0", e.velocity_markov_sigma_mps);
  Require(std::isfinite(e.velocity_markov_tau_s) && e.velocity_markov_tau_s > 0.0,
          "velocity_markov_tau_s", "must be > 0", e.velocity_markov_tau_s);
  Require(std::isfinite(e.time_offset_s), "time_offset_s", "must be finite", e.time_offset_s);
}

ImuSample IdealImuSample(const VehicleState& state, const Mounting& mounting) {
  ImuSample sample;
  sample.t = state.t;
  sample.w_B = mounting.R_VB.transpose() * state.w_V;
  sample.v_B = mounting.R_VB.transpose() * state.v_V - sample.w_B.cross(mounting.l_B);
  return sample;
}

ImuLog IdealImuLog(const Drive& drive, const Mounting& mounting) {
  ImuLog log;
  log.reserve(drive.states.size());
  for (const VehicleState& state : drive.states) log.push_back(IdealImuSample(state, mounting));
  return log;
}

std::vector<double> ImuOutputTimes(const Drive& drive, const ImuErrorModel& errors) {
  ValidateImuErrorModel(errors);
  std::vector<double> times;
  if (drive.states.empty()) return times;
  const double offset = errors.enabled ? errors.time_offset_s : 0.0;
  const double first = drive.states.front().t + std::max(0.0, offset);
  const double last = drive.states.back().t + std::min(0.0, offset);
  if (last < first) return times;
  const double span_samples = (last - first) * errors.rate_hz;
  if (span_samples > 1e9) {
    throw ImuErrorModelError("IMU error model: rate_hz = " + std::to_string(errors.rate_hz) +
                             " gives more than 1e9 samples for this drive");
  }
  const auto n = static_cast<std::size_t>(std::floor(span_samples + kSnap)) + 1;
  times.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    times[j] = std::min(first + static_cast<double>(j) / errors.rate_hz, last);
  }
  return times;
}

VehicleState InterpolateDriveState(const Drive& drive, double t) {
  const std::vector<VehicleState>& states = drive.states;
  if (states.empty() || !(t >= states.front().t - kSnap) || !(t <= states.back().t + kSnap)) {
    throw std::out_of_range("InterpolateDriveState: t = " + std::to_string(t) +
                            " s is outside the drive");
  }
  // Binary search: k is the last sample with t_k <= t (clamped so that k + 1 exists).
  const auto after = std::upper_bound(states.begin(), states.end(), t,
                                      [](double x, const VehicleState& s) { return x < s.t; });
  std::size_t k =
      after == states.begin() ? 0 : static_cast<std::size_t>(after - states.begin()) - 1;
  double alpha = 0.0;
  if (states.size() > 1) {
    k = std::min(k, states.size() - 2);
    alpha = std::clamp((t - states[k].t) / (states[k + 1].t - states[k].t), 0.0, 1.0);
    if (alpha < kSnap) alpha = 0.0;
    if (alpha > 1.0 - kSnap) {
      ++k;
      alpha = 0.0;
    }
  }
  VehicleState state = drive.states[k];
  state.t = t;
  if (alpha == 0.0) return state;
  const VehicleState& next = drive.states[k + 1];
  state.p_WVo_W = Lerp(state.p_WVo_W, next.p_WVo_W, alpha);
  state.v_V = Lerp(state.v_V, next.v_V, alpha);
  state.w_V = Lerp(state.w_V, next.w_V, alpha);
  state.R_WV = InterpolateRotation(state.R_WV, next.R_WV, alpha);
  return state;
}

ImuLog MakeImuLog(const Drive& drive, const Mounting& mounting, const ImuErrorModel& errors,
                  std::uint64_t master_seed, std::uint64_t point, std::uint64_t trial) {
  const std::vector<double> out_times = ImuOutputTimes(drive, errors);  // validates `errors`
  ImuLog log(out_times.size());
  if (out_times.empty()) return log;
  const std::vector<double> drive_times = DriveTimes(drive);
  const ImuLog ideal = IdealImuLog(drive, mounting);
  const double offset = errors.enabled ? errors.time_offset_s : 0.0;

  // Kinematics: velocity at t_j, gyro at t_j - offset (the gyro stamps an event `offset` late).
  Cursor velocity_cursor(drive_times), gyro_cursor(drive_times);
  for (std::size_t j = 0; j < out_times.size(); ++j) {
    std::size_t k;
    double alpha;
    velocity_cursor.Locate(out_times[j], &k, &alpha);
    log[j].t = out_times[j];
    log[j].v_B = alpha == 0.0 ? ideal[k].v_B : Lerp(ideal[k].v_B, ideal[k + 1].v_B, alpha);
    gyro_cursor.Locate(out_times[j] - offset, &k, &alpha);
    log[j].w_B = alpha == 0.0 ? ideal[k].w_B : Lerp(ideal[k].w_B, ideal[k + 1].w_B, alpha);
  }
  if (!errors.enabled) return log;

  // Sensor errors, one stream per source; a source with zero sigma draws nothing and adds nothing.
  const double dt = 1.0 / errors.rate_hz;
  if (errors.velocity_white_sigma_mps > 0.0) {
    NormalStream stream(master_seed, point, trial, RandomPurpose::kVelocityWhite);
    for (ImuSample& s : log) s.v_B += Draw3(stream, errors.velocity_white_sigma_mps);
  }
  if (errors.velocity_markov_sigma_mps > 0.0) {
    NormalStream stream(master_seed, point, trial, RandomPurpose::kVelocityMarkov);
    const double sigma = errors.velocity_markov_sigma_mps;
    const double phi = std::exp(-dt / errors.velocity_markov_tau_s);
    const double drive_sigma =
        sigma * std::sqrt(-std::expm1(-2.0 * dt / errors.velocity_markov_tau_s));
    Eigen::Vector3d m = Draw3(stream, sigma);  // stationary start
    for (std::size_t j = 0; j < log.size(); ++j) {
      if (j > 0) m = phi * m + Draw3(stream, drive_sigma);
      log[j].v_B += m;
    }
  }
  if (errors.gyro_white_sigma_radps > 0.0) {
    NormalStream stream(master_seed, point, trial, RandomPurpose::kGyroWhite);
    for (ImuSample& s : log) s.w_B += Draw3(stream, errors.gyro_white_sigma_radps);
  }
  if (errors.gyro_bias_sigma_radps > 0.0) {
    NormalStream stream(master_seed, point, trial, RandomPurpose::kGyroBias);
    const Eigen::Vector3d b0 = Draw3(stream, errors.gyro_bias_sigma_radps);
    for (ImuSample& s : log) s.w_B += b0;
  }
  if (errors.gyro_bias_walk_radps_per_sqrt_s > 0.0) {
    NormalStream stream(master_seed, point, trial, RandomPurpose::kGyroBiasWalk);
    const double step_sigma = errors.gyro_bias_walk_radps_per_sqrt_s * std::sqrt(dt);
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < log.size(); ++j) {
      if (j > 0) b += Draw3(stream, step_sigma);
      log[j].w_B += b;
    }
  }
  return log;
}

}  // namespace vfe::sim
