// Tyre forces from Pacejka's Magic Formula (H. B. Pacejka, "Tire and Vehicle Dynamics", 3rd ed.,
// Elsevier 2012, ch. 4: the MF 5.2 "pure slip" curves and the cosine weighting functions for
// combined slip; ch. 7: the single-point transient model with relaxation lengths). Shifts, camber
// and inflation terms are left out (zero camber, nominal pressure); docs/vehicle_dynamics.md lists
// the equations with their numbers and models/README.md the parameter sources.
//
// Slip definitions in the tyre's road-plane axes (x along the wheel's heading, y to its left, both
// perpendicular to the road normal), with V_x the forward speed of the wheel centre and V_s the
// slip velocity of the tread at the contact point (the contact point's material velocity):
//   longitudinal slip  kappa = -V_sx / |V_x|          (> 0 driving: the tread moves backwards)
//   lateral slip       tan(alpha) = V_sy / |V_x|      (> 0: the tread slides to the left)
// The forces oppose the sliding: F_x has the sign of kappa, F_y the opposite sign of alpha.
#pragma once

namespace vfe::sim {

struct PacejkaTyreParams {
  double nominal_load_n = 4000.0;  // F_z0

  // Lateral, pure slip: K_y = pky1 F_z0 sin(2 atan(F_z / (pky2 F_z0))) (Pacejka 2012, sec. 4.3.2,
  // without camber), mu_y = pdy1 (1 + pdy2 dfz), dfz = (F_z - F_z0) / F_z0 (load sensitivity).
  double pky1 = 15.0;  // cornering stiffness at F_z = pky2 F_z0, in units of F_z0 per rad
  double pky2 = 1.7;
  double pcy1 = 1.3;  // shape factor C_y
  double pdy1 = 1.0;  // peak friction coefficient at F_z0
  double pdy2 = -0.1;
  double pey1 = -0.8;  // curvature factor E_y

  // Longitudinal, pure slip: K_x = pkx1 F_z (the load exponent left out),
  // mu_x = pdx1 (1 + pdx2 dfz).
  double pkx1 = 20.0;
  double pcx1 = 1.65;
  double pdx1 = 1.05;
  double pdx2 = -0.08;
  double pex1 = 0.0;

  // Combined slip (sec. 4.3.2): G_xa = cos(atan(B_xa alpha)), B_xa = rbx1 cos(atan(rbx2
  // kappa)); G_yk = cos(atan(B_yk kappa)), B_yk = rby1 cos(atan(rby2 alpha)).
  double rbx1 = 13.0;
  double rbx2 = 9.7;
  double rby1 = 10.6;
  double rby2 = 7.8;

  // Pneumatic trail at small slip (self-aligning torque M_z = -t F_y), t = t0 cos(atan(bt alpha)).
  double trail0_m = 0.03;
  double trail_b = 10.0;

  // Transient slip (ch. 7): the contact point's deflection u (x), v (y) relative to the rim obeys
  //   du/dt = V_sx - |V_x| u / sigma_x,   dv/dt = V_sy - |V_x| v / sigma_y,
  // and the forces follow from kappa' = -u / sigma_x, tan(alpha') = v / sigma_y. In steady state
  // these are the slips above; at standstill the deflection is a spring (no creep), damped by
  // low_speed_damping_* faded out linearly up to low_speed_blend_mps.
  double relaxation_length_x_m = 0.3;
  double relaxation_length_y_m = 0.5;
  double low_speed_damping_x_nspm = 1500.0;
  double low_speed_damping_y_nspm = 6000.0;
  double low_speed_blend_mps = 2.0;

  // Rolling resistance (Gillespie, Fundamentals of Vehicle Dynamics, 1992, ch. 4): the contact
  // pressure's centre lies ahead of the contact centre, a moment -f_r F_z r about the spin axis,
  // with f_r = f_r0 + f_r1 |V_x| (Gillespie's passenger-car fit f_r = 0.01 (1 + V / 100 mph): f_r0
  // 0.01, f_r1 2.2e-4 s/m), faded in with speed like the trail.
  double rolling_resistance = 0.010;
  double rolling_resistance_per_mps = 2.2e-4;

  // Vertical: a radial spring and damper on the deflection of the unloaded radius against the road.
  double unloaded_radius_m = 0.32;
  double vertical_stiffness_npm = 230000.0;
  double vertical_damping_nspm = 300.0;
};

struct TyreForce {
  double fx_n = 0.0, fy_n = 0.0;  // in the tyre's road-plane axes
  double trail_m = 0.0;           // pneumatic trail: M_z = -trail_m * fy_n about the road normal
};

// Cornering stiffness K_y = dF_y/d(alpha) at alpha = 0 for the vertical load F_z (N/rad).
double CorneringStiffness(const PacejkaTyreParams& p, double fz_n);

// Steady-state Magic Formula forces at slips (kappa, alpha) and vertical load fz_n >= 0 (combined
// slip by the cosine weighting functions). Zero load gives zero force.
TyreForce MagicFormula(const PacejkaTyreParams& p, double kappa, double alpha_rad, double fz_n);

}  // namespace vfe::sim
