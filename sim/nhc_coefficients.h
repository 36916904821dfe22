// The systematic NHC violations of a drive, as coefficients (CONVENTIONS.md fact 6, issue 10), by
// least squares over the moving samples of a log of the reference point's motion in vehicle axes
// (v = v_V, w = w_V; for a real log, the sensor's own v_B, w_B of a roughly aligned INS):
//   lateral   v_y = -K v_x a_y + h_roll w_x [+ c0 + c1 v_x + c2 w_z],      a_y = v_x w_z,
//   vertical  v_z = K_z v_x a_x             [+ d0 + d1 v_x + d2 w_y],      a_x = dv_x/dt.
// K (s^2/m) is the rear-axle slip coefficient m_rear / C_alpha,rear; h_roll (m) the sideways motion
// of the point per roll rate (a roll centre h above it gives h_roll = h); K_z (s^2/m) minus the
// pitch gradient (dive and squat). The bracketed mounting terms (a constant, a yaw / pitch
// misalignment and a lever arm along x) are fitted alongside for a real log, where the sensor is
// not exactly at Vo nor aligned with V; leave them out for a log of the true V at Vo (they are
// collinear with the coefficients on constant-speed drives). a_x is the slope of a local
// straight-line fit to v_x over
// +-accel_window_s. Eigen only.
#pragma once

#include <cstddef>

#include "estimator/imu_sample.h"

namespace vfe::sim {

struct NhcCoefficientOptions {
  double min_speed_mps = 3.0;   // samples below this speed carry no slip information
  double accel_window_s = 0.5;  // half-width of the a_x slope fit
  bool mounting_terms = true;   // fit the bracketed terms alongside
};

struct NhcCoefficients {
  double k_lateral_s2pm = 0.0, k_lateral_sigma = 0.0;
  double roll_lever_m = 0.0, roll_lever_sigma = 0.0;  // h_roll
  double k_vertical_s2pm = 0.0, k_vertical_sigma = 0.0;
  std::size_t samples = 0;  // moving samples used
  // Standard errors are those of independent residuals; real NHC residuals are correlated over
  // seconds, so they are lower bounds.
};

// Throws std::invalid_argument if fewer than 20 moving samples remain or the regressors are
// degenerate (a drive without turns or without speed changes).
NhcCoefficients FitNhcCoefficients(const ImuLog& log, const NhcCoefficientOptions& options = {});

}  // namespace vfe::sim
