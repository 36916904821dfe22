// The moving samples of a log in structure-of-arrays form, and the one-pass moments the normal
// equations need.
//
// Per sample the estimator uses the augmented data vector (docs/vehicle_terms_derivation.txt)
//   z = (v_B, w_B, u_B, s a_x),  s = |v_B + w_B x lbar_B| the speed of Vo at the lever arm
//   lbar_B the features were built with, u_B = s L[s w_B] the slip regressor (L the tyres'
//   relaxation lag; s^2 w_B without it), a_x the smoothed rate of change of s,
// 10 numbers. The seed's residual rows y,z of Rbar_VB (v_B + w_B x l_B), plus the vehicle-dynamics
// terms K_y u_z(V), -K_z (s a_x + a_r v_x(V)) and -x_pc (w_y(V) - beta w_z(V)) (ModelConstants:
// a_r, beta), is Tyz z: linear in z, and so are the Jacobians.
// For weights that are the same for every sample, the stacked normal equations therefore depend on
// the data only through the 10x10 second moment sum(z z^T) (nhc_normal_equations.h). Robust (Huber)
// weights differ per sample, so each iteration rebuilds the weighted moment in one pass.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "estimator/imu_sample.h"
#include "estimator/uninitialized_vector.h"

namespace vfe {

// z = (v_B, w_B, s L[s w_B], s a_x), L the tyre-relaxation lag (SampleSet::Assign).
inline constexpr int kDataDim = 10;
// The vehicle-dynamics terms k = (K_y, K_z, x_pc) (docs/vehicle_terms.md).
inline constexpr int kVehicleTermCount = 3;
// x = (e, l_B, k).
inline constexpr int kParamDim = 6 + kVehicleTermCount;
using VehicleTerms = Eigen::Matrix<double, kVehicleTermCount, 1>;
// The constants of the measurement model in one linearisation (not parameters): the squat term's
// drive resistance a_r (m/s^2) and beta, the share of the yaw rate removed from the pitch-centre
// term's pitch rate, w_y(V) - beta w_z(V) (beta = sum w_y w_z / sum w_z^2 over the samples at the
// current Rbar_VB: a roll error delta turns delta w_z into w_y(V) and the slip into the vertical,
// both along w_z; removing w_z's share keeps x_pc, and the pitch it confounds, off them).
struct ModelConstants {
  double drive_resistance_mps2 = 0.0;
  double pitch_rate_yaw_share = 0.0;
};
using Matrix10d = Eigen::Matrix<double, kDataDim, kDataDim>;
using Vector10d = Eigen::Matrix<double, kDataDim, 1>;
using ParamMatrix = Eigen::Matrix<double, kParamDim, kParamDim>;
using ParamVector = Eigen::Matrix<double, kParamDim, 1>;
using ResidualMatrix = Eigen::Matrix<double, 2, kDataDim>;  // r = Tyz z

struct WeightedMoments {
  Matrix10d S = Matrix10d::Zero();          // sum rho_i z_i z_i^T
  double n = 0.0;                           // sum rho_i
  Matrix10d S_squared = Matrix10d::Zero();  // sum rho_i^2 z_i z_i^T (only when requested)
  double n_squared = 0.0;                   // sum rho_i^2
  double sum_rho_mahalanobis2 = 0.0;        // sum rho_i r_i^T W r_i
};

// Sums over the kept samples that the noise's expected share of the moment needs (errors in
// variables): with white gyro noise sigma_w, E[noise share of sum u u^T] = sigma_w^2 sum_s4 I, of
// sum w u^T = sigma_w^2 sum_s2 I (without lag u = s^2 w and the sums are of s^2 and s^4; with it
// each sample's share is scaled by its lag gain, SampleSet::AddNoiseSums); a_x = (s_+ - s_-) / dt_i
// from two samples dt_i apart has noise variance 2 sigma_v^2 / dt_i^2, so E[noise share of sum (s
// a_x)^2] = sigma_v^2 sum_s2_accel.
struct NoiseSums {
  double sum_s2 = 0.0;        // sum g_i s_i^2 (g_i the lag gain, 1 without lag)
  double sum_s4 = 0.0;        // sum s_i^4 g_i / (2 - g_i)
  double sum_s2_accel = 0.0;  // sum s_i^2 * 2 / dt_i^2
};

class SampleSet {
 public:
  // Keeps the samples with |v_B| >= min_speed_mps and not marked in `drop` (indexed like the log,
  // empty: none), computes the speed s = |v_B + w_B x lbar_B| of Vo and a_x of each by a central
  // difference of s over the samples nearest t - half_window_s and t + half_window_s (all samples
  // of the log, moving or not; one-sided at the ends), and the slip regressor u_B = s L[s w_B]
  // with the tyres' relaxation length (> 0: lagged over every sample of the log; 0: s^2 w_B).
  // Returns false, leaving the set empty, and names the first non-finite sample, or the first
  // whose time does not increase, in *error.
  bool Assign(const ImuLog& log, double min_speed_mps, double accel_half_window_s,
              std::string* error, const Eigen::Vector3d& lbar_B = Eigen::Vector3d::Zero(),
              const std::vector<char>& drop = {}, double relaxation_length_m = 0.0);

  // The same as Assign with the log, speed limit, window and relaxation length of the last
  // successful Assign (kept in the set's own copy of the log, so the log itself is not needed),
  // at a new feature lever arm and drop mask: what the estimator's feature rounds redo, without
  // validating the log and finding the a_x windows again.
  void Rebuild(const Eigen::Vector3d& lbar_B, const std::vector<char>& drop);

  std::size_t size() const { return size_; }
  // k: vx, vy, vz, wx, wy, wz, ux, uy, uz, s a_x.
  const double* column(int k) const { return columns_[k].data(); }
  double time(std::size_t i) const { return log_.t[log_index_[i]]; }
  std::size_t log_index(std::size_t i) const { return log_index_[i]; }
  const NoiseSums& noise_sums() const { return noise_sums_; }

  // Keeps sample i where keep[i] (size() entries), in order; the noise sums follow.
  void Keep(const std::vector<char>& keep);

  // sum z z^T over the samples; *sum_z (if given) receives sum z.
  Matrix10d SecondMoment(Vector10d* sum_z = nullptr) const;

  // sum w_B over the samples (kept from when the samples last changed: feature rebuilds at the
  // same samples do not change it).
  const Eigen::Vector3d& SumRates() const { return sum_w_B_; }

  // Huber IRLS weights rho_i = min(1, k / m_i), m_i = sqrt(r_i^T W r_i), r_i = Tyz z_i, and the
  // weighted moments.
  WeightedMoments HuberMoments(const ResidualMatrix& Tyz, const Eigen::Matrix2d& W, double k,
                               bool with_squared) const;

  // m_i^2 = r_i^T W r_i, r_i = Tyz z_i, for every sample, into *out (resized to size()).
  void Mahalanobis2(const ResidualMatrix& Tyz, const Eigen::Matrix2d& W,
                    std::vector<double>* out) const;

 private:
  // noise_sums_ over the kept samples.
  void ComputeNoiseSums();
  // The sums of columns first .. first + 2 over the kept samples.
  Eigen::Vector3d SumColumns(int first) const;

  // The whole log in structure-of-arrays form and what depends on its times only (Assign).
  struct LogColumns {
    std::size_t size = 0;
    UninitializedVector<double> t, v[3], w[3];
    UninitializedVector<double> step_dt;        // t_i - t_{i-1} (0 for i = 0)
    UninitializedVector<std::uint32_t> lo, hi;  // the a_x window's ends per sample
    UninitializedVector<double> window_dt;      // t_hi - t_lo
    UninitializedVector<char> moving;           // |v_B| >= min speed
    double relaxation_length_m = 0.0;
  };
  LogColumns log_;
  // Per log sample (Rebuild): s and the lag gain g; scratch for u_B and s a_x when samples are
  // dropped.
  UninitializedVector<double> speed_, gain_, full_[4];

  std::size_t size_ = 0;
  UninitializedVector<double> columns_[kDataDim];
  UninitializedVector<std::size_t> log_index_, scratch_index_;
  NoiseSums noise_sums_;
  Eigen::Vector3d sum_w_B_ = Eigen::Vector3d::Zero();
};

}  // namespace vfe
