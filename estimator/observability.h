// What a drive determines: the information matrix's spectrum and the names of undetermined or weak directions.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace vfe {

struct Observability {
  // Expected information of the data about (e, l_B) in SI units (rad, m), without priors: roll from H1 with
  // a2 = a3 = 0, gyro noise's expected share removed (CONVENTIONS facts 1 and 3). Eigenvalues ascending.
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> eigenvectors = Eigen::Matrix<double, 6, 6>::Zero();  // columns
  double condition_number = 0.0;  // largest / smallest eigenvalue (inf when singular)
  int rank = 0;                   // eigenvalues above 1e-12 of the largest
  std::array<bool, 6> determined{};  // per parameter: estimated from the data (false: held at the prior/nominal)
  std::vector<std::string> unobservable;  // e.g. "roll: unobservable from NHC, held at prior"
  std::vector<std::string> weak;          // e.g. "yaw: sigma 2.1 deg"
};

}  // namespace vfe
