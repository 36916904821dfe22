#include "experiments/sweep/predict.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>
#include <optional>

#include "estimator/mounting_angles.h"
#include "estimator/prior_angles.h"
#include "estimator/rotation.h"
#include "experiments/sweep/monte_carlo.h"
#include "sim/drive_simulator.h"
#include "sim/imu_model.h"
#include "sim/random_stream.h"

namespace vfe::experiments {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

NoiseFreeSolve SolveNoiseFree(const EstimatorOptions& options, const ImuLog& log,
                              const sim::Mounting& truth) {
  NoiseFreeSolve d;
  d.summary = Solve(options, log);
  if (!d.summary.IsSolutionUsable()) return d;
  const EstimatorSummary& s = d.summary;
  d.error.head<3>() = RotationErrorAngles(s.R_VB, truth.R_VB);
  d.error.tail<3>() = truth.R_VB * (s.l_B - truth.l_B);
  // The lever arm along the true V axes, as the Monte Carlo's lever_arm_error_V: T P T^T with
  // T = diag(I, R_VB_true). An undetermined parameter keeps its infinite variance, its
  // covariances zero.
  Matrix6d T = Matrix6d::Identity();
  T.bottomRightCorner<3, 3>() = truth.R_VB;
  Matrix6d P = s.noise_covariance;
  Eigen::Matrix<bool, 6, 1> undetermined;
  for (int k = 0; k < 6; ++k) undetermined[k] = !std::isfinite(P(k, k));
  for (int k = 0; k < 6; ++k) {
    if (!undetermined[k]) continue;
    P.row(k).setZero();
    P.col(k).setZero();
  }
  d.noise_covariance_V = T * P * T.transpose();
  for (int k = 0; k < 6; ++k) {
    const bool lever = k >= 3;
    if (undetermined[k] || (lever && undetermined.tail<3>().any()))
      d.noise_covariance_V(k, k) = kInf;
  }
  return d;
}

std::vector<RollErrorNode> RollErrorNodes(const Experiment& experiment, std::size_t point) {
  const PointConfig& config = experiment.points[point].config;
  if (config.nominal.mode == NominalMode::kNone) return {{0.0, 1.0}};
  // The roll the estimator holds (prior_angles.h: the left rotation about V's x between the truth
  // and the nominal) of the Monte Carlo's trials 0, 1, ...: minus the nominal's roll error (the
  // Monte Carlo draws the nominal in prior angles, DrawNominal).
  std::vector<double> roll_rad(kRollErrorDraws);
  for (std::size_t k = 0; k < roll_rad.size(); ++k) {
    const sim::Mounting truth = DrawTrueMounting(config.mounting, experiment.seed, point, k);
    const sim::Mounting nominal = *DrawNominal(config, truth, experiment.seed, point, k);
    roll_rad[k] = PriorAngles(truth.R_VB, nominal.R_VB)[0];
  }
  std::sort(roll_rad.begin(), roll_rad.end());
  std::vector<RollErrorNode> nodes;
  const std::size_t n = roll_rad.size(), bins = kRollErrorNodes;
  for (std::size_t i = 0; i < bins; ++i) {
    const auto first = roll_rad.begin() + static_cast<std::ptrdiff_t>(i * n / bins),
               last = roll_rad.begin() + static_cast<std::ptrdiff_t>((i + 1) * n / bins);
    const double count = static_cast<double>(last - first);
    nodes.push_back({std::accumulate(first, last, 0.0) / count, count / static_cast<double>(n)});
  }
  return nodes;
}

int PredictionDrives(const Experiment& experiment, std::size_t point) {
  const PointConfig& config = experiment.points[point].config;
  if (!sim::DriveDependsOnSeed(config.drive)) return 1;
  const std::int64_t drives =
      (experiment.trials + config.trials_per_drive - 1) / config.trials_per_drive;
  return static_cast<int>(std::clamp<std::int64_t>(drives, 1, kMaxPredictionDrives));
}

PointPrediction PredictPoint(const Experiment& experiment, std::size_t point, double curve_step_s,
                             bool with_curve) {
  const SweepPoint& sp = experiment.points[point];
  const PointConfig& config = sp.config;
  PointPrediction out;
  out.label = sp.label;
  for (std::size_t a = 0; a < experiment.axes.size(); ++a)
    out.values.push_back(experiment.axes[a].texts[sp.axis_index[a]]);
  // The Monte Carlo's drives of the point (the same seed stream as vfe sweep), the IMU at the mean
  // mounting (the errors in V's axes do not depend on where the IMU sits: the log is a rigid
  // transformation of Vo's motion).
  sim::ImuErrorModel clean = config.imu;
  clean.enabled = false;
  const sim::Mounting truth = MeanMounting(config.mounting);
  const auto drive_log = [&](int g) {
    const sim::Drive drive = sim::SimulateDrive(
        config.drive, sim::StreamSeed(experiment.seed, point, static_cast<std::uint64_t>(g),
                                      sim::RandomPurpose::kDrive));
    return sim::MakeImuLog(drive, truth, clean, experiment.seed, point, 0);
  };
  const ImuLog log = drive_log(0);
  out.drive_duration_s = log.empty() ? 0.0 : log.back().t - log.front().t;
  EstimatorOptions options = ResolvedEstimatorOptions(config);
  options.noise_free_input = true;
  options.nominal_l_B = truth.l_B;
  options.nominal_lever_arm_sigma_m = NominalLeverArmSigma(config);

  // The nominal at the truth but for its roll, which the NHC cannot see (the estimator holds it
  // at the nominal's, CONVENTIONS fact 1) and which moves the other parameters non-linearly
  // where the vehicle terms are non-zero: the bias and its scatter are expectations over the roll
  // error (RollErrorNodes). The nominal's other errors are estimated out.
  const std::vector<RollErrorNode> nodes = RollErrorNodes(experiment, point);
  std::size_t centre = 0;
  for (std::size_t i = 1; i < nodes.size(); ++i)
    if (std::abs(nodes[i].roll_rad) < std::abs(nodes[centre].roll_rad)) centre = i;
  const auto node_options = [&](const RollErrorNode& node) {
    EstimatorOptions o = options;
    if (config.nominal.mode != NominalMode::kNone)
      o.nominal_R_VB =
          R1(-node.roll_rad) * truth.R_VB;  // PriorAngles(truth, nominal)[0] = roll_rad
    return o;
  };
  Vector6d mean = Vector6d::Zero();
  Matrix6d second = Matrix6d::Zero(), noise = Matrix6d::Zero();
  out.status = Status::kConverged;
  out.determined.fill(true);
  const EstimatorOptions centre_options = node_options(nodes[centre]);
  Vector6d centre_error = Vector6d::Zero();
  // The nominal lever arm's error along the directions the drive does not determine moves pitch
  // and yaw (the estimator considers it: sigma budget "nominal lever arm"); the Monte Carlo draws
  // that error per trial, so its share (its variances: the diagonal) is part of the spread too.
  Vector6d nominal_share = Vector6d::Zero();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const NoiseFreeSolve d = SolveNoiseFree(node_options(nodes[i]), log, truth);
    out.status = d.summary.status;
    if (!d.summary.IsSolutionUsable()) break;
    mean += nodes[i].weight * d.error;
    second += nodes[i].weight * d.error * d.error.transpose();
    noise += nodes[i].weight * d.noise_covariance_V;
    for (int j = 0; j < 6; ++j)
      out.determined[j] = out.determined[j] && d.summary.observability.determined[j];
    if (i == centre) {
      out.reported_sigma = d.summary.sigma;
      for (int k = 0; k < kSigmaSourceCount; ++k)
        out.reported_sigma_budget[static_cast<std::size_t>(k)] =
            SigmaBudgetAlong(d.summary, k, truth.R_VB);
      const Eigen::Matrix3d P_ll = d.summary.covariance.block<3, 3>(3, 3);
      if (P_ll.allFinite())
        out.reported_sigma.tail<3>() =
            (truth.R_VB * P_ll * truth.R_VB.transpose()).diagonal().cwiseSqrt();
      centre_error = d.error;
      nominal_share = SigmaBudgetAlong(d.summary, kNominalLeverArmSource, truth.R_VB);
    }
  }
  // Where the drive depends on its seed (a rough road: where on it the car drives), the bias moves
  // from drive to drive, and the Monte Carlo's spread holds that scatter: the other drives are
  // solved at the centre roll node, their mean shifts the bias and their covariance adds to the
  // predicted one (on the bumpy figure-eight it was 5-8 times the noise's sigma).
  out.drives = PredictionDrives(experiment, point);
  Vector6d drive_mean = centre_error;
  Matrix6d drive_second = centre_error * centre_error.transpose();
  for (int g = 1; g < out.drives && out.status == Status::kConverged; ++g) {
    const NoiseFreeSolve d = SolveNoiseFree(centre_options, drive_log(g), truth);
    out.status = d.summary.status;
    if (!d.summary.IsSolutionUsable()) break;
    drive_mean += d.error;
    drive_second += d.error * d.error.transpose();
    for (int j = 0; j < 6; ++j)
      out.determined[j] = out.determined[j] && d.summary.observability.determined[j];
  }
  out.sigma.setConstant(kInf);
  out.noise_sigma.setConstant(kInf);
  out.roll_error_sigma.setConstant(kInf);
  out.drive_sigma.setConstant(kInf);
  out.bias.setConstant(std::numeric_limits<double>::quiet_NaN());
  if (out.status != Status::kConverged) {
    out.determined.fill(false);
    out.rmse.setConstant(kInf);
    return out;
  }
  Matrix6d drive_scatter = Matrix6d::Zero();
  if (out.drives > 1) {
    const double n = out.drives;
    drive_mean /= n;
    drive_scatter = (drive_second - n * drive_mean * drive_mean.transpose()) / (n - 1.0);
  }
  out.bias = mean + (drive_mean - centre_error);
  const Matrix6d scatter = second - mean * mean.transpose();
  out.covariance = noise + scatter + drive_scatter;
  for (int j = 0; j < 6; ++j)
    if (std::isfinite(nominal_share[j])) out.covariance(j, j) += nominal_share[j];
  out.noise_sigma = noise.diagonal().cwiseSqrt();
  out.roll_error_sigma = scatter.diagonal().cwiseMax(0.0).cwiseSqrt();
  out.drive_sigma = drive_scatter.diagonal().cwiseMax(0.0).cwiseSqrt();
  out.sigma = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int j = 0; j < 6; ++j) {
    if (!out.determined[j]) out.sigma[j] = kInf;
    out.rmse[j] = out.determined[j] ? std::hypot(out.bias[j], out.sigma[j]) : kInf;
  }
  if (!with_curve) return out;
  out.sigma_vs_time = ConvergenceCurve(
      log, centre_options,
      curve_step_s > 0.0 ? curve_step_s : DefaultConvergenceStep(out.drive_duration_s));
  return out;
}

std::vector<PointPrediction> PredictExperiment(const Experiment& experiment, double curve_step_s) {
  std::vector<PointPrediction> out(experiment.points.size());
  std::vector<std::exception_ptr> failed(out.size());
  const long n = static_cast<long>(out.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long p = 0; p < n; ++p) {
    const std::size_t i = static_cast<std::size_t>(p);
    try {
      out[i] = PredictPoint(experiment, i, curve_step_s, true);
    } catch (...) {
      failed[i] = std::current_exception();
    }
  }
  // The first failing point's error (a config the simulator rejects names its field).
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace vfe::experiments
