#include "estimator/mounting_angles.h"

#include <array>
#include <cmath>
#include <limits>

#include "estimator/rotation.h"

namespace vfe {

Eigen::Matrix3d MountingRpyJacobian(const Eigen::Matrix3d& R_VB) {
  // rpy is smooth away from |roll| = 90 deg; step 1e-6 rad keeps the truncation error ~1e-12
  // relative.
  constexpr double kStep = 1e-6;
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(i) * kStep;
    Eigen::Vector3d diff =
        MountingRpyFromR_VB(Euler312(d) * R_VB) - MountingRpyFromR_VB(Euler312(-d) * R_VB);
    for (int k = 0; k < 3; ++k)
      diff[k] = std::remainder(diff[k], 2.0 * M_PI);  // across the +-pi cut
    J.col(i) = diff / (2.0 * kStep);
  }
  return J;
}

Eigen::Vector3d MountingRpySigma(const Eigen::Matrix3d& R_VB, const Eigen::Matrix3d& covariance_e) {
  const Eigen::Matrix3d J = MountingRpyJacobian(R_VB);
  Eigen::Matrix3d finite = covariance_e;
  std::array<bool, 3> infinite{};
  for (int i = 0; i < 3; ++i) {
    infinite[i] = !std::isfinite(covariance_e(i, i));
    if (infinite[i]) {
      finite.row(i).setZero();
      finite.col(i).setZero();
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (!std::isfinite(finite(i, j))) finite(i, j) = 0.0;
    }
  }
  Eigen::Vector3d sigma = (J * finite * J.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int i = 0; i < 3; ++i) {
    if (!infinite[i]) continue;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(J(k, i)) > 1e-6) sigma[k] = std::numeric_limits<double>::infinity();
    }
  }
  return sigma;
}

}  // namespace vfe
