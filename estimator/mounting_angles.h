// The mounting angles shown to users, (roll, pitch, yaw) with R_BV = euler312(rpy)
// (estimator/rotation.h), and their uncertainty from the covariance of the estimator's rotation
// errors e about the V axes.
#pragma once

#include <Eigen/Core>

namespace vfe {

// d rpy / d e at e = 0: how the mounting angles (roll, pitch, yaw), R_BV = euler312(rpy), move with
// the rotation errors e about the V axes, R_VB = euler312(e) R_VB_est. Central differences with
// step 1e-6 rad.
Eigen::Matrix3d MountingRpyJacobian(const Eigen::Matrix3d& R_VB);

// 1-sigma of the mounting angles (roll, pitch, yaw), R_BV = euler312(rpy), by linear propagation of
// the covariance of the rotation errors e about the V axes (R_VB = euler312(e) R_VB_est): rpy
// depends on e through MountingRpyFromR_VB(euler312(e) R_VB_est), differentiated numerically at e =
// 0. An angle that depends on an undetermined e (infinite variance) gets +inf. Radians.
Eigen::Vector3d MountingRpySigma(const Eigen::Matrix3d& R_VB, const Eigen::Matrix3d& covariance_e);

}  // namespace vfe
