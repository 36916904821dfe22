// Rotation conventions of vfe (docs/CONVENTIONS.md, "Rotations"). Every function here is passive:
// R_AB maps B-components to A-components, x_A = R_AB * x_B.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vfe {

// Passive elementary rotations by angle a (rad) about x, y, z:
// R1(a) = [[1,0,0],[0,c,s],[0,-s,c]], R2(a) = [[c,0,-s],[0,1,0],[s,0,c]], R3(a) =
// [[c,s,0],[-s,c,0],[0,0,1]].
Eigen::Matrix3d R1(double a);
Eigen::Matrix3d R2(double a);
Eigen::Matrix3d R3(double a);

// The seed's 3-1-2 sequence: euler312(e) = R2(e2) * R1(e1) * R3(e3); euler312(e) ~ I - [e x] for
// small e.
Eigen::Matrix3d Euler312(const Eigen::Vector3d& e);

// Inverse of Euler312: e with Euler312(e) == R, e1 in [-pi/2, pi/2], e2 and e3 in (-pi, pi].
// At the singularity (|e1| = pi/2) e3 is set to 0.
Eigen::Vector3d Euler312Angles(const Eigen::Matrix3d& R);

// [v x]: Skew(v) * u == v.cross(u).
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// Mounting angles shown to users: (roll, pitch, yaw) of the IMU in the vehicle, R_BV =
// euler312(roll, pitch, yaw). Every R has two such triples, (r, p, y) and (pi - r, p + pi, y + pi);
// MountingRpyFromR_VB returns the one with |pitch| <= pi/2 and roll, yaw in (-pi, pi], so that an
// IMU upside down about its x axis reads roll = 180 deg.
Eigen::Matrix3d R_VB_FromMountingRpy(const Eigen::Vector3d& rpy_rad);
Eigen::Vector3d MountingRpyFromR_VB(const Eigen::Matrix3d& R_VB);

// Small rotation angles e about the axes of frame A with R_AB_est = Euler312(e) * R_AB_true, i.e.
// the error of an estimate expressed as the seed's correction (e = Euler312Angles(R_AB_est *
// R_AB_true^T)), of the two triples the one with |e2| <= pi/2: a roll error of 180 deg (an IMU
// upside down that the NHC, blind to roll, took for upright: CONVENTIONS fact 1) reads (pi, 0, 0),
// not (0, pi, pi), which had reported pitch and yaw 180 deg off.
Eigen::Vector3d RotationErrorAngles(const Eigen::Matrix3d& R_AB_est,
                                    const Eigen::Matrix3d& R_AB_true);

// MuJoCo stores quaternions as (w, x, y, z) with the active convention: mju_quat2Mat(q) gives the
// matrix that maps body-frame components to parent-frame components, i.e. R_PC for a child C in
// parent P.
Eigen::Matrix3d RotationFromMujocoQuat(const double q_wxyz[4]);
void MujocoQuatFromRotation(const Eigen::Matrix3d& R_PC, double q_wxyz[4]);

// Rotation matrix of a unit Hamilton quaternion q = [w, x, y, z] (normalised here; throws
// std::invalid_argument for a zero quaternion), active: R * u rotates u by q. For a pose quaternion
// q_AB this is R_AB (maps B-components to A-components). The same convention as MuJoCo's.
// clang-format off
//   R = [[w²+x²-y²-z², 2(xy-wz),    2(xz+wy)   ],
//        [2(xy+wz),    w²-x²+y²-z², 2(yz-wx)   ],
//        [2(xz-wy),    2(yz+wx),    w²-x²-y²+z²]]
// clang-format on
Eigen::Matrix3d RotationFromHamiltonQuatWxyz(const Eigen::Vector4d& q_wxyz);

// ACTIVE elementary rotations by angle a (rad), as public datasets state their attitudes: Rx(a)
// turns a vector by +a about x, Rx(a) = [[1,0,0],[0,c,-s],[0,s,c]] = R1(a)^T; likewise y and z.
Eigen::Matrix3d ActiveRx(double a);
Eigen::Matrix3d ActiveRy(double a);
Eigen::Matrix3d ActiveRz(double a);

// The exponential and logarithm maps of SO(3): RotationFromVector(phi) = exp([phi x]) (Rodrigues'
// formula; the identity for |phi| < 1e-300), RotationVector(R) = phi with R = exp([phi x]),
// |phi| <= pi.
Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& phi);
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R);

// Geodesic interpolation from R_a (alpha = 0) to R_b (alpha = 1):
// R_a exp(alpha log(R_a^T R_b)).
Eigen::Matrix3d InterpolateRotation(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b,
                                    double alpha);

}  // namespace vfe
