// The stacked Gauss-Newton normal equations of the seed, built from the data's second moment.
//
// With z = (v_B, w_B) and a = Rbar_VB (v_B + w_B x lbar_B) = T z, T = Rbar_VB [I, -[lbar_B x]], the
// residual r = rows y,z of a = Tyz z, and the seed's Jacobian J = [H1, H2] = sum_m z_m M_m is
// linear in z as well (H1 = [[a3, 0, -a1], [-a2, a1, 0]], H2 = rows 2-3 of Rbar_VB [w_B x]). For a
// weight W common to all samples:
//   sum J^T W J = sum_mn S_mn M_m^T W M_n,  sum J^T W r = sum_mn S_mn M_m^T W Tyz_n,  sum r^T W r =
//   tr(W Tyz S Tyz^T),
// with S = sum z z^T: one pass over the data builds S, every iteration after it costs O(1).
#pragma once

#include <Eigen/Core>

namespace vfe {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();  // sum J^T W J over (e, l_B)
  Vector6d g = Vector6d::Zero();  // sum J^T W r
  double cost = 0.0;              // 0.5 sum r^T W r
};

// Tyz: the residual map r = Tyz z.
Eigen::Matrix<double, 2, 6> ResidualMap(const Eigen::Matrix3d& Rbar_VB,
                                        const Eigen::Vector3d& lbar_B);

// Normal equations from S = sum z z^T. expected_roll: H1's roll column from a2 = a3 = 0, i.e. zero,
// which is its expected value where the NHC hold (CONVENTIONS fact 1); the data then carry no roll
// information or gradient.
NormalEquations BuildNormalEquations(const Matrix6d& S, const Eigen::Matrix3d& Rbar_VB,
                                     const Eigen::Vector3d& lbar_B, const Eigen::Matrix2d& W,
                                     bool expected_roll);

// Covariance of a residual pair (CONVENTIONS "Weights"): rows/cols y,z of
// Rbar_VB (S_v + [l_B x] S_w [l_B x]^T) Rbar_VB^T + sigma_nhc^2 I, with S_v = sigma_v^2 I, S_w =
// sigma_w^2 I.
Eigen::Matrix2d ResidualCovariance(double velocity_sigma_mps, double gyro_sigma_radps,
                                   double nhc_sigma_mps, const Eigen::Matrix3d& Rbar_VB,
                                   const Eigen::Vector3d& lbar_B);

}  // namespace vfe
