// The measurement model for one sample, the seed's plus the vehicle-dynamics terms
// (docs/vehicle_terms_derivation.txt), and its analytic Jacobians.
#pragma once

#include <Eigen/Core>

#include "estimator/sample_moments.h"

namespace vfe {

// One sample's inputs: v_B, w_B, the smoothed rate of change a_x of the speed s = |v_B| and the
// slip regressor u_B = s L[s w_B] (L the tyre-relaxation lag of SampleSet::Assign; s^2 w_B without
// lag), and the cornering features s w_z^2 and s a_y^2 = s^3 w_z^2 (w_z the yaw rate about V's z
// axis the features were built with; data, like u_B and a_x).
struct NhcSample {
  Eigen::Vector3d v_B;
  Eigen::Vector3d w_B;
  // m/s^2: the squat's force per unit mass less the rolling resistance, f_x = a_x + c_d s^2
  // (SampleSet::SetAeroDrag; a_x alone without the drag)
  double a_x = 0.0;
  Eigen::Vector3d u_B = Eigen::Vector3d::Zero();
  double s_w_z2 = 0.0;   // m/s^3
  double s_a_y2 = 0.0;   // m^3/s^5
  double a_y_w_x = 0.0;  // m/s^3: a_y w_x(V) at the feature mounting
};

// Returns rows y, z of euler312(e) * Rbar_VB * (v_B + w_B x l_B) = v_V (seed, "Meas. model") plus
// the vehicle-dynamics terms k = (K_y, K_z, x_pc, K_c, K_d, K_r): [K_y u_z(V); -K_z (s a_x + a_r
// v_x(V)) - x_pc (w_y(V) - beta w_z(V) - gamma s w_z^2) - K_c s a_y^2 - K_d s w_z^2 - K_r a_y
// w_x(V)], with u_V = euler312(e) Rbar_VB u_B,
// w_V = euler312(e) Rbar_VB w_B and the model's constants (a_r the drive resistance's a_0, m/s^2;
// beta and gamma the pitch rate's yaw and body-roll shares, ModelConstants). Zero where the car
// slips sideways by v_y(Vo) = -K_y s a_y (a_y = s w_z(V), lagged by the tyres' relaxation), squats
// so that v_z(Vo) = K_z v (a_x + a_r) (the speed of the resistance term taken as v_x(V), linear in
// v_B and w_B), pitches about a point x_pc ahead of Vo (v_z(Vo) = x_pc times the pitch rate
// without the yaw rate's and the body roll's shares), and rises by v_z(Vo) = K_c v a_y^2 in turns
// (the body's roll turning the rear slip into its z axis, and the squat under the cornering drag),
// dives by v_z(Vo) = K_d v w_z^2 (the steered wheels' cornering drag) and moves by v_z(Vo) = K_r
// a_y w_x(V) under roll about an axis that shifts sideways in a turn.
Eigen::Vector2d NhcResidual(const Eigen::Vector3d& e, const Eigen::Matrix3d& Rbar_VB,
                            const Eigen::Vector3d& l_B, const VehicleTerms& k,
                            const ModelConstants& model, const NhcSample& sample);

// The Jacobians at e = 0, l_B = lbar_B, k: with a = Rbar_VB (v_B + w_B x lbar_B), b = Rbar_VB u_B
// and c = Rbar_VB w_B,
//   H1 = d(residual)/de = [[a3 - K_y b2, K_y b1, -a1],
//                          [-a2 - x_pc c3, a1 + K_z a_r a3, x_pc c1 - K_z a_r a2]]
// (the seed's H1 plus the terms'; beta's and gamma's entries in nhc_measurement.cc), H2 =
// d(residual)/dl_B = rows 2-3 of Rbar_VB [w_B x] (the seed's) with row z less K_z a_r (row x of
// Rbar_VB [w_B x]), H3 = d(residual)/dk = [[b3, 0, 0, 0, 0, 0], [0, -s a_x - a_r a1, -(c2 - beta c3
// - gamma s w_z^2), -s a_y^2, -s w_z^2, -a_y w_x(V)]].
struct NhcJacobians {
  Eigen::Matrix<double, 2, 3> H1;
  Eigen::Matrix<double, 2, 3> H2;
  Eigen::Matrix<double, 2, kVehicleTermCount> H3;
};
NhcJacobians NhcJacobiansAt(const Eigen::Matrix3d& Rbar_VB, const Eigen::Vector3d& lbar_B,
                            const VehicleTerms& k, const ModelConstants& model,
                            const NhcSample& sample);

}  // namespace vfe
