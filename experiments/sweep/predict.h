// `vfe predict`: a calibration's accuracy at every sweep point of an experiment without Monte Carlo
// (issue 12). Per point: the point's drive simulated once without sensor errors (drive 0 of the
// point's seed) and the estimator solved on it, in its noise-free mode
// (EstimatorOptions::noise_free_input) with the point's own options and noise model, at the
// nominal's roll errors of RollErrorNodes (the nominal otherwise at the truth). The errors'
// expectation over the roll error is the systematic bias (NHC violations the model does not
// capture, and what a held roll error does through them); the predicted sigma adds the covariance
// the sensor noise alone gives (EstimatorSummary::noise_covariance) and the errors' scatter over
// the roll error. Where the drive depends on its seed (sim::DriveDependsOnSeed: a rough road), the
// Monte Carlo's next drives too (PredictionDrives), solved at the centre roll node: their mean
// shifts the bias, their scatter adds to sigma. Angles are rotations about V's axes, the lever arm
// is along V's axes.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "estimator/convergence.h"
#include "estimator/nhc_estimator.h"
#include "experiments/sweep/experiment_config.h"
#include "sim/imu_model.h"

namespace vfe::experiments {

struct PointPrediction {
  std::string label;
  // the point's value of each sweep axis, as written in the file
  std::vector<std::string> values;
  double drive_duration_s = 0.0;
  Status status = Status::kBadInput;
  // roll, pitch, yaw about V's axes (rad); lever arm x, y, z along V's axes (m). sigma +inf and
  // rmse +inf where not determined.
  Vector6d sigma = Vector6d::Zero();
  // sigma's parts: sigma^2 = noise_sigma^2 + roll_error_sigma^2 + drive_sigma^2. noise_sigma: the
  // sensor noise's (RMS over the roll errors); roll_error_sigma: the errors' scatter over the roll
  // error; drive_sigma: their scatter over the `drives` drives (0 with one).
  Vector6d noise_sigma = Vector6d::Zero();
  Vector6d roll_error_sigma = Vector6d::Zero();
  Vector6d drive_sigma = Vector6d::Zero();
  int drives = 1;
  // The sigma the estimator itself reports at the roll error's centre node (priors and held
  // vehicle terms considered, as vfe estimate and the Monte Carlo's /trials/sigma); sigma_vs_time
  // is its curve.
  Vector6d reported_sigma = Vector6d::Zero();
  // reported_sigma's variance by source (SigmaSourceName order; vfe::SigmaBudgetAlong the true V
  // axes): what sets it, e.g. a vehicle term held at its prior.
  std::array<Vector6d, kSigmaSourceCount> reported_sigma_budget{};
  // The predicted covariance of the error (noise_sigma's covariance plus the errors' scatter over
  // the roll error), same order and axes; +inf on the diagonal where not determined.
  Matrix6d covariance = Matrix6d::Zero();
  // the error's expectation over the roll error
  Vector6d bias = Vector6d::Zero();
  Vector6d rmse = Vector6d::Zero();
  std::array<bool, 6> determined{};
  // reported sigma versus drive time (prefixes of the first draw's drive, ConvergenceCurve)
  std::vector<ConvergencePoint> sigma_vs_time;
};

// One noise-free solve (EstimatorOptions::noise_free_input) of a log made at the true mounting
// `truth`: its error (the bias at this nominal) and the covariance the sensor noise alone gives it
// (EstimatorSummary::noise_covariance), angles about V's axes, lever arm along the true V axes;
// +inf on the diagonal where not determined.
struct NoiseFreeSolve {
  EstimatorSummary summary;
  Vector6d error = Vector6d::Zero();
  Matrix6d noise_covariance_V = Matrix6d::Zero();
};
NoiseFreeSolve SolveNoiseFree(const EstimatorOptions& options, const ImuLog& log,
                              const sim::Mounting& truth);

// The held roll errors a prediction solves at, with their weights (sum 1): the roll error the
// Monte Carlo's first kRollErrorDraws trials' nominals leave (PriorAngles' roll between truth and
// nominal), sorted into kRollErrorNodes equal-probability bins, each bin's node its draws' mean
// (the mean of the draws exactly; their variance within 0.6 % for a normal roll error, where the
// bins' middle quantiles left it 5 % short and every roll-driven sigma 2.6 % short). The bias is an
// even, sharply peaked function of it on a car whose tyres slip (the pitch centre takes up the
// slip a roll error turns into the vertical), so a polynomial rule would not do. One node (0)
// without a nominal.
inline constexpr int kRollErrorNodes = 24;
inline constexpr std::size_t kRollErrorDraws = 4096;
struct RollErrorNode {
  double roll_rad = 0.0;
  double weight = 1.0;
};
std::vector<RollErrorNode> RollErrorNodes(const Experiment& experiment, std::size_t point);

// The drives a prediction solves: 1 where the drive does not depend on its seed, else the Monte
// Carlo's drive count for the point (trials / trials_per_drive, rounded up), at most
// kMaxPredictionDrives (8 drives estimate the scatter's variance within about +-50 %, chi-square
// with 7 degrees of freedom, at 8 simulations instead of the Monte Carlo's 10-30).
inline constexpr int kMaxPredictionDrives = 8;
int PredictionDrives(const Experiment& experiment, std::size_t point);

// Predicts every point (in parallel over points with OpenMP; the result does not depend on the
// thread count). curve_step_s: the prefix step of sigma_vs_time (<= 0: DefaultConvergenceStep).
std::vector<PointPrediction> PredictExperiment(const Experiment& experiment, double curve_step_s);

// The predicted accuracy of one point (index `point` of experiment.points, for its seed); without
// the curve (sigma_vs_time left empty) when with_curve is false.
PointPrediction PredictPoint(const Experiment& experiment, std::size_t point, double curve_step_s,
                             bool with_curve);

}  // namespace vfe::experiments
