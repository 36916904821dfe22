#include "estimator/rotation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vfe {

Eigen::Matrix3d R1(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, c, s, 0, -s, c;
  return R;
}

Eigen::Matrix3d R2(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, 0, -s, 0, 1, 0, s, 0, c;
  return R;
}

Eigen::Matrix3d R3(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, s, 0, -s, c, 0, 0, 0, 1;
  return R;
}

Eigen::Matrix3d Euler312(const Eigen::Vector3d& e) { return R2(e[1]) * R1(e[0]) * R3(e[2]); }

// Euler312(e) = [[c2 c3 - s2 s1 s3, c2 s3 + s2 s1 c3, -s2 c1],
//                [-c1 s3,           c1 c3,           s1   ],
//                [s2 c3 + c2 s1 s3, s2 s3 - c2 s1 c3, c2 c1]].
Eigen::Vector3d Euler312Angles(const Eigen::Matrix3d& R) {
  const double s1 = std::clamp(R(1, 2), -1.0, 1.0);
  const double e1 = std::asin(s1);
  if (std::abs(s1) > 1.0 - 1e-15) {
    // Gimbal lock: only e2 + e3 (or e2 - e3) is defined; put it all in e2.
    return Eigen::Vector3d(e1, std::atan2(R(2, 0), R(0, 0)), 0.0);
  }
  return Eigen::Vector3d(e1, std::atan2(-R(0, 2), R(2, 2)), std::atan2(-R(1, 0), R(1, 1)));
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Eigen::Matrix3d R_VB_FromMountingRpy(const Eigen::Vector3d& rpy_rad) {
  return Euler312(rpy_rad).transpose();
}

namespace {

// Euler312Angles' triple, or its twin where that has |e2| > pi/2: R2(p) R1(r) R3(y) = R2(p - pi)
// R1(pi - r) R3(y + pi) (rotation_test checks the round trip).
Eigen::Vector3d Euler312AnglesPitchWithin90(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d e = Euler312Angles(R);
  if (std::abs(e[1]) <= M_PI / 2) return e;
  const auto wrap = [](double a) { return std::remainder(a, 2.0 * M_PI); };
  return Eigen::Vector3d(wrap(M_PI - e[0]), wrap(e[1] - M_PI), wrap(e[2] + M_PI));
}

}  // namespace

Eigen::Vector3d MountingRpyFromR_VB(const Eigen::Matrix3d& R_VB) {
  return Euler312AnglesPitchWithin90(R_VB.transpose());
}

Eigen::Vector3d RotationErrorAngles(const Eigen::Matrix3d& R_AB_est,
                                    const Eigen::Matrix3d& R_AB_true) {
  return Euler312AnglesPitchWithin90(R_AB_est * R_AB_true.transpose());
}

Eigen::Matrix3d RotationFromMujocoQuat(const double q_wxyz[4]) {
  return Eigen::Quaterniond(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3])
      .normalized()
      .toRotationMatrix();
}

void MujocoQuatFromRotation(const Eigen::Matrix3d& R_PC, double q_wxyz[4]) {
  const Eigen::Quaterniond q(R_PC);
  q_wxyz[0] = q.w();
  q_wxyz[1] = q.x();
  q_wxyz[2] = q.y();
  q_wxyz[3] = q.z();
}

Eigen::Matrix3d RotationFromHamiltonQuatWxyz(const Eigen::Vector4d& q_wxyz) {
  const double n = q_wxyz.norm();
  if (!(n > 0.0)) throw std::invalid_argument("RotationFromHamiltonQuatWxyz: zero quaternion");
  const double q[4] = {q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]};
  return RotationFromMujocoQuat(q);
}

Eigen::Matrix3d ActiveRx(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d ActiveRy(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d ActiveRz(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d InterpolateRotation(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b,
                                    double alpha) {
  const Eigen::AngleAxisd step(Eigen::Matrix3d(R_a.transpose() * R_b));
  return R_a * Eigen::AngleAxisd(alpha * step.angle(), step.axis()).toRotationMatrix();
}

}  // namespace vfe
