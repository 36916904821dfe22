#include "estimator/nhc_normal_equations.h"

#include <array>

#include "estimator/rotation.h"

namespace vfe {

Eigen::Matrix<double, 2, 6> ResidualMap(const Eigen::Matrix3d& Rbar_VB,
                                        const Eigen::Vector3d& lbar_B) {
  Eigen::Matrix<double, 3, 6> T;
  T << Rbar_VB, -Rbar_VB * Skew(lbar_B);
  return T.bottomRows<2>();
}

NormalEquations BuildNormalEquations(const Matrix6d& S, const Eigen::Matrix3d& Rbar_VB,
                                     const Eigen::Vector3d& lbar_B, const Eigen::Matrix2d& W,
                                     bool expected_roll) {
  Eigen::Matrix<double, 3, 6> T;
  T << Rbar_VB, -Rbar_VB * Skew(lbar_B);
  // H1 = sum_k a_k B_k with B_1 (a1) = [[0,0,-1],[0,1,0]], B_2 (a2) = [[0,0,0],[-1,0,0]], B_3 (a3)
  // = [[1,0,0],[0,0,0]].
  std::array<Eigen::Matrix<double, 2, 6>, 6> M;
  for (int m = 0; m < 6; ++m) {
    M[m].setZero();
    M[m](0, 2) = -T(0, m);
    M[m](1, 1) = T(0, m);
    if (!expected_roll) {
      M[m](1, 0) = -T(1, m);
      M[m](0, 0) = T(2, m);
    }
    if (m >= 3)
      M[m].rightCols<3>() = (Rbar_VB * Skew(Eigen::Vector3d::Unit(m - 3))).bottomRows<2>();
  }
  const Eigen::Matrix<double, 2, 6> Tyz = T.bottomRows<2>();
  NormalEquations ne;
  for (int m = 0; m < 6; ++m) {
    Eigen::Matrix<double, 2, 6> Q = Eigen::Matrix<double, 2, 6>::Zero();  // sum_n S_mn M_n
    Eigen::Vector2d q = Eigen::Vector2d::Zero();                          // sum_n S_mn Tyz_n
    for (int n = 0; n < 6; ++n) {
      Q += S(m, n) * M[n];
      q += S(m, n) * Tyz.col(n);
    }
    ne.H += M[m].transpose() * W * Q;
    ne.g += M[m].transpose() * W * q;
  }
  ne.cost = 0.5 * (W * Tyz * S * Tyz.transpose()).trace();
  return ne;
}

Eigen::Matrix2d ResidualCovariance(double velocity_sigma_mps, double gyro_sigma_radps,
                                   double nhc_sigma_mps, const Eigen::Matrix3d& Rbar_VB,
                                   const Eigen::Vector3d& lbar_B) {
  const Eigen::Matrix3d L = Skew(lbar_B);
  const Eigen::Matrix3d C_B =
      velocity_sigma_mps * velocity_sigma_mps * Eigen::Matrix3d::Identity() +
      gyro_sigma_radps * gyro_sigma_radps * L * L.transpose();
  const Eigen::Matrix3d C_V = Rbar_VB * C_B * Rbar_VB.transpose();
  return C_V.bottomRightCorner<2, 2>() +
         nhc_sigma_mps * nhc_sigma_mps * Eigen::Matrix2d::Identity();
}

}  // namespace vfe
