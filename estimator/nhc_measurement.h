// The measurement model for one sample, the seed's plus the vehicle-dynamics terms
// (docs/vehicle_terms_derivation.txt), and its analytic Jacobians.
#pragma once

#include <Eigen/Core>

namespace vfe {

// One sample's inputs: v_B, w_B and the smoothed rate of change of the speed s = |v_B|.
struct NhcSample {
  Eigen::Vector3d v_B;
  Eigen::Vector3d w_B;
  double a_x = 0.0;  // m/s^2
};

// Returns rows y, z of euler312(e) * Rbar_VB * (v_B + w_B x l_B) (seed, "Meas. model") plus the
// vehicle-dynamics terms k = (K_y, K_z): [K_y s^2 w_z(V); -K_z s a_x], w_V = euler312(e) Rbar_VB
// w_B. Zero where the car slips sideways by v_y(Vo) = -K_y s a_y (a_y = s w_z(V)) and pitches so
// that v_z(Vo) = K_z s a_x.
Eigen::Vector2d NhcResidual(const Eigen::Vector3d& e, const Eigen::Matrix3d& Rbar_VB,
                            const Eigen::Vector3d& l_B, const Eigen::Vector2d& k,
                            const NhcSample& sample);

// The Jacobians at e = 0, l_B = lbar_B, k: with a = Rbar_VB (v_B + w_B x lbar_B) and b = Rbar_VB
// s^2 w_B, H1 = d(residual)/de = [[a3 - K_y b2, K_y b1, -a1], [-a2, a1, 0]] (the seed's H1 plus
// the slip term's), H2 = d(residual)/dl_B = rows 2-3 of Rbar_VB [w_B x] (the seed's), H3 =
// d(residual)/dk = [[b3, 0], [0, -s a_x]].
struct NhcJacobians {
  Eigen::Matrix<double, 2, 3> H1;
  Eigen::Matrix<double, 2, 3> H2;
  Eigen::Matrix<double, 2, 2> H3;
};
NhcJacobians NhcJacobiansAt(const Eigen::Matrix3d& Rbar_VB, const Eigen::Vector3d& lbar_B,
                            const Eigen::Vector2d& k, const NhcSample& sample);

}  // namespace vfe
