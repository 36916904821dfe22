#include "estimator/nhc_measurement.h"

#include "estimator/rotation.h"

namespace vfe {

Eigen::Vector2d NhcResidual(const Eigen::Vector3d& e, const Eigen::Matrix3d& Rbar_VB,
                            const Eigen::Vector3d& l_B, const Eigen::Vector3d& v_B,
                            const Eigen::Vector3d& w_B) {
  const Eigen::Vector3d v_V = Euler312(e) * Rbar_VB * (v_B + w_B.cross(l_B));
  return v_V.tail<2>();
}

NhcJacobians NhcJacobiansAt(const Eigen::Matrix3d& Rbar_VB, const Eigen::Vector3d& lbar_B,
                            const Eigen::Vector3d& v_B, const Eigen::Vector3d& w_B) {
  const Eigen::Vector3d a = Rbar_VB * (v_B + w_B.cross(lbar_B));
  NhcJacobians J;
  J.H1 << a[2], 0.0, -a[0], -a[1], a[0], 0.0;
  J.H2 = (Rbar_VB * Skew(w_B)).bottomRows<2>();
  return J;
}

}  // namespace vfe
