// What a drive determines: the information matrix's spectrum and the names of undetermined or weak
// directions.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace vfe {

struct Observability {
  // Expected information of the data about (e, l_B) in SI units (rad, m), without priors: roll from
  // H1 with a2 = a3 = 0, gyro noise's expected share removed (CONVENTIONS facts 1 and 3).
  // Eigenvalues ascending.
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> eigenvectors = Eigen::Matrix<double, 6, 6>::Zero();  // columns
  double condition_number = 0.0;  // largest / smallest eigenvalue (inf when singular)
  int rank = 0;                   // eigenvalues above 1e-12 of the largest
  // Per parameter: from_data = the data alone determine it; determined = its sigma is finite (from
  // the data or from a prior). A parameter with determined = false is held at the nominal and its
  // sigma is +inf.
  std::array<bool, 6> from_data{};
  std::array<bool, 6> determined{};
  std::vector<std::string> unobservable;  // e.g. "roll: unobservable from NHC, held at prior"
  std::vector<std::string> weak;          // e.g. "yaw: sigma 2.1 deg"
};

// Which lever-arm directions the drive excites (CONVENTIONS fact 3). H_expected is the data's
// expected information about (e, l_B) (roll column zero, gyro noise's share removed); H_threshold
// the information that excitation must exceed: excitation_sigmas times the statistical fluctuation
// of the noise's share, plus a floor of 1e-4 rad/s RMS. The lever block's Schur complement (pitch
// and yaw estimated alongside) is split into orthonormal eigenvectors: determined where u^T S u >
// u^T Theta u and the direction is not confounded with pitch/yaw, i.e. the Schur complement keeps
// more than 1 / max_variance_inflation of the information u^T H_ll u it would have alone.
struct LeverArmExcitation {
  Eigen::Matrix<double, 3, Eigen::Dynamic> determined_B;    // orthonormal columns in B
  Eigen::Matrix<double, 3, Eigen::Dynamic> undetermined_B;  // orthonormal columns in B
  std::vector<std::string> reasons;                         // one per undetermined vehicle axis
};
LeverArmExcitation AnalyzeLeverArmExcitation(const Eigen::Matrix<double, 6, 6>& H_expected,
                                             const Eigen::Matrix<double, 6, 6>& H_threshold,
                                             const Eigen::Matrix3d& R_VB,
                                             double max_variance_inflation);

// Eigen-decomposition, condition number (over pitch, yaw and lever arm: roll's information is zero
// by construction) and rank of the data's expected information.
void FillSpectrum(const Eigen::Matrix<double, 6, 6>& H_expected, Observability* observability);

}  // namespace vfe
