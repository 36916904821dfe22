#include "estimator/nhc_measurement.h"

#include "estimator/rotation.h"

namespace vfe {

Eigen::Vector2d NhcResidual(const Eigen::Vector3d& e, const Eigen::Matrix3d& Rbar_VB,
                            const Eigen::Vector3d& l_B, const VehicleTerms& k,
                            const ModelConstants& model, const NhcSample& sample) {
  const Eigen::Matrix3d R_VB = Euler312(e) * Rbar_VB;
  const Eigen::Vector3d v_V = R_VB * (sample.v_B + sample.w_B.cross(l_B));
  const double s = sample.v_B.norm();
  const double u_z_V = R_VB.row(2).dot(sample.u_B);
  const double w_yz_V = (R_VB.row(1) - model.pitch_rate_yaw_share * R_VB.row(2)).dot(sample.w_B);
  return Eigen::Vector2d(v_V.y() + k[0] * u_z_V,
                         v_V.z() - k[1] * (s * sample.a_x + model.drive_resistance_mps2 * v_V.x()) -
                             k[2] * (w_yz_V - model.pitch_rate_roll_share * sample.s_w_z2) -
                             k[3] * sample.s_a_y2 - k[4] * sample.s_w_z2 - k[5] * sample.a_y_w_x);
}

NhcJacobians NhcJacobiansAt(const Eigen::Matrix3d& Rbar_VB, const Eigen::Vector3d& lbar_B,
                            const VehicleTerms& k, const ModelConstants& model,
                            const NhcSample& sample) {
  const Eigen::Vector3d a = Rbar_VB * (sample.v_B + sample.w_B.cross(lbar_B));
  const double s = sample.v_B.norm();
  const Eigen::Vector3d b = Rbar_VB * sample.u_B;
  const Eigen::Vector3d c = Rbar_VB * sample.w_B;
  const double Ka = k[1] * model.drive_resistance_mps2, beta = model.pitch_rate_yaw_share;
  NhcJacobians J;
  // -K_z a_r (euler312(e) a)_x: d/de = -K_z a_r [0, -a3, a2] (the first row of the seed's H1').
  J.H1 << a[2] - k[0] * b[1], k[0] * b[0], -a[0], -a[1] - k[2] * (c[2] + beta * c[1]),
      a[0] + Ka * a[2] + k[2] * beta * c[0], k[2] * c[0] - Ka * a[1];
  const Eigen::Matrix3d RW = Rbar_VB * Skew(sample.w_B);
  J.H2 = RW.bottomRows<2>();
  J.H2.row(1) -= Ka * RW.row(0);
  J.H3 << b[2], 0.0, 0.0, 0.0, 0.0, 0.0,  // K_y u_z(V)
      0.0, -s * sample.a_x - model.drive_resistance_mps2 * a[0],
      -(c[1] - beta * c[2] - model.pitch_rate_roll_share * sample.s_w_z2), -sample.s_a_y2,
      -sample.s_w_z2, -sample.a_y_w_x;
  return J;
}

}  // namespace vfe
