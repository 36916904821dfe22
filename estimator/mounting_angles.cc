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

namespace {

// 1 sigma of y = J x by linear propagation of the covariance C of x; a y that depends (|J| > 1e-6)
// on an undetermined x (infinite variance) gets +inf.
template <int N>
Eigen::Vector3d PropagateSigma(const Eigen::Matrix<double, 3, N>& J,
                               const Eigen::Matrix<double, N, N>& C) {
  Eigen::Matrix<double, N, N> finite = C;
  std::array<bool, N> infinite{};
  for (int i = 0; i < N; ++i) {
    infinite[i] = !std::isfinite(C(i, i));
    if (infinite[i]) {
      finite.row(i).setZero();
      finite.col(i).setZero();
    }
  }
  finite = finite.unaryExpr([](double c) { return std::isfinite(c) ? c : 0.0; });
  Eigen::Vector3d sigma = (J * finite * J.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int i = 0; i < N; ++i) {
    if (!infinite[i]) continue;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(J(k, i)) > 1e-6) sigma[k] = std::numeric_limits<double>::infinity();
    }
  }
  return sigma;
}

}  // namespace

Eigen::Vector3d MountingRpySigma(const Eigen::Matrix3d& R_VB, const Eigen::Matrix3d& covariance_e) {
  return PropagateSigma<3>(MountingRpyJacobian(R_VB), covariance_e);
}

LeverArmV LeverArmInVehicleAxes(const EstimatorSummary& s) {
  LeverArmV out;
  out.l_V = s.R_VB * s.l_B;
  Eigen::Matrix<double, 3, 6> J;
  J << Skew(out.l_V), s.R_VB;
  out.sigma = PropagateSigma<6>(J, s.covariance);
  return out;
}

}  // namespace vfe
