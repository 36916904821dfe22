// The moving samples of a log in structure-of-arrays form, and the one-pass moments the normal
// equations need.
//
// Per sample the estimator uses the augmented data vector (docs/vehicle_terms_derivation.txt)
//   z = (v_B, w_B, u_B, s f_x, s w_z(V)^2, s a_y^2, a_y w_x(V)),  s = |v_B + w_B x lbar_B| the
//   speed of Vo at the lever arm lbar_B the features were built with, u_B = s L[s w_B] the slip
//   regressor (L the tyres' relaxation lag; s^2 w_B without it), f_x = a_x + c_d s^2 the tyres'
//   longitudinal force per unit mass less the rolling resistance (a_x the smoothed rate of change
//   of s, c_d the aerodynamic drag, SetAeroDrag), w_z(V) = zbar_B . w_B the yaw rate about V's z
//   axis zbar_B the features were built with, a_y = s w_z(V),
// w_x(V) = xbar_B . w_B the roll rate about V's x axis xbar_B, 13 numbers. The seed's residual rows
// y,z of Rbar_VB (v_B + w_B x l_B), plus the vehicle-dynamics terms K_y u_z(V), -K_z (s f_x + a_r
// v_x(V)), -x_pc (w_y(V) - beta w_z(V) - gamma s w_z(V)^2) , -K_c s a_y^2, -K_d s w_z(V)^2 and -K_r
// a_y w_x(V) (ModelConstants: a_r, beta, gamma), is Tyz z: linear in z, and so are the Jacobians.
// For weights that are the same for every sample, the stacked normal equations therefore depend on
// the data only through the 13x13 second moment sum(z z^T) (nhc_normal_equations.h). Robust (Huber)
// weights differ per sample, so each iteration rebuilds the weighted moment in one pass.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "estimator/imu_sample.h"
#include "estimator/uninitialized_vector.h"

namespace vfe {

// z = (v_B, w_B, s L[s w_B], s f_x, s w_z(V)^2, s a_y^2, a_y w_x(V)), L the tyre-relaxation lag
// (SampleSet::Assign).
inline constexpr int kDataDim = 13;
// Standard gravity, m/s^2.
inline constexpr double kGravityMps2 = 9.80665;
// The exponent p of the tyres' cornering stiffness against their load, C_alpha ~ F_z^p, in the slip
// regressor's load factor (VehicleDynamicsOptions::rear_load_transfer_s2pm): Pacejka's K_y = pky1
// F_z0 sin(2 atan(F_z / (pky2 F_z0))) (Tyre and Vehicle Dynamics, 2012, sec. 4.3.2) with pky2 1.7
// at 0.8 of the rated load gives 0.6.
inline constexpr double kCorneringStiffnessLoadExponent = 0.6;
// The rear load fraction q = 1 + eps a_x is kept at or above this (a_x beyond about 1 g).
inline constexpr double kMinRearLoadFraction = 0.5;
// The lateral acceleration the rear slip follows, a_y q^-p (1 + kappa (a_y / (g q))^2), q = 1 + eps
// a_x (at least kMinRearLoadFraction): the slip regressor's law (VehicleDynamicsOptions'
// tyre_saturation and rear_load_transfer_s2pm), which SampleSet builds vectorised, for the
// kinematic truths that follow it.
inline double SlipLateralAccel(double a_y_mps2, double a_x_mps2, double kappa, double eps_s2pm) {
  const double q = std::max(kMinRearLoadFraction, 1.0 + eps_s2pm * a_x_mps2);
  const double u = a_y_mps2 / (kGravityMps2 * q);
  return a_y_mps2 * std::pow(q, -kCorneringStiffnessLoadExponent) * (1.0 + kappa * u * u);
}
// The vehicle-dynamics terms k = (K_y, K_z, x_pc, K_c, K_d, K_r) (docs/vehicle_terms.md).
inline constexpr int kVehicleTermCount = 6;
// x = (e, l_B, k).
inline constexpr int kParamDim = 6 + kVehicleTermCount;
using VehicleTerms = Eigen::Matrix<double, kVehicleTermCount, 1>;
// The constants of the measurement model in one linearisation (not parameters): the squat term's
// drive resistance a_r (m/s^2), and what the pitch-centre term's pitch rate leaves out of w_y(V):
// beta, the share of the yaw rate (beta = sum w_y w_z / sum w_z^2 over the samples at the current
// Rbar_VB: a roll error delta turns delta w_z into w_y(V) and the slip into the vertical, both
// along w_z; removing w_z's share keeps x_pc, and the pitch it confounds, off them), and gamma, the
// body roll's share: a body rolled by phi = gamma a_y in a turn turns its yaw rate into phi w_z =
// gamma s w_z^2 about its own y axis, a pitch rate that is not the suspension's pitching (it
// has the same sign in left and right turns, so it has a mean, which x_pc would turn into a
// vertical velocity and the pitch would take up).
struct ModelConstants {
  // a_r: the drive resistance's speed-independent part a_0; its drag c_d s^2 is in column 9's s f_x
  double drive_resistance_mps2 = 0.0;
  double pitch_rate_yaw_share = 0.0;
  double pitch_rate_roll_share = 0.0;  // gamma, rad per m/s^2
};
using DataMatrix = Eigen::Matrix<double, kDataDim, kDataDim>;
using DataVector = Eigen::Matrix<double, kDataDim, 1>;
using ParamMatrix = Eigen::Matrix<double, kParamDim, kParamDim>;
using ParamVector = Eigen::Matrix<double, kParamDim, 1>;
using ResidualMatrix = Eigen::Matrix<double, 2, kDataDim>;  // r = Tyz z

struct WeightedMoments {
  DataMatrix S = DataMatrix::Zero();          // sum rho_i z_i z_i^T
  double n = 0.0;                             // sum rho_i
  DataMatrix S_squared = DataMatrix::Zero();  // sum rho_i^2 z_i z_i^T (only when requested)
  double n_squared = 0.0;                     // sum rho_i^2
  double sum_rho_mahalanobis2 = 0.0;          // sum rho_i r_i^T W r_i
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
  // The cornering features use w_z(V) = zbar_B . w_B and w_x(V) = xbar_B . w_B, zbar_B and xbar_B
  // V's z and x axes in B (unit; rows z and x of Rbar_VB); in s w_z(V)^2 and s a_y^2, w_z(V)'s
  // local quadratic fit over the samples within +-cornering_half_window_s (0: each sample's own).
  // build_features false: only the v_B and w_B columns and their moments (RateMoment,
  // SumVelocity, SumRates), for a caller that knows the axes to build the features at only from
  // them; the next Rebuild builds the rest, and SecondMoment may not be called before it.
  bool Assign(const ImuLog& log, double min_speed_mps, double accel_half_window_s,
              std::string* error, const Eigen::Vector3d& lbar_B = Eigen::Vector3d::Zero(),
              const std::vector<char>& drop = {}, double relaxation_length_m = 0.0,
              const Eigen::Vector3d& zbar_B = Eigen::Vector3d::UnitZ(),
              const Eigen::Vector3d& xbar_B = Eigen::Vector3d::UnitX(),
              double tyre_saturation = 0.0, double cornering_half_window_s = 0.0,
              bool build_features = true);

  // The same as Assign with the log, speed limit, window and relaxation length of the last
  // successful Assign (kept in the set's own copy of the log, so the log itself is not needed),
  // at a new feature lever arm, vertical axis and drop mask: what the estimator's feature rounds
  // redo, without validating the log and finding the a_x windows again. At the samples, lever arm
  // and axes of the last build only the slip regressor is rebuilt (for a new SetTyreSaturation or
  // SetRelaxationLength).
  void Rebuild(const Eigen::Vector3d& lbar_B, const std::vector<char>& drop,
               const Eigen::Vector3d& zbar_B = Eigen::Vector3d::UnitZ(),
               const Eigen::Vector3d& xbar_B = Eigen::Vector3d::UnitX());
  // The tyres' saturation kappa the next Rebuild builds the slip regressor with (Assign's
  // tyre_saturation until then).
  void SetTyreSaturation(double kappa) { log_.tyre_saturation = kappa; }
  // The tyres' relaxation length the next Rebuild lags the slip regressor by (Assign's until then).
  void SetRelaxationLength(double sigma_m) { log_.relaxation_length_m = sigma_m; }
  // The rear axle's load transfer eps (VehicleDynamicsOptions::rear_load_transfer_s2pm) the slip
  // regressor's factor uses from the next build on (Assign or Rebuild; kept across them; 0 until
  // set).
  void SetRearLoadTransfer(double eps_s2pm) { log_.rear_load_transfer_s2pm = eps_s2pm; }
  // The aerodynamic drag c_d (VehicleDynamicsOptions::aero_drag_prior_mean_per_m) in the squat's
  // force f_x = a_x + c_d s^2 from the next full build on (Assign or Rebuild; 0 until set).
  void SetAeroDrag(double c_d_per_m) { log_.aero_drag_per_m = c_d_per_m; }
  // sum (s a_x)^2 over the samples: column 9's moment without the drag's share, the signal that
  // tells the squat K_z from the mounting's pitch (a constant speed's c_d s^3 does not).
  double AccelMoment() const;

  std::size_t size() const { return size_; }
  // k: vx, vy, vz, wx, wy, wz, ux, uy, uz, s f_x, s w_z(V)^2, s a_y^2, a_y w_x(V).
  const double* column(int k) const { return columns_[k].data(); }
  double time(std::size_t i) const { return log_.t[log_index_[i]]; }
  std::size_t log_index(std::size_t i) const { return log_index_[i]; }
  const NoiseSums& noise_sums() const { return noise_sums_; }

  // Keeps sample i where keep[i] (size() entries), in order; the noise sums follow.
  void Keep(const std::vector<char>& keep);

  // sum z z^T over the samples; *sum_z (if given) receives sum z.
  DataMatrix SecondMoment(DataVector* sum_z = nullptr) const;
  // S, SecondMoment() of these samples before a Rebuild that changed the slip regressor alone
  // (its saturation, load transfer or relaxation length), with the entries that involve the slip
  // regressor summed again: bit-identical to SecondMoment() after it, at 42 of its 70 feature
  // pairs (the consider rebuilds).
  DataMatrix SlipMoment(const DataMatrix& S) const;
  // Whether the last build (Assign or Rebuild) rebuilt the slip regressor alone: the samples, lever
  // arm and axes were the build's before it.
  bool LastBuildWasSlipOnly() const { return last_build_slip_only_; }

  // sum (v_B, w_B) (v_B, w_B)^T over the samples: SecondMoment's top-left block.
  const Eigen::Matrix<double, 6, 6>& RateMoment() const { return rate_moment_; }
  // sum v_B over the samples, bit-identical to SecondMoment's sum_z head.
  Eigen::Vector3d SumVelocity() const;

  // sum w_B over the samples (kept from when the samples last changed: feature rebuilds at the
  // same samples do not change it).
  const Eigen::Vector3d& SumRates() const { return sum_w_B_; }

  // What speed variation leaves of the slip's information beside the lever arm's x: in the lateral
  // channel the slip's lag-free regressor is s^2 w_z(V) and x's is w_z(V) (w_z = zbar_B . w_B, s
  // the feature speed), so the share is 1 - (sum s^2 w_z^2)^2 / (sum w_z^2 sum s^4 w_z^2) over the
  // samples: 0 when every turn is at one speed, where only the slip regressor's lag separates them.
  double SlipSeparationBySpeed(const Eigen::Vector3d& zbar_B) const;

  // What the turns leave of the roll-axis shift's information beside the lever arm's y: in the
  // vertical channel K_r's regressor is a_y w_x(V) and y's is w_x(V), so the share is
  // 1 - (sum a w_x^2)^2 / (sum w_x^2 sum a^2 w_x^2) with a = s w_z_mean, the turns' quasi-static
  // lateral acceleration (the yaw rate's fit over the cornering window, as K_d's), at the last
  // build's axes: 0 when every turn is one way at one lateral acceleration, where only a rough
  // road's fluctuations of a_y separate them.
  double RollAxisSeparationByTurns() const;

  // Huber IRLS weights rho_i = min(1, k / m_i), m_i = sqrt(r_i^T W r_i), r_i = Tyz z_i, and the
  // weighted moments.
  WeightedMoments HuberMoments(const ResidualMatrix& Tyz, const Eigen::Matrix2d& W, double k,
                               bool with_squared) const;

  // m_i^2 = r_i^T W r_i, r_i = Tyz z_i, for every sample, into *out (resized to size()).
  void Mahalanobis2(const ResidualMatrix& Tyz, const Eigen::Matrix2d& W,
                    UninitializedVector<double>* out) const;

 private:
  // 1 - (sum q w^2)^2 / (sum w^2 sum q^2 w^2) over the kept samples, w = axis_B . w_B and q the
  // log sample's per_log value (squared if `squared`): what q's variation leaves of a regressor q w
  // beside w (SlipSeparationBySpeed, RollAxisSeparationByTurns).
  double ShareBeside(const Eigen::Vector3d& axis_B, const double* per_log, bool squared) const;
  // The kept samples of the log (moving, not in `drop`) and their v_B, w_B columns and moments
  // (nothing redone when they are the samples already kept).
  void SelectSamples(const std::vector<char>& drop);
  // The feature columns 6-12 and the noise sums at lbar_B, zbar_B and xbar_B (Rebuild).
  void BuildFeatures(const Eigen::Vector3d& lbar_B, const Eigen::Vector3d& zbar_B,
                     const Eigen::Vector3d& xbar_B);
  // noise_sums_ over the kept samples.
  void ComputeNoiseSums();
  // The sums of columns first .. first + 2 over the kept samples.
  Eigen::Vector3d SumColumns(int first) const;
  void ComputeRateMoment();  // rate_moment_ from the (padded) columns 0-5

  // The whole log in structure-of-arrays form and what depends on its times only (Assign).
  struct LogColumns {
    std::size_t size = 0;
    UninitializedVector<double> t, v[3], w[3];
    UninitializedVector<double> step_dt;        // t_i - t_{i-1} (0 for i = 0)
    UninitializedVector<std::uint32_t> lo, hi;  // the a_x window's ends per sample
    // the cornering features' yaw-rate fit window's ends per sample (empty: no fit)
    UninitializedVector<std::uint32_t> corner_lo, corner_hi;
    // the fit's weights c0..c2 of the window's sums per sample, and whether a sample keeps its own
    // value (a window of fewer than 3 samples)
    UninitializedVector<double> corner_weight[3];
    UninitializedVector<char> corner_own;
    UninitializedVector<double> inv_window_dt;  // 1 / (t_hi - t_lo); 0 for a one-sample window
    UninitializedVector<char> moving;           // |v_B| >= min speed
    double relaxation_length_m = 0.0;
    double tyre_saturation = 0.0;  // kappa of the slip regressor's saturation factor (Rebuild)
    double rear_load_transfer_s2pm = 0.0;  // eps of its load factor (SetRearLoadTransfer)
    double aero_drag_per_m = 0.0;          // c_d of the squat's force (SetAeroDrag)
  };
  LogColumns log_;
  // Per log sample (Rebuild): s, the lag gain g and the saturation factor f; scratch for u_B, s a_x
  // and the cornering features when samples are dropped.
  UninitializedVector<double> speed_, gain_, saturation_, full_[kDataDim - 6];
  // Per log sample: s w_z_mean (RollAxisSeparationByTurns).
  UninitializedVector<double> turn_accel_;

  std::size_t size_ = 0;
  UninitializedVector<double> columns_[kDataDim];
  UninitializedVector<std::size_t> log_index_, scratch_index_;
  NoiseSums noise_sums_;
  Eigen::Vector3d sum_w_B_ = Eigen::Vector3d::Zero();
  // sum over the samples of (v_B, w_B) (v_B, w_B)^T, the second moment's top-left block: like
  // sum_w_B_ kept from when the samples last changed, so that the moments of feature rebuilds at
  // the same samples sum only the 70 pairs with a feature (bit-identical to summing all 91).
  Eigen::Matrix<double, 6, 6> rate_moment_ = Eigen::Matrix<double, 6, 6>::Zero();
  // Whether columns 6-12 hold the features of the kept samples (Keep keeps them), and the lever arm
  // and axes they were built at.
  bool features_built_ = false;
  Eigen::Vector3d built_lbar_B_, built_zbar_B_, built_xbar_B_;
  double built_relaxation_length_m_ = 0.0;  // the lag gains' (gain_)
  bool last_build_slip_only_ = false;
};

}  // namespace vfe
