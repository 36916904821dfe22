// The moving samples of a log in structure-of-arrays form, and the one-pass moments the normal
// equations need.
//
// With z = (v_B, w_B), the seed's residual rows y,z of Rbar_VB (v_B + w_B x l_B) = Tyz z are linear
// in z, and so are the Jacobians H1, H2. For weights that are the same for every sample, the
// stacked normal equations therefore depend on the data only through the 6x6 second moment sum(z
// z^T) (nhc_normal_equations.h). Robust (Huber) weights differ per sample, so each iteration
// rebuilds the weighted moment in one pass.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "estimator/imu_sample.h"

namespace vfe {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct WeightedMoments {
  Matrix6d S = Matrix6d::Zero();          // sum rho_i z_i z_i^T
  double n = 0.0;                         // sum rho_i
  Matrix6d S_squared = Matrix6d::Zero();  // sum rho_i^2 z_i z_i^T (only when requested)
  double n_squared = 0.0;                 // sum rho_i^2
  double sum_rho_mahalanobis2 = 0.0;      // sum rho_i r_i^T W r_i
};

class SampleSet {
 public:
  // Keeps the samples with |v_B| >= min_speed_mps. Returns false and names the first non-finite
  // sample in *error.
  bool Assign(const ImuLog& log, double min_speed_mps, std::string* error);

  std::size_t size() const { return size_; }
  const double* column(int k) const { return columns_[k].data(); }  // k: vx, vy, vz, wx, wy, wz

  // sum z z^T over the samples; *sum_z (if given) receives sum z.
  Matrix6d SecondMoment(Eigen::Matrix<double, 6, 1>* sum_z = nullptr) const;

  // Huber IRLS weights rho_i = min(1, k / m_i), m_i = sqrt(r_i^T W r_i), r_i = Tyz z_i, and the
  // weighted moments.
  WeightedMoments HuberMoments(const Eigen::Matrix<double, 2, 6>& Tyz, const Eigen::Matrix2d& W,
                               double k, bool with_squared) const;

 private:
  std::size_t size_ = 0;
  std::vector<double> columns_[6];
};

}  // namespace vfe
