#include "estimator/nhc_estimator.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <limits>

#include "estimator/initialization.h"
#include "estimator/nhc_normal_equations.h"
#include "estimator/prior_angles.h"
#include "estimator/rotation.h"
#include "estimator/sample_moments.h"

namespace vfe {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kExcitationFloorRadps = 1e-4;  // RMS rate below which nothing counts as excitation
constexpr double kDivergedLeverArmM = 1e4;

std::string Format(const char* fmt, double a) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), fmt, a);
  return buf;
}

bool PositiveOrInf(double x) { return x > 0.0 && !std::isnan(x); }

// The estimator's state during the iteration: the seed's nominal (Rbar_VB, lbar_B).
struct State {
  Eigen::Matrix3d R_VB;
  Eigen::Vector3d l_B;
};

// Prior information and gradient in the seed's coordinates (e, l_B) at the state (see Prior in the
// header).
struct PriorTerms {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double cost = 0.0;
};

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
  const Eigen::Vector3d dl = s.l_B - options.nominal_l_B;
  for (int k = 0; k < 3; ++k) {
    const double sigma = options.prior.lever_arm_sigma_m[k];
    if (std::isinf(sigma)) continue;
    const double w = 1.0 / (sigma * sigma);
    p.H(3 + k, 3 + k) += w;
    p.g[3 + k] += w * dl[k];
    p.cost += 0.5 * w * dl[k] * dl[k];
  }
  return p;
}

// Everything one linearisation gives: the normal equations used for the step and the subspace they
// determine.
struct Linearisation {
  Eigen::Matrix2d W;
  NormalEquations fit;  // from the noise-corrected moment, roll column at its expected value 0
  PriorTerms prior;
  LeverArmExcitation lever;  // which lever-arm directions the data determine
  Eigen::MatrixXd basis;     // 6 x p: the directions the step may move (orthonormal)
  std::array<bool, 6> from_data{};
};

Matrix6d NoiseMoment(const NoiseModel& noise, double n) {
  Matrix6d S = Matrix6d::Zero();
  S.topLeftCorner<3, 3>().diagonal().setConstant(n * noise.velocity_sigma_mps *
                                                 noise.velocity_sigma_mps);
  S.bottomRightCorner<3, 3>().diagonal().setConstant(n * noise.gyro_sigma_radps *
                                                     noise.gyro_sigma_radps);
  return S;
}

Linearisation Linearise(const EstimatorOptions& options, const Eigen::Matrix3d& R0_VB,
                        const State& s, const Matrix6d& S, double n) {
  Linearisation lin;
  lin.W = ResidualCovariance(options.noise.velocity_sigma_mps, options.noise.gyro_sigma_radps,
                             options.noise.nhc_sigma_mps, s.R_VB, s.l_B)
              .inverse();
  // Errors in variables: gyro (and velocity) noise inflate S by n * diag(S_v, S_w); removing that
  // share keeps the lever arm from being pulled towards zero (CONVENTIONS fact 3).
  const Matrix6d S_fit = S - NoiseMoment(options.noise, n);
  lin.fit = BuildNormalEquations(S_fit, s.R_VB, s.l_B, lin.W, /*expected_roll=*/true);
  lin.prior = BuildPrior(options, R0_VB, s);

  Matrix6d S_threshold = Matrix6d::Zero();
  const double sw2 = options.noise.gyro_sigma_radps * options.noise.gyro_sigma_radps;
  S_threshold.bottomRightCorner<3, 3>().diagonal().setConstant(
      options.excitation_sigmas * std::sqrt(2.0 * n) * sw2 +
      n * kExcitationFloorRadps * kExcitationFloorRadps);
  const Matrix6d H_threshold = BuildNormalEquations(S_threshold, s.R_VB, s.l_B, lin.W, true).H;
  lin.lever =
      AnalyzeLeverArmExcitation(lin.fit.H, H_threshold, s.R_VB, options.max_variance_inflation);

  // Step directions: roll only if a prior holds it; pitch, yaw always; the lever-arm directions the
  // data determine, plus the others where a prior gives them information.
  std::vector<Eigen::Matrix<double, 6, 1>> dirs;
  if (!std::isinf(options.prior.roll_sigma_rad)) dirs.push_back(Vector6d::Unit(0));
  dirs.push_back(Vector6d::Unit(1));
  dirs.push_back(Vector6d::Unit(2));
  lin.from_data = {false, true, true, false, false, false};
  for (Eigen::Index j = 0; j < lin.lever.determined_B.cols(); ++j) {
    Vector6d d = Vector6d::Zero();
    d.tail<3>() = lin.lever.determined_B.col(j);
    dirs.push_back(d);
  }
  for (Eigen::Index j = 0; j < lin.lever.undetermined_B.cols(); ++j) {
    const Eigen::Vector3d u = lin.lever.undetermined_B.col(j);
    if (u.dot(lin.prior.H.bottomRightCorner<3, 3>() * u) <= 0.0) continue;
    Vector6d d = Vector6d::Zero();
    d.tail<3>() = u;
    dirs.push_back(d);
  }
  for (int k = 0; k < 3; ++k) {
    double held = 0.0;
    for (Eigen::Index j = 0; j < lin.lever.undetermined_B.cols(); ++j)
      held += std::abs(lin.lever.undetermined_B(k, j));
    lin.from_data[3 + k] = held < 1e-6;
  }
  lin.basis.resize(6, static_cast<Eigen::Index>(dirs.size()));
  for (std::size_t j = 0; j < dirs.size(); ++j) lin.basis.col(j) = dirs[j];
  return lin;
}

void Apply(const Vector6d& dx, State* s) {
  s->R_VB = Euler312(dx.head<3>()) * s->R_VB;  // seed: Rbar_VB <- euler312(e_hat) Rbar_VB
  s->l_B += dx.tail<3>();
}

EstimatorSummary Failure(Status status, const std::string& message,
                         const EstimatorSummary& partial) {
  EstimatorSummary summary = partial;
  summary.status = status;
  summary.message = message;
  summary.covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
  summary.covariance.diagonal().setConstant(kInf);
  summary.sigma.setConstant(kInf);
  summary.observability.determined.fill(false);
  summary.observability.from_data.fill(false);
  return summary;
}

}  // namespace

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
  if (nominal_R_VB) {
    const Eigen::Matrix3d& R = *nominal_R_VB;
    if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        R.determinant() < 0.0)
      return fail("nominal R_VB is not a rotation matrix");
  }
  if (!nominal_l_B.allFinite()) return fail("nominal lever arm must be finite");
  if (!(min_speed_mps >= 0.0) || !std::isfinite(min_speed_mps))
    return fail("min speed must be finite and >= 0 m/s");
  if (!(huber_threshold > 0.0) || !std::isfinite(huber_threshold))
    return fail("Huber threshold must be > 0");
  if (max_iterations < 1) return fail("max iterations must be >= 1");
  if (!(angle_tolerance_rad > 0.0) || !(lever_arm_tolerance_m > 0.0))
    return fail("tolerances must be > 0");
  if (min_samples < 1) return fail("min samples must be >= 1");
  if (!(excitation_sigmas >= 0.0)) return fail("excitation sigmas must be >= 0");
  if (!(max_variance_inflation >= 1.0)) return fail("max variance inflation must be >= 1");
  if (!(weak_angle_sigma_rad > 0.0) || !(weak_lever_arm_sigma_m > 0.0))
    return fail("weak thresholds must be > 0");
  return true;
}

EstimatorSummary Solve(const EstimatorOptions& options, const ImuLog& log) {
  EstimatorSummary summary;
  summary.samples_total = static_cast<int>(log.size());
  std::string error;
  if (!options.IsValid(&error))
    return Failure(Status::kBadInput, "invalid options: " + error, summary);
  SampleSet samples;
  if (!samples.Assign(log, options.min_speed_mps, &error))
    return Failure(Status::kBadInput, error, summary);
  summary.samples_used = static_cast<int>(samples.size());
  if (options.nominal_R_VB) summary.R_VB = *options.nominal_R_VB;
  summary.l_B = options.nominal_l_B;
  summary.mounting_rpy_rad = MountingRpyFromR_VB(summary.R_VB);
  if (static_cast<int>(samples.size()) < options.min_samples) {
    return Failure(Status::kNotEnoughMotion,
                   std::to_string(samples.size()) + " samples at or above " +
                       Format("%.3g", options.min_speed_mps) + " m/s; at least " +
                       std::to_string(options.min_samples) + " needed",
                   summary);
  }

  Eigen::Matrix<double, 6, 1> sum_z;
  const Matrix6d S_raw = samples.SecondMoment(&sum_z);
  const double n_raw = static_cast<double>(samples.size());
  const InitialAttitude init = InitialR_VB(n_raw, S_raw, sum_z.head<3>(), options.nominal_R_VB);
  const Eigen::Matrix3d R0_VB = options.nominal_R_VB ? *options.nominal_R_VB : init.R_VB;
  State s{init.R_VB, options.nominal_l_B};

  // The weighted moment at a state: fixed weights use the one-pass moment; Huber reweights every
  // iteration.
  auto moments = [&](const State& at, bool with_squared) {
    if (!options.robust) {
      WeightedMoments m;
      m.S = S_raw;
      m.n = n_raw;
      m.S_squared = S_raw;
      m.n_squared = n_raw;
      return m;
    }
    const Eigen::Matrix2d W =
        ResidualCovariance(options.noise.velocity_sigma_mps, options.noise.gyro_sigma_radps,
                           options.noise.nhc_sigma_mps, at.R_VB, at.l_B)
            .inverse();
    return samples.HuberMoments(ResidualMap(at.R_VB, at.l_B), W, options.huber_threshold,
                                with_squared);
  };

  Status status = Status::kMaxIterations;
  int iteration = 0;
  for (iteration = 1; iteration <= options.max_iterations; ++iteration) {
    const WeightedMoments m = moments(s, false);
    const Linearisation lin = Linearise(options, R0_VB, s, m.S, m.n);
    const Matrix6d H = lin.fit.H + lin.prior.H;
    const Vector6d g = lin.fit.g + lin.prior.g;
    const Eigen::MatrixXd& B = lin.basis;
    const Eigen::LDLT<Eigen::MatrixXd> reduced(B.transpose() * H * B);
    if (reduced.info() != Eigen::Success || !reduced.isPositive()) {
      status = Status::kDiverged;
      error = "normal equations not positive definite at iteration " + std::to_string(iteration);
      break;
    }
    Vector6d dx = -B * reduced.solve(B.transpose() * g);
    if (!options.robust) {
      // Step halving on the linearisation's own cost (weights held), O(1) through the moment.
      const double cost0 = lin.fit.cost + lin.prior.cost;
      for (int halving = 0; halving < 30; ++halving) {
        State trial = s;
        Apply(dx, &trial);
        const double cost = BuildNormalEquations(S_raw - NoiseMoment(options.noise, n_raw),
                                                 trial.R_VB, trial.l_B, lin.W, true)
                                .cost +
                            BuildPrior(options, R0_VB, trial).cost;
        if (cost <= cost0 + 1e-12 * std::abs(cost0) || dx.lpNorm<Eigen::Infinity>() < 1e-9) break;
        dx *= 0.5;
      }
    }
    Apply(dx, &s);
    if (!s.R_VB.allFinite() || !s.l_B.allFinite() || s.l_B.norm() > kDivergedLeverArmM) {
      status = Status::kDiverged;
      error = "the lever arm ran away (|l_B| > 1e4 m) at iteration " + std::to_string(iteration);
      break;
    }
    if (dx.head<3>().lpNorm<Eigen::Infinity>() < options.angle_tolerance_rad &&
        dx.tail<3>().lpNorm<Eigen::Infinity>() < options.lever_arm_tolerance_m) {
      status = Status::kConverged;
      break;
    }
  }
  summary.iterations = std::min(iteration, options.max_iterations);
  summary.R_VB = s.R_VB;
  summary.l_B = s.l_B;
  summary.mounting_rpy_rad = MountingRpyFromR_VB(s.R_VB);
  if (status == Status::kDiverged) return Failure(status, error, summary);

  // Covariance at the estimate: sandwich A^-1 B A^-1 on the step subspace, A from the
  // noise-corrected moment (the estimating equations), B = sum J^T W J from the measured moment
  // (their scatter); roll from its expected value.
  const WeightedMoments m = moments(s, true);
  const Linearisation lin = Linearise(options, R0_VB, s, m.S, m.n);
  const NormalEquations measured = BuildNormalEquations(m.S_squared, s.R_VB, s.l_B, lin.W, true);
  const NormalEquations raw = BuildNormalEquations(S_raw, s.R_VB, s.l_B, lin.W, true);
  const Eigen::MatrixXd& B = lin.basis;
  const Eigen::MatrixXd A_inv = (B.transpose() * (lin.fit.H + lin.prior.H) * B).inverse();
  const Eigen::MatrixXd C = A_inv * (B.transpose() * (measured.H + lin.prior.H) * B) * A_inv;
  // Variance factor: residuals larger than the noise model says (real NHC violations) inflate the
  // covariance.
  const double dof = 2.0 * m.n - static_cast<double>(B.cols());
  const double variance_factor =
      dof > 0.0 ? 2.0 * (options.robust ? 0.5 * m.sum_rho_mahalanobis2 : raw.cost) / dof : 1.0;
  summary.covariance = B * C * B.transpose() * std::max(1.0, variance_factor);
  summary.final_cost = (options.robust ? 0.5 * m.sum_rho_mahalanobis2 : raw.cost) + lin.prior.cost;
  const Eigen::Matrix<double, 2, 6> Tyz = ResidualMap(s.R_VB, s.l_B);
  summary.residual_rms_mps =
      std::sqrt(std::max(0.0, (Tyz * S_raw * Tyz.transpose()).trace() / (2.0 * n_raw)));

  Observability& obs = summary.observability;
  FillSpectrum(lin.fit.H, &obs);
  obs.from_data = lin.from_data;
  obs.determined = lin.from_data;
  obs.determined[0] = !std::isinf(options.prior.roll_sigma_rad);
  for (int k = 0; k < 3; ++k) {
    if (!obs.from_data[3 + k] && !std::isinf(options.prior.lever_arm_sigma_m[k]))
      obs.determined[3 + k] = true;
  }
  // A parameter with a component along a held direction has no finite variance.
  for (int k = 0; k < 6; ++k) {
    if (obs.determined[k]) continue;
    summary.covariance.row(k).setConstant(std::numeric_limits<double>::quiet_NaN());
    summary.covariance.col(k).setConstant(std::numeric_limits<double>::quiet_NaN());
    summary.covariance(k, k) = kInf;
  }
  summary.sigma = summary.covariance.diagonal().cwiseSqrt();

  obs.unobservable.push_back(
      std::isinf(options.prior.roll_sigma_rad)
          ? "roll: unobservable from NHC, held at the start (no prior)"
          : "roll: unobservable from NHC, held at prior (sigma " +
                Format("%.3g", options.prior.roll_sigma_rad * 180.0 / M_PI) +
                " deg, centre: " + (options.nominal_R_VB ? "nominal" : init.roll_source) + ")");
  const bool lever_prior = lin.prior.H.bottomRightCorner<3, 3>().trace() > 0.0;
  bool confounded = false;
  for (const std::string& reason : lin.lever.reasons) {
    obs.unobservable.push_back(reason + (lever_prior ? ", held at prior" : ", held at nominal"));
    confounded = confounded || reason.find("confounded") != std::string::npos;
  }
  if (confounded)
    obs.weak.push_back("pitch, yaw: conditional on the confounded lever arm held at the " +
                       std::string(lever_prior ? "prior" : "nominal") +
                       "; their sigma excludes its error");
  for (int k = 1; k < 6; ++k) {
    if (!obs.determined[k] || !std::isfinite(summary.sigma[k])) continue;
    const bool angle = k < 3;
    const double limit = angle ? options.weak_angle_sigma_rad : options.weak_lever_arm_sigma_m;
    if (summary.sigma[k] > limit)
      obs.weak.push_back(std::string(kParameterNames[k]) + ": sigma " +
                         (angle ? Format("%.3g deg", summary.sigma[k] * 180.0 / M_PI)
                                : Format("%.3g m", summary.sigma[k])));
  }

  summary.status = status;
  summary.message = status == Status::kConverged
                        ? "converged in " + std::to_string(summary.iterations) + " iterations"
                        : "stopped after " + std::to_string(summary.iterations) +
                              " iterations without converging";
  if (variance_factor > 1.0)
    summary.message += "; residuals exceed the noise model by " +
                       Format("%.3g", std::sqrt(variance_factor)) + "x, covariance scaled up";
  return summary;
}

}  // namespace vfe
