#include "estimator/nhc_estimator.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "estimator/initialization.h"
#include "estimator/nhc_normal_equations.h"
#include "estimator/noise_share.h"
#include "estimator/prior_angles.h"
#include "estimator/rotation.h"
#include "estimator/sample_moments.h"
#include "estimator/score_covariance.h"

namespace vfe {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kExcitationFloorRadps = 1e-4;  // RMS rate below which nothing counts as excitation
constexpr double kDivergedLeverArmM = 1e4;
constexpr const char* kNotPositiveDefinite = "normal equations not positive definite at iteration ";
// The vehicle terms' features are rebuilt at the estimated lever arm until it moves less than this.
constexpr double kFeatureLeverToleranceM = 1e-4;
// ... and at the estimated vertical axis (row z of R_VB, the cornering features' w_z(V)) until it
// turns by less than this.
constexpr double kFeatureAxisToleranceRad = 1e-4;
// gamma's prior sigma, a roll gradient (rad per m/s^2): passenger cars roll 3-7 deg/g (Gillespie,
// Fundamentals of Vehicle Dynamics, 1992, ch. 8), 0.0053-0.0125 rad per m/s^2; twice the largest.
constexpr double kRollGradientPriorSigma = 0.025;
// K_c's regressor s a_y^2 (and K_d's s w_z^2, excited by the same turns) counts as excited when its
// RMS exceeds that of a turn at this lateral acceleration at the drive's RMS speed (below it, the
// term at the prior's sigma is K_c a_y^2 < 4e-6 rad of pitch).
constexpr double kCorneringFloorMps2 = 0.2;
constexpr int kMaxFeatureRounds = 5;
// A stalled step (ten halvings without lowering the cost) whose full Gauss-Newton step is shorter
// than this many sigmas, sqrt(dx^T H dx) = sqrt(2 decrement), converges: the estimate is that close
// to the model's minimum. (With the cornering rise, nearly a pitch on drives whose turns are all
// alike, 4 of the default experiment's 300 solves stalled 0.005-0.022 sigma from it at the
// relative test's 1e-6 of the cost.)
constexpr double kStalledStepSigmas = 0.05;
constexpr double kChi2Median2Dof = 1.3862943611198906;  // 2 ln 2
constexpr std::size_t kMedianSubsample = 16384;  // robust scale from at most this many samples

std::string Format(const char* fmt, double a) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), fmt, a);
  return buf;
}

bool PositiveOrInf(double x) { return x > 0.0 && !std::isnan(x); }

// The estimator's state during the iteration: the seed's nominal (Rbar_VB, lbar_B) and k = (K_y,
// K_z, x_pc, K_c).
struct State {
  Eigen::Matrix3d R_VB;
  Eigen::Vector3d l_B;
  VehicleTerms k;
  // beta of ModelConstants, set from the data at R_VB (PitchRateYawShare) before each step
  double pitch_rate_yaw_share = 0.0;
  // gamma of ModelConstants, set from the data at R_VB (PitchRateRollShare) with beta
  double pitch_rate_roll_share = 0.0;
};

// The drive resistance a_0 + c_d v^2 at the drive's speed v, v^2 = sum s^4 / sum s^2 over the
// samples (|v_B|), with its sigma (VehicleDynamicsOptions::aero_drag_prior_mean_per_m): the model
// has a_0 as ModelConstants' a_r and c_d s^2 in the squat's force f_x (SampleSet::SetAeroDrag);
// c_d's sigma is considered as a_r's at v^2 times it (exact at constant speed, where the drag is
// the constant pitch's; a speed change moves a share of it to K_z, which the consider leaves out).
struct DriveResistanceAtSpeed {
  double mean_mps2 = 0.0, sigma_mps2 = 0.0, speed_mps = 0.0;
};
DriveResistanceAtSpeed DriveResistance(const VehicleDynamicsOptions& vehicle,
                                       const SampleSet& samples) {
  double s2 = 0.0, s4 = 0.0;
  const double *v0 = samples.column(0), *v1 = samples.column(1), *v2 = samples.column(2);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double q = v0[i] * v0[i] + v1[i] * v1[i] + v2[i] * v2[i];
    s2 += q;
    s4 += q * q;
  }
  const double v2_mean = s2 > 0.0 ? s4 / s2 : 0.0;
  const double sigma_aero = vehicle.aero_drag_prior_sigma_per_m * v2_mean;
  return {vehicle.drive_resistance_prior_mean_mps2 + vehicle.aero_drag_prior_mean_per_m * v2_mean,
          std::hypot(vehicle.drive_resistance_prior_sigma_mps2, sigma_aero), std::sqrt(v2_mean)};
}

// The model's constants at a state (ModelConstants).
ModelConstants Constants(const EstimatorOptions& options, const State& s) {
  return {options.vehicle.drive_resistance_prior_mean_mps2, s.pitch_rate_yaw_share,
          s.pitch_rate_roll_share};
}

// beta: the share of the yaw rate in the pitch rate that a roll error delta puts there (delta
// w_z(V)) and the pitch-centre term leaves out (ModelConstants). Estimated as the regression of
// w_y(V) on w_z(V) over the samples at Rbar_VB, about their means (a steady yaw rate cannot tell a
// roll error from the body's roll in a one-way turn, phi w_z: that stays in the regressor, and beta
// is scaled by the centred share of sum w_z^2), with the roll prior as the prior of beta
// (shrinkage: a drive with little yaw-rate variation keeps beta near 0) and at most 5 prior
// sigmas.
double PitchRateYawShare(const DataMatrix& S, const Eigen::Vector3d& sum_w_B, double n,
                         const Eigen::Matrix3d& Rbar_VB, double roll_sigma_rad) {
  if (!(n > 1.0)) return 0.0;
  const Eigen::Vector3d sum_w_V = Rbar_VB * sum_w_B;
  const Eigen::Matrix3d C =
      Rbar_VB * S.block<3, 3>(3, 3) * Rbar_VB.transpose() - sum_w_V * sum_w_V.transpose() / n;
  if (!(C(2, 2) > 0.0)) return 0.0;
  // w_y's variance about beta w_z per sample, the noise of the regression
  const double var_y = std::max(0.0, C(1, 1) - C(1, 2) * C(1, 2) / C(2, 2)) / n;
  const double prior = std::isinf(roll_sigma_rad) ? 0.0 : var_y / (roll_sigma_rad * roll_sigma_rad);
  // Removing beta w_z also removes beta times the mean yaw rate, which the fluctuations do not
  // measure: a turn mostly one way keeps only the centred share of beta.
  const double centred_share = C(2, 2) / (C(2, 2) + sum_w_V[2] * sum_w_V[2] / n);
  const double beta = centred_share * C(1, 2) / (C(2, 2) + prior);
  const double bound = std::isinf(roll_sigma_rad) ? kInf : 5.0 * roll_sigma_rad;
  return std::clamp(beta, -bound, bound);
}

// gamma: the body roll's share of the pitch rate w_y(V) - beta w_z(V) (ModelConstants), the
// regression on the feature s w_z(V)^2 over the samples through the origin (the share has a mean:
// it is the mean that matters), with a roll-gradient prior (kRollGradientPriorSigma) as shrinkage
// and at most 5 of its sigmas. A drive without turns has no feature and keeps gamma near 0.
double PitchRateRollShare(const DataMatrix& S, double n, const Eigen::Matrix3d& Rbar_VB,
                          double beta) {
  if (!(n > 1.0) || !(S(10, 10) > 0.0)) return 0.0;
  const Eigen::Vector3d r = Rbar_VB.row(1).transpose() - beta * Rbar_VB.row(2).transpose();
  const double yy = r.dot(S.block<3, 3>(3, 3) * r), yf = r.dot(S.block<3, 1>(3, 10));
  const double var_y = std::max(0.0, yy - yf * yf / S(10, 10)) / n;
  const double gamma =
      yf / (S(10, 10) + var_y / (kRollGradientPriorSigma * kRollGradientPriorSigma));
  return std::clamp(gamma, -5.0 * kRollGradientPriorSigma, 5.0 * kRollGradientPriorSigma);
}

// Which vehicle-dynamics terms the step holds at their prior means (true: held).
using TermMask = std::array<bool, kVehicleTermCount>;

// Prior information and gradient in the coordinates (e, l_B, k) at the state (see
// Prior and VehicleDynamicsOptions in the header).
struct PriorTerms {
  ParamMatrix H = ParamMatrix::Zero();
  ParamVector g = ParamVector::Zero();
  double cost = 0.0;
};

VehicleTerms VehiclePriorMean(const EstimatorOptions& o) {
  return {
      o.vehicle.K_y_prior_mean, o.vehicle.K_z_prior_mean,   o.vehicle.pitch_centre_x_prior_mean_m,
      o.vehicle.K_c_prior_mean, o.vehicle.K_d_prior_mean_m, o.vehicle.K_r_prior_mean_s2};
}
VehicleTerms VehiclePriorSigma(const EstimatorOptions& o) {
  return {o.vehicle.K_y_prior_sigma,
          o.vehicle.K_z_prior_sigma,
          o.vehicle.pitch_centre_x_prior_sigma_m,
          o.vehicle.K_c_prior_sigma,
          o.vehicle.K_d_prior_sigma_m,
          o.vehicle.K_r_prior_sigma_s2};
}

PriorTerms BuildPrior(const EstimatorOptions& options, const Eigen::Matrix3d& R0_VB,
                      const State& s) {
  PriorTerms p;
  const Eigen::Vector3d d = PriorAngles(s.R_VB, R0_VB);
  const Eigen::Matrix3d D = PriorAnglesJacobian(s.R_VB, R0_VB);
  const double angle_sigma[3] = {options.prior.roll_sigma_rad, options.prior.pitch_sigma_rad,
                                 options.prior.yaw_sigma_rad};
  for (int k = 0; k < 3; ++k) {
    if (std::isinf(angle_sigma[k])) continue;
    const double w = 1.0 / (angle_sigma[k] * angle_sigma[k]);
    const Eigen::Vector3d row = D.row(k).transpose();
    p.H.topLeftCorner<3, 3>() += w * row * row.transpose();
    p.g.head<3>() += w * d[k] * row;
    p.cost += 0.5 * w * d[k] * d[k];
  }
  Eigen::Matrix<double, 3 + kVehicleTermCount, 1> dx, sigma;
  dx << s.l_B - options.nominal_l_B, s.k - VehiclePriorMean(options);
  sigma << options.prior.lever_arm_sigma_m, VehiclePriorSigma(options);
  for (int k = 0; k < 3 + kVehicleTermCount; ++k) {
    if (std::isinf(sigma[k])) continue;
    const double w = 1.0 / (sigma[k] * sigma[k]);
    p.H(3 + k, 3 + k) += w;
    p.g[3 + k] += w * dx[k];
    p.cost += 0.5 * w * dx[k] * dx[k];
  }
  return p;
}

// The noise's expected share of the moment S (errors in variables, sample_moments.h NoiseSums),
// for `weight` times the samples' sums (Huber: the weighted count over the count). The share of
// the vehicle terms' regressors (s^2 w_B, s a_x) is capped at half of the measured moment: their
// parameters are always estimated (they have priors), so the corrected moment must stay positive
// there; a drive whose regressor is mostly noise keeps a little information and K rests on its
// prior. (The lever-arm block is not capped: undetermined lever directions leave the step.)
DataMatrix NoiseMoment(const NoiseModel& noise, const NoiseSums& sums, double n, double weight,
                       const DataMatrix& S) {
  const double sv2 = noise.velocity_sigma_mps * noise.velocity_sigma_mps;
  const double sw2 = noise.gyro_sigma_radps * noise.gyro_sigma_radps;
  DataMatrix N = DataMatrix::Zero();
  for (int j = 0; j < 3; ++j) {
    N(j, j) = n * sv2;
    N(3 + j, 3 + j) = n * sw2;
    const double share = weight * sums.sum_s4 * sw2;
    const double cap = share > 0.5 * S(6 + j, 6 + j) ? 0.5 * S(6 + j, 6 + j) / share : 1.0;
    N(6 + j, 6 + j) = cap * share;
    N(3 + j, 6 + j) = N(6 + j, 3 + j) = cap * weight * sums.sum_s2 * sw2;
  }
  const double share_f = weight * sums.sum_s2_accel * sv2;
  N(9, 9) = std::min(share_f, 0.5 * S(9, 9));
  return N;
}

// Whether the drive's lateral acceleration stays below the cornering floor: sum u_z(V)^2 <=
// kCorneringFloorMps2^2 sum s^2, u_z(V) = zbar_B . u_B ~ s a_y the slip regressor's (u = s L[s
// w_B]), sum |v_B|^2 ~ sum s^2. The rear axle is the point without lateral velocity when the tyres
// corner; under the yaw a rough road's kicks give a straight the car turns about a point nearer its
// centre of mass (ISO 8608 class C straight, a_y 0.06 m/s^2 RMS: the rear axle's lateral velocity
// is 0.8-1.9 m times the yaw rate in every band from 0.1 to 10 Hz, where the car's K_y v^2 is 0.6
// m; docs/vehicle_terms.md, "Realistic drives"). Below the floor neither the slip nor the lever
// arm's x is determined by the yaw rate.
bool BelowCorneringFloor(const DataMatrix& S, const Eigen::Vector3d& zbar_B) {
  const double sum_v2 = S(0, 0) + S(1, 1) + S(2, 2);
  return zbar_B.transpose() * S.block<3, 3>(6, 6) * zbar_B <=
         sum_v2 * kCorneringFloorMps2 * kCorneringFloorMps2;
}

// Whether the regressor of vehicle term t carries more signal than noise: its measured second
// moment exceeds twice the noise's expected share (NoiseMoment), i.e. the noise does not reach the
// cap (K_z's: accel_moment, sum (s a_x)^2 without the drag's share, SampleSet::AccelMoment). A
// noise-free input (EstimatorOptions::noise_free_input) is all signal: its moment is compared with
// the share a noisy one would add, so a prediction classifies as the noisy solve would. (A
// constant-speed drive's a_x, a central difference of the measured speed, is almost pure noise:
// left free, K_z would fit the noise, attenuated and spuriously "determined".) The pitch-centre
// term's regressor is the pitch rate, tested with the lever arm's excitation test, and the
// roll-axis shift's is left to ClassifyVehicleTerm; the cornering terms', s a_y^2 and s w_z^2,
// against a floor (kCorneringFloorMps2: their noise share is negligible). The slip's regressor is
// also held to that floor (BelowCorneringFloor): K_y v a_y is the tyres' steady-state cornering
// compliance, and the yaw a rough road's kicks give a straight is not cornering (on an ISO 8608
// class C straight K_y came out 0.0014 s^2/m "from the data" and x_V 1.1 m off with sigma 0.07 m).
bool VehicleRegressorExcited(const EstimatorOptions& options, const NoiseSums& sums, double weight,
                             const DataMatrix& S, double accel_moment,
                             const Eigen::Vector3d& zbar_B, int t) {
  if (t == 2 || t == 5) return true;
  if (t >= 3) {
    const double sum_v2 = S(0, 0) + S(1, 1) + S(2, 2);  // ~ sum s^2
    const double a4 = std::pow(kCorneringFloorMps2, 4);
    return S(11, 11) > sum_v2 * a4;  // K_d's s w_z^2 is excited by the same turns
  }
  if (t == 0 && BelowCorneringFloor(S, zbar_B)) return false;
  const double sv2 = options.noise.velocity_sigma_mps * options.noise.velocity_sigma_mps;
  const double sw2 = options.noise.gyro_sigma_radps * options.noise.gyro_sigma_radps;
  double moment = 0.0, share = 0.0;
  if (t == 0) {
    for (int j = 0; j < 3; ++j) {
      moment += S(6 + j, 6 + j);
      share += weight * sums.sum_s4 * sw2;
    }
  } else {
    moment = weight * accel_moment;  // s a_x's, without the drag's c_d s^3 (SampleSet)
    share = weight * sums.sum_s2_accel * sv2;
  }
  return options.noise_free_input ? moment > share : moment > 2.0 * share;
}

// The moment the estimating equations use: the measured one less the noise's expected share, or
// the measured one itself when the input is noise-free (EstimatorOptions::noise_free_input). With
// EstimatorOptions::scale_noise_share the share is scaled down where the log varies less than its
// stated noise allows (NoiseShareScale; the scale in *scale when given).
DataMatrix CorrectedMoment(const EstimatorOptions& options, const NoiseSums& sums, double n,
                           double weight, const DataMatrix& S, double* scale = nullptr) {
  if (scale != nullptr) *scale = 1.0;
  if (options.noise_free_input) return S;
  const DataMatrix N = NoiseMoment(options.noise, sums, n, weight, S);
  const double c = options.scale_noise_share ? NoiseShareScale(S, N) : 1.0;
  if (scale != nullptr) *scale = c;
  return S - c * N;
}

// Everything one linearisation gives: the normal equations used for the step and the subspace they
// determine.
struct Linearisation {
  Eigen::Matrix2d W;
  NormalEquations fit;  // from the noise-corrected moment, roll column at its expected value 0
  PriorTerms prior;
  LeverArmExcitation lever;  // which lever-arm directions the data determine
  // kParamDim x p: the directions the step may move (orthonormal)
  Eigen::MatrixXd basis;
  // kParamDim x (kParamDim - p): the directions held (orthonormal complement)
  Eigen::MatrixXd held;
  std::array<bool, 6> from_data{};
};

// basis with roll's direction among its columns (appended if roll is held).
Eigen::MatrixXd WithRoll(const Eigen::MatrixXd& basis) {
  for (Eigen::Index j = 0; j < basis.cols(); ++j)
    if (std::abs(basis(0, j)) > 0.5) return basis;
  Eigen::MatrixXd out(basis.rows(), basis.cols() + 1);
  out << basis, ParamVector::Unit(0);
  return out;
}

Linearisation Linearise(const EstimatorOptions& options, const Eigen::Matrix3d& R0_VB,
                        const State& s, const DataMatrix& S, double n, const NoiseSums& sums,
                        double n_samples, const TermMask& held_terms) {
  Linearisation lin;
  lin.W = ResidualCovariance(options.noise.velocity_sigma_mps, options.noise.gyro_sigma_radps,
                             options.noise.nhc_sigma_mps, s.R_VB, s.l_B)
              .inverse();
  // Errors in variables: gyro (and velocity) noise inflate S by their expected share; removing it
  // keeps the lever arm from being pulled towards zero (CONVENTIONS fact 3).
  const DataMatrix S_fit = CorrectedMoment(options, sums, n, n / n_samples, S);
  lin.fit = BuildNormalEquations(S_fit, s.R_VB, s.l_B, s.k, Constants(options, s), lin.W,
                                 /*expected_roll=*/true);
  lin.prior = BuildPrior(options, R0_VB, s);

  DataMatrix S_threshold = DataMatrix::Zero();
  const double sw2 = options.noise.gyro_sigma_radps * options.noise.gyro_sigma_radps;
  S_threshold.block<3, 3>(3, 3).diagonal().setConstant(
      options.excitation_sigmas * std::sqrt(2.0 * n) * sw2 +
      n * kExcitationFloorRadps * kExcitationFloorRadps);
  // The yaw rate excites the lever arm's x (lateral velocity x w_z(V), CONVENTIONS fact 3) only in
  // turns (BelowCorneringFloor): below the floor its share, times max_variance_inflation, is in the
  // threshold, so x is determined there only where the yaw rate's (biased) share of its
  // information is below 1 / max_variance_inflation. With the share alone in the threshold, the
  // pitch rate's last 1 % beyond the pitch centre's (x_pc w_y(V) is x's vertical regressor) passed
  // it, and the fit, which uses the yaw rate, put x_V 1.0 m off with its sigma 0.19 m in 67 of 100
  // trials of a class C straight.
  const Eigen::Vector3d zbar_B = s.R_VB.row(2).transpose();
  if (BelowCorneringFloor(S, zbar_B)) {
    const double yaw_moment = zbar_B.transpose() * S.block<3, 3>(3, 3) * zbar_B;
    S_threshold.block<3, 3>(3, 3) +=
        options.max_variance_inflation * yaw_moment * zbar_B * zbar_B.transpose();
  }
  const ParamMatrix H_threshold =
      BuildNormalEquations(S_threshold, s.R_VB, s.l_B, s.k, Constants(options, s), lin.W, true).H;
  // The lever arm's information net of the vehicle terms estimated alongside (Schur complement
  // over them, with their priors): the pitch centre's regressor w_y(V) is the lever arm's x in the
  // vertical, so where x_pc is free that share is not the lever arm's.
  Matrix6d H_lever = lin.fit.H.topLeftCorner<6, 6>();
  {
    std::vector<int> free;
    for (int t = 0; t < kVehicleTermCount; ++t)
      if (!held_terms[t]) free.push_back(6 + t);
    if (!free.empty()) {
      const int f = static_cast<int>(free.size());
      Eigen::MatrixXd H_kk(f, f), H_lk(6, f);
      for (int a = 0; a < f; ++a) {
        H_lk.col(a) = lin.fit.H.block<6, 1>(0, free[a]);
        for (int b = 0; b < f; ++b)
          H_kk(a, b) = lin.fit.H(free[a], free[b]) + lin.prior.H(free[a], free[b]);
      }
      H_lever -= H_lk * H_kk.ldlt().solve(H_lk.transpose());
    }
  }
  lin.lever = AnalyzeLeverArmExcitation(H_lever, H_threshold.topLeftCorner<6, 6>(), s.R_VB,
                                        options.max_variance_inflation);

  // Step directions: roll only if a prior holds it; pitch, yaw always; the lever-arm directions the
  // data determine, plus the others where a prior gives them information; the vehicle terms not
  // held.
  std::vector<ParamVector> dirs;
  if (!std::isinf(options.prior.roll_sigma_rad)) dirs.push_back(ParamVector::Unit(0));
  dirs.push_back(ParamVector::Unit(1));
  dirs.push_back(ParamVector::Unit(2));
  lin.from_data = {false, true, true, false, false, false};
  for (Eigen::Index j = 0; j < lin.lever.determined_B.cols(); ++j) {
    ParamVector d = ParamVector::Zero();
    d.segment<3>(3) = lin.lever.determined_B.col(j);
    dirs.push_back(d);
  }
  std::vector<ParamVector> held;
  if (std::isinf(options.prior.roll_sigma_rad)) held.push_back(ParamVector::Unit(0));
  for (Eigen::Index j = 0; j < lin.lever.undetermined_B.cols(); ++j) {
    const Eigen::Vector3d u = lin.lever.undetermined_B.col(j);
    ParamVector d = ParamVector::Zero();
    d.segment<3>(3) = u;
    (u.dot(lin.prior.H.block<3, 3>(3, 3) * u) > 0.0 ? dirs : held).push_back(d);
  }
  for (int k = 0; k < 3; ++k) {
    double along_held = 0.0;
    for (Eigen::Index j = 0; j < lin.lever.undetermined_B.cols(); ++j)
      along_held += std::abs(lin.lever.undetermined_B(k, j));
    lin.from_data[3 + k] = along_held < 1e-6;
  }
  // x_pc's regressor is w_y(V), noise-corrected like the lever arm's: without pitch-rate
  // excitation above the noise's fluctuation (the lever arm's test) it stays at its prior.
  TermMask hold = held_terms;
  hold[2] = hold[2] || !(lin.fit.H(8, 8) > H_threshold(8, 8));
  for (int t = 0; t < kVehicleTermCount; ++t)
    (hold[t] ? held : dirs).push_back(ParamVector::Unit(6 + t));
  lin.basis.resize(kParamDim, static_cast<Eigen::Index>(dirs.size()));
  for (std::size_t j = 0; j < dirs.size(); ++j) lin.basis.col(j) = dirs[j];
  lin.held.resize(kParamDim, static_cast<Eigen::Index>(held.size()));
  for (std::size_t j = 0; j < held.size(); ++j) lin.held.col(j) = held[j];
  return lin;
}

void Apply(const ParamVector& dx, State* s) {
  s->R_VB = Euler312(dx.head<3>()) * s->R_VB;  // seed: Rbar_VB <- euler312(e_hat) Rbar_VB
  s->l_B += dx.segment<3>(3);
  s->k += dx.tail<kVehicleTermCount>();
}

EstimatorSummary Failure(Status status, const std::string& message,
                         const EstimatorSummary& partial) {
  EstimatorSummary summary = partial;
  summary.status = status;
  summary.message = message;
  summary.covariance.setConstant(kNaN);
  summary.covariance.diagonal().setConstant(kInf);
  summary.covariance_full.setConstant(kNaN);
  summary.covariance_full.diagonal().setConstant(kInf);
  summary.noise_covariance = summary.covariance;
  summary.sigma.setConstant(kInf);
  summary.vehicle.sigma.setConstant(kInf);
  summary.observability.determined.fill(false);
  summary.observability.from_data.fill(false);
  summary.observability.unobservable.clear();
  summary.observability.weak.clear();
  return summary;
}

// The moment the iteration uses at a state: fixed weights use the one-pass moment; Huber reweights
// every iteration.
WeightedMoments MomentsAt(const EstimatorOptions& options, const SampleSet& samples,
                          const DataMatrix& S_raw, const State& at, bool with_squared) {
  if (!options.robust) {
    WeightedMoments m;
    m.S = S_raw;
    m.n = static_cast<double>(samples.size());
    m.S_squared = S_raw;
    m.n_squared = m.n;
    return m;
  }
  const Eigen::Matrix2d W =
      ResidualCovariance(options.noise.velocity_sigma_mps, options.noise.gyro_sigma_radps,
                         options.noise.nhc_sigma_mps, at.R_VB, at.l_B)
          .inverse();
  return samples.HuberMoments(ResidualMap(at.R_VB, at.l_B, at.k, Constants(options, at)), W,
                              options.huber_threshold, with_squared);
}

struct IterationResult {
  Status status = Status::kMaxIterations;
  int iterations = 0;
  std::string error;
  // diverged because the reduced normal equations were not positive definite (Solve's retry)
  bool not_positive_definite = false;
};

// Gauss-Newton from *s to convergence on the samples (moment S_raw).
IterationResult Iterate(const EstimatorOptions& options, const Eigen::Matrix3d& R0_VB,
                        const SampleSet& samples, const DataMatrix& S_raw,
                        const TermMask& held_terms, State* s) {
  IterationResult result;
  const double n_raw = static_cast<double>(samples.size());
  const NoiseSums& sums = samples.noise_sums();
  const Eigen::Vector3d sum_w_B = samples.SumRates();
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    result.iterations = iteration;
    s->pitch_rate_yaw_share =
        PitchRateYawShare(S_raw, sum_w_B, n_raw, s->R_VB, options.prior.roll_sigma_rad);
    s->pitch_rate_roll_share = PitchRateRollShare(S_raw, n_raw, s->R_VB, s->pitch_rate_yaw_share);
    const WeightedMoments m = MomentsAt(options, samples, S_raw, *s, false);
    const Linearisation lin = Linearise(options, R0_VB, *s, m.S, m.n, sums, n_raw, held_terms);
    const ParamMatrix H = lin.fit.H + lin.prior.H;
    const ParamVector g = lin.fit.g + lin.prior.g;
    const Eigen::MatrixXd& B = lin.basis;
    const Eigen::LDLT<Eigen::MatrixXd> reduced(B.transpose() * H * B);
    if (reduced.info() != Eigen::Success || !reduced.isPositive()) {
      result.status = Status::kDiverged;
      result.error = kNotPositiveDefinite + std::to_string(iteration);
      result.not_positive_definite = true;
      return result;
    }
    ParamVector dx = -B * reduced.solve(B.transpose() * g);
    const double cost0 = lin.fit.cost + lin.prior.cost;
    // The Gauss-Newton decrement: the cost the step is predicted to remove.
    const double decrement = -0.5 * g.dot(dx);
    bool stalled = false;  // no step along dx lowers the cost: the minimum within round-off
    if (!options.robust) {
      // Step halving on the linearisation's own cost (weights held), O(1) through the moment. The
      // data carry no roll gradient (expected_roll), so their cost is taken with the roll step left
      // out: the merit's slope along dx is then the step's own g.dx. With the data's roll
      // dependence in it the cost rose along steps the normal equations took, and a solve whose
      // roll prior is off-centre stalled at max_iterations (4 of 100 plan_example.toml trials).
      const DataMatrix S_fit = CorrectedMoment(options, sums, n_raw, 1.0, S_raw);
      for (int halving = 0; halving < 30; ++halving) {
        State trial = *s, trial_fit = *s;
        Apply(dx, &trial);
        ParamVector dx_fit = dx;
        dx_fit[0] = 0.0;
        Apply(dx_fit, &trial_fit);
        const double cost = BuildNormalEquations(S_fit, trial_fit.R_VB, trial_fit.l_B, trial_fit.k,
                                                 Constants(options, trial_fit), lin.W, true)
                                .cost +
                            BuildPrior(options, R0_VB, trial).cost;
        // Ten halvings: the quadratic model no longer predicts the cost, which is flat at its
        // minimum within round-off.
        stalled = halving >= 10;
        if (cost <= cost0 + 1e-12 * std::abs(cost0) || dx.lpNorm<Eigen::Infinity>() < 1e-9) break;
        dx *= 0.5;
      }
    }
    Apply(dx, s);
    if (!s->R_VB.allFinite() || !s->l_B.allFinite() || !s->k.allFinite() ||
        s->l_B.norm() > kDivergedLeverArmM) {
      result.status = Status::kDiverged;
      result.error =
          "the lever arm ran away (|l_B| > 1e4 m) at iteration " + std::to_string(iteration);
      return result;
    }
    if ((dx.head<3>().lpNorm<Eigen::Infinity>() < options.angle_tolerance_rad &&
         dx.segment<3>(3).lpNorm<Eigen::Infinity>() < options.lever_arm_tolerance_m &&
         dx.segment<2>(6).lpNorm<Eigen::Infinity>() < options.vehicle_term_tolerance_s2pm &&
         std::abs(dx[8]) < options.lever_arm_tolerance_m &&
         std::abs(dx[9]) < options.vehicle_term_tolerance_s2pm) ||
        decrement <= options.decrement_tolerance * (1.0 + std::abs(cost0)) ||
        (stalled && (decrement <= 1e3 * options.decrement_tolerance * (1.0 + std::abs(cost0)) ||
                     decrement <= 0.5 * kStalledStepSigmas * kStalledStepSigmas))) {
      result.status = Status::kConverged;
      return result;
    }
  }
  return result;
}

// Screens the samples at the state: rejects those whose whitened residual exceeds the threshold in
// robust sigmas (OutlierOptions). Returns the number rejected.
int ScreenOutliers(const EstimatorOptions& options, const State& s, SampleSet* samples,
                   std::vector<double>* rejected_times, std::vector<char>* rejected_log,
                   double* robust_sigma) {
  const Eigen::Matrix2d W =
      ResidualCovariance(options.noise.velocity_sigma_mps, options.noise.gyro_sigma_radps,
                         options.noise.nhc_sigma_mps, s.R_VB, s.l_B)
          .inverse();
  UninitializedVector<double> m2;
  samples->Mahalanobis2(ResidualMap(s.R_VB, s.l_B, s.k, Constants(options, s)), W, &m2);
  const std::size_t n = m2.size();
  const std::size_t stride = std::max<std::size_t>(1, n / kMedianSubsample);
  std::vector<double> sub;
  sub.reserve(n / stride + 1);
  for (std::size_t i = 0; i < n; i += stride) sub.push_back(m2[i]);
  std::nth_element(sub.begin(), sub.begin() + static_cast<std::ptrdiff_t>(sub.size() / 2),
                   sub.end());
  const double sigma2 = sub[sub.size() / 2] / kChi2Median2Dof;
  *robust_sigma = std::sqrt(sigma2);
  const double limit =
      options.outliers.threshold_sigmas * options.outliers.threshold_sigmas * sigma2;
  std::vector<char> keep(n, 1);
  int rejected = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(m2[i] > limit)) continue;
    keep[i] = 0;
    ++rejected;
    rejected_times->push_back(samples->time(i));
    (*rejected_log)[samples->log_index(i)] = 1;
  }
  if (rejected > 0) samples->Keep(keep);
  return rejected;
}

// What a roll error e_0 moves the lever arm by through the roll-centre shift (ApplyRollCentre:
// l_B -= h P u, u = V's z axis in B, P the projection onto the determined lever-arm directions),
// per rad: -h P du/de_0, u turned with R_VB <- euler312(e) R_VB (central difference). The roll
// tilts u towards V's y axis, so the shift puts h e_0 into the lever arm's y along V: on the
// default figure-eight (h = 0.15 m) 2.6 mm per deg of roll error, beside the solve's 6 mm.
ParamVector RollCentreRollSensitivity(const VehicleDynamicsOptions& o,
                                      const LeverArmExcitation& lever,
                                      const Eigen::Matrix3d& R_VB) {
  constexpr double kStep = 1e-6;
  const auto u = [&](double e0) {
    return Eigen::Vector3d((Euler312(Eigen::Vector3d(e0, 0.0, 0.0)) * R_VB).row(2).transpose());
  };
  const Eigen::Vector3d du = (u(kStep) - u(-kStep)) / (2.0 * kStep);
  ParamVector d = ParamVector::Zero();
  d.segment<3>(3) = -o.roll_centre_height_prior_mean_m * lever.determined_B *
                    (lever.determined_B.transpose() * du);
  return d;
}

// The roll-centre correction (VehicleDynamicsOptions::roll_centre_height_prior_*): the lever arm
// the NHC find ends on the roll axis, h above Vo, because the lateral row sees the lever arm along
// V's z axis only through the roll rate, -w_x(V) l_z(V), exactly as the roll centre's h w_x(V).
// With u = R_VB^T e_z (V's z axis in B) and P = D D^T the projection on the determined lever-arm
// directions D, l_B moves by -h P u and the lever-arm covariance gains sigma_h^2 (P u)(P u)^T.
void ApplyRollCentre(const VehicleDynamicsOptions& o, const LeverArmExcitation& lever, State* s,
                     ParamMatrix* full, VehicleDynamicsEstimate* out) {
  const double h = o.roll_centre_height_prior_mean_m, sigma_h = o.roll_centre_height_prior_sigma_m;
  if (lever.determined_B.cols() == 0 || (h == 0.0 && sigma_h == 0.0)) return;
  const Eigen::Vector3d u = s->R_VB.row(2).transpose();
  const Eigen::Vector3d Pu = lever.determined_B * (lever.determined_B.transpose() * u);
  const double along_z = u.dot(Pu);
  s->l_B -= h * Pu;
  full->block<3, 3>(3, 3) += sigma_h * sigma_h * Pu * Pu.transpose();
  out->roll_centre_height_m = h * along_z;
  out->roll_centre_height_sigma_m = sigma_h * along_z;
}

// Runs of rejected samples (times sorted) as [first, last] ranges: a gap of more than one median
// sample interval of the log starts a new range.
std::vector<std::array<double, 2>> TimeRanges(std::vector<double> times, double dt) {
  std::sort(times.begin(), times.end());
  std::vector<std::array<double, 2>> ranges;
  for (double t : times) {
    if (ranges.empty() || t - ranges.back()[1] > 1.5 * dt)
      ranges.push_back({t, t});
    else
      ranges.back()[1] = t;
  }
  return ranges;
}

// The move that puts the lever arm's undetermined directions without a prior (at state s) at the
// nominal's: sum over them of u u^T (l0_B - l_B).
Eigen::Vector3d UndeterminedLeverArmToNominal(const EstimatorOptions& options,
                                              const Eigen::Matrix3d& R0_VB,
                                              const SampleSet& samples, const DataMatrix& S_raw,
                                              const TermMask& held_terms, const State& s) {
  const WeightedMoments m = MomentsAt(options, samples, S_raw, s, false);
  const Linearisation lin = Linearise(options, R0_VB, s, m.S, m.n, samples.noise_sums(),
                                      static_cast<double>(samples.size()), held_terms);
  Eigen::Vector3d back = Eigen::Vector3d::Zero();
  for (Eigen::Index j = 0; j < lin.lever.undetermined_B.cols(); ++j) {
    const Eigen::Vector3d u = lin.lever.undetermined_B.col(j);
    if (u.dot(lin.prior.H.block<3, 3>(3, 3) * u) > 0.0) continue;  // in the step (its prior)
    back += u * u.dot(options.nominal_l_B - s.l_B);
  }
  return back;
}

}  // namespace

const char* SigmaSourceName(int source) {
  static const char* const kNames[kSigmaSourceCount] = {"data",
                                                        "priors",
                                                        "drive resistance",
                                                        "K_y",
                                                        "K_z",
                                                        "x_pc",
                                                        "K_c",
                                                        "K_d",
                                                        "K_r",
                                                        "roll centre",
                                                        "tyre saturation",
                                                        "slip lag",
                                                        "nominal lever arm",
                                                        "road crossfall",
                                                        "road grade"};
  return source >= 0 && source < kSigmaSourceCount ? kNames[source] : "unknown";
}

SigmaShare LargestSigmaSource(const std::array<Vector6d, kSigmaSourceCount>& variance, int k) {
  double total = 0.0;
  SigmaShare largest;
  for (int i = 0; i < kSigmaSourceCount; ++i) {
    const double v = variance[static_cast<std::size_t>(i)][k];
    if (!std::isfinite(v)) return {};
    total += v;
    if (largest.source < 0 || v > variance[static_cast<std::size_t>(largest.source)][k])
      largest.source = i;
  }
  if (!(total > 0.0)) return {};
  largest.share = variance[static_cast<std::size_t>(largest.source)][k] / total;
  return largest;
}

Vector6d SigmaBudgetAlong(const EstimatorSummary& summary, int source,
                          const Eigen::Matrix3d& R_VB) {
  const Matrix6d& c = summary.sigma_budget.covariance[static_cast<std::size_t>(source)];
  const Vector6d& estimate_axes = summary.sigma_budget.variance[static_cast<std::size_t>(source)];
  Vector6d v;
  v.head<3>() = estimate_axes.head<3>();
  v.tail<3>() = (R_VB * c.block<3, 3>(3, 3) * R_VB.transpose()).diagonal();
  if (std::isnan(estimate_axes[3])) v.tail<3>().setConstant(kNaN);
  return v;
}

const char* StatusName(Status status) {
  switch (status) {
    case Status::kConverged:
      return "converged";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kNotEnoughMotion:
      return "not_enough_motion";
    case Status::kDiverged:
      return "diverged";
    case Status::kBadInput:
      return "bad_input";
  }
  return "unknown";
}

bool EstimatorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  const NoiseModel& s = noise;
  if (!(s.velocity_sigma_mps >= 0.0) || !std::isfinite(s.velocity_sigma_mps))
    return fail("velocity noise sigma must be finite and >= 0 m/s");
  if (!(s.gyro_sigma_radps >= 0.0) || !std::isfinite(s.gyro_sigma_radps))
    return fail("gyro noise sigma must be finite and >= 0 rad/s");
  if (!(s.nhc_sigma_mps >= 0.0) || !std::isfinite(s.nhc_sigma_mps))
    return fail("NHC violation sigma must be finite and >= 0 m/s");
  if (s.velocity_sigma_mps == 0.0 && s.nhc_sigma_mps == 0.0)
    return fail("velocity noise and NHC sigma are both 0: the residuals would have no weight");
  if (!PositiveOrInf(prior.roll_sigma_rad) || !PositiveOrInf(prior.pitch_sigma_rad) ||
      !PositiveOrInf(prior.yaw_sigma_rad))
    return fail("angle prior sigmas must be > 0 (infinity: no prior)");
  for (int k = 0; k < 3; ++k)
    if (!PositiveOrInf(prior.lever_arm_sigma_m[k]))
      return fail("lever-arm prior sigmas must be > 0 (inf: none)");
  if (!std::isfinite(vehicle.K_y_prior_mean) || !std::isfinite(vehicle.K_z_prior_mean))
    return fail("vehicle-dynamics prior means K_y, K_z must be finite");
  if (!PositiveOrInf(vehicle.K_y_prior_sigma) || !PositiveOrInf(vehicle.K_z_prior_sigma))
    return fail("vehicle-dynamics prior sigmas K_y, K_z must be > 0 (inf: none)");
  if (!std::isfinite(vehicle.pitch_centre_x_prior_mean_m) ||
      !PositiveOrInf(vehicle.pitch_centre_x_prior_sigma_m))
    return fail("pitch-centre prior: mean must be finite, sigma > 0 m (inf: none)");
  if (!std::isfinite(vehicle.K_c_prior_mean) || !PositiveOrInf(vehicle.K_c_prior_sigma))
    return fail("cornering prior K_c: mean must be finite, sigma > 0 s^4/m^2 (inf: none)");
  if (!std::isfinite(vehicle.K_d_prior_mean_m) || !PositiveOrInf(vehicle.K_d_prior_sigma_m))
    return fail("cornering prior K_d: mean must be finite, sigma > 0 m (inf: none)");
  if (!std::isfinite(vehicle.K_r_prior_mean_s2) || !PositiveOrInf(vehicle.K_r_prior_sigma_s2))
    return fail("roll-axis prior K_r: mean must be finite, sigma > 0 s^2 (inf: none)");
  if (!vehicle.estimate &&
      (std::isinf(vehicle.K_y_prior_sigma) || std::isinf(vehicle.K_z_prior_sigma) ||
       std::isinf(vehicle.pitch_centre_x_prior_sigma_m) || std::isinf(vehicle.K_c_prior_sigma) ||
       std::isinf(vehicle.K_d_prior_sigma_m) || std::isinf(vehicle.K_r_prior_sigma_s2)))
    return fail("vehicle-dynamics terms held (not estimated) need finite prior sigmas");
  if (!(vehicle.tyre_relaxation_length_m >= 0.0) ||
      !std::isfinite(vehicle.tyre_relaxation_length_m))
    return fail("tyre relaxation length must be finite and >= 0 m");
  if (!(vehicle.tyre_saturation >= 0.0) || !std::isfinite(vehicle.tyre_saturation))
    return fail("tyre saturation must be finite and >= 0");
  if (!(vehicle.tyre_saturation_sigma >= 0.0) || !std::isfinite(vehicle.tyre_saturation_sigma))
    return fail("tyre saturation sigma must be finite and >= 0");
  if (!(vehicle.rear_load_transfer_s2pm >= 0.0) || !std::isfinite(vehicle.rear_load_transfer_s2pm))
    return fail("rear load transfer must be finite and >= 0 s^2/m");
  if (!(vehicle.rear_load_transfer_sigma_s2pm >= 0.0) ||
      !std::isfinite(vehicle.rear_load_transfer_sigma_s2pm))
    return fail("rear load transfer sigma must be finite and >= 0 s^2/m");
  if (!(vehicle.tyre_relaxation_sigma_m >= 0.0) || !std::isfinite(vehicle.tyre_relaxation_sigma_m))
    return fail("tyre relaxation sigma must be finite and >= 0 m");
  if (!std::isfinite(vehicle.roll_centre_height_prior_mean_m) ||
      !(vehicle.roll_centre_height_prior_sigma_m >= 0.0) ||
      !std::isfinite(vehicle.roll_centre_height_prior_sigma_m))
    return fail("roll-centre height prior: mean must be finite, sigma finite and >= 0 m");
  if (!std::isfinite(vehicle.drive_resistance_prior_mean_mps2) ||
      !(vehicle.drive_resistance_prior_sigma_mps2 >= 0.0) ||
      !std::isfinite(vehicle.drive_resistance_prior_sigma_mps2))
    return fail("drive-resistance prior: mean must be finite, sigma finite and >= 0 m/s^2");
  if (!std::isfinite(vehicle.aero_drag_prior_mean_per_m) ||
      !(vehicle.aero_drag_prior_sigma_per_m >= 0.0) ||
      !std::isfinite(vehicle.aero_drag_prior_sigma_per_m))
    return fail("aerodynamic-drag prior: mean must be finite, sigma finite and >= 0 1/m");
  if (!(vehicle.road_crossfall_sigma >= 0.0) || !std::isfinite(vehicle.road_crossfall_sigma))
    return fail("road crossfall sigma must be finite and >= 0");
  if (!(vehicle.road_grade_sigma >= 0.0) || !std::isfinite(vehicle.road_grade_sigma))
    return fail("road grade sigma must be finite and >= 0");
  if (!(vehicle.max_prior_sigmas > 0.0)) return fail("max prior sigmas must be > 0");
  if (!(vehicle.accel_half_window_s > 0.0) || !std::isfinite(vehicle.accel_half_window_s))
    return fail("acceleration half window must be finite and > 0 s");
  if (!(vehicle.cornering_half_window_s >= 0.0) || !std::isfinite(vehicle.cornering_half_window_s))
    return fail("cornering half window must be finite and >= 0 s");
  if (!(outliers.threshold_sigmas > 0.0) || !(outliers.max_speed_mps > 0.0) ||
      !(outliers.max_rate_radps > 0.0) || outliers.max_rounds < 1)
    return fail("outlier threshold, max speed and max rate must be > 0, max rounds >= 1");
  if (nominal_R_VB) {
    const Eigen::Matrix3d& R = *nominal_R_VB;
    if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        R.determinant() < 0.0)
      return fail("nominal R_VB is not a rotation matrix");
  }
  if (!nominal_l_B.allFinite()) return fail("nominal lever arm must be finite");
  if (!(nominal_lever_arm_sigma_m.array() >= 0.0).all())
    return fail("nominal lever arm sigma must be >= 0 m (inf: not stated)");
  if (!(min_speed_mps >= 0.0) || !std::isfinite(min_speed_mps))
    return fail("min speed must be finite and >= 0 m/s");
  if (!(huber_threshold > 0.0) || !std::isfinite(huber_threshold))
    return fail("Huber threshold must be > 0");
  if (max_iterations < 1) return fail("max iterations must be >= 1");
  if (!(angle_tolerance_rad > 0.0) || !(lever_arm_tolerance_m > 0.0) ||
      !(vehicle_term_tolerance_s2pm > 0.0) || !(decrement_tolerance > 0.0))
    return fail("tolerances must be > 0");
  if (min_samples < 1) return fail("min samples must be >= 1");
  if (!(excitation_sigmas >= 0.0)) return fail("excitation sigmas must be >= 0");
  if (!(max_variance_inflation >= 1.0)) return fail("max variance inflation must be >= 1");
  if (!(revisit_cell_m >= 0.0) || !std::isfinite(revisit_cell_m))
    return fail("revisit cell must be finite and >= 0 m");
  if (!(weak_angle_sigma_rad > 0.0) || !(weak_lever_arm_sigma_m > 0.0))
    return fail("weak thresholds must be > 0");
  return true;
}

namespace {

// *not_positive_definite: set when the solve diverged on normal equations that were not positive
// definite (IterationResult).
EstimatorSummary SolveOnce(const EstimatorOptions& options, const ImuLog& log,
                           bool* not_positive_definite) {
  EstimatorSummary summary;
  summary.samples_total = static_cast<int>(log.size());
  summary.vehicle.terms = VehiclePriorMean(options);
  summary.vehicle.estimated = options.vehicle.estimate;
  std::string error;
  if (!options.IsValid(&error))
    return Failure(Status::kBadInput, "invalid options: " + error, summary);
  ImuLog plausible;  // the log without the samples the speed / rate screen rejects
  const ImuLog* input = &log;
  std::vector<double> rejected_times;
  if (options.outliers.reject) {
    const double v_max2 = options.outliers.max_speed_mps * options.outliers.max_speed_mps;
    const double w_max2 = options.outliers.max_rate_radps * options.outliers.max_rate_radps;
    // Non-finite samples are bad input (SampleSet::Assign names them), not outliers. |v_B|^2 of a
    // row of 1e308 overflows to inf, which is above the limit too. Branch-free: almost every sample
    // is plausible.
    const auto implausible = [&](const ImuSample& sample) {
      const bool large = (sample.v_B.squaredNorm() > v_max2) | (sample.w_B.squaredNorm() > w_max2);
      return RatesAndVelocityFinite(sample) & large;
    };
    for (const ImuSample& sample : log) {
      if (implausible(sample)) rejected_times.push_back(sample.t);
    }
    if (!rejected_times.empty()) {
      plausible.reserve(log.size());
      for (const ImuSample& sample : log) {
        if (!implausible(sample)) plausible.push_back(sample);
      }
      input = &plausible;
    }
  }
  summary.outliers.implausible = static_cast<int>(rejected_times.size());
  SampleSet samples;
  // The cornering features' vertical and forward axes: the nominal's, else B's z and x axes until
  // the initial attitude is known (rebuilt there below).
  Eigen::Vector3d feature_zbar_B = options.nominal_R_VB
                                       ? Eigen::Vector3d(options.nominal_R_VB->row(2).transpose())
                                       : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d feature_xbar_B = options.nominal_R_VB
                                       ? Eigen::Vector3d(options.nominal_R_VB->row(0).transpose())
                                       : Eigen::Vector3d::UnitX();
  samples.SetRearLoadTransfer(options.vehicle.rear_load_transfer_s2pm);
  samples.SetAeroDrag(options.vehicle.aero_drag_prior_mean_per_m);
  if (!samples.Assign(*input, options.min_speed_mps, options.vehicle.accel_half_window_s, &error,
                      options.nominal_l_B, {}, options.vehicle.tyre_relaxation_length_m,
                      feature_zbar_B, feature_xbar_B, options.vehicle.tyre_saturation,
                      options.vehicle.cornering_half_window_s,
                      /*build_features=*/options.nominal_R_VB.has_value()))
    return Failure(Status::kBadInput, error, summary);
  if (options.nominal_R_VB) summary.R_VB = *options.nominal_R_VB;
  summary.l_B = options.nominal_l_B;
  summary.mounting_rpy_rad = MountingRpyFromR_VB(summary.R_VB);
  summary.samples_used = static_cast<int>(samples.size());
  auto not_enough = [&] {
    return Failure(Status::kNotEnoughMotion,
                   "too few moving samples: " + std::to_string(samples.size()) + " of " +
                       std::to_string(log.size()) +
                       " have speed |v_B| >= " + Format("%.3g", options.min_speed_mps) +
                       " m/s and are not outliers; the estimator needs at least " +
                       std::to_string(options.min_samples),
                   summary);
  };
  if (static_cast<int>(samples.size()) < options.min_samples) return not_enough();

  const InitialAttitude init =
      InitialR_VB(static_cast<double>(samples.size()), samples.RateMoment(), samples.SumVelocity(),
                  options.nominal_R_VB);
  const Eigen::Matrix3d R0_VB = options.nominal_R_VB ? *options.nominal_R_VB : init.R_VB;
  if (!options.nominal_R_VB) {  // the features at the initial attitude's axes (not built before)
    feature_zbar_B = init.R_VB.row(2).transpose();
    feature_xbar_B = init.R_VB.row(0).transpose();
    samples.Rebuild(options.nominal_l_B, {}, feature_zbar_B, feature_xbar_B);
  }
  DataMatrix S_raw = samples.SecondMoment();
  State s{init.R_VB, options.nominal_l_B, VehiclePriorMean(options)};
  const DriveResistanceAtSpeed drive_resistance = DriveResistance(options.vehicle, samples);
  summary.vehicle.drive_resistance_mps2 = drive_resistance.mean_mps2;
  summary.vehicle.drive_resistance_sigma_mps2 = drive_resistance.sigma_mps2;
  summary.vehicle.drive_resistance_speed_mps = drive_resistance.speed_mps;
  TermMask held_terms;
  held_terms.fill(!options.vehicle.estimate);

  IterationResult it = Iterate(options, R0_VB, samples, S_raw, held_terms, &s);
  int iterations = it.iterations;
  std::vector<char> rejected_log(input->size(), 0);
  summary.vehicle.feature_lever_arm_B = options.nominal_l_B;
  summary.vehicle.feature_z_axis_B = feature_zbar_B;
  summary.vehicle.feature_x_axis_B = feature_xbar_B;
  for (int round = 0; options.outliers.reject && !options.noise_free_input &&
                      it.status == Status::kConverged && round < options.outliers.max_rounds;
       ++round) {
    if (ScreenOutliers(options, s, &samples, &rejected_times, &rejected_log,
                       &summary.outliers.robust_sigma) == 0)
      break;
    if (static_cast<int>(samples.size()) < options.min_samples) return not_enough();
    S_raw = samples.SecondMoment();
    it = Iterate(options, R0_VB, samples, S_raw, held_terms, &s);
    iterations += it.iterations;
  }
  // The vehicle terms' features use the speed of Vo, |v_B + w_B x l_B|, and the yaw rate about V's
  // z axis: built at the nominal, then rebuilt at the estimate and solved again until the lever
  // arm and axis they were built at and the estimate agree (kFeatureLeverToleranceM,
  // kFeatureAxisToleranceRad; at most kMaxFeatureRounds). Stopping after one rebuild left the
  // estimate depending on the nominal. The rounds are a fixed-point iteration whose moves shrink by
  // a factor c (the features depend on where they are built only through the w_B x l_B share of
  // the speed and the axes' tilt): once the last move d_k, with c = d_k / d_(k-1) < 1/2, leaves the
  // estimate at most c d_k / (1 - c) from the fixed point (the geometric tail) within the
  // tolerances, the next round is not needed (benchmark drive: d_0 = 1.12 m, d_1 = 0.58 mm, c =
  // 5e-4: a third round moved the lever arm by 0.3 um).
  const auto feature_distance = [&] {  // the estimate's move since the last build, in tolerances
    return std::max(
        {(s.l_B - summary.vehicle.feature_lever_arm_B).norm() / kFeatureLeverToleranceM,
         (s.R_VB.row(2).transpose() - feature_zbar_B).norm() / kFeatureAxisToleranceRad,
         (s.R_VB.row(0).transpose() - feature_xbar_B).norm() / kFeatureAxisToleranceRad});
  };
  // The features rebuilt at the estimate's lever arm and axes, and solved again.
  const auto rebuild_and_solve = [&] {
    feature_zbar_B = s.R_VB.row(2).transpose();
    feature_xbar_B = s.R_VB.row(0).transpose();
    samples.Rebuild(s.l_B, rejected_log, feature_zbar_B, feature_xbar_B);
    summary.vehicle.feature_lever_arm_B = s.l_B;
    summary.vehicle.feature_z_axis_B = feature_zbar_B;
    summary.vehicle.feature_x_axis_B = feature_xbar_B;
    S_raw = samples.SecondMoment();
    it = Iterate(options, R0_VB, samples, S_raw, held_terms, &s);
    iterations += it.iterations;
  };
  double last_move = kInf;
  for (int round = 0; round < kMaxFeatureRounds && it.status == Status::kConverged; ++round) {
    const double move = feature_distance(), c = move / last_move;
    if (move <= 1.0 || (round > 0 && c < 0.5 && c * move / (1.0 - c) <= 1.0)) break;
    last_move = move;
    rebuild_and_solve();
  }
  // A term the data do not determine, or determine only through a small difference from another
  // parameter's regressor (ClassifyVehicleTerm), is held at its prior mean and considered: left
  // free, it would take up the unmodelled NHC violations along that difference.
  // Holding a term moves the others (K_d takes up what a held K_c leaves): after each re-solve the
  // terms still free are classified again, at their new values, until none is held. A term held
  // only because another term is free beside it (kConfoundedTerms) is released when a term is held
  // for any other reason, and classified again: K_c held beside K_d, then K_d implausible, leaves
  // K_c to carry the cornering. Holds for other reasons are final, so the passes end.
  const VehicleTerms k_sigma = VehiclePriorSigma(options);
  // the passes change neither the samples nor their features
  const double accel_moment = options.vehicle.estimate ? samples.AccelMoment() : 0.0;
  for (int pass = 0; pass < 2 * kVehicleTermCount + 1 && it.status == Status::kConverged &&
                     options.vehicle.estimate;
       ++pass) {
    bool held_one = false, held_final = false;
    const double n = static_cast<double>(samples.size());
    const WeightedMoments m = MomentsAt(options, samples, S_raw, s, false);
    const DataMatrix S_fit = CorrectedMoment(options, samples.noise_sums(), m.n, m.n / n, m.S);
    for (int t = 0; t < kVehicleTermCount; ++t) {
      if (held_terms[t]) continue;
      const Linearisation lin =
          Linearise(options, R0_VB, s, m.S, m.n, samples.noise_sums(), n, held_terms);
      const double prior_info = std::isinf(k_sigma[t]) ? 0.0 : 1.0 / (k_sigma[t] * k_sigma[t]);
      // Roll free, without its prior, and its column where the model holds with the term at its
      // prior mean: the NHC alone do not fix roll (CONVENTIONS fact 1), so information that
      // separates a term only at the held roll is not the data's. At one speed the slip K_y and
      // lever arm x are confounded; a roll error delta turns x's lateral velocity into the vertical
      // by delta, where it separates them unless roll may move (3-sigma roll errors put K_y at 0
      // "from data" and x 0.6 m off: docs/vehicle_terms_derivation.txt item 6).
      VehicleTerms k_null = s.k;
      k_null[t] = VehiclePriorMean(options)[t];
      const ParamMatrix H_roll_free = WithExpectedRollInformation(
          lin.fit.H, S_fit, s.R_VB, s.l_B, s.k, k_null, Constants(options, s), lin.W);
      ParamMatrix H_prior_roll_free = lin.prior.H;
      H_prior_roll_free.row(0).setZero();
      H_prior_roll_free.col(0).setZero();
      summary.vehicle.source[t] =
          VehicleRegressorExcited(options, samples.noise_sums(), m.n / n, m.S, accel_moment,
                                  feature_zbar_B, t)
              ? ClassifyVehicleTerm(H_roll_free, H_prior_roll_free, WithRoll(lin.basis), 6 + t,
                                    prior_info, options.max_variance_inflation)
              : VehicleTermSource::kPriorNoExcitation;
      // The slip is told from the lever arm's x by speed variation in the turns or by its
      // regressor's lag; the lag alone is not trusted (a car's slip lags by more than the tyres'
      // relaxation: at one speed K_y came out 0.0013-0.0055 s^2/m on the bumpy lane change and
      // -0.0065 at 6 m/s, x_V 0.2-0.44 m off), so without speed variation the slip is held.
      if (t == 0 && summary.vehicle.source[t] == VehicleTermSource::kFromData &&
          samples.SlipSeparationBySpeed(feature_zbar_B) * options.max_variance_inflation < 1.0)
        summary.vehicle.source[t] = VehicleTermSource::kConfoundedLeverArm;
      // K_r is told from the lever arm's y by turns at different lateral accelerations (both ways,
      // or straights between them); a rough road's fluctuations of a_y are not the quasi-static
      // shift's (on a one-way 15 m/s bumpy circle K_r came out -0.05 +- 0.08 s^2 from them, y_V
      // 0.4 m off), so without such turns it is held.
      if (t == 5 && summary.vehicle.source[t] == VehicleTermSource::kFromData &&
          samples.RollAxisSeparationByTurns() * options.max_variance_inflation < 1.0)
        summary.vehicle.source[t] = VehicleTermSource::kConfoundedLeverArm;
      if (summary.vehicle.source[t] == VehicleTermSource::kFromData &&
          std::abs(s.k[t] - VehiclePriorMean(options)[t]) >
              options.vehicle.max_prior_sigmas * k_sigma[t])
        summary.vehicle.source[t] = VehicleTermSource::kImplausible;
      if (summary.vehicle.source[t] == VehicleTermSource::kFromData || std::isinf(k_sigma[t]))
        continue;
      held_terms[t] = true;
      s.k[t] = VehiclePriorMean(options)[t];
      held_one = true;
      held_final = held_final || summary.vehicle.source[t] != VehicleTermSource::kConfoundedTerms;
    }
    if (!held_one) break;
    if (held_final) {
      for (int t = 0; t < kVehicleTermCount; ++t)
        if (summary.vehicle.source[t] == VehicleTermSource::kConfoundedTerms) held_terms[t] = false;
    }
    it = Iterate(options, R0_VB, samples, S_raw, held_terms, &s);
    iterations += it.iterations;
  }
  // A lever-arm direction the data leave undetermined and no prior holds is held at the nominal
  // (what the observability report says): an earlier linearisation, before a term was held or
  // released, can have moved it, and the estimate would keep that move. On the bumpy circle x_V
  // ended 1.8 m off (sd 0.3 m across trials, the nominal's error) and the yaw, which the lateral
  // channel ties to x (CONVENTIONS fact 2), 3.8 deg off with sigma 1.1 deg. Put back, the features
  // are rebuilt there and the solve repeated (once: the repeat can move the determined directions,
  // which changes the undetermined ones a little).
  if (it.status == Status::kConverged) {
    const Eigen::Vector3d back =
        UndeterminedLeverArmToNominal(options, R0_VB, samples, S_raw, held_terms, s);
    if (back.norm() > kFeatureLeverToleranceM) {
      s.l_B += back;
      rebuild_and_solve();
    }
  }
  summary.samples_used = static_cast<int>(samples.size());
  summary.outliers.rejected = static_cast<int>(rejected_times.size());
  {
    std::vector<double> dts;
    for (std::size_t i = 1; i < input->size(); i += std::max<std::size_t>(1, input->size() / 1000))
      dts.push_back((*input)[i].t - (*input)[i - 1].t);
    std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2),
                     dts.end());
    summary.outliers.time_ranges_s =
        TimeRanges(rejected_times, dts.empty() ? 0.0 : dts[dts.size() / 2]);
  }
  summary.iterations = iterations;
  summary.R_VB = s.R_VB;
  summary.l_B = s.l_B;
  summary.vehicle.terms = s.k;
  summary.mounting_rpy_rad = MountingRpyFromR_VB(s.R_VB);
  if (it.status == Status::kDiverged) {
    *not_positive_definite = it.not_positive_definite;
    return Failure(it.status, it.error, summary);
  }

  // Covariance at the estimate: sandwich A^-1 B A^-1 on the step subspace, A from the
  // noise-corrected moment (the estimating equations) plus the priors, B the HAC estimate of the
  // scores' covariance (score_covariance.h: NHC violations are correlated in time) plus the
  // priors' information (so the roll prior's sigma comes out unscaled).
  summary.vehicle.pitch_rate_yaw_share = s.pitch_rate_yaw_share;
  summary.vehicle.pitch_rate_roll_share = s.pitch_rate_roll_share;
  const double n_raw = static_cast<double>(samples.size());
  const WeightedMoments m = MomentsAt(options, samples, S_raw, s, true);
  const Linearisation lin =
      Linearise(options, R0_VB, s, m.S, m.n, samples.noise_sums(), n_raw, held_terms);
  const Eigen::MatrixXd& B = lin.basis;
  const Eigen::MatrixXd A = B.transpose() * (lin.fit.H + lin.prior.H) * B;
  const Eigen::MatrixXd A_inv = A.inverse();
  ScoreCovariance hac;
  if (options.noise_free_input) {
    // The scores' covariance the NoiseModel's white velocity and gyro noise would give: sum J^T W
    // Sigma_s W J, Sigma_s their residual covariance (ResidualCovariance without the NHC share,
    // which the noise-free drive's own violations stand for).
    const Eigen::Matrix2d Sigma_s = ResidualCovariance(
        options.noise.velocity_sigma_mps, options.noise.gyro_sigma_radps, 0.0, s.R_VB, s.l_B);
    hac.B = B.transpose() *
            BuildNormalEquations(m.S, s.R_VB, s.l_B, s.k, Constants(options, s),
                                 lin.W * Sigma_s * lin.W, true)
                .H *
            B;
  } else {
    hac = HacScoreCovariance(samples, s.R_VB, s.l_B, s.k, Constants(options, s), lin.W,
                             options.robust ? options.huber_threshold : 0.0, B,
                             options.revisit_cell_m);
  }
  const Eigen::MatrixXd C = A_inv * (hac.B + B.transpose() * lin.prior.H * B) * A_inv;
  summary.covariance_report.hac_batch_samples = hac.batch_samples;
  summary.covariance_report.hac_batches = hac.batches;
  summary.covariance_report.lag1_correlation = hac.lag1_correlation;
  summary.covariance_report.revisit_cells = hac.revisit_cells;
  summary.covariance_report.revisited_cells = hac.revisited_cells;

  // Consider (Schmidt) analysis: a held direction with a finite prior sigma moves the estimate by
  // S = -A^-1 B^T H U_h per unit; its prior covariance P enters as S P S^T, cross terms S P.
  const Eigen::MatrixXd& U = lin.held;
  const Eigen::Index p = B.cols(), h = U.cols();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(h, h);
  std::vector<bool> held_finite(static_cast<std::size_t>(h), false);
  // Held lever-arm directions whose nominal has a stated uncertainty (nominal_lever_arm_sigma_m):
  // considered like the held terms, but the lever arm along them stays not determined.
  std::vector<bool> held_at_nominal(static_cast<std::size_t>(h), false);
  for (Eigen::Index j = 0; j < h; ++j) {
    // Held directions with a prior: the held vehicle terms (lever-arm and roll directions with a
    // prior are estimated, so a held one has none).
    for (int t = 0; t < kVehicleTermCount; ++t) {
      if (std::abs(U(6 + t, j)) > 0.5) {
        P(j, j) = k_sigma[t] * k_sigma[t];
        held_finite[static_cast<std::size_t>(j)] = true;
      }
    }
    const Eigen::Vector3d u_l = U.block<3, 1>(3, j);
    if (held_finite[static_cast<std::size_t>(j)] || u_l.squaredNorm() < 0.5) continue;
    double var = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double sigma_i = options.nominal_lever_arm_sigma_m[i];
      if (std::abs(u_l[i]) > 1e-6) var += u_l[i] * u_l[i] * sigma_i * sigma_i;
    }
    if (std::isfinite(var)) {
      P(j, j) = var;
      held_finite[static_cast<std::size_t>(j)] = true;
      held_at_nominal[static_cast<std::size_t>(j)] = true;
    }
  }
  // Roll rests on its prior (the data's roll column is taken at zero), but where the vehicle terms
  // are non-zero a roll error moves the other parameters (RollCrossInformation): consider it.
  // Both consider terms use the noise-corrected moment (the estimating equations' information).
  const DataMatrix S_fit = CorrectedMoment(options, samples.noise_sums(), m.n, m.n / n_raw, m.S,
                                           &summary.covariance_report.noise_share_scale);
  const ModelConstants model = Constants(options, s);
  Eigen::MatrixXd C_considered = C;
  if (!std::isinf(options.prior.roll_sigma_rad) && std::abs(B(0, 0)) > 0.5) {
    ParamVector h_roll = RollCrossInformation(S_fit, s.R_VB, s.l_B, s.k, s.k, model, lin.W);
    h_roll[0] = 0.0;
    // per rad of roll error: through the solve, and through the roll-centre shift
    const Eigen::VectorXd sens =
        -A_inv * (B.transpose() * h_roll) +
        B.transpose() * RollCentreRollSensitivity(options.vehicle, lin.lever, s.R_VB);
    const double var_roll = C(0, 0);
    Eigen::VectorXd sens_others = sens;
    sens_others[0] = 0.0;
    C_considered += var_roll * sens_others * sens_others.transpose();
    for (Eigen::Index j = 1; j < p; ++j)
      C_considered(0, j) = C_considered(j, 0) = C(0, j) + var_roll * sens[j];
    // The roll column takes the lateral and vertical velocities at their model values, which are
    // the data's at the estimate wherever the free parameters absorb a held term's error (the
    // lever arm's x a held slip's at one speed): a held term's prior spread does not widen the
    // roll error's move there, and counting it as a product of the two errors (as for K_z a_r
    // below) took the flat figure-eight's yaw sigma from 0.0040 to 0.0055 deg.
  }
  const Eigen::MatrixXd roll_share = C_considered - C;
  // The drive resistance a_r of the squat term K_z s (a_x + a_r) is a model constant with an
  // uncertainty (VehicleDynamicsOptions): a resistance error moves the estimate by -A^-1 B^T h_a
  // per m/s^2, h_a linear in K_z; consider it. With K_z held too, the cruise's squat is the
  // product K_z a_r of two independent uncertain constants, whose spread about the product of the
  // means is, exactly, a_r's along K_z (in K_z's held share), K_z's along a_r (here) and sigma_K
  // sigma_a (here as well, per unit of K_z a_r): without that last part a fleet drawn from the
  // priors scattered pitch 1.083 times the reported sigma at one speed, with it 1.037 (1500 trials,
  // nhc_estimator_test "Fleet"; sqrt(1 + sigma_K^2 sigma_a^2 / (mu_a^2 sigma_K^2 + mu_K^2
  // sigma_a^2)) = 1.05 at the default priors).
  // The road's grade (VehicleDynamicsOptions::road_grade_sigma) adds g times it to the force the
  // tyres push with, as the resistance does: its share is the resistance's at g sigma_grade.
  const double sigma_a = drive_resistance.sigma_mps2;
  const double sigma_grade_mps2 = kGravityMps2 * options.vehicle.road_grade_sigma;
  Eigen::MatrixXd grade_share = Eigen::MatrixXd::Zero(p, p);
  if (sigma_a > 0.0 || sigma_grade_mps2 > 0.0) {
    const ParamVector h_a_per_K_z =
        DriveResistanceCrossInformation(S_fit, s.R_VB, s.l_B, s.k, model, lin.W, 1.0);
    const Eigen::VectorXd sens_per_K_z = -A_inv * (B.transpose() * h_a_per_K_z);
    const double K_z_spread2 =
        held_terms[1] && std::isfinite(k_sigma[1]) ? k_sigma[1] * k_sigma[1] : 0.0;
    const Eigen::MatrixXd per_mps2 =
        (s.k[1] * s.k[1] + K_z_spread2) * sens_per_K_z * sens_per_K_z.transpose();
    C_considered += sigma_a * sigma_a * per_mps2;
    grade_share = sigma_grade_mps2 * sigma_grade_mps2 * per_mps2;
  }
  const Eigen::MatrixXd resistance_share = C_considered - C - roll_share;
  C_considered += grade_share;
  // The road's cross slope c (VehicleDynamicsOptions::road_crossfall_sigma) acts through the rear
  // slip and the roll axis's shift as the resistance does through the squat: -A^-1 B^T h_c per
  // unit of c, h_c linear in K_y and K_r; a held term's product with c, of two uncertain constants,
  // spreads as the term's mean and sigma together. (The roll axis's share was left out until the
  // banked terrain's 7 % put the slalom's y_V 2.0 times its sigma off: K_r g c, 0.07 m.)
  Eigen::MatrixXd crossfall_share = Eigen::MatrixXd::Zero(p, p);
  const double sigma_c = options.vehicle.road_crossfall_sigma;
  if (sigma_c > 0.0) {
    // per unit of K_y (the slip) and of K_r (the roll axis's shift), each with its held spread
    const auto sensitivity = [&](double per_K_y, double per_K_r) -> Eigen::VectorXd {
      return -A_inv * (B.transpose() * CrossfallCrossInformation(S_fit, s.R_VB, s.l_B, s.k, model,
                                                                 lin.W, per_K_y, per_K_r));
    };
    const Eigen::VectorXd sens_K_y = sensitivity(1.0, 0.0), sens_K_r = sensitivity(0.0, 1.0);
    const auto spread2 = [&](int t) {
      return held_terms[t] && std::isfinite(k_sigma[t]) ? k_sigma[t] * k_sigma[t] : 0.0;
    };
    const Eigen::VectorXd at_estimate = s.k[0] * sens_K_y + s.k[5] * sens_K_r;
    crossfall_share =
        sigma_c * sigma_c *
        (at_estimate * at_estimate.transpose() + spread2(0) * sens_K_y * sens_K_y.transpose() +
         spread2(5) * sens_K_r * sens_K_r.transpose());
    C_considered += crossfall_share;
  }
  // The tyres' saturation kappa is a model constant with an uncertainty too
  // (VehicleDynamicsOptions::tyre_saturation_sigma): its one-sigma error moves the estimate by the
  // difference between the solution with the slip regressor built at kappa + sigma (derivation item
  // 12) and this one, at the same held terms. The Gauss-Newton iterations there start at this
  // solution and work on the moment alone. These consider rebuilds are the samples' last use, so
  // the samples are left at the last one's constants. (Started at the solution, the re-solve
  // converges in a few iterations; if it does not, no share is added.)
  // The slip regressor's one-sigma change (built by `set`, with the same samples, lever arm and
  // axes) moves the estimate by the re-solve's difference; its outer product is the share.
  EstimatorOptions unweighted = options;
  // Unweighted: the Huber weights' own response is second order, and a weighted pass per
  // iteration made the robust benchmark 1.45x slower.
  unweighted.robust = false;
  const auto slip_regressor_share = [&](const auto& set) -> Eigen::MatrixXd {
    set();
    samples.Rebuild(summary.vehicle.feature_lever_arm_B, rejected_log, feature_zbar_B,
                    feature_xbar_B);
    // S_raw is the moment of the features at the estimate: a rebuild of the slip regressor alone
    // changes only its pairs.
    const DataMatrix S_moved =
        samples.LastBuildWasSlipOnly() ? samples.SlipMoment(S_raw) : samples.SecondMoment();
    State moved = s;
    const IterationResult r = Iterate(unweighted, R0_VB, samples, S_moved, held_terms, &moved);
    if (r.status != Status::kConverged) return Eigen::MatrixXd::Zero(p, p);
    ParamVector d;
    d << Euler312Angles(moved.R_VB * s.R_VB.transpose()), moved.l_B - s.l_B, moved.k - s.k;
    const Eigen::VectorXd sens = B.transpose() * d;  // B orthonormal, d in its span
    return sens * sens.transpose();
  };
  const double sigma_kappa = options.vehicle.tyre_saturation_sigma;
  Eigen::MatrixXd saturation_share = Eigen::MatrixXd::Zero(p, p);
  if (sigma_kappa > 0.0 && s.k[0] != 0.0) {
    saturation_share = slip_regressor_share(
        [&] { samples.SetTyreSaturation(options.vehicle.tyre_saturation + sigma_kappa); });
    C_considered += saturation_share;
  }
  // The slip's lag (VehicleDynamicsOptions::tyre_relaxation_sigma_m), the same way, at the
  // estimate's kappa.
  const double sigma_lag = options.vehicle.tyre_relaxation_sigma_m;
  Eigen::MatrixXd lag_share = Eigen::MatrixXd::Zero(p, p);
  if (sigma_lag > 0.0 && s.k[0] != 0.0) {
    lag_share = slip_regressor_share([&] {
      samples.SetTyreSaturation(options.vehicle.tyre_saturation);
      samples.SetRelaxationLength(options.vehicle.tyre_relaxation_length_m + sigma_lag);
    });
    C_considered += lag_share;
  }
  // The rear load transfer (VehicleDynamicsOptions::rear_load_transfer_sigma_s2pm), the same way;
  // its share is the tyres' with the saturation's (both are the rear slip's nonlinearity).
  const double sigma_eps = options.vehicle.rear_load_transfer_sigma_s2pm;
  if (sigma_eps > 0.0 && s.k[0] != 0.0) {
    const Eigen::MatrixXd load_share = slip_regressor_share([&] {
      samples.SetTyreSaturation(options.vehicle.tyre_saturation);
      samples.SetRelaxationLength(options.vehicle.tyre_relaxation_length_m);
      samples.SetRearLoadTransfer(options.vehicle.rear_load_transfer_s2pm + sigma_eps);
    });
    saturation_share += load_share;
    C_considered += load_share;
  }
  Eigen::MatrixXd T(kParamDim, p + h);
  T << B, U;
  Eigen::MatrixXd C_all = Eigen::MatrixXd::Zero(p + h, p + h);
  const Eigen::MatrixXd Sens = -A_inv * (B.transpose() * lin.fit.H * U);
  C_all.topLeftCorner(p, p) = C_considered + Sens * P * Sens.transpose();
  C_all.topRightCorner(p, h) = Sens * P;
  C_all.bottomLeftCorner(h, p) = P * Sens.transpose();
  C_all.bottomRightCorner(h, h) = P;
  ParamMatrix full = T * C_all * T.transpose();
  // A parameter with a component along a held direction without prior has no finite variance.
  Eigen::Matrix<bool, kParamDim, 1> infinite = Eigen::Matrix<bool, kParamDim, 1>::Constant(false);
  for (Eigen::Index j = 0; j < h; ++j) {
    if (held_finite[static_cast<std::size_t>(j)] && !held_at_nominal[static_cast<std::size_t>(j)])
      continue;
    // (held at the nominal: the lever arm along it, not the others' move, is not determined)
    const bool at_nominal = held_at_nominal[static_cast<std::size_t>(j)];
    for (int k = at_nominal ? 3 : 0; k < (at_nominal ? 6 : kParamDim); ++k)
      infinite[k] = infinite[k] || std::abs(U(k, j)) > 1e-6;
  }
  ParamMatrix noise_only = B * (A_inv * hac.B * A_inv) * B.transpose();
  for (int k = 0; k < kParamDim; ++k) {
    if (!infinite[k]) continue;
    for (ParamMatrix* c : {&full, &noise_only}) {
      c->row(k).setConstant(kNaN);
      c->col(k).setConstant(kNaN);
      (*c)(k, k) = kInf;
    }
  }
  if (options.noise_free_input) summary.noise_covariance = noise_only.topLeftCorner<6, 6>();
  // The sigma budget: each independent source's share of `full` (P is diagonal, so each held term
  // j enters as P_jj w w^T with w = B Sens_j + U_j); the roll centre's is what ApplyRollCentre
  // adds.
  std::array<ParamMatrix, kSigmaSourceCount> share;
  share[0] = B * (A_inv * hac.B * A_inv) * B.transpose();
  // the priors with the roll error's move of the others (one random variable: together the share
  // is positive semi-definite, apart it is not)
  share[1] = B * (A_inv * (B.transpose() * lin.prior.H * B) * A_inv + roll_share) * B.transpose();
  share[2] = B * resistance_share * B.transpose();
  for (int t = 0; t < kVehicleTermCount; ++t) share[3 + t].setZero();
  share[kNominalLeverArmSource].setZero();
  for (Eigen::Index j = 0; j < h; ++j) {
    if (!held_finite[static_cast<std::size_t>(j)]) continue;
    const ParamVector w = B * Sens.col(j) + U.col(j);
    for (int t = 0; t < kVehicleTermCount; ++t)
      if (std::abs(U(6 + t, j)) > 0.5) share[3 + t] += P(j, j) * w * w.transpose();
    if (held_at_nominal[static_cast<std::size_t>(j)])
      share[kNominalLeverArmSource] += P(j, j) * w * w.transpose();
  }
  const ParamMatrix before_roll_centre = full;
  ApplyRollCentre(options.vehicle, lin.lever, &s, &full, &summary.vehicle);
  share[kRollCentreSource] = full - before_roll_centre;
  share[kTyreSaturationSource] = B * saturation_share * B.transpose();
  share[kSlipLagSource] = B * lag_share * B.transpose();
  share[kRoadCrossfallSource] = B * crossfall_share * B.transpose();
  share[kRoadGradeSource] = B * grade_share * B.transpose();
  // The lever arm along V's axes as LeverArmInVehicleAxes: l_V = R_VB l_B, J = [[l_V x], R_VB].
  Eigen::Matrix<double, 3, 6> J_V;
  J_V << Skew(s.R_VB * s.l_B), s.R_VB;
  for (int k = 0; k < kSigmaSourceCount; ++k) {
    Vector6d& v = summary.sigma_budget.variance[static_cast<std::size_t>(k)];
    const Matrix6d c = share[k].topLeftCorner<6, 6>();
    summary.sigma_budget.covariance[static_cast<std::size_t>(k)] = c;
    v.head<3>() = c.diagonal().head<3>();
    v.tail<3>() = (J_V * c * J_V.transpose()).diagonal();
    for (int i = 0; i < 3; ++i)
      if (infinite[i]) v[i] = kNaN;
    if (infinite[3] || infinite[4] || infinite[5]) v.tail<3>().setConstant(kNaN);
  }
  summary.l_B = s.l_B;
  summary.covariance_full = full;
  summary.covariance = full.topLeftCorner<6, 6>();
  summary.sigma = summary.covariance.diagonal().cwiseSqrt();
  summary.vehicle.sigma = full.diagonal().tail<kVehicleTermCount>().cwiseSqrt();

  const NormalEquations raw =
      BuildNormalEquations(S_raw, s.R_VB, s.l_B, s.k, Constants(options, s), lin.W, true);
  const double data_cost = options.robust ? 0.5 * m.sum_rho_mahalanobis2 : raw.cost;
  summary.final_cost = data_cost + lin.prior.cost;
  summary.covariance_report.residual_ratio = std::sqrt(raw.cost / n_raw);
  const ResidualMatrix Tyz = ResidualMap(s.R_VB, s.l_B, s.k, Constants(options, s));
  summary.residual_rms_mps =
      std::sqrt(std::max(0.0, (Tyz * S_raw * Tyz.transpose()).trace() / (2.0 * n_raw)));

  Observability& obs = summary.observability;
  FillSpectrum(lin.fit.H.topLeftCorner<6, 6>(), &obs);
  obs.from_data = lin.from_data;
  for (int k = 0; k < 6; ++k) obs.determined[k] = !infinite[k];
  ObservabilityFacts facts;
  for (int t = 0; t < kVehicleTermCount; ++t) {
    if (!options.vehicle.estimate) summary.vehicle.source[t] = VehicleTermSource::kHeld;
    facts.vehicle[t] = summary.vehicle.source[t];
    facts.vehicle_value[t] = s.k[t];
    facts.vehicle_sigma[t] = summary.vehicle.sigma[t];
  }
  facts.roll_prior_sigma_rad = options.prior.roll_sigma_rad;
  facts.max_prior_sigmas = options.vehicle.max_prior_sigmas;
  facts.roll_prior_centre = options.nominal_R_VB ? "nominal" : init.roll_source;
  facts.lever_undetermined = lin.lever.undetermined_axes;
  facts.lever_prior = lin.prior.H.block<3, 3>(3, 3).trace() > 0.0;
  facts.lever_nominal_sigma_known = options.nominal_lever_arm_sigma_m.allFinite();
  facts.determined = obs.determined;
  facts.sigma = summary.sigma;
  facts.weak_angle_sigma_rad = options.weak_angle_sigma_rad;
  facts.weak_lever_arm_sigma_m = options.weak_lever_arm_sigma_m;
  DescribeObservability(facts, &obs);

  summary.status = it.status;
  summary.message = StatusSentence(summary);
  return summary;
}

}  // namespace

EstimatorSummary Solve(const EstimatorOptions& options, const ImuLog& log) {
  bool not_positive_definite = false;
  EstimatorSummary summary = SolveOnce(options, log, &not_positive_definite);
  // A log less noisy than stated can leave the noise-corrected normal equations indefinite: solve
  // again with the correction scaled to what the log's moment holds (scale_noise_share).
  if (not_positive_definite && !options.scale_noise_share) {
    EstimatorOptions scaled = options;
    scaled.scale_noise_share = true;
    summary = SolveOnce(scaled, log, &not_positive_definite);
  }
  return summary;
}

}  // namespace vfe
