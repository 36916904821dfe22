// The stacked Gauss-Newton normal equations of the seed, with the vehicle-dynamics terms
// (docs/vehicle_terms_derivation.txt), built from the data's second moment.
//
// With z = (v_B, w_B, u_B, s a_x, s w_z^2, s a_y^2, a_y w_x) (sample_moments.h; u_B = s L[s w_B]
// the lagged slip regressor, w_z and w_x the rates about the features' vertical and forward axes,
// a_y = s w_z), a = Rbar_VB (v_B + w_B x lbar_B), b = Rbar_VB u_B, c = Rbar_VB w_B, k = (K_y, K_z,
// x_pc, K_c, K_d, K_r), a_r the drive resistance's a_0 (VehicleDynamicsOptions; s a_x is s f_x,
// the drag's c_d s^2 included, sample_moments.h), beta
// and gamma the pitch rate's yaw and body-roll shares (ModelConstants), the residual
//   r = rows y,z of a + [K_y b3 ; -K_z (s a_x + a_r a1) - x_pc (c2 - beta c3 - gamma s w_z^2)
//       - K_c s a_y^2 - K_d s w_z^2 - K_r a_y w_x] = Tyz z
// is linear in z, and so is the Jacobian J = [H1 + H1k, H2 + H2k, H3] = sum_m z_m M_m over x = (e,
// l_B, k): H1 = [[a3, 0, -a1], [-a2, a1, 0]], H1k = [[-K_y b2, K_y b1, 0], [-x_pc c3, K_z a_r a3,
// x_pc c1 - K_z a_r a2]] (with beta's entries), H2 = rows 2-3 of Rbar_VB [w_B x], H2k = [0; -K_z
// a_r (row x of Rbar_VB [w_B x])], H3 = [[b3, 0, 0, 0, 0, 0], [0, -s a_x - a_r a1, -(c2 - beta c3 -
// gamma s w_z^2), -s a_y^2, -s w_z^2, -a_y w_x]] (the cornering features are data: built at the
// feature mounting and rebuilt with it, like s). For a weight W common to all samples:
//   sum J^T W J = sum_mn S_mn M_m^T W M_n,  sum J^T W r = sum_mn S_mn M_m^T W Tyz_n,  sum r^T W r =
//   tr(W Tyz S Tyz^T),
// with S = sum z z^T: one pass over the data builds S, every iteration after it costs O(1).
#pragma once

#include <Eigen/Core>
#include <array>

#include "estimator/sample_moments.h"

namespace vfe {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct NormalEquations {
  // sum J^T W J over (e, l_B, k)
  ParamMatrix H = ParamMatrix::Zero();
  // sum J^T W r
  ParamVector g = ParamVector::Zero();
  double cost = 0.0;  // 0.5 sum r^T W r
};

// Tyz: the residual map r = Tyz z at (Rbar_VB, lbar_B, k = (K_y, ..., K_r)) with the model's
// constants.
ResidualMatrix ResidualMap(const Eigen::Matrix3d& Rbar_VB, const Eigen::Vector3d& lbar_B,
                           const VehicleTerms& k, const ModelConstants& model);

// The Jacobian's coefficient matrices: J = sum_m z_m M_m (2 x kParamDim each). expected_roll: the
// roll column at its expected value, zero (H1's roll column [a3, -a2] vanishes where the NHC hold,
// CONVENTIONS fact 1; the terms' roll entries -K_y b2, -x_pc c3 are left out with it, so the data
// carry no roll information or gradient).
std::array<Eigen::Matrix<double, 2, kParamDim>, kDataDim> JacobianCoefficients(
    const Eigen::Matrix3d& Rbar_VB, const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
    const ModelConstants& model, bool expected_roll);

// Normal equations from S = sum z z^T.
NormalEquations BuildNormalEquations(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                                     const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                     const ModelConstants& model, const Eigen::Matrix2d& W,
                                     bool expected_roll);

// The residual's sensitivity to roll where the model holds: the full roll column [a3 - K_y b2,
// -a2 - x_pc c3] with a2, a3 at their model values a2 = -K_y b3, a3 = K_z (s a_x + a_r a1) + x_pc
// (c2 - gamma s w_z^2) + K_c s a_y^2 (beta's share in nhc_normal_equations.cc), i.e. [a3 - K_y b2,
// K_y b3 - x_pc c3]: zero without vehicle terms (CONVENTIONS fact 1), but with tyre slip the
// lateral velocity at Vo turns into the vertical under a roll error.
// Returns sum J^T W J_roll over (e, l_B, k), J with the expected (zero) roll column at k and
// J_roll the roll column with the terms k_roll: the cross information through which a roll error
// moves the other parameters (consider analysis in Solve).
ParamVector RollCrossInformation(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                                 const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                 const VehicleTerms& k_roll, const ModelConstants& model,
                                 const Eigen::Matrix2d& W);

// H (over (e, l_B, k), its roll column at the expected value zero) with roll's row and column
// replaced by the information of the roll column where the model holds (RollCrossInformation),
// that column taken with the terms k_roll: sum J^T W J_roll and sum J_roll^T W J_roll. For the
// classification of the vehicle terms with roll free (Solve).
ParamMatrix WithExpectedRollInformation(const ParamMatrix& H, const DataMatrix& S,
                                        const Eigen::Matrix3d& Rbar_VB,
                                        const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                        const VehicleTerms& k_roll, const ModelConstants& model,
                                        const Eigen::Matrix2d& W);

// The residual's sensitivity to the drive resistance a_r of the squat term: [0, -K a1] per m/s^2,
// K = squat_K_z (the state's K_z, k[1], for the residual's own sensitivity; 1 for it per unit of
// K_z: the product K_z a_r of a held K_z and the resistance). Returns sum J^T W J_a over (e, l_B,
// k), J with the expected (zero) roll column and at k (consider analysis in Solve: the resistance
// is a model constant with an uncertainty, not estimated).
ParamVector DriveResistanceCrossInformation(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                                            const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                            const ModelConstants& model, const Eigen::Matrix2d& W,
                                            double squat_K_z);

// The residual's sensitivity to the road's cross slope c (rise over run towards V's +y): the tyres
// hold the car against gravity's share g c as against a lateral acceleration, so the rear axle's
// slip is -K_y s (a_y + g c) and the roll axis's shift K_r (a_y + g c) w_x(V):
// d r / d c = [K_y g a1; -K_r g w_x(V)] (a1 as above; slip_K_y, roll_axis_K_r = 1, 0 or 0, 1 give
// the response per unit of either term). Returns sum J^T W J_c over (e, l_B, k) (consider analysis
// in Solve: on a crowned road the cross slope in the car's frame has the same sign on both
// directions of travel, and its lateral velocity K_y g c s is the yaw's own, v psi, its vertical
// K_r g c w_x the lever arm's y: no drive separates them).
ParamVector CrossfallCrossInformation(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                                      const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                      const ModelConstants& model, const Eigen::Matrix2d& W,
                                      double slip_K_y, double roll_axis_K_r);

// Covariance of a residual pair (CONVENTIONS "Weights"): rows/cols y,z of
// Rbar_VB (S_v + [l_B x] S_w [l_B x]^T) Rbar_VB^T + sigma_nhc^2 I, with S_v = sigma_v^2 I, S_w =
// sigma_w^2 I.
Eigen::Matrix2d ResidualCovariance(double velocity_sigma_mps, double gyro_sigma_radps,
                                   double nhc_sigma_mps, const Eigen::Matrix3d& Rbar_VB,
                                   const Eigen::Vector3d& lbar_B);

}  // namespace vfe
