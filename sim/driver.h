// The driver: speed by PI control with anti-windup, steering by path tracking, within the vehicle's
// drive, brake and steering limits.
//
// Speed: the commanded longitudinal acceleration is a_cmd = a_ff + kp (v_ref - v) + I, where a_ff
// is the slope of the speed profile and the integral I (grade, drag, tyre losses) stops integrating
// while the torque is saturated in the direction the error pushes (conditional-integration
// anti-windup). The wheel torque is m r a_cmd: positive torque drives the driven wheels, negative
// torque brakes all four (front share `brake_front_fraction`).
//
// Steering: a kinematic-bicycle path tracker on the rear axle (Vo, where the NHC hold). With
// lateral error e (left positive) and heading error h, the kinematic model e'' = v^2 (kappa_cmd -
// kappa_path) is given the error dynamics e'' + 2 zeta (v/Lp) e' + (v/Lp)^2 e = 0 by
//     kappa_cmd = kappa_path(s + v t_preview) - 2 zeta h / Lp - e / Lp^2 - z,   z' = ki v e / Lp^3,
// where the integral z removes the steady-state offset from understeer. The bicycle steer angle
// atan(L kappa_cmd) is rate- and angle-limited and split into left/right road-wheel angles by
// Ackermann geometry.
#pragma once

#include <array>

#include "sim/manoeuvre.h"
#include "sim/vehicle_model_info.h"

namespace vfe::sim {

struct DriverGains {
  double speed_kp_per_s = 1.0;   // acceleration per speed error, 1/s
  double speed_ki_per_s2 = 0.3;  // 1/s^2
  double speed_integral_limit_mps2 = 3.0;
  double preview_time_s = 0.15;          // curvature feed-forward preview (steering lag)
  double tracking_distance_min_m = 6.0;  // Lp = max(min, v * tracking_time_s)
  double tracking_time_s = 0.8;
  double tracking_damping = 0.9;  // zeta
  double tracking_ki = 0.5;       // integral gain (dimensionless)
  double curvature_integral_limit_per_m = 0.03;
  double standstill_speed_mps = 0.3;  // below it, with a zero target speed, the brakes hold
  double brake_fade_radps =
      1.0;  // brake torque ramps in over this wheel speed (no chatter at standstill)
};

struct DriverInput {
  double t = 0.0;           // s, manoeuvre time
  double x = 0.0, y = 0.0;  // Vo in W, m
  double heading = 0.0;     // of V's x-axis in W's x-y plane, rad
  double speed_mps = 0.0;   // v_V.x
  std::array<double, kNumWheels> wheel_spin_radps{};
};

struct DriverCommand {
  // Signed wheel torque: drive (> 0) or brake (< 0, opposing the spin, faded in over
  // brake_fade_radps); brake_capacity_nm is the brake's full torque per wheel (>= 0, 0 when
  // driving), for a dry-friction brake (sim/wheel_brakes.h).
  std::array<double, kNumWheels> wheel_torque_nm{};
  std::array<double, kNumWheels> brake_capacity_nm{};
  double steer_left_rad = 0.0, steer_right_rad = 0.0;
  double bicycle_steer_rad = 0.0;
};

// Road-wheel angles (left, right) for a bicycle steer angle: both wheels' axes through the turn
// centre on the rear axle line, tan(delta_l) = L / (R - t/2), tan(delta_r) = L / (R + t/2), R = L /
// tan(delta).
std::array<double, 2> AckermannSteer(double bicycle_steer_rad, double wheelbase_m, double track_m);

class Driver {
 public:
  Driver(const VehicleParams& vehicle, const Manoeuvre& manoeuvre, DriverGains gains = {});

  // Steer angle that holds the path's curvature at the start (for placing the car before the
  // drive).
  double InitialSteer() const;

  // One control update over the step dt (s).
  DriverCommand Update(const DriverInput& in, double dt);

  double lateral_error_m() const { return lateral_error_m_; }

 private:
  VehicleParams vehicle_;
  const Manoeuvre* manoeuvre_;
  DriverGains gains_;
  std::size_t path_index_ = 0;
  double speed_integral_ = 0.0;
  double curvature_integral_ = 0.0;
  double steer_ = 0.0;
  double lateral_error_m_ = 0.0;
};

}  // namespace vfe::sim
