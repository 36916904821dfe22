// Angles of a rotation relative to the prior centre R0_VB, chosen so that roll is exactly the
// NHC-invariant direction: R_VB R0_VB^T = R1(d1) R2(d2) R3(d3). A rotation about V's x axis applied
// on the left (R_VB <- R1(a) R_VB, the direction the NHC cannot see, CONVENTIONS fact 1) changes d1
// by a and nothing else.
#pragma once

#include <Eigen/Core>

namespace vfe {

Eigen::Vector3d PriorAngles(const Eigen::Matrix3d& R_VB, const Eigen::Matrix3d& R0_VB);

// d(PriorAngles)/de for the seed's correction R_VB <- euler312(e) R_VB at e = 0. A small left
// rotation e about the V axes and the angle rates d' relate by e = K d', K = [x, R1(d1) y, R1(d1)
// R2(d2) z] (columns), so dd/de = K^-1.
Eigen::Matrix3d PriorAnglesJacobian(const Eigen::Matrix3d& R_VB, const Eigen::Matrix3d& R0_VB);

}  // namespace vfe
