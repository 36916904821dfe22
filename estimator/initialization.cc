#include "estimator/initialization.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

#include "estimator/rotation.h"

namespace vfe {
namespace {

// rad/s: enough yaw-rate content for the gyro axis to define V's z
constexpr double kTurningRateRms = 0.05;

// The rotation about V's x axis that turns V's z axis closest to B's (the IMU upright), applied on
// the left: (R1(a) R)(2, 2) = cos(a) R22 - sin(a) R12 is largest at a = atan2(-R12, R22). Closest
// to the identity (largest trace) is not upright for an IMU mounted backwards: there the upright
// and the upside-down starts both have trace -1, and a degree of pitch chose the upside-down one
// (initial_error.toml without a nominal: roll 180 deg off in all 50 trials).
Eigen::Matrix3d RollToUpright(const Eigen::Matrix3d& R_VB) {
  return R1(std::atan2(-R_VB(1, 2), R_VB(2, 2))) * R_VB;
}

Eigen::Matrix3d FromForwardAndUp(const Eigen::Vector3d& x_B, const Eigen::Vector3d& z_B) {
  Eigen::Matrix3d R_VB;  // rows: V's axes expressed in B
  R_VB.row(0) = x_B.transpose();
  R_VB.row(1) = z_B.cross(x_B).transpose();
  R_VB.row(2) = z_B.transpose();
  return R_VB;
}

}  // namespace

InitialAttitude InitialR_VB(double n, const Matrix6d& second_moment, const Eigen::Vector3d& sum_v_B,
                            const std::optional<Eigen::Matrix3d>& nominal_R_VB) {
  InitialAttitude init;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> velocity_axes(
      second_moment.topLeftCorner<3, 3>());
  Eigen::Vector3d f = velocity_axes.eigenvectors().col(2);
  if (sum_v_B.dot(f) < 0.0) f = -f;
  init.forward_B = f;

  if (nominal_R_VB) {
    // Smallest rotation (in V) taking the data's forward axis, seen through the nominal, onto V's x
    // axis.
    const Eigen::Vector3d f_V = *nominal_R_VB * f;
    const Eigen::Matrix3d align =
        Eigen::Quaterniond::FromTwoVectors(f_V, Eigen::Vector3d::UnitX()).toRotationMatrix();
    init.R_VB = align * *nominal_R_VB;
    init.roll_source = "nominal";
    return init;
  }

  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - f * f.transpose();
  const Eigen::Matrix3d S_w = across * second_moment.bottomRightCorner<3, 3>() * across;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rate_axes(S_w);
  const double l1 = rate_axes.eigenvalues()[2], l2 = rate_axes.eigenvalues()[1];
  if (l1 / n > kTurningRateRms * kTurningRateRms && l1 > 4.0 * l2) {
    const Eigen::Vector3d z = rate_axes.eigenvectors().col(2).normalized();
    const Eigen::Matrix3d up = FromForwardAndUp(f, z), down = FromForwardAndUp(f, -z);
    init.R_VB = up(2, 2) >= down(2, 2) ? up : down;  // V's z closest to B's: the IMU upright
    init.roll_source = "gyro yaw axis (sign: IMU assumed upright)";
    return init;
  }
  // Any axis across f, then the rotation about f that puts the IMU upright.
  const Eigen::Vector3d seed_axis =
      std::abs(f.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d z = (across * seed_axis).normalized();
  init.R_VB = RollToUpright(FromForwardAndUp(f, z));
  init.roll_source = "IMU assumed upright (no turns to find the yaw axis)";
  return init;
}

}  // namespace vfe
