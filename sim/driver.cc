#include "sim/driver.h"

#include <algorithm>
#include <cmath>

namespace vfe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

std::array<double, 2> AckermannSteer(double bicycle_steer_rad, double wheelbase_m, double track_m) {
  const double tan_d = std::tan(bicycle_steer_rad);
  const double half = 0.5 * track_m * tan_d;  // (t/2) tan(delta): with L/R = tan(delta)
  return {std::atan(wheelbase_m * tan_d / (wheelbase_m - half)),
          std::atan(wheelbase_m * tan_d / (wheelbase_m + half))};
}

Driver::Driver(const VehicleParams& vehicle, const Manoeuvre& manoeuvre, DriverGains gains)
    : vehicle_(vehicle), manoeuvre_(&manoeuvre), gains_(gains) {
  steer_ = InitialSteer();
}

double Driver::InitialSteer() const {
  return std::clamp(std::atan(vehicle_.wheelbase_m * manoeuvre_->path.points().front().curvature),
                    -vehicle_.max_steer_rad, vehicle_.max_steer_rad);
}

DriverCommand Driver::Update(const DriverInput& in, double dt) {
  DriverCommand cmd;
  const double v = std::max(in.speed_mps, 0.5);

  // Steering.
  const PathProjection proj = manoeuvre_->path.Project(in.x, in.y, path_index_);
  path_index_ = proj.index;
  lateral_error_m_ = proj.lateral_error_m;
  const double heading_error = std::remainder(in.heading - proj.heading, 2.0 * kPi);
  const double lp = std::max(gains_.tracking_distance_min_m, v * gains_.tracking_time_s);
  const double kappa_ff =
      manoeuvre_->path.At(proj.s + v * gains_.preview_time_s, proj.index).curvature;
  const double kappa_cmd = kappa_ff - 2.0 * gains_.tracking_damping * heading_error / lp -
                           proj.lateral_error_m / (lp * lp) - curvature_integral_;
  const double steer_target = std::clamp(std::atan(vehicle_.wheelbase_m * kappa_cmd),
                                         -vehicle_.max_steer_rad, vehicle_.max_steer_rad);
  const double max_change = vehicle_.max_steer_rate_radps * dt;
  steer_ += std::clamp(steer_target - steer_, -max_change, max_change);
  const bool steer_saturated = std::abs(steer_target) >= vehicle_.max_steer_rad;
  if (!steer_saturated) {
    curvature_integral_ += gains_.tracking_ki * v * proj.lateral_error_m / (lp * lp * lp) * dt;
    curvature_integral_ = std::clamp(curvature_integral_, -gains_.curvature_integral_limit_per_m,
                                     gains_.curvature_integral_limit_per_m);
  }
  const std::array<double, 2> wheels =
      AckermannSteer(steer_, vehicle_.wheelbase_m, vehicle_.track_m);
  cmd.bicycle_steer_rad = steer_;
  cmd.steer_left_rad = wheels[0];
  cmd.steer_right_rad = wheels[1];

  // Speed.
  const double v_ref = manoeuvre_->speed.SpeedAt(in.t);
  const double error = v_ref - in.speed_mps;
  const double a_cmd =
      manoeuvre_->speed.AccelerationAt(in.t) + gains_.speed_kp_per_s * error + speed_integral_;
  const double torque = vehicle_.mass_kg * vehicle_.wheel_radius_m * a_cmd;
  const double drive = std::min(torque, vehicle_.max_drive_torque_nm);
  const double brake = std::min(-torque, vehicle_.max_brake_torque_nm);
  const bool saturated_up = torque > vehicle_.max_drive_torque_nm && error > 0.0;
  const bool saturated_down = -torque > vehicle_.max_brake_torque_nm && error < 0.0;
  if (!saturated_up && !saturated_down) {
    speed_integral_ =
        std::clamp(speed_integral_ + gains_.speed_ki_per_s2 * error * dt,
                   -gains_.speed_integral_limit_mps2, gains_.speed_integral_limit_mps2);
  }
  if (v_ref <= 0.0 && std::abs(in.speed_mps) < gains_.standstill_speed_mps) {
    // Stopped at a zero target: hold the car on the brakes (a quarter of their torque per wheel,
    // dry friction, sim/wheel_brakes.h) and let go of the speed integral.
    speed_integral_ = 0.0;
    for (int w = 0; w < kNumWheels; ++w) {
      cmd.brake_capacity_nm[w] = 0.25 * vehicle_.max_brake_torque_nm;
      cmd.wheel_torque_nm[w] = 0.0;
    }
    return cmd;
  }
  if (torque >= 0.0) {
    const double front = 0.5 * vehicle_.drive_front_fraction * drive;
    const double rear = 0.5 * (1.0 - vehicle_.drive_front_fraction) * drive;
    cmd.wheel_torque_nm = {front, front, rear, rear};
  } else {
    const double share[kNumWheels] = {
        0.5 * vehicle_.brake_front_fraction, 0.5 * vehicle_.brake_front_fraction,
        0.5 * (1.0 - vehicle_.brake_front_fraction), 0.5 * (1.0 - vehicle_.brake_front_fraction)};
    for (int w = 0; w < kNumWheels; ++w) {
      // Brakes oppose the wheel's spin; the torque fades in linearly over brake_fade_radps so a
      // stopped wheel holds.
      const double fade = std::clamp(in.wheel_spin_radps[w] / gains_.brake_fade_radps, -1.0, 1.0);
      cmd.wheel_torque_nm[w] = -share[w] * brake * fade;
      cmd.brake_capacity_nm[w] = share[w] * std::max(brake, 0.0);
    }
  }
  return cmd;
}

}  // namespace vfe::sim
