// Tests of `vfe estimate`'s library side (estimate_run.h, estimate_output.h) on the real logs
// shipped in data/: a known extra mounting applied on top of the real motion moves the estimate by
// exactly that; the straight-line NovAtel drive is reported lever-arm-unobservable; bad input (too
// few moving samples) is an error; the JSON output carries every documented key.
#include "experiments/estimate/estimate_run.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "estimator/rotation.h"
#include "experiments/estimate/estimate_output.h"
#include "experiments/import/log_import_frames.h"
#include "experiments/io/imu_log_io.h"
#include "experiments/testing/source_tree.h"

namespace vfe {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string DataDir() { return testing::SourceDir() + "/data"; }

// The same motion seen by an IMU B' mounted differently on the same vehicle: B' has axes R_BpB
// (x_B' = R_BpB x_B) and sits at Bo' = Bo + p_BoBop_B. Rigid-body kinematics (CONVENTIONS):
// v_WBo'_B = v_B + w_B x p_BoBop_B, so
//   v_B' = R_BpB (v_B + w_B x p_BoBop_B),   w_B' = R_BpB w_B,
// and from v_V = R_VB (v_B + w_B x l_B) = R_VB' (v_B' + w_B' x l_B') the new mounting is
//   R_VB' = R_VB R_BpB^T,   l_B' = R_BpB (l_B - p_BoBop_B).
ImuLog Remount(const ImuLog& log, const Eigen::Matrix3d& R_BpB, const Eigen::Vector3d& p_BoBop_B) {
  ImuLog out = log;
  for (ImuSample& s : out) {
    const Eigen::Vector3d w_B = s.w_B;
    s.v_B = R_BpB * (s.v_B + w_B.cross(p_BoBop_B));
    s.w_B = R_BpB * w_B;
  }
  return out;
}

struct RemountCase {
  const char* log;
  Eigen::Vector3d extra_rpy_deg;  // R_BpB = R_BV' R_VB with R_BV' = euler312(rpy) R_BV, see below
  Eigen::Vector3d p_BoBop_B;
  // start from a nominal 3 deg off in pitch and yaw instead of the estimator's own start
  bool give_nominal;
  // Roll is unobservable from the NHC and held at a prior; its centre is remounted with the data
  // only when it comes from the data (the gyro's yaw axis in turns) or from a remounted nominal,
  // not when the estimator has to assume the IMU upright (a drive without turns).
  bool check_roll = true;
};

// The estimate on the remounted log must equal the remounted estimate, within 3 sigma of its own
// uncertainty (issue 3). The remounting is exact algebra on the same real samples, so the two
// solves see the same residuals up to the speed gate (|v_B'| differs from |v_B| by |w x p| < 0.5
// m/s x ...) and the gyro-noise weight term.
void CheckRemount(const RemountCase& c) {
  SCOPED_TRACE(std::string(c.log) + " extra rpy " + std::to_string(c.extra_rpy_deg.x()) + "," +
               std::to_string(c.extra_rpy_deg.y()) + "," + std::to_string(c.extra_rpy_deg.z()));
  const std::string path = DataDir() + "/" + c.log;
  const ImuLog log = ReadImuLog(path);
  const EstimatorOptions base_options;
  const EstimateRun base = EstimateFromLog(log, path, base_options);
  ASSERT_EQ(base.summary.status, Status::kConverged) << base.summary.message;

  // The extra mounting: B' is B turned by R_BpB = euler312(extra_rpy), i.e. x_B' = R_BpB x_B.
  const Eigen::Matrix3d R_BpB = Euler312(c.extra_rpy_deg * kDeg);
  const ImuLog remounted = Remount(log, R_BpB, c.p_BoBop_B);
  const Eigen::Matrix3d R_VBp_expected = base.summary.R_VB * R_BpB.transpose();
  const Eigen::Vector3d l_Bp_expected = R_BpB * (base.summary.l_B - c.p_BoBop_B);

  EstimatorOptions options;
  if (c.give_nominal) {
    options.nominal_R_VB = Euler312(Eigen::Vector3d(0.0, 3.0 * kDeg, -3.0 * kDeg)) * R_VBp_expected;
  }
  const EstimateRun run = EstimateFromLog(remounted, path, options);
  ASSERT_EQ(run.summary.status, Status::kConverged) << run.summary.message;
  const EstimatorSummary& s = run.summary;

  // Rotation error about the V axes, e with R_VB'_est = euler312(e) R_VB'_expected.
  const Eigen::Vector3d e = RotationErrorAngles(s.R_VB, R_VBp_expected);
  for (int k = c.check_roll ? 0 : 1; k < 3; ++k) {
    ASSERT_TRUE(std::isfinite(s.sigma[k])) << kParameterNames[k];
    EXPECT_LE(std::abs(e[k]), 3.0 * s.sigma[k])
        << kParameterNames[k] << ": moved by " << e[k] / kDeg << " deg more than expected, sigma "
        << s.sigma[k] / kDeg << " deg";
  }
  // The data-determined angles (pitch, yaw) must also agree far better than the roll prior's 1 deg.
  EXPECT_LT(std::abs(e[1]), 0.5 * kDeg);
  EXPECT_LT(std::abs(e[2]), 0.5 * kDeg);
  const Eigen::Vector3d dl = s.l_B - l_Bp_expected;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(s.sigma[3 + k])) continue;  // held: nothing to compare
    EXPECT_LE(std::abs(dl[k]), 3.0 * s.sigma[3 + k])
        << kParameterNames[3 + k] << ": " << s.l_B[k] << " m vs expected " << l_Bp_expected[k]
        << " m, sigma " << s.sigma[3 + k];
  }
  // The base drive determines the lever arm; the remounted one must too (same excitation).
  for (int k = 3; k < 6; ++k)
    EXPECT_EQ(s.observability.determined[k], base.summary.observability.determined[k]);
}

TEST(EstimateRealLog, KittiRemountedMovesTheEstimateByExactlyTheRemounting) {
  CheckRemount({"kitti_raw_oxts/2011_09_30_drive_0018.csv", Eigen::Vector3d(4, -6, 35),
                Eigen::Vector3d(0.3, -0.2, 0.4), false});
  CheckRemount({"kitti_raw_oxts/2011_10_03_drive_0027.csv", Eigen::Vector3d(-10, 2, -120),
                Eigen::Vector3d(-0.5, 0.1, -0.3), false});
}

TEST(EstimateRealLog, KittiRemountedSidewaysAndUpsideDownFromANominal) {
  CheckRemount({"kitti_raw_oxts/2011_09_30_drive_0027.csv", Eigen::Vector3d(180, 0, 90),
                Eigen::Vector3d(0.2, 0.2, -0.1), true});
  CheckRemount({"kitti_raw_oxts/2011_09_30_drive_0018.csv", Eigen::Vector3d(0, 90, 0),
                Eigen::Vector3d(0, 0, 0.5), true});
}

TEST(EstimateRealLog, CommaRemountedMovesTheRotationByExactlyTheRemounting) {
  // Highway curves only: the roll centre is "IMU assumed upright", which the remounting does not
  // follow.
  CheckRemount({"comma2k19_example1/imu_log.csv", Eigen::Vector3d(3, 12, -25),
                Eigen::Vector3d(0.1, 0, 0), false, false});
}

// The NovAtel drive is a straight line: no yaw rate, so no lever-arm information along the
// vehicle's x axis, and the differenced attitudes carry a 12-20 Hz roll vibration (90 % of the
// roll-rate power; the NHC do not hold at such frequencies) at the level of their own noise. With
// the gyro noise set to the rate noise of the differenced attitudes (estimated from the data, not
// assumed), the estimator must report the lever arm undetermined, while pitch and yaw stay
// determined to better than 0.05 deg.
TEST(EstimateRealLog, StraightNovatelDriveIsLeverArmUnobservable) {
  const std::string path = DataDir() + "/pjlab_novatel_straight/imu_log.csv";
  const ImuLog log = ReadImuLog(path);
  std::vector<Eigen::Vector3d> w;
  for (const ImuSample& s : log) w.push_back(s.w_B);
  const double rate_noise = WhiteNoiseFromLag1Differences(w).maxCoeff();
  EXPECT_GT(rate_noise, 0.01);  // far above a real gyro's: the attitude is differenced
  EstimatorOptions options;
  options.noise.gyro_sigma_radps = rate_noise;
  const EstimateRun run = EstimateFromLog(log, path, options);
  const EstimatorSummary& s = run.summary;
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  for (int k = 3; k < 6; ++k) {
    EXPECT_FALSE(s.observability.determined[k]) << kParameterNames[k];
    EXPECT_TRUE(std::isinf(s.sigma[k])) << kParameterNames[k];
  }
  bool named = false;
  for (const std::string& u : s.observability.unobservable) {
    named |= u.find("lever arm x") != std::string::npos && u.find("yaw") != std::string::npos;
  }
  EXPECT_TRUE(named) << "the lever arm x (no yaw rate) is not named unobservable";
  EXPECT_LT(s.sigma[1], 0.05 * kDeg);
  // yaw's includes the road's unknown cross slope (2 %, K_y g c: 0.06 deg at the prior's K_y)
  EXPECT_LT(s.sigma[2], 0.1 * kDeg);
  // And the text output says so in words.
  const std::string text = FormatEstimateText(run);
  EXPECT_NE(text.find("lever arm x (vehicle axis): no yaw- or pitch-rate excitation"),
            std::string::npos)
      << text;
}

// The text names the mounting angle that carries the unobservable vehicle roll: for an IMU turned
// 90 deg about the vertical (x to the vehicle's left) it is the mounting pitch, not the mounting
// roll (MountingRpySigma's Jacobian).
TEST(EstimateOutput, TextSaysWhichMountingAngleRestsOnTheRollPrior) {
  const std::string path = DataDir() + "/kitti_raw_oxts/2011_09_30_drive_0018.csv";
  const ImuLog sideways = Remount(ReadImuLog(path), Euler312(Eigen::Vector3d(0, 0, 90 * kDeg)),
                                  Eigen::Vector3d::Zero());
  const std::string text = FormatEstimateText(EstimateFromLog(sideways, path, EstimatorOptions{}));
  auto line = [&](const std::string& start) {
    const std::size_t at = text.find("\n  " + start);
    return at == std::string::npos ? std::string()
                                   : text.substr(at + 1, text.find('\n', at + 1) - at - 1);
  };
  EXPECT_NE(line("pitch").find("(from the vehicle roll prior)"), std::string::npos) << text;
  EXPECT_NE(line("pitch").find("+/- 1 deg"), std::string::npos) << text;
  EXPECT_EQ(line("roll").find("prior"), std::string::npos) << text;
  EXPECT_NE(line("yaw").find("89.9"), std::string::npos) << text;
}

// A single corrupted row in a real drive (issue 11): rejected as a gross outlier, listed with its
// time, and no determined parameter moves by more than 0.5 sigma.
TEST(EstimateRealLog, SpikeRowIsRejectedAndMovesNothing) {
  const std::string path = DataDir() + "/kitti_raw_oxts/2011_10_03_drive_0027.csv";
  const ImuLog log = ReadImuLog(path);
  const EstimatorOptions options;
  const EstimateRun clean = EstimateFromLog(log, path, options);
  ASSERT_EQ(clean.summary.status, Status::kConverged) << clean.summary.message;
  for (const double spike : {1000.0, 1e308}) {
    SCOPED_TRACE("v_y = " + std::to_string(spike));
    ImuLog bad = log;
    const std::size_t k = bad.size() / 2;
    bad[k].v_B.y() = spike;
    const EstimateRun run = EstimateFromLog(bad, path, options);
    const EstimatorSummary& s = run.summary;
    ASSERT_EQ(s.status, Status::kConverged) << s.message;
    ASSERT_GE(s.outliers.rejected, 1);
    bool listed = false;
    for (const auto& r : s.outliers.time_ranges_s) listed |= r[0] <= bad[k].t && bad[k].t <= r[1];
    EXPECT_TRUE(listed) << "the spike at t = " << bad[k].t << " s is not in the rejected ranges";
    const Eigen::Vector3d e = RotationErrorAngles(s.R_VB, clean.summary.R_VB);
    for (int j = 1; j < 3; ++j)
      EXPECT_LT(std::abs(e[j]), 0.5 * clean.summary.sigma[j]) << kParameterNames[j];
    for (int j = 3; j < 6; ++j) {
      if (!clean.summary.observability.determined[j]) continue;
      EXPECT_LT(std::abs(s.l_B[j - 3] - clean.summary.l_B[j - 3]), 0.5 * clean.summary.sigma[j])
          << kParameterNames[j];
    }
    for (int t = 0; t < kVehicleTermCount; ++t)
      EXPECT_LT(std::abs(s.vehicle.terms[t] - clean.summary.vehicle.terms[t]),
                0.5 * clean.summary.vehicle.sigma[t])
          << "vehicle term " << t;
  }
}

// The roll prior's sigma is the prior's, whatever the residuals (issue 11: it was scaled by the
// variance factor, 1 deg became 8.8 deg with a too-small declared noise).
TEST(EstimateRealLog, RollPriorSigmaIsNeverScaled) {
  const std::string path = DataDir() + "/kitti_raw_oxts/2011_10_03_drive_0027.csv";
  EstimatorOptions options;
  options.noise.nhc_sigma_mps = 0.005;
  options.noise.velocity_sigma_mps = 0.005;
  const EstimateRun run = EstimateFromFile(path, options);
  ASSERT_EQ(run.summary.status, Status::kConverged) << run.summary.message;
  // Roll's own variance is the prior's; the prior-angle coupling with pitch/yaw (a few hundredths
  // of a degree here) adds < 1e-3 relative.
  EXPECT_NEAR(run.summary.sigma[0], options.prior.roll_sigma_rad,
              1e-3 * options.prior.roll_sigma_rad);
}

// A solve stopped at max_iterations says one thing: not usable. It lists no term "held at its
// prior" (its terms are the last iterate's, not the priors).
TEST(EstimateOutput, MaxIterationsTextQuotesNoHeldValue) {
  const std::string path = DataDir() + "/kitti_raw_oxts/2011_09_30_drive_0018.csv";
  EstimatorOptions options;
  options.max_iterations = 1;
  const EstimateRun run = EstimateFromFile(path, options);
  ASSERT_EQ(run.summary.status, Status::kMaxIterations) << run.summary.message;
  const std::string text = FormatEstimateText(run);
  EXPECT_NE(text.find("NOT USABLE (max_iterations)"), std::string::npos) << text;
  EXPECT_NE(text.find("everything: the solve is not usable (max_iterations)"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("held at"), std::string::npos) << text;
}

TEST(EstimateInput, TooFewMovingSamplesIsAnUnusableResult) {
  ImuLog log(200);
  for (std::size_t k = 0; k < log.size(); ++k) {
    log[k].t = 0.01 * k;
    log[k].v_B = Eigen::Vector3d(k < 10 ? 5.0 : 0.2, 0, 0);  // 10 moving samples, 190 creeping
  }
  EstimatorOptions options;  // min_samples 20, min_speed 1 m/s
  const EstimateRun run = EstimateFromLog(log, "parked.csv", options);
  EXPECT_EQ(run.summary.status, Status::kNotEnoughMotion);
  EXPECT_FALSE(run.summary.IsSolutionUsable());
  EXPECT_NE(run.summary.message.find("too few moving samples: 10 of 200"), std::string::npos)
      << run.summary.message;
  options.min_speed_mps = 0.1;  // now all 200 count as moving: no error from the check
  EXPECT_NO_THROW(CheckEnoughMotion(log, options, "parked.csv"));
}

TEST(EstimateInput, BadFileThroughEstimateFromFileIsAnImuLogError) {
  const std::string path =
      ::testing::TempDir() + "estimate_run_test_" + std::to_string(::getpid()) + ".csv";
  std::ofstream(path) << "t,vx,vy,vz,wx,wy\n0,1,0,0,0,0\n";
  EXPECT_THROW(EstimateFromFile(path, EstimatorOptions{}), ImuLogError);
  std::remove(path.c_str());
}

TEST(EstimateOutput, ExpectedResidualSigma) {
  NoiseModel noise;
  noise.velocity_sigma_mps = 0.03;
  noise.nhc_sigma_mps = 0.04;
  noise.gyro_sigma_radps = 0.01;
  EXPECT_NEAR(ExpectedResidualSigma(noise, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
              0.05, 1e-15);
  // Lever arm 2 m along x: [l x] S_w [l x]^T adds 0.02^2 on y and z.
  EXPECT_NEAR(ExpectedResidualSigma(noise, Eigen::Matrix3d::Identity(), Eigen::Vector3d(2, 0, 0)),
              std::sqrt(0.05 * 0.05 + 0.02 * 0.02), 1e-15);
}

TEST(EstimateOutput, JsonCarriesEveryDocumentedKey) {
  const std::string path = DataDir() + "/pjlab_novatel_straight/imu_log.csv";
  EstimatorOptions options;
  options.noise.gyro_sigma_radps = 0.03;  // lever arm undetermined: null entries
  const EstimateRun run = EstimateFromFile(path, options);
  const nlohmann::json j =
      nlohmann::json::parse(EstimateToJson(run).dump());  // valid JSON (no NaN/Inf)
  for (const char* key : {"R_VB",
                          "rpy_deg",
                          "rpy_std_deg",
                          "lever_arm_B",
                          "std",
                          "covariance",
                          "converged",
                          "usable",
                          "status",
                          "message",
                          "iterations",
                          "samples_used",
                          "samples_total",
                          "samples_slow",
                          "rows_skipped",
                          "residual_rms_mps",
                          "residual_rms_expected_mps",
                          "final_cost",
                          "observability",
                          "options",
                          "input",
                          "parameters",
                          "timing_s",
                          "vfe_version"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"eigenvalues", "condition_number", "rank", "unobservable", "weak",
                          "determined", "from_data"}) {
    EXPECT_TRUE(j["observability"].contains(key)) << key;
  }
  ASSERT_EQ(j["R_VB"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(j["R_VB"][i][k].get<double>(), run.summary.R_VB(i, k));
  }
  ASSERT_EQ(j["std"].size(), 6u);
  EXPECT_NEAR(j["std"][1].get<double>(), run.summary.sigma[1], 0.0);
  EXPECT_TRUE(j["std"][3].is_null());  // undetermined lever arm: +inf -> null
  EXPECT_TRUE(j["covariance"][3][3].is_null());
  EXPECT_TRUE(j["covariance"][1][2].is_number());
  // The sigma budget: the sources' squares add up to pitch's variance; the undetermined lever arm
  // has none.
  ASSERT_EQ(j["sigma_budget"]["sources"].size(), static_cast<std::size_t>(kSigmaSourceCount));
  ASSERT_EQ(j["sigma_budget"]["sigma"].size(), static_cast<std::size_t>(kSigmaSourceCount));
  double pitch_variance = 0.0;
  for (const auto& per_source : j["sigma_budget"]["sigma"]) {
    ASSERT_EQ(per_source.size(), 6u);
    pitch_variance += std::pow(per_source[1].get<double>(), 2);
    EXPECT_TRUE(per_source[3].is_null());
  }
  EXPECT_NEAR(std::sqrt(pitch_variance), run.summary.sigma[1], 1e-9 * run.summary.sigma[1]);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["samples_total"], 18965);
  EXPECT_EQ(j["options"]["gyro_noise_radps"], 0.03);
  // Within 4 ulp: the writer multiplies by 180/pi, this divides by pi/180 (the JSON itself
  // round-trips doubles exactly).
  EXPECT_DOUBLE_EQ(j["rpy_deg"][2].get<double>(), run.summary.mounting_rpy_rad[2] / kDeg);
  EXPECT_FALSE(j["observability"]["unobservable"].empty());
}

}  // namespace
}  // namespace vfe
