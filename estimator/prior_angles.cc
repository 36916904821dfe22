#include "estimator/prior_angles.h"

#include <cmath>

#include "estimator/rotation.h"

namespace vfe {

// With N = R2(d2) R3(d3) = [[c2 c3, c2 s3, -s2], [-s3, c3, 0], [s2 c3, s2 s3, c2]] and M = R1(d1)
// N: M(1,2) = s1 c2, M(2,2) = c1 c2, so d1 = atan2(M(1,2), M(2,2)); then N = R1(d1)^T M gives d2
// and d3.
Eigen::Vector3d PriorAngles(const Eigen::Matrix3d& R_VB, const Eigen::Matrix3d& R0_VB) {
  const Eigen::Matrix3d M = R_VB * R0_VB.transpose();
  const double d1 = std::atan2(M(1, 2), M(2, 2));
  const Eigen::Matrix3d N = R1(d1).transpose() * M;
  return Eigen::Vector3d(d1, std::atan2(-N(0, 2), N(2, 2)), std::atan2(-N(1, 0), N(1, 1)));
}

Eigen::Matrix3d PriorAnglesJacobian(const Eigen::Matrix3d& R_VB, const Eigen::Matrix3d& R0_VB) {
  const Eigen::Vector3d d = PriorAngles(R_VB, R0_VB);
  const double c1 = std::cos(d[0]), s1 = std::sin(d[0]), c2 = std::cos(d[1]), s2 = std::sin(d[1]);
  Eigen::Matrix3d K;
  K << 1, 0, -s2, 0, c1, s1 * c2, 0, -s1, c1 * c2;
  return K.inverse();
}

}  // namespace vfe
