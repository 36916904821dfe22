// The starting attitude of the Gauss-Newton iteration (CONVENTIONS fact 4: a 180 deg turn about V's
// z axis also satisfies the NHC, so the forward axis must come from the sign of the motion).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "estimator/nhc_normal_equations.h"

namespace vfe {

struct InitialAttitude {
  Eigen::Matrix3d R_VB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d forward_B = Eigen::Vector3d::UnitX();  // V's x axis in B, from the data
  std::string roll_source;  // where the start's rotation about forward_B comes from
};

// forward_B is the principal axis of sum v_B v_B^T, signed along the mean velocity (vehicles mostly
// drive forward: the distance driven forward exceeds the distance reversed). With a nominal, the
// start is the nominal turned by the smallest rotation that puts forward_B on V's x axis. Without
// one, V's z axis is the principal axis of the gyro rate across forward_B when the drive turns
// (its sign, and otherwise the rotation about forward_B, chosen so that V's z axis is closest to
// B's z axis: the IMU upright).
InitialAttitude InitialR_VB(double n, const Matrix6d& second_moment, const Eigen::Vector3d& sum_v_B,
                            const std::optional<Eigen::Matrix3d>& nominal_R_VB);

}  // namespace vfe
