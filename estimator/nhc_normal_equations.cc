#include "estimator/nhc_normal_equations.h"

#include "estimator/rotation.h"

namespace vfe {

ResidualMatrix ResidualMap(const Eigen::Matrix3d& Rbar_VB, const Eigen::Vector3d& lbar_B,
                           const VehicleTerms& k, const ModelConstants& model) {
  Eigen::Matrix<double, 3, 6> T;  // a = Rbar_VB (v_B + w_B x lbar_B) = T (v_B, w_B)
  T << Rbar_VB, -Rbar_VB * Skew(lbar_B);
  ResidualMatrix Tyz = ResidualMatrix::Zero();
  Tyz.leftCols<6>() = T.bottomRows<2>();
  // + K_y u_z(V), - K_z (s a_x + a_r a1), - x_pc (w_y(V) - beta w_z(V) - gamma s w_z^2),
  // - K_c s a_y^2 - K_d s w_z^2 - K_r a_y w_x(V)
  Tyz.block<1, 6>(1, 0) -= k[1] * model.drive_resistance_mps2 * T.row(0);
  Tyz.block<1, 3>(0, 6) = k[0] * Rbar_VB.row(2);
  Tyz(1, 9) = -k[1];
  Tyz.block<1, 3>(1, 3) -= k[2] * (Rbar_VB.row(1) - model.pitch_rate_yaw_share * Rbar_VB.row(2));
  Tyz(1, 10) = k[2] * model.pitch_rate_roll_share - k[4];
  Tyz(1, 12) = -k[5];
  Tyz(1, 11) = -k[3];
  return Tyz;
}

std::array<Eigen::Matrix<double, 2, kParamDim>, kDataDim> JacobianCoefficients(
    const Eigen::Matrix3d& Rbar_VB, const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
    const ModelConstants& model, bool expected_roll) {
  const double Ka = k[1] * model.drive_resistance_mps2, beta = model.pitch_rate_yaw_share;
  Eigen::Matrix<double, 3, 6> T;
  T << Rbar_VB, -Rbar_VB * Skew(lbar_B);
  std::array<Eigen::Matrix<double, 2, kParamDim>, kDataDim> M;
  for (auto& m : M) m.setZero();
  // H1 = sum_k a_k B_k with B_1 (a1) = [[0,0,-1],[0,1,0]], B_2 (a2) = [[0,0,0],[-1,0,0]], B_3 (a3)
  // = [[1,0,0],[0,0,0]]; a = T (v_B, w_B).
  // The resistance term -K_z a_r a1: d/de = K_z a_r [0, a3, -a2], d/dK_z = -a_r a1, d/dl_B = -K_z
  // a_r (row x of Rbar_VB [w_B x]).
  for (int m = 0; m < 6; ++m) {
    M[m](0, 2) = -T(0, m);
    M[m](1, 1) = T(0, m) + Ka * T(2, m);
    M[m](1, 2) = -Ka * T(1, m);
    M[m](1, 7) = -model.drive_resistance_mps2 * T(0, m);
    if (!expected_roll) {
      M[m](1, 0) = -T(1, m);
      M[m](0, 0) = T(2, m);
    }
    if (m >= 3) {
      const int j = m - 3;
      const Eigen::Matrix3d RE = Rbar_VB * Skew(Eigen::Vector3d::Unit(j));
      M[m].middleCols<3>(3) = RE.bottomRows<2>();
      M[m].block<1, 3>(1, 3) -= Ka * RE.row(0);
      // The pitch-centre term -x_pc ((euler312(e) c)_y - beta (euler312(e) c)_z), c = Rbar_VB w_B:
      // d/de = x_pc [-c3 - beta c2, beta c1, c1], d/dx_pc = -(c2 - beta c3).
      M[m](1, 2) += k[2] * Rbar_VB(0, j);
      M[m](1, 1) += k[2] * beta * Rbar_VB(0, j);
      if (!expected_roll) M[m](1, 0) -= k[2] * (Rbar_VB(2, j) + beta * Rbar_VB(1, j));
      M[m](1, 8) = -(Rbar_VB(1, j) - beta * Rbar_VB(2, j));
    }
  }
  // The slip term K_y (euler312(e) b)_z, b = Rbar_VB u_B: d/de = K_y [-b2, b1, 0] (the third row of
  // the seed's H1' for the vector b), d/dK_y = b3.
  for (int j = 0; j < 3; ++j) {
    Eigen::Matrix<double, 2, kParamDim>& m = M[6 + j];
    m(0, 1) = k[0] * Rbar_VB(0, j);
    if (!expected_roll) m(0, 0) = -k[0] * Rbar_VB(1, j);
    m(0, 6) = Rbar_VB(2, j);
  }
  M[9](1, 7) = -1.0;                          // d/dK_z of -K_z s a_x
  M[10](1, 8) = model.pitch_rate_roll_share;  // d/dx_pc of x_pc gamma s w_z^2
  M[11](1, 9) = -1.0;                         // d/dK_c of -K_c s a_y^2
  M[10](1, 10) = -1.0;                        // d/dK_d of -K_d s w_z^2
  M[12](1, 11) = -1.0;                        // d/dK_r of -K_r a_y w_x(V)
  return M;
}

NormalEquations BuildNormalEquations(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                                     const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                     const ModelConstants& model, const Eigen::Matrix2d& W,
                                     bool expected_roll) {
  const auto M = JacobianCoefficients(Rbar_VB, lbar_B, k, model, expected_roll);
  const ResidualMatrix Tyz = ResidualMap(Rbar_VB, lbar_B, k, model);
  NormalEquations ne;
  for (int m = 0; m < kDataDim; ++m) {
    Eigen::Matrix<double, 2, kParamDim> Q = Eigen::Matrix<double, 2, kParamDim>::Zero();
    Eigen::Vector2d q = Eigen::Vector2d::Zero();  // sum_n S_mn Tyz_n
    for (int n = 0; n < kDataDim; ++n) {
      Q += S(m, n) * M[n];
      q += S(m, n) * Tyz.col(n);
    }
    ne.H += M[m].transpose() * W * Q;
    ne.g += M[m].transpose() * W * q;
  }
  ne.cost = 0.5 * (W * Tyz * S * Tyz.transpose()).trace();
  return ne;
}

namespace {

// sum J^T W J_c over (e, l_B, k), J with the expected (zero) roll column and J_c = sum_n z_n c_n
// the residual's sensitivity to a quantity the solve does not estimate.
ParamVector CrossInformation(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                             const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                             const ModelConstants& model, const Eigen::Matrix2d& W,
                             const std::array<Eigen::Vector2d, kDataDim>& c) {
  const auto M = JacobianCoefficients(Rbar_VB, lbar_B, k, model, /*expected_roll=*/true);
  ParamVector h = ParamVector::Zero();
  for (int m = 0; m < kDataDim; ++m) {
    Eigen::Vector2d q = Eigen::Vector2d::Zero();  // sum_n S_mn c_n
    for (int n = 0; n < kDataDim; ++n) q += S(m, n) * c[n];
    h += M[m].transpose() * W * q;
  }
  return h;
}

// The roll column where the model holds, per data component (RollCrossInformation), with the terms
// k.
std::array<Eigen::Vector2d, kDataDim> ExpectedRollColumn(const Eigen::Matrix3d& Rbar_VB,
                                                         const Eigen::Vector3d& lbar_B,
                                                         const VehicleTerms& k,
                                                         const ModelConstants& model) {
  Eigen::Matrix<double, 1, 6> a1;  // a1 = row x of Rbar_VB (v_B + w_B x lbar_B), linear in z
  a1 << Rbar_VB.row(0), -Rbar_VB.row(0) * Skew(lbar_B);
  std::array<Eigen::Vector2d, kDataDim> roll;
  for (auto& r : roll) r.setZero();
  const double beta = model.pitch_rate_yaw_share;
  for (int n = 0; n < 6; ++n)
    roll[n] = Eigen::Vector2d(k[1] * model.drive_resistance_mps2 * a1(n), 0.0);
  for (int j = 0; j < 3; ++j) {
    // The pitch-centre term's own roll entry: beta follows the roll (a roll delta moves beta by
    // delta), so w_y(V) - beta w_z(V) turns by -beta w_y(V) only, not by w_z(V).
    roll[3 + j] += Eigen::Vector2d(k[2] * (Rbar_VB(1, j) - beta * Rbar_VB(2, j)),
                                   -k[2] * beta * Rbar_VB(1, j));
    roll[6 + j] = Eigen::Vector2d(-k[0] * Rbar_VB(1, j), k[0] * Rbar_VB(2, j));
  }
  roll[9] = Eigen::Vector2d(k[1], 0.0);
  // a3's cornering shares, -x_pc gamma s w_z^2 + K_d s w_z^2 + K_c s a_y^2 (gamma, a body-roll
  // share, does not follow a roll error of the mounting).
  roll[10] = Eigen::Vector2d(k[4] - k[2] * model.pitch_rate_roll_share, 0.0);
  roll[11] = Eigen::Vector2d(k[3], 0.0);
  roll[12] = Eigen::Vector2d(k[5], 0.0);
  return roll;
}

}  // namespace

ParamVector RollCrossInformation(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                                 const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                 const VehicleTerms& k_roll, const ModelConstants& model,
                                 const Eigen::Matrix2d& W) {
  return CrossInformation(S, Rbar_VB, lbar_B, k, model, W,
                          ExpectedRollColumn(Rbar_VB, lbar_B, k_roll, model));
}

ParamMatrix WithExpectedRollInformation(const ParamMatrix& H, const DataMatrix& S,
                                        const Eigen::Matrix3d& Rbar_VB,
                                        const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                        const VehicleTerms& k_roll, const ModelConstants& model,
                                        const Eigen::Matrix2d& W) {
  const auto c = ExpectedRollColumn(Rbar_VB, lbar_B, k_roll, model);
  ParamMatrix out = H;
  const ParamVector cross = RollCrossInformation(S, Rbar_VB, lbar_B, k, k_roll, model, W);
  out.row(0) = cross.transpose();
  out.col(0) = cross;
  double roll_roll = 0.0;  // sum_mn S_mn c_m^T W c_n
  for (int m = 0; m < kDataDim; ++m)
    for (int n = 0; n < kDataDim; ++n) roll_roll += S(m, n) * c[m].dot(W * c[n]);
  out(0, 0) = roll_roll;
  return out;
}

namespace {

// sum J^T W J_u for a residual sensitivity `per_speed` a1 in (y, z), a1 = row x of Rbar_VB (v_B +
// w_B x lbar_B), the speed of Vo where the NHC hold: linear in (v_B, w_B).
ParamVector SpeedCrossInformation(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                                  const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                  const ModelConstants& model, const Eigen::Matrix2d& W,
                                  const Eigen::Vector2d& per_speed) {
  Eigen::Matrix<double, 1, 6> a1;
  a1 << Rbar_VB.row(0), -Rbar_VB.row(0) * Skew(lbar_B);
  std::array<Eigen::Vector2d, kDataDim> c;
  for (auto& v : c) v.setZero();
  for (int n = 0; n < 6; ++n) c[n] = per_speed * a1(n);
  return CrossInformation(S, Rbar_VB, lbar_B, k, model, W, c);
}

}  // namespace

ParamVector DriveResistanceCrossInformation(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                                            const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                            const ModelConstants& model, const Eigen::Matrix2d& W,
                                            double squat_K_z) {
  // d r_z / d a_r = -K_z a1
  return SpeedCrossInformation(S, Rbar_VB, lbar_B, k, model, W, Eigen::Vector2d(0.0, -squat_K_z));
}

ParamVector CrossfallCrossInformation(const DataMatrix& S, const Eigen::Matrix3d& Rbar_VB,
                                      const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                      const ModelConstants& model, const Eigen::Matrix2d& W,
                                      double slip_K_y, double roll_axis_K_r) {
  // d r_y / d c = K_y g a1, d r_z / d c = -K_r g w_x(V), w_x(V) = row x of Rbar_VB w_B
  Eigen::Matrix<double, 1, 6> a1;
  a1 << Rbar_VB.row(0), -Rbar_VB.row(0) * Skew(lbar_B);
  std::array<Eigen::Vector2d, kDataDim> c;
  for (auto& v : c) v.setZero();
  for (int n = 0; n < 6; ++n) c[n].x() = slip_K_y * kGravityMps2 * a1(n);
  for (int n = 0; n < 3; ++n) c[3 + n].y() = -roll_axis_K_r * kGravityMps2 * Rbar_VB(0, n);
  return CrossInformation(S, Rbar_VB, lbar_B, k, model, W, c);
}

Eigen::Matrix2d ResidualCovariance(double velocity_sigma_mps, double gyro_sigma_radps,
                                   double nhc_sigma_mps, const Eigen::Matrix3d& Rbar_VB,
                                   const Eigen::Vector3d& lbar_B) {
  const Eigen::Matrix3d L = Skew(lbar_B);
  const Eigen::Matrix3d C_B =
      velocity_sigma_mps * velocity_sigma_mps * Eigen::Matrix3d::Identity() +
      gyro_sigma_radps * gyro_sigma_radps * L * L.transpose();
  const Eigen::Matrix3d C_V = Rbar_VB * C_B * Rbar_VB.transpose();
  return C_V.bottomRightCorner<2, 2>() +
         nhc_sigma_mps * nhc_sigma_mps * Eigen::Matrix2d::Identity();
}

}  // namespace vfe
