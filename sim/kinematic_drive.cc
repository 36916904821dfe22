#include "sim/kinematic_drive.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>

#include "estimator/rotation.h"
#include "sim/drive_config.h"

namespace vfe::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

void Require(bool ok, const std::string& field, const std::string& what, double value) {
  if (!ok) {
    char text[64];
    std::snprintf(text, sizeof text, "%.9g", value);
    throw DriveConfigError("kinematic drive: " + field + " = " + text + ": " + what);
  }
}

void Validate(const DriveConfig& config) {
  const KinematicConfig& k = config.kinematic;
  Require(std::isfinite(config.duration_s) && config.duration_s > 0.0, "duration_s", "must be > 0",
          config.duration_s);
  Require(std::isfinite(config.sample_period_s) && config.sample_period_s > 0.0 &&
              config.sample_period_s <= config.duration_s,
          "sample_period_s", "must be > 0 and <= duration_s", config.sample_period_s);
  Require(std::isfinite(config.duration_s / config.sample_period_s) &&
              config.duration_s / config.sample_period_s <= 1e9,
          "duration_s / sample_period_s", "is too many samples (> 1e9)",
          config.duration_s / config.sample_period_s);
  const struct {
    const char* name;
    double value;
  } amplitudes[] = {{"kinematic.yaw_rate_amplitude_radps", k.yaw_rate_amplitude_radps},
                    {"kinematic.pitch_rate_amplitude_radps", k.pitch_rate_amplitude_radps},
                    {"kinematic.roll_rate_amplitude_radps", k.roll_rate_amplitude_radps},
                    {"kinematic.speed_amplitude_mps", k.speed_amplitude_mps}},
    periods[] = {{"kinematic.yaw_rate_period_s", k.yaw_rate_period_s},
                 {"kinematic.pitch_rate_period_s", k.pitch_rate_period_s},
                 {"kinematic.roll_rate_period_s", k.roll_rate_period_s},
                 {"kinematic.speed_period_s", k.speed_period_s}};
  for (const auto& a : amplitudes) {
    Require(std::isfinite(a.value) && a.value >= 0.0, a.name, "must be finite and >= 0", a.value);
  }
  for (const auto& p : periods) {
    Require(std::isfinite(p.value) && p.value > 0.0, p.name, "must be > 0", p.value);
  }
  Require(std::isfinite(config.manoeuvre.speed_mps) && config.manoeuvre.speed_mps > 0.0,
          "manoeuvre.speed_mps", "must be > 0", config.manoeuvre.speed_mps);
  Require(config.manoeuvre.speed_mps >= k.speed_amplitude_mps, "manoeuvre.speed_mps",
          "must be >= kinematic.speed_amplitude_mps (the vehicle never reverses)",
          config.manoeuvre.speed_mps);
}

// The prescribed motion, analytic in t.
struct Profile {
  const DriveConfig& config;

  double Speed(double t) const {
    const KinematicConfig& k = config.kinematic;
    return config.manoeuvre.speed_mps +
           k.speed_amplitude_mps * std::sin(kTwoPi * t / k.speed_period_s);
  }
  // v_WVo_V: the NHC hold exactly.
  Eigen::Vector3d v_V(double t) const { return Eigen::Vector3d(Speed(t), 0.0, 0.0); }
  // w_WV_V = (roll rate, pitch rate, yaw rate).
  Eigen::Vector3d w_V(double t) const {
    const KinematicConfig& k = config.kinematic;
    return Eigen::Vector3d(
        k.roll_rate_amplitude_radps * std::sin(kTwoPi * t / k.roll_rate_period_s),
        k.pitch_rate_amplitude_radps * std::sin(kTwoPi * t / k.pitch_rate_period_s),
        k.yaw_rate_amplitude_radps * std::sin(kTwoPi * t / k.yaw_rate_period_s));
  }
};

// R_WV(t + h) from R_WV(t) for dR_WV/dt = R_WV [w_V x]: the fourth-order Magnus step, with w1, w2
// the rates at the two Gauss points t + (1/2 -+ sqrt(3)/6) h,
//   R_WV(t + h) = R_WV(t) exp([Omega x]),  Omega = h/2 (w1 + w2) + sqrt(3)/12 h^2 (w1 x w2).
Eigen::Matrix3d MagnusStep(const Profile& profile, const Eigen::Matrix3d& R_WV, double t,
                           double h) {
  const double offset = std::sqrt(3.0) / 6.0;
  const Eigen::Vector3d w1 = profile.w_V(t + (0.5 - offset) * h);
  const Eigen::Vector3d w2 = profile.w_V(t + (0.5 + offset) * h);
  const Eigen::Vector3d omega = 0.5 * h * (w1 + w2) + std::sqrt(3.0) / 12.0 * h * h * w1.cross(w2);
  return R_WV * RotationFromVector(omega);
}

}  // namespace

Drive SimulateKinematicDrive(const DriveConfig& config) {
  Validate(config);
  const Profile profile{config};
  const double h = config.sample_period_s;
  const auto n_intervals = static_cast<long long>(std::floor(config.duration_s / h + 1e-9));

  Drive drive;
  drive.sample_period_s = h;
  {
    const KinematicConfig& k = config.kinematic;
    char text[256];
    std::snprintf(text, sizeof text,
                  "kinematic (exact NHC): %g +- %g m/s, yaw/pitch/roll rate %g/%g/%g rad/s "
                  "(periods %g/%g/%g s), %g s",
                  config.manoeuvre.speed_mps, k.speed_amplitude_mps, k.yaw_rate_amplitude_radps,
                  k.pitch_rate_amplitude_radps, k.roll_rate_amplitude_radps, k.yaw_rate_period_s,
                  k.pitch_rate_period_s, k.roll_rate_period_s, config.duration_s);
    drive.description = text;
  }
  drive.states.resize(static_cast<std::size_t>(n_intervals) + 1);

  Eigen::Matrix3d R_WV = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WVo_W = Eigen::Vector3d::Zero();
  for (long long i = 0; i <= n_intervals; ++i) {
    const double t = static_cast<double>(i) * h;
    VehicleState& state = drive.states[static_cast<std::size_t>(i)];
    state.t = t;
    state.R_WV = R_WV;
    state.p_WVo_W = p_WVo_W;
    state.v_V = profile.v_V(t);
    state.w_V = profile.w_V(t);
    if (i == n_intervals) break;
    // Two half-steps give R_WV at the midpoint for Simpson's rule on dp_WVo_W/dt = R_WV v_V.
    const Eigen::Matrix3d R_mid = MagnusStep(profile, R_WV, t, 0.5 * h);
    const Eigen::Matrix3d R_end = MagnusStep(profile, R_mid, t + 0.5 * h, 0.5 * h);
    p_WVo_W += h / 6.0 *
               (R_WV * profile.v_V(t) + 4.0 * R_mid * profile.v_V(t + 0.5 * h) +
                R_end * profile.v_V(t + h));
    // Re-orthonormalise against round-off accumulated over many steps (each step is a rotation).
    const Eigen::Quaterniond q(R_end);
    R_WV = q.normalized().toRotationMatrix();
  }
  return drive;
}

}  // namespace vfe::sim
