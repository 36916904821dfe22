#include "sim/kinematic_drive.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "estimator/rotation.h"
#include "estimator/sample_moments.h"
#include "sim/drive_config.h"
#include "sim/drive_plan.h"

namespace vfe::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// v_y(Vo) of the rear-tyre slip at speed v, yaw rate w_z and acceleration a_x: -K_y v a_y q^-p
// (1 + kappa (a_y / (g q))^2), a_y = v w_z, q = 1 + eps a_x the rear axle's load fraction
// (KinematicConfig; the estimator's law, SlipLateralAccel).
double SlipVelocity(const KinematicConfig& k, double v, double w_z, double a_x) {
  return -k.K_y * v * SlipLateralAccel(v * w_z, a_x, k.tyre_saturation, k.rear_load_transfer_s2pm);
}

void Require(bool ok, const std::string& field, const std::string& what, double value) {
  if (!ok) {
    char text[64];
    std::snprintf(text, sizeof text, "%.9g", value);
    throw DriveConfigError("kinematic drive: " + field + " = " + text + ": " + what);
  }
}

// `duration_s`: config.duration_s, or the plan's.
void Validate(const DriveConfig& config, double duration_s) {
  const KinematicConfig& k = config.kinematic;
  Require(std::isfinite(duration_s) && duration_s > 0.0, "duration_s", "must be > 0", duration_s);
  Require(std::isfinite(config.sample_period_s) && config.sample_period_s > 0.0 &&
              config.sample_period_s <= duration_s,
          "sample_period_s", "must be > 0 and <= duration_s", config.sample_period_s);
  Require(std::isfinite(duration_s / config.sample_period_s) &&
              duration_s / config.sample_period_s <= 1e9,
          "duration_s / sample_period_s", "is too many samples (> 1e9)",
          duration_s / config.sample_period_s);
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
  if (!config.segments.empty()) return;  // the plan gives the speed (checked by BuildDrivePlan)
  Require(std::isfinite(config.manoeuvre.speed_mps) && config.manoeuvre.speed_mps > 0.0,
          "manoeuvre.speed_mps", "must be > 0", config.manoeuvre.speed_mps);
  Require(config.manoeuvre.speed_mps >= k.speed_amplitude_mps, "manoeuvre.speed_mps",
          "must be >= kinematic.speed_amplitude_mps (the vehicle never reverses)",
          config.manoeuvre.speed_mps);
}

// The prescribed motion of a drive without segments, analytic in t.
struct SinusoidProfile {
  const DriveConfig& config;

  // Smooth everywhere: no times where the motion's rates jump.
  std::vector<double> Breaks(double, double) const { return {}; }

  double Speed(double t) const {
    const KinematicConfig& k = config.kinematic;
    return config.manoeuvre.speed_mps +
           k.speed_amplitude_mps * std::sin(kTwoPi * t / k.speed_period_s);
  }
  double Accel(double t) const {
    const KinematicConfig& k = config.kinematic;
    return k.speed_amplitude_mps * kTwoPi / k.speed_period_s *
           std::cos(kTwoPi * t / k.speed_period_s);
  }
  // v_WVo_V: the NHC hold exactly, up to the vehicle-dynamics terms K_y, K_z (zero by default).
  Eigen::Vector3d v_V(double t) const {
    const double v = Speed(t);
    return Eigen::Vector3d(
        v, SlipVelocity(config.kinematic, v, w_V(t).z(), Accel(t)),
        config.kinematic.K_z * v * (Accel(t) + config.kinematic.drive_resistance_mps2));
  }
  // w_WV_V = (roll rate, pitch rate, yaw rate).
  Eigen::Vector3d w_V(double t) const {
    const KinematicConfig& k = config.kinematic;
    return Eigen::Vector3d(
        k.roll_rate_amplitude_radps * std::sin(kTwoPi * t / k.roll_rate_period_s),
        k.pitch_rate_amplitude_radps * std::sin(kTwoPi * t / k.pitch_rate_period_s),
        k.yaw_rate_amplitude_radps * std::sin(kTwoPi * t / k.yaw_rate_period_s));
  }
};

// The motion along a drive plan: speed and yaw rate (speed x path curvature) from the plan, roll
// and pitch rates the sinusoids of KinematicConfig.
struct PlanProfile {
  const DriveConfig& config;
  const DrivePlan& plan;

  // The path's heading change per arc length on the step holding arc length s: its curvature
  // there, the same on every step of an arc, so that the motion's heading is the path's at its
  // points.
  double Curvature(double s) const {
    const std::vector<PathPoint>& points = plan.path.points();
    auto it = std::upper_bound(points.begin(), points.end(), s,
                               [](double value, const PathPoint& p) { return value < p.s; });
    if (it == points.begin()) ++it;
    if (it == points.end()) --it;
    const PathPoint &a = *(it - 1), &b = *it;
    return (b.heading - a.heading) / (b.s - a.s);
  }
  double YawRate(double t) const { return plan.SpeedAt(t) * Curvature(plan.ArcAt(t)); }

  // The times in (t0, t1) where the rates jump or kink: where the plan reaches a path point (the
  // heading slope changes there) and the speed knots. An integration step split there integrates
  // smooth rates only.
  std::vector<double> Breaks(double t0, double t1) const {
    std::vector<double> breaks;
    for (const SpeedKnot& knot : plan.speed) {
      if (knot.t > t0 && knot.t < t1) breaks.push_back(knot.t);
    }
    const double a0 = plan.ArcAt(t0), a1 = plan.ArcAt(t1);
    const std::vector<PathPoint>& points = plan.path.points();
    auto it = std::upper_bound(points.begin(), points.end(), a0,
                               [](double value, const PathPoint& p) { return value < p.s; });
    for (; it != points.end() && it->s < a1; ++it) {
      // The arc length is non-decreasing in t: bisect for the time it reaches the point.
      double lo = t0, hi = t1;
      for (int k = 0; k < 60 && hi - lo > 1e-14; ++k) {
        const double mid = 0.5 * (lo + hi);
        (plan.ArcAt(mid) < it->s ? lo : hi) = mid;
      }
      if (hi > t0 && hi < t1) breaks.push_back(hi);
    }
    std::sort(breaks.begin(), breaks.end());
    return breaks;
  }
  Eigen::Vector3d v_V(double t) const {
    const double v = plan.SpeedAt(t);
    return Eigen::Vector3d(v, SlipVelocity(config.kinematic, v, YawRate(t), plan.AccelerationAt(t)),
                           config.kinematic.K_z * v *
                               (plan.AccelerationAt(t) + config.kinematic.drive_resistance_mps2));
  }
  Eigen::Vector3d w_V(double t) const {
    const KinematicConfig& k = config.kinematic;
    return Eigen::Vector3d(
        k.roll_rate_amplitude_radps * std::sin(kTwoPi * t / k.roll_rate_period_s),
        k.pitch_rate_amplitude_radps * std::sin(kTwoPi * t / k.pitch_rate_period_s), YawRate(t));
  }
};

// R_WV(t + h) from R_WV(t) for dR_WV/dt = R_WV [w_V x]: the fourth-order Magnus step, with w1, w2
// the rates at the two Gauss points t + (1/2 -+ sqrt(3)/6) h,
//   R_WV(t + h) = R_WV(t) exp([Omega x]),  Omega = h/2 (w1 + w2) + sqrt(3)/12 h^2 (w1 x w2).
template <typename Profile>
Eigen::Matrix3d MagnusStep(const Profile& profile, const Eigen::Matrix3d& R_WV, double t,
                           double h) {
  const double offset = std::sqrt(3.0) / 6.0;
  const Eigen::Vector3d w1 = profile.w_V(t + (0.5 - offset) * h);
  const Eigen::Vector3d w2 = profile.w_V(t + (0.5 + offset) * h);
  const Eigen::Vector3d omega = 0.5 * h * (w1 + w2) + std::sqrt(3.0) / 12.0 * h * h * w1.cross(w2);
  return R_WV * RotationFromVector(omega);
}

// Integrates the motion from (R_WV, p_WVo_W) at t = 0 over duration_s.
template <typename Profile>
void Integrate(const Profile& profile, double duration_s, double h, Eigen::Matrix3d R_WV,
               Eigen::Vector3d p_WVo_W, Drive& drive) {
  const auto n_intervals = static_cast<long long>(std::floor(duration_s / h + 1e-9));
  drive.sample_period_s = h;
  drive.states.resize(static_cast<std::size_t>(n_intervals) + 1);
  for (long long i = 0; i <= n_intervals; ++i) {
    const double t = static_cast<double>(i) * h;
    VehicleState& state = drive.states[static_cast<std::size_t>(i)];
    state.t = t;
    state.R_WV = R_WV;
    state.p_WVo_W = p_WVo_W;
    state.v_V = profile.v_V(t);
    state.w_V = profile.w_V(t);
    if (i == n_intervals) break;
    // The sample interval, split where the rates jump (each piece integrates smooth rates).
    const std::vector<double> breaks = profile.Breaks(t, t + h);
    double begin = t;
    for (std::size_t k = 0; k <= breaks.size(); ++k) {
      const double step = breaks.empty() ? h : (k < breaks.size() ? breaks[k] : t + h) - begin;
      // Two half-steps give R_WV at the midpoint for Simpson's rule on dp_WVo_W/dt = R_WV v_V.
      const Eigen::Matrix3d R_mid = MagnusStep(profile, R_WV, begin, 0.5 * step);
      const Eigen::Matrix3d R_end = MagnusStep(profile, R_mid, begin + 0.5 * step, 0.5 * step);
      p_WVo_W += step / 6.0 *
                 (R_WV * profile.v_V(begin) + 4.0 * R_mid * profile.v_V(begin + 0.5 * step) +
                  R_end * profile.v_V(begin + step));
      // Re-orthonormalise against round-off accumulated over many steps (each step is a
      // rotation).
      const Eigen::Quaterniond q(R_end);
      R_WV = q.normalized().toRotationMatrix();
      if (k < breaks.size()) begin = breaks[k];
    }
  }
}

Drive PlanDrive(const DriveConfig& config) {
  const DrivePlan plan = BuildDrivePlan(config.segments);
  Validate(config, plan.duration_s);
  const KinematicConfig& k = config.kinematic;
  Drive drive;
  char text[256];
  std::snprintf(text, sizeof text,
                "kinematic (exact NHC): plan of %zu segments, pitch/roll rate %g/%g rad/s "
                "(periods %g/%g s), %g s",
                plan.segments.size(), k.pitch_rate_amplitude_radps, k.roll_rate_amplitude_radps,
                k.pitch_rate_period_s, k.roll_rate_period_s, plan.duration_s);
  drive.description = text;
  const PathPoint start = plan.path.At(plan.ArcAt(0.0));
  const Eigen::Matrix3d R_WV =
      Eigen::AngleAxisd(start.heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Integrate(PlanProfile{config, plan}, plan.duration_s, config.sample_period_s, R_WV,
            Eigen::Vector3d(start.x, start.y, 0.0), drive);
  return drive;
}

}  // namespace

Drive SimulateKinematicDrive(const DriveConfig& config) {
  if (!config.segments.empty()) return PlanDrive(config);
  Validate(config, config.duration_s);
  Drive drive;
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
  Integrate(SinusoidProfile{config}, config.duration_s, config.sample_period_s,
            Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), drive);
  return drive;
}

}  // namespace vfe::sim
