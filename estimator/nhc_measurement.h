// The seed's measurement model for one sample, and its analytic Jacobians.
#pragma once

#include <Eigen/Core>

namespace vfe {

// Returns rows y, z of euler312(e) * Rbar_VB * (v_B + w_B x l_B): the NHC residual (seed, "Meas.
// model").
Eigen::Vector2d NhcResidual(const Eigen::Vector3d& e, const Eigen::Matrix3d& Rbar_VB,
                            const Eigen::Vector3d& l_B, const Eigen::Vector3d& v_B,
                            const Eigen::Vector3d& w_B);

// The seed's Jacobians at e = 0, l_B = lbar_B, with a = Rbar_VB (v_B + w_B x lbar_B):
// H1 = d(residual)/de = [[a3, 0, -a1], [-a2, a1, 0]], H2 = d(residual)/dl_B = rows 2-3 of Rbar_VB
// [w_B x].
struct NhcJacobians {
  Eigen::Matrix<double, 2, 3> H1;
  Eigen::Matrix<double, 2, 3> H2;
};
NhcJacobians NhcJacobiansAt(const Eigen::Matrix3d& Rbar_VB, const Eigen::Vector3d& lbar_B,
                            const Eigen::Vector3d& v_B, const Eigen::Vector3d& w_B);

}  // namespace vfe
