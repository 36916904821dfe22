#include "experiments/sweep/monte_carlo.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "estimator/observability.h"
#include "estimator/prior_angles.h"
#include "estimator/rotation.h"
#include "experiments/results/point_statistics.h"
#include "experiments/results/whole_results_file.h"
#include "experiments/testing/source_tree.h"

namespace vfe::experiments {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/vfe_mc_" + std::to_string(getpid()) + "_" + name;
}

// A small kinematic experiment: 2 sweep points, 13 trials each in drive groups of 5 (uneven),
// random mountings, nominal errors and IMU noise, so every random stream is exercised.
Experiment SmallExperiment() {
  return ParseExperiment(R"(
trials = 13
seed = 99
trials_per_drive = 5
[drive]
backend = "kinematic"
duration_s = 20
[mounting]
yaw_deg = { distribution = "uniform", min = -180, max = 180 }
pitch_deg = { distribution = "normal", std = 3 }
lever_arm_x_m = { distribution = "normal", mean = 1, std = 0.3 }
[nominal]
yaw_error_deg = { distribution = "normal", std = 2 }
lever_arm_x_error_m = { distribution = "normal", std = 0.1 }
[estimator.noise]
nhc_sigma_mps = 0
[sweep]
"imu.velocity_white_sigma_mps" = [0.02, 0.05]
)",
                         "small.toml");
}

template <typename M>
bool SameBits(const M& a, const M& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// Every column of two row sets, bit for bit.
void ExpectIdentical(const std::vector<TrialRow>& a, const std::vector<TrialRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const TrialRow &x = a[i], &y = b[i];
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(x.point_index, y.point_index);
    EXPECT_EQ(x.trial_index, y.trial_index);
    EXPECT_EQ(x.drive_index, y.drive_index);
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.iterations, y.iterations);
    EXPECT_EQ(x.samples_used, y.samples_used);
    EXPECT_TRUE(SameBits(x.R_VB_true, y.R_VB_true) && SameBits(x.R_VB_nominal, y.R_VB_nominal) &&
                SameBits(x.R_VB_est, y.R_VB_est) && SameBits(x.l_B_est, y.l_B_est) &&
                SameBits(x.error, y.error) && SameBits(x.sigma, y.sigma) &&
                SameBits(x.covariance, y.covariance) &&
                SameBits(x.info_eigenvalues, y.info_eigenvalues) &&
                SameBits(x.initial_error, y.initial_error));
    EXPECT_EQ(std::memcmp(&x.nees, &y.nees, sizeof x.nees), 0);
    EXPECT_EQ(x.determined, y.determined);
    EXPECT_EQ(x.residual_rms_mps, y.residual_rms_mps);
    EXPECT_EQ(x.speed_mean_mps, y.speed_mean_mps);
  }
}

RunSummary RunTrials(const Experiment& e, const std::string& path, int threads, int shard = 1,
                     int shards = 1, bool resume = false, std::int64_t limit = -1) {
  RunOptions o;
  o.output_path = path;
  o.threads = threads;
  o.shard_index = shard;
  o.shard_count = shards;
  o.resume = resume;
  o.max_new_trials = limit;
  o.batch_rows = 4;  // many small batches: the batching must not change the results
  return RunExperiment(e, o);
}

TEST(MonteCarloTest, ResultsAreIdenticalForAnyThreadCountAndShardSplit) {
  const Experiment e = SmallExperiment();
  const std::string one = TempPath("one.h5"), two = TempPath("two.h5"), s1 = TempPath("s1.h5"),
                    s2 = TempPath("s2.h5"), merged = TempPath("merged.h5");
  const RunSummary a = RunTrials(e, one, 1);
  EXPECT_TRUE(a.complete);
  EXPECT_EQ(a.trials_run, 26);
  EXPECT_EQ(a.drives_simulated, 6);  // ceil(13 / 5) = 3 drive groups per point
  EXPECT_TRUE(RunTrials(e, two, 2).complete);
  const RunSummary first = RunTrials(e, s1, 2, 1, 2);
  const RunSummary second = RunTrials(e, s2, 1, 2, 2);
  EXPECT_TRUE(first.shard_complete && second.shard_complete);
  EXPECT_FALSE(first.complete);
  EXPECT_EQ(first.trials_run + second.trials_run, 26);
  const MergeSummary m = MergeResults(merged, {s1, s2});
  EXPECT_TRUE(m.complete);

  const ResultsContents r1 = ReadResults(one);
  EXPECT_TRUE(r1.complete);
  ASSERT_EQ(r1.rows.size(), 26u);
  // The trials really differ (random mountings and noise), so identity below is not trivial.
  EXPECT_NE(r1.rows[0].R_VB_true(0, 0), r1.rows[1].R_VB_true(0, 0));
  EXPECT_NE(r1.rows[0].error[2], r1.rows[1].error[2]);
  // Trials of one drive group share the drive (same excitation), other groups and points have their
  // own index.
  EXPECT_EQ(r1.rows[0].drive_index, 0);
  EXPECT_EQ(r1.rows[5].drive_index, 1);
  EXPECT_EQ(r1.rows[0].speed_mean_mps, r1.rows[4].speed_mean_mps);
  ExpectIdentical(r1.rows, ReadResults(two).rows);
  const ResultsContents rm = ReadResults(merged);
  EXPECT_TRUE(rm.complete);
  ExpectIdentical(r1.rows, rm.rows);
  ASSERT_TRUE(rm.example.has_value());
  EXPECT_EQ(rm.example->t.size(), r1.example->t.size());
  EXPECT_EQ(rm.header.resolved_config, r1.header.resolved_config);
  for (const std::string& p : {one, two, s1, s2, merged}) std::remove(p.c_str());
}

TEST(MonteCarloTest, InterruptedRunKeepsItsTrialsAndResumeFinishesIdentically) {
  const Experiment e = SmallExperiment();
  const std::string full = TempPath("full.h5"), part = TempPath("part.h5");
  ASSERT_TRUE(RunTrials(e, full, 2).complete);
  // Stop after 9 new trials, as an interrupt would: the file is valid and holds exactly those
  // trials.
  const RunSummary stopped = RunTrials(e, part, 2, 1, 1, false, 9);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_FALSE(stopped.complete);
  const ResultsContents partial = ReadResults(part);
  EXPECT_FALSE(partial.complete);
  EXPECT_EQ(partial.rows.size(), 9u);
  // A second interruption, then the resume that finishes.
  EXPECT_EQ(RunTrials(e, part, 1, 1, 1, true, 5).trials_in_file, 14);
  const RunSummary resumed = RunTrials(e, part, 2, 1, 1, true);
  EXPECT_EQ(resumed.trials_run, 12);
  EXPECT_TRUE(resumed.complete);
  const ResultsContents done = ReadResults(part);
  EXPECT_TRUE(done.complete);
  ExpectIdentical(ReadResults(full).rows, done.rows);
  // A cancel flag set before the start runs nothing and leaves a valid, empty file.
  std::atomic<bool> cancel{true};
  RunOptions o;
  o.output_path = TempPath("cancelled.h5");
  o.cancel = &cancel;
  EXPECT_EQ(RunExperiment(e, o).trials_run, 0);
  EXPECT_EQ(ReadResults(o.output_path).rows.size(), 0u);
  // Resuming with a different experiment (another seed) is refused.
  const Experiment other = ParseExperiment(e.text, "small.toml", {"seed=100"});
  EXPECT_THROW(RunTrials(other, part, 1, 1, 1, true), ResumeError);
  for (const std::string& p : {full, part, o.output_path}) std::remove(p.c_str());
}

// Every trial goes to its final row as it completes: an interrupted file holds its trials sorted by
// (point, trial), each in the row the finished file gives it; a file whose rows sit elsewhere (an
// older vfe compacted its partial files) is not resumed into.
TEST(MonteCarloTest, TrialsAreWrittenOnceIntoTheirFinalRows) {
  const Experiment e = SmallExperiment();
  const std::string full = TempPath("rows_full.h5"), part = TempPath("rows_part.h5"),
                    compacted = TempPath("rows_compacted.h5");
  ASSERT_TRUE(RunTrials(e, full, 2).complete);
  const ResultsContents all = ReadResults(full);
  ASSERT_EQ(all.rows.size(), 26u);
  for (std::size_t i = 0; i < all.rows.size(); ++i) EXPECT_EQ(all.slots[i], std::int64_t(i));
  RunTrials(e, part, 2, 1, 1, false, 9);
  const ResultsContents partial = ReadResults(part);
  ASSERT_EQ(partial.rows.size(), 9u);
  for (std::size_t i = 0; i < partial.rows.size(); ++i) {
    const TrialRow& r = partial.rows[i];
    const std::int64_t slot = r.point_index * 13 + r.trial_index;  // 13 trials per point
    EXPECT_EQ(partial.slots[i], slot);
    ExpectIdentical({all.rows[slot]}, {r});
  }
  std::vector<TrialRow> gap(all.rows.begin(), all.rows.begin() + 4);
  gap.push_back(all.rows[6]);
  WriteResultsFile(compacted, all.header, gap, std::nullopt, false);
  EXPECT_THROW(RunTrials(e, compacted, 1, 1, 1, true), ResumeError);
  for (const std::string& p : {full, part, compacted}) std::remove(p.c_str());
}

TEST(MonteCarloTest, NominalModesAndMountingDraws) {
  PointConfig c;
  c.mounting.yaw = Distribution::Fixed(90 * kDeg);
  c.mounting.lever_arm_y = Distribution::Uniform(1.0, 3.0);
  const sim::Mounting truth = DrawTrueMounting(c.mounting, 1, 0, 0);
  // yaw = +90 deg: the IMU's x axis points to the vehicle's left (CONVENTIONS.md), R_VB * x_B =
  // y_V.
  EXPECT_NEAR((truth.R_VB * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0,
              1e-15);
  EXPECT_GE(truth.l_B.y(), 1.0);
  EXPECT_EQ(DrawTrueMounting(c.mounting, 1, 0, 0).l_B, truth.l_B);
  EXPECT_NE(DrawTrueMounting(c.mounting, 1, 0, 1).l_B, truth.l_B);
  c.nominal.mode = NominalMode::kTruthMean;
  const auto mean = DrawNominal(c, truth, 1, 0, 0);
  ASSERT_TRUE(mean.has_value());
  EXPECT_DOUBLE_EQ(mean->l_B.y(), 2.0);
  c.nominal.mode = NominalMode::kNone;
  EXPECT_FALSE(DrawNominal(c, truth, 1, 0, 0).has_value());
  c.nominal.mode = NominalMode::kTruthPlusError;
  // Large pitch and yaw errors beside the roll error: the truth's prior angles relative to the
  // nominal are exactly minus the drawn errors, so the roll the estimator's roll prior holds is the
  // drawn roll error (with euler312(e) R_true the pitch and yaw errors added about e2 e3 = 5 deg).
  const Eigen::Vector3d e(2.0 * kDeg, 10.0 * kDeg, 30.0 * kDeg);
  c.nominal.roll_error = Distribution::Fixed(e.x());
  c.nominal.pitch_error = Distribution::Fixed(e.y());
  c.nominal.yaw_error = Distribution::Fixed(e.z());
  const auto plus = DrawNominal(c, truth, 1, 0, 0);
  EXPECT_LT((PriorAngles(truth.R_VB, plus->R_VB) + e).norm(), 1e-12);
}

using testing::SourceDir;

// Issue 5's statistical acceptance test on the shipped control experiment (500 trials of a 60 s
// kinematic drive): the estimator's model is exactly true there, so its reported uncertainty must
// match the Monte Carlo scatter.
TEST(MonteCarloTest, KinematicControlCaseIsConsistent) {
  const Experiment e = LoadExperiment(SourceDir() + "/experiments/configs/kinematic_control.toml");
  ASSERT_EQ(e.trials, 500);
  const std::string path = TempPath("control.h5");
  const RunSummary s = RunTrials(e, path, 0);
  ASSERT_TRUE(s.complete);
  const ResultsContents c = ReadResults(path);
  const std::vector<PointStatistics> stats = ComputePointStatistics(c.rows, 1);
  const PointStatistics& p = stats[0];
  EXPECT_EQ(p.n_trials, 500);
  EXPECT_EQ(p.convergence_rate, 1.0);
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(kParameterNames[i]);
    ASSERT_EQ(p.n_used[i], 500);
    if (i == 0) {
      // Roll: unobservable from the NHC (CONVENTIONS fact 1), held at the nominal, whose error is
      // N(0, 1 deg).
      EXPECT_EQ(p.unobservable_fraction[0], 1.0);
      // Its reported sigma is the prior's (the data add no roll information; the prior's angles are
      // not exactly the e angles of the error, hence 1%, not exact).
      EXPECT_NEAR(p.sigma_reported_mean[0] / (1 * kDeg), 1.0, 0.01);
      // The sample std of 500 normal draws has a relative standard error of 1/sqrt(2 * 499) = 3.2%:
      // 10% is 3 of them.
      EXPECT_NEAR(p.std_empirical[0] / (1 * kDeg), 1.0, 0.10);
      continue;
    }
    EXPECT_EQ(p.unobservable_fraction[i], 0.0);
    // Spread within 10% of the reported sigma (3 standard errors of the sample std, see above).
    EXPECT_NEAR(p.spread_ratio[i], 1.0, 0.10);
    // No bias: 0 inside the 95% CI of the mean error.
    EXPECT_LE(p.bias_ci95_low[i], 0.0);
    EXPECT_GE(p.bias_ci95_high[i], 0.0);
  }
  // NEES over the determined parameters (roll via its prior included): inside its chi-square 95%
  // bounds.
  EXPECT_EQ(p.nees_dof, 6.0);
  EXPECT_GE(p.nees_mean, p.nees_ci95_low);
  EXPECT_LE(p.nees_mean, p.nees_ci95_high);
  std::printf(
      "control: spread ratios %s, NEES %.3f in [%.3f, %.3f], %.1f trials/s\n",
      [&] {
        std::string t;
        for (int i = 0; i < 6; ++i) t += std::to_string(p.spread_ratio[i]).substr(0, 5) + " ";
        return t;
      }()
          .c_str(),
      p.nees_mean, p.nees_ci95_low, p.nees_ci95_high, s.trials_run / s.wall_s);
  std::remove(path.c_str());
}

// The car's figure-eight at one speed with every nominal roll 3 prior sigmas (6 deg) off: the
// tyre slip K_y is confounded with the lever arm along V's x and must stay held at its prior. With
// roll held at the nominal, the roll error's share of the lever arm's lateral velocity in the
// vertical once separated them: K_y came out "from data" at 0 and x_V 0.6 m off with a sigma of
// centimetres (NEES about 3200) in 55 of 60 such trials (estimator: ClassifyVehicleTerm with roll
// free).
TEST(MonteCarloTest, MujocoSlipStaysHeldAtANominalRollThreePriorSigmasOff) {
  for (const char* roll_error : {"6", "-6"}) {
    const Experiment e =
        LoadExperiment(SourceDir() + "/experiments/configs/default.toml",
                       {"trials=10", "trials_per_drive=10",
                        std::string("nominal.roll_error_deg={distribution=\"normal\", mean=") +
                            roll_error + ", std=0.01}"});
    const std::string path = TempPath(std::string("roll_off") + roll_error + ".h5");
    ASSERT_TRUE(RunTrials(e, path, 0).complete);
    for (const TrialRow& row : ReadResults(path).rows) {
      SCOPED_TRACE("roll error " + std::string(roll_error) + " deg, trial " +
                   std::to_string(row.trial_index));
      EXPECT_NE(row.vehicle_terms_source[0], static_cast<std::int8_t>(VehicleTermSource::kFromData))
          << "K_y " << row.vehicle_terms[0];
      const Eigen::Matrix3d C_V =
          row.R_VB_true * row.covariance.bottomRightCorner<3, 3>() * row.R_VB_true.transpose();
      EXPECT_LT(std::abs(row.lever_arm_error_V.x()), 3.0 * std::sqrt(C_V(0, 0)));
    }
    std::remove(path.c_str());
  }
}

// Ten trials on one 120 s drive of the default car on `terrain` with `manoeuvre`: each converged
// with no lever-arm axis determined; the rows are returned.
std::vector<TrialRow> TrialsWithoutLeverArm(const std::string& terrain,
                                            const std::string& manoeuvre) {
  const Experiment e = LoadExperiment(
      SourceDir() + "/experiments/configs/default.toml",
      {"trials=10", "trials_per_drive=10", "drive.duration_s=120",
       "drive.terrain=\"" + terrain + "\"", "drive.manoeuvre.name=\"" + manoeuvre + "\""});
  const std::string path = TempPath(terrain + "_" + manoeuvre + ".h5");
  EXPECT_TRUE(RunTrials(e, path, 0).complete);
  std::vector<TrialRow> rows = ReadResults(path).rows;
  std::remove(path.c_str());
  EXPECT_EQ(rows.size(), 10u);
  for (const TrialRow& row : rows) {
    EXPECT_EQ(row.status, 0) << "trial " << row.trial_index;
    for (int i = 3; i < 6; ++i)
      EXPECT_FALSE(row.determined[i]) << "trial " << row.trial_index << " " << kParameterNames[i];
  }
  return rows;
}

// A one-way circle at one speed on the bumpy road: the lateral channel cannot tell the lever arm's
// x (x w_z, constant) from yaw (v yaw), and in the vertical the bumps' pitch rate is the pitch
// centre's regressor as well as x's. The lever arm's excitation is analysed net of the terms
// estimated alongside: x is not determined. Analysed without them the bumps "determined" x 1.4 m
// off with a 0.46 m sigma and yaw 2.9 deg off with a 0.18 deg sigma (manoeuvres.toml, 100 trials).
// The undetermined lever arm rests at the nominal, and the yaw the lateral channel ties to it is
// honest (RMS error / RMS sigma below 1.5): before the lever arm was put back at the nominal, an
// earlier linearisation's move of x (1.8 m on manoeuvres.toml) left the yaw 2.4-2.7 sigma off in
// every trial here (ratio 2.55; now 0.63).
TEST(MonteCarloTest, MujocoBumpyCircleLeavesTheLeverArmUndetermined) {
  double yaw_error2 = 0.0, yaw_sigma2 = 0.0;
  for (const TrialRow& row : TrialsWithoutLeverArm("bumpy", "circle")) {
    yaw_error2 += row.error[2] * row.error[2];
    yaw_sigma2 += row.sigma[2] * row.sigma[2];
  }
  EXPECT_LT(std::sqrt(yaw_error2 / yaw_sigma2), 1.5);
}

// A one-way circle at 15 m/s (R 40 m, a_y 5.6 m/s^2) on the bumpy road: K_r's regressor a_y w_x(V)
// is the lever arm's y times the constant a_y, and only the bumps' fluctuations of a_y told them
// apart. The quasi-static roll-axis shift does not describe those: K_r came "from the data" in 77
// of 100 trials (-0.05 +- 0.08 s^2), y_V's error followed it (5.8 K_r, correlation 0.996) and
// scattered 2.19 times its sigma (manoeuvres.toml at 15 m/s). Without turns at different lateral
// accelerations K_r is held (SampleSet::RollAxisSeparationByTurns) and considered; where the lever
// arm is determined (10 of these 40 trials) y is within 3 sigma (measured: RMS error 32 mm, its
// sigma 0.55 m, nearly all K_r's prior).
TEST(MonteCarloTest, MujocoFastBumpyCircleHoldsTheRollAxisShift) {
  const Experiment e =
      LoadExperiment(SourceDir() + "/experiments/configs/default.toml",
                     {"trials=40", "trials_per_drive=4", "drive.terrain=\"bumpy\"",
                      "drive.manoeuvre.name=\"circle\"", "drive.manoeuvre.speed_mps=15",
                      "drive.manoeuvre.radius_m=40"});
  const std::string path = TempPath("fast_bumpy_circle.h5");
  ASSERT_TRUE(RunTrials(e, path, 0).complete);
  const std::vector<TrialRow> rows = ReadResults(path).rows;
  std::remove(path.c_str());
  int determined = 0;
  for (const TrialRow& row : rows) {
    ASSERT_EQ(row.status, 0) << "trial " << row.trial_index;
    EXPECT_EQ(row.vehicle_terms_source[5],
              static_cast<std::int8_t>(VehicleTermSource::kConfoundedLeverArm))
        << "trial " << row.trial_index;
    if (!row.determined[4]) continue;
    ++determined;
    const double sigma_y = std::sqrt(row.sigma_budget.col(4).sum());
    EXPECT_LT(std::abs(row.lever_arm_error_V.y()), 3.0 * sigma_y) << "trial " << row.trial_index;
  }
  EXPECT_GT(determined, 0);
}

// The bumpy slalom: the bumps vary the tyres' load and with it their cornering force, so the yaw
// rate carries 1-2 Hz fluctuations that correlate with the bumps' vertical velocity at Vo. In the
// cornering dive's regressor s w_z^2 they took K_d from 0.016 m (flat) to 0.028 m, and its mean
// into the pitch: +0.076 deg against a 0.035 deg sigma (ratio 2.23, manoeuvres.toml, 100 trials).
// The cornering features use the yaw rate's local quadratic fit over +-0.6 s
// (cornering_half_window_s). Measured, RMS pitch error / RMS sigma over these 80 trials (20
// drives): 1.66 with the fit, 2.92 without (2026-12-25, with the tyres' rolling resistance, whose
// pitch at cruise is 1.7 times K_z's on this car: a bias of 1.4 of the held terms' sigma in every
// trial, 1.48 over the manoeuvres.toml cell's 100; before it 1.29 and 2.62; 10 drives decide the
// ratio to +-0.2).
// RMS error / RMS reported sigma of parameter k over the trials of `e` (each must converge).
double ErrorOverSigma(const Experiment& e, const std::string& file, int k) {
  const std::string path = TempPath(file);
  EXPECT_TRUE(RunTrials(e, path, 0).complete);
  const std::vector<TrialRow> rows = ReadResults(path).rows;
  std::remove(path.c_str());
  double error2 = 0.0, sigma2 = 0.0;
  for (const TrialRow& row : rows) {
    EXPECT_EQ(row.status, 0) << "trial " << row.trial_index;
    error2 += row.error[k] * row.error[k];
    sigma2 += row.sigma[k] * row.sigma[k];
  }
  std::printf("%s: %s ratio %.2f\n", file.c_str(), kParameterNames[k], std::sqrt(error2 / sigma2));
  return std::sqrt(error2 / sigma2);
}

// A straight across the banked terrain's 7 % crossfall (brake/accelerate, 10 m/s): the rear tyres
// hold the car against g c as in a turn, a slip K_y v g c that is the yaw's own signature. Taken as
// level (the experiments' estimator was not told the slope), yaw was 0.19 deg off against a 0.003
// deg sigma (ratio 60.97, manoeuvres.toml on `banked`, 100 trials); the simulated road's slope is
// now its cross slope's sigma (ResolvedEstimatorOptions): measured over these 20 trials, 0.79.
TEST(MonteCarloTest, MujocoBankedStraightYawHoldsTheCrossSlope) {
  const Experiment e =
      LoadExperiment(SourceDir() + "/experiments/configs/default.toml",
                     {"trials=20", "trials_per_drive=20", "drive.duration_s=60",
                      "drive.terrain=\"banked\"", "drive.manoeuvre.name=\"straight\""});
  EXPECT_LT(ErrorOverSigma(e, "banked_straight.h5", 2), 1.5);
}

double BumpySlalomPitchRatio(const std::string& cornering_half_window_s) {
  const Experiment e = LoadExperiment(
      SourceDir() + "/experiments/configs/default.toml",
      {"trials=80", "trials_per_drive=4", "drive.terrain=\"bumpy\"",
       "drive.manoeuvre.name=\"slalom\"", "drive.manoeuvre.amplitude_m=2",
       "drive.manoeuvre.wavelength_m=40",
       "estimator.vehicle_dynamics.cornering_half_window_s=" + cornering_half_window_s});
  return ErrorOverSigma(e, "bumpy_slalom_" + cornering_half_window_s + ".h5", 1);
}

TEST(MonteCarloTest, MujocoBumpySlalomPitchIsNotTheBumpsYawRate) {
  EXPECT_LT(BumpySlalomPitchRatio("0.6"), 1.8);
  EXPECT_GT(BumpySlalomPitchRatio("0"), 2.5);  // the effect the fit removes
}

// Half a figure-eight lap (15 s, duration_sweep.toml): one turn one way, where yaw is told from the
// lever arm's x only by the turn's entry, whose slip transient lags by more than the tyres'
// relaxation length (the rear axle's own lag K_y v^2). Without the lag's consider
// (tyre_relaxation_sigma_m) yaw was +0.072 deg off in every trial against a 0.039 deg sigma (ratio
// 1.91, 100 trials); with it 1.19. Measured over these 40 trials (10 drives): RMS yaw error / RMS
// sigma 1.21 with it, 1.94 without.
double HalfLapYawRatio(const std::string& tyre_relaxation_sigma_m) {
  const Experiment e = LoadExperiment(
      SourceDir() + "/experiments/configs/default.toml",
      {"trials=40", "trials_per_drive=4", "drive.duration_s=15",
       "estimator.vehicle_dynamics.tyre_relaxation_sigma_m=" + tyre_relaxation_sigma_m});
  return ErrorOverSigma(e, "half_lap_" + tyre_relaxation_sigma_m + ".h5", 2);
}

TEST(MonteCarloTest, MujocoHalfLapYawSigmaHoldsTheSlipLag) {
  EXPECT_LT(HalfLapYawRatio("0.5"), 1.4);
  EXPECT_GT(HalfLapYawRatio("0"), 1.6);  // the lag's share the consider adds
}

// The drive plan of plan_example.toml with its nominal mountings (roll prior centred 2 deg off the
// truth): the data carry no roll gradient (expected_roll), so a line search on a cost that keeps
// the data's roll dependence rejected the steps the normal equations took and trials 9, 33 and 38
// stopped at max_iterations (4 of 100 there, 18 of 5,300 over the shipped experiments). Every
// trial must converge.
TEST(MonteCarloTest, MujocoPlanTrialsAllConverge) {
  const Experiment e =
      LoadExperiment(SourceDir() + "/experiments/configs/plan_example.toml", {"trials=40"});
  const std::string path = TempPath("plan_converge.h5");
  ASSERT_TRUE(RunTrials(e, path, 0).complete);
  const std::vector<TrialRow> rows = ReadResults(path).rows;
  std::remove(path.c_str());
  ASSERT_EQ(rows.size(), 40u);
  for (const TrialRow& row : rows) EXPECT_EQ(row.status, 0) << "trial " << row.trial_index;
}

// A straight on a rough road (ISO 8608 class B, brake/accelerate): the road's kicks yaw the car by
// 0.006 rad/s RMS, about a point nearer its centre of mass than the rear axle, so the yaw rate does
// not determine the lever arm's x (CONVENTIONS fact 3: straight driving leaves the lever arm
// unobservable). Before the cornering floor on the yaw rate's excitation x was "determined" 0.98 m
// off with a 0.23 m sigma (ratio 4.3, manoeuvres.toml on iso-b, 100 trials).
TEST(MonteCarloTest, MujocoRoughStraightLeavesTheLeverArmUndetermined) {
  TrialsWithoutLeverArm("iso-b", "straight");
}

// The MuJoCo case: a short figure-eight of the car. The NHC are violated (tyre slip, suspension),
// so a bias is expected; it must be computed and stored, not hidden. The stored statistics are
// checked against numpy's own computation from the stored trial errors.
TEST(MonteCarloTest, MujocoCaseStoresItsStatistics) {
  const Experiment e = LoadExperiment(SourceDir() + "/experiments/configs/default.toml",
                                      {"trials=40", "trials_per_drive=20", "drive.duration_s=40"});
  const std::string path = TempPath("mujoco.h5");
  const RunSummary s = RunTrials(e, path, 0);
  ASSERT_TRUE(s.complete);
  EXPECT_EQ(s.drives_simulated, 2);
  const ResultsContents c = ReadResults(path);
  ASSERT_EQ(c.rows.size(), 40u);
  const PointStatistics p = ComputePointStatistics(c.rows, 1)[0];
  EXPECT_GT(c.rows[0].nhc_violation_rms_mps,
            0.0);                // the MuJoCo car really violates the constraints
  for (int i = 1; i < 3; ++i) {  // pitch and yaw: determined in every trial
    EXPECT_EQ(p.n_used[i], 40) << kParameterNames[i];
    EXPECT_TRUE(std::isfinite(p.bias[i]) && std::isfinite(p.std_empirical[i]) &&
                std::isfinite(p.spread_ratio[i]));
  }
  std::printf(
      "mujoco: bias pitch %.4f deg [%.4f, %.4f], yaw %.4f deg; spread ratios %.2f %.2f; NEES %.1f "
      "in [%.2f, %.2f]; lever-arm bias in V %.3f %.3f %.3f m\n",
      p.bias[1] / kDeg, p.bias_ci95_low[1] / kDeg, p.bias_ci95_high[1] / kDeg, p.bias[2] / kDeg,
      p.spread_ratio[1], p.spread_ratio[2], p.nees_mean, p.nees_ci95_low, p.nees_ci95_high,
      p.lever_arm_bias_V[0], p.lever_arm_bias_V[1], p.lever_arm_bias_V[2]);
  if (std::system("/usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null") != 0)
    GTEST_SKIP() << "no h5py";
  const std::string check =
      "/usr/bin/python3 -c 'import h5py, numpy as np, sys\n"
      "f = h5py.File(sys.argv[1], \"r\")\n"
      "e = f[\"trials/error\"][:]; ok = (f[\"trials/status\"][:] == 0)\n"
      "b = f[\"points/bias\"][0]; s = f[\"points/std_empirical\"][0]\n"
      "assert f.attrs[\"complete\"] == 1\n"
      "assert np.allclose(b[1:3], e[ok, 1:3].mean(axis=0), rtol=1e-12, atol=0), (b, e.mean(0))\n"
      "assert np.allclose(s[1:3], e[ok, 1:3].std(axis=0, ddof=1), rtol=1e-9, atol=0)\n"
      "assert np.isfinite(f[\"points/nees_mean\"][0])\n"
      "assert f[\"drives/example/t\"].shape[0] > 1000\n' " +
      path;
  EXPECT_EQ(std::system(check.c_str()), 0);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace vfe::experiments
