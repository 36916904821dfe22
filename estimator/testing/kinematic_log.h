// Test support: IMU logs from an analytic drive on which the NHC hold exactly at Vo (v_V = (speed,
// 0, 0)), with sinusoidal yaw, pitch and roll rates, mapped into B by rigid-body kinematics
// (CONVENTIONS): w_B = R_VB^T w_V, v_B = R_VB^T v_V - w_B x l_B. Optionally the vehicle-dynamics
// violations of docs/vehicle_terms_derivation.txt are added at Vo: v_V.y = -K_y v L[a_y] + h w_x
// with a_y = v w_z (L the tyres' relaxation lag, none by default), v_V.z = K_z v a_x + x_pc w_y +
// K_c v a_y^2 + K_d v w_z^2 + K_r (a_y + g c) w_x with a_x = dv/dt (exact, or averaged over a
// window), and the body's roll in turns phi = gamma a_y adds phi w_z to the gyro's pitch rate (not
// to the pitching x_pc acts on). Independent of sim/ so that estimator tests depend on Eigen only.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "estimator/imu_sample.h"
#include "estimator/nhc_estimator.h"
#include "estimator/sample_moments.h"

namespace vfe::testing {

struct KinematicDrive {
  double duration_s = 60.0;
  double rate_hz = 100.0;
  double speed_mps = 10.0;
  double speed_amplitude_mps = 2.0, speed_period_s = 17.0;
  double yaw_rate_amplitude_radps = 0.3, yaw_rate_period_s = 20.0, yaw_rate_offset_radps = 0.0;
  double pitch_rate_amplitude_radps = 0.02, pitch_rate_period_s = 3.0;
  double roll_rate_amplitude_radps = 0.05, roll_rate_period_s = 2.0;
  double K_y = 0.0;  // s^2/m, rear-tyre slip: v_y(Vo) = -K_y v L[a_y]
  double K_z = 0.0;  // s^2/m, squat/dive: v_z(Vo) = K_z v (a_x + a_r)
  // m/s^2, a_r = this + aero_drag_per_m v^2: the drive resistance the squat also responds to (the
  // estimator's prior means)
  double drive_resistance_mps2 = VehicleDynamicsOptions().drive_resistance_prior_mean_mps2;
  double aero_drag_per_m = VehicleDynamicsOptions().aero_drag_prior_mean_per_m;  // 1/m
  // s: a_x of the squat/dive term is (v(t + h) - v(t - h)) / 2h, the body responding to the
  // acceleration averaged over +-h (0: dv/dt)
  double accel_half_window_s = 0.0;
  // m: a_y lags by this distance travelled, d(L)/dx = (a_y - L) / relaxation (0: no lag)
  double relaxation_length_m = 0.0;
  // the tyres' saturation kappa: the lagged a_y is that of a_y (1 + kappa (a_y / g)^2) (0: linear)
  double tyre_saturation = 0.0;
  // s^2/m, the rear load transfer eps: that of a_y q^-p (1 + kappa (a_y / (g q))^2), q = 1 + eps
  // a_x with the squat term's a_x (the estimator's law, sample_moments.cc; 0: none)
  double rear_load_transfer_s2pm = 0.0;
  // m, pitch centre ahead of Vo: v_z(Vo) += x_pc w_y
  double pitch_centre_x_m = 0.0;
  // m, roll centre above Vo: v_y(Vo) += h w_x
  double roll_centre_height_m = 0.0;
  // s^4/m^2, cornering rise: v_z(Vo) += K_c v a_y^2
  double K_c = 0.0;
  // m, cornering dive: v_z(Vo) += K_d v w_z^2
  double K_d = 0.0;
  // s^2, roll-axis shift: v_z(Vo) += K_r (a_y + g c) w_x (c the road's cross slope below)
  double K_r = 0.0;
  // rad per m/s^2, the body's roll gradient: w_y(V) += gamma a_y w_z
  double roll_gradient_radpmps2 = 0.0;
  // the road's cross slope in the car's frame (rise over run towards V's +y): the rear tyres hold
  // the car against g c as against a lateral acceleration, v_y(Vo) += -K_y v g c (and the roll
  // axis shifts by K_r g c)
  // (VehicleDynamicsOptions::road_crossfall_sigma)
  double road_crossfall = 0.0;
};

struct KinematicNoise {
  double velocity_sigma_mps = 0.0;  // white, per axis of v_B
  double gyro_sigma_radps = 0.0;    // white, per axis of w_B
  double nhc_sigma_mps = 0.0;       // white NHC violation on v_V y and z
  // An oscillating NHC violation on v_V y and z, independent on each: the response of a body mode
  // of this frequency and damping ratio to white forcing (a road's bumps exciting the body's roll
  // and pitch), an AR(2) process of this standard deviation.
  double nhc_oscillation_sigma_mps = 0.0;
  double nhc_oscillation_hz = 1.5;
  double nhc_oscillation_damping = 0.3;
};

inline ImuLog MakeKinematicLog(const KinematicDrive& d, const Eigen::Matrix3d& R_VB,
                               const Eigen::Vector3d& l_B, const KinematicNoise& noise = {},
                               unsigned long long seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int n = static_cast<int>(std::lround(d.duration_s * d.rate_hz));
  const double two_pi = 2.0 * M_PI;
  ImuLog log(n);
  double a_y_lagged = 0.0;
  // x_i = phi1 x_(i-1) + phi2 x_(i-2) + e_i with poles r exp(+-i w dt), r = exp(-zeta w dt); e's
  // sigma from the process's stationary variance sigma_e^2 (1 - phi2) / ((1 + phi2) ((1 - phi2)^2 -
  // phi1^2)).
  const double w_osc = two_pi * noise.nhc_oscillation_hz / d.rate_hz;
  const double r = std::exp(-noise.nhc_oscillation_damping * w_osc);
  const double phi1 = 2.0 * r * std::cos(w_osc), phi2 = -r * r;
  const double e_sigma =
      noise.nhc_oscillation_sigma_mps *
      std::sqrt((1.0 + phi2) * ((1.0 - phi2) * (1.0 - phi2) - phi1 * phi1) / (1.0 - phi2));
  Eigen::Vector2d osc = Eigen::Vector2d::Zero(), osc_last = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const double t = i / d.rate_hz;
    const double speed =
        d.speed_mps + d.speed_amplitude_mps * std::sin(two_pi * t / d.speed_period_s);
    // d/dt of the speed, times sin(w h) / (w h) for the average over +-h
    const double w_speed = two_pi / d.speed_period_s;
    const double window = d.accel_half_window_s > 0.0 ? std::sin(w_speed * d.accel_half_window_s) /
                                                            (w_speed * d.accel_half_window_s)
                                                      : 1.0;
    const double a_x = window * d.speed_amplitude_mps * w_speed * std::cos(w_speed * t);
    Eigen::Vector3d v_V(speed, 0.0, 0.0);
    const Eigen::Vector3d w_V(
        d.roll_rate_amplitude_radps * std::sin(two_pi * t / d.roll_rate_period_s),
        d.pitch_rate_amplitude_radps * std::sin(two_pi * t / d.pitch_rate_period_s),
        d.yaw_rate_offset_radps +
            d.yaw_rate_amplitude_radps * std::sin(two_pi * t / d.yaw_rate_period_s));
    const double a_y = speed * w_V.z();
    const double gain = i == 0 || d.relaxation_length_m == 0.0
                            ? 1.0
                            : -std::expm1(-speed / d.rate_hz / d.relaxation_length_m);
    const double a_y_slip =
        SlipLateralAccel(a_y, a_x, d.tyre_saturation, d.rear_load_transfer_s2pm);
    a_y_lagged += gain * (a_y_slip - a_y_lagged);
    v_V.y() += -d.K_y * speed * (a_y_lagged + kGravityMps2 * d.road_crossfall) +
               d.roll_centre_height_m * w_V.x() + noise.nhc_sigma_mps * gauss(rng);
    const double a_r = d.drive_resistance_mps2 + d.aero_drag_per_m * speed * speed;
    v_V.z() += d.K_z * speed * (a_x + a_r) + d.pitch_centre_x_m * w_V.y() +
               d.K_c * speed * a_y * a_y + d.K_d * speed * w_V.z() * w_V.z() +
               d.K_r * (a_y + kGravityMps2 * d.road_crossfall) * w_V.x();
    v_V.z() += noise.nhc_sigma_mps * gauss(rng);
    if (noise.nhc_oscillation_sigma_mps > 0.0) {
      const Eigen::Vector2d next =
          phi1 * osc + phi2 * osc_last + e_sigma * Eigen::Vector2d(gauss(rng), gauss(rng));
      osc_last = osc;
      osc = next;
      v_V.tail<2>() += osc;
    }
    ImuSample& s = log[i];
    s.t = t;
    // the body's angular velocity: its suspension pitching w_V plus the rolled body's yaw share
    const Eigen::Vector3d w_body =
        w_V + Eigen::Vector3d(0.0, d.roll_gradient_radpmps2 * a_y * w_V.z(), 0.0);
    s.w_B = R_VB.transpose() * w_body;
    s.v_B = R_VB.transpose() * v_V - s.w_B.cross(l_B);
    for (int k = 0; k < 3; ++k) {
      s.v_B[k] += noise.velocity_sigma_mps * gauss(rng);
      s.w_B[k] += noise.gyro_sigma_radps * gauss(rng);
    }
  }
  return log;
}

}  // namespace vfe::testing
