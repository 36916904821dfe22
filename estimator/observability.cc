#include "estimator/observability.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace vfe {

LeverArmExcitation AnalyzeLeverArmExcitation(const Eigen::Matrix<double, 6, 6>& H_expected,
                                             const Eigen::Matrix<double, 6, 6>& H_threshold,
                                             const Eigen::Matrix3d& R_VB,
                                             double max_variance_inflation) {
  // Schur complement of the lever block given pitch and yaw (indices 1, 2); roll carries no data
  // information.
  const Eigen::Matrix2d H_ee = H_expected.block<2, 2>(1, 1);
  const Eigen::Matrix<double, 3, 2> H_le = H_expected.block<3, 2>(3, 1);
  const Eigen::Matrix3d H_ll = H_expected.block<3, 3>(3, 3);
  const Eigen::Matrix3d schur = H_ll - H_le * H_ee.ldlt().solve(H_le.transpose());
  const Eigen::Matrix3d theta = H_threshold.block<3, 3>(3, 3);

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (schur + schur.transpose()));
  LeverArmExcitation result;
  std::vector<int> determined, undetermined;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = eig.eigenvectors().col(k);
    const double lambda = eig.eigenvalues()[k];
    const bool excited =
        lambda > u.dot(theta * u) && lambda * max_variance_inflation > u.dot(H_ll * u);
    (excited ? determined : undetermined).push_back(k);
  }
  result.determined_B.resize(3, static_cast<Eigen::Index>(determined.size()));
  result.undetermined_B.resize(3, static_cast<Eigen::Index>(undetermined.size()));
  for (std::size_t j = 0; j < determined.size(); ++j)
    result.determined_B.col(j) = eig.eigenvectors().col(determined[j]);
  for (std::size_t j = 0; j < undetermined.size(); ++j)
    result.undetermined_B.col(j) = eig.eigenvectors().col(undetermined[j]);

  // Name the undetermined subspace by the vehicle axes it contains.
  if (!undetermined.empty()) {
    const Eigen::MatrixXd U_V = R_VB * result.undetermined_B;
    static const char* kAxis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      if (U_V.row(a).norm() < 0.5) continue;
      const Eigen::Vector3d u = (R_VB.transpose() * Eigen::Vector3d::Unit(a)).normalized();
      const bool excited_alone = u.dot(H_ll * u) > max_variance_inflation * u.dot(theta * u);
      std::string reason = std::string("lever arm ") + kAxis[a] + " (vehicle axis): ";
      if (excited_alone) {
        reason += "confounded with pitch/yaw (turns in one direction at constant speed?)";
      } else if (a == 0) {
        reason += "no yaw- or pitch-rate excitation";
      } else {
        reason += "no roll-rate excitation";
      }
      result.reasons.push_back(reason);
    }
  }
  return result;
}

void FillSpectrum(const Eigen::Matrix<double, 6, 6>& H_expected, Observability* observability) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(
      0.5 * (H_expected + H_expected.transpose()));
  observability->eigenvalues = eig.eigenvalues();
  observability->eigenvectors = eig.eigenvectors();
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  observability->rank = 0;
  for (int k = 0; k < 6; ++k) {
    if (eig.eigenvalues()[k] > 1e-12 * largest) ++observability->rank;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 5, 5>> data_part(
      H_expected.bottomRightCorner<5, 5>());
  const double smallest = data_part.eigenvalues()[0];
  observability->condition_number = smallest > 0.0 ? data_part.eigenvalues()[4] / smallest
                                                   : std::numeric_limits<double>::infinity();
}

}  // namespace vfe
