#include "experiments/sweep/experiment_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>

#include "experiments/testing/source_tree.h"

namespace vfe::experiments {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

::testing::AssertionResult ThrowsWith(const std::function<void()>& f,
                                      const std::vector<std::string>& parts) {
  try {
    f();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    for (const std::string& p : parts) {
      if (what.find(p) == std::string::npos) {
        return ::testing::AssertionFailure() << "message \"" << what << "\" lacks \"" << p << "\"";
      }
    }
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "no ConfigError";
}

TEST(ExperimentConfigTest, ReadsValuesDefaultsAndConvertsDegrees) {
  const Experiment e = ParseExperiment(R"(
name = "demo"
trials = 7
seed = 42
[drive]
backend = "kinematic"
duration_s = 30
[drive.manoeuvre]
speed_mps = 12.5
[imu]
velocity_white_sigma_mps = 0.02
[mounting]
yaw_deg = 90
roll_deg = { distribution = "normal", mean = 180, std = 2 }
lever_arm_x_m = { distribution = "uniform", min = -0.5, max = 1.5 }
[estimator.prior]
roll_sigma_deg = 2
pitch_sigma_deg = inf
)",
                                       "demo.toml");
  EXPECT_EQ(e.name, "demo");
  EXPECT_EQ(e.trials, 7);
  EXPECT_EQ(e.seed, 42u);
  ASSERT_EQ(e.points.size(), 1u);
  const PointConfig& c = e.points[0].config;
  EXPECT_EQ(c.drive.backend, "kinematic");
  EXPECT_DOUBLE_EQ(c.drive.duration_s, 30.0);
  EXPECT_DOUBLE_EQ(c.drive.manoeuvre.speed_mps, 12.5);
  EXPECT_EQ(c.drive.vehicle, "car");  // default
  EXPECT_DOUBLE_EQ(c.mounting.yaw.value, 90 * kDeg);
  EXPECT_EQ(c.mounting.roll.kind, Distribution::Kind::kNormal);
  EXPECT_DOUBLE_EQ(c.mounting.roll.mean, 180 * kDeg);
  EXPECT_DOUBLE_EQ(c.mounting.roll.std, 2 * kDeg);
  EXPECT_EQ(c.mounting.lever_arm_x.kind, Distribution::Kind::kUniform);
  EXPECT_DOUBLE_EQ(c.mounting.lever_arm_x.Mean(), 0.5);
  EXPECT_DOUBLE_EQ(c.estimator.options.prior.roll_sigma_rad, 2 * kDeg);
  EXPECT_TRUE(std::isinf(c.estimator.options.prior.pitch_sigma_rad));
  // noise_from_imu: the estimator is told the IMU's velocity noise.
  EXPECT_DOUBLE_EQ(ResolvedEstimatorOptions(c).noise.velocity_sigma_mps, 0.02);
  EXPECT_EQ(e.points[0].resolved["mounting"]["roll_deg"]["std"].get<double>(), 2.0);
  EXPECT_EQ(e.points[0].resolved["estimator"]["prior"]["pitch_sigma_deg"], "inf");
}

// The simulated road's slope (the terrain's and [drive.road]'s) is its magnitude in the estimator's
// cross slope and grade sigma, beside the config's own; a level road leaves them as configured.
TEST(ExperimentConfigTest, TheSimulatedRoadsSlopeIsInsideTheSlopeSigmas) {
  const Experiment e = ParseExperiment(R"(
[drive]
terrain = "banked"
road = { grade_percent = 3 }
[estimator.vehicle_dynamics]
road_crossfall_sigma_percent = 2
[sweep]
"drive.terrain" = ["banked", "flat"]
)",
                                       "slope.toml");
  ASSERT_EQ(e.points.size(), 2u);
  const double slope = std::hypot(0.03, std::tan(4.0 * kDeg));
  const EstimatorOptions banked = ResolvedEstimatorOptions(e.points[0].config);
  EXPECT_NEAR(banked.vehicle.road_crossfall_sigma, std::hypot(0.02, slope), 1e-6);
  EXPECT_NEAR(banked.vehicle.road_grade_sigma, slope, 1e-6);
  const EstimatorOptions flat = ResolvedEstimatorOptions(e.points[1].config);
  EXPECT_NEAR(flat.vehicle.road_crossfall_sigma, std::hypot(0.02, 0.03), 1e-12);
  EXPECT_NEAR(flat.vehicle.road_grade_sigma, 0.03, 1e-12);
  PointConfig level = e.points[1].config;
  level.drive.road = {};
  EXPECT_EQ(ResolvedEstimatorOptions(level).vehicle.road_crossfall_sigma, 0.02);
  EXPECT_EQ(ResolvedEstimatorOptions(level).vehicle.road_grade_sigma, 0.0);
}

TEST(ExperimentConfigTest, SweepIsTheCartesianProductFirstKeySlowest) {
  const Experiment e = ParseExperiment(R"(
[sweep]
"drive.manoeuvre.name" = ["circle", "slalom"]
"imu.velocity_white_sigma_mps" = [0.01, 0.02, 0.05]
"mounting.roll_deg.std" = [3]
)",
                                       "s.toml");
  ASSERT_EQ(e.axes.size(), 3u);
  EXPECT_EQ(e.axes[0].key, "drive.manoeuvre.name");
  EXPECT_FALSE(e.axes[0].numeric);
  EXPECT_TRUE(e.axes[1].numeric);
  EXPECT_EQ(e.axes[1].numbers, (std::vector<double>{0.01, 0.02, 0.05}));
  ASSERT_EQ(e.points.size(), 6u);
  EXPECT_EQ(e.points[0].config.drive.manoeuvre.name, "circle");
  EXPECT_EQ(e.points[2].config.drive.manoeuvre.name, "circle");
  EXPECT_EQ(e.points[3].config.drive.manoeuvre.name, "slalom");
  EXPECT_DOUBLE_EQ(e.points[4].config.imu.velocity_white_sigma_mps, 0.02);
  EXPECT_EQ(
      e.points[4].label,
      "drive.manoeuvre.name=slalom, imu.velocity_white_sigma_mps=0.02, mounting.roll_deg.std=3");
  // A distribution part swept on its own: the default fixed 0 becomes normal(0, 3 deg).
  EXPECT_EQ(e.points[5].config.mounting.roll.kind, Distribution::Kind::kNormal);
  EXPECT_DOUBLE_EQ(e.points[5].config.mounting.roll.std, 3 * kDeg);
  EXPECT_EQ(e.TotalTrials(), 600);
}

TEST(ExperimentConfigTest, ErrorsNameFileLineAndKey) {
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("[imu]\nrate_hz = 100\nrate_hzz = 5\n", "x.toml"); },
                         {"x.toml:3:", "imu.rate_hzz", "unknown key"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("[imu]\n\nrate_hz = -100\n", "x.toml"); },
                         {"x.toml:3:", "imu.rate_hz", "must be > 0", "-100"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("[drive]\nduration_s = \"long\"\n", "x.toml"); },
                         {"x.toml:2:", "drive.duration_s", "must be a number"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("[drive]\nvehicle = \"tank\"\n", "x.toml"); },
                         {"x.toml:2:", "drive.vehicle", "tank", "\"suv\""}));
  EXPECT_TRUE(
      ThrowsWith([] { ParseExperiment("[mounting]\nroll_deg = { std = 1, min = 0 }\n", "x.toml"); },
                 {"x.toml:2:", "mounting.roll_deg.min", "normal"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("[sweep]\n\"imu.rate\" = [1, 2]\n", "x.toml"); },
                         {"x.toml:2:", "imu.rate", "unknown key in [sweep]"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("[sweep]\n\"imu.rate_hz\" = [100, 0]\n", "x.toml"); },
                         {"x.toml:2:", "imu.rate_hz", "must be > 0"}));
  EXPECT_TRUE(
      ThrowsWith([] { ParseExperiment("trials = 0\n", "x.toml"); }, {"x.toml:1:", "trials"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("[imu\n", "x.toml"); }, {"x.toml:1:"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("", "x.toml", {"drive.duration_s=-1"}); },
                         {"--set drive.duration_s=-1", "drive.duration_s", "must be > 0"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("", "x.toml", {"drive.durationz=1"}); },
                         {"--set drive.durationz=1", "unknown key"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("[drive.manoeuvre]\ndirection = 0\n", "x.toml"); },
                         {"x.toml", "drive.manoeuvre.direction"}));
  EXPECT_TRUE(ThrowsWith([] { ParseExperiment("[drive.road]\ngrade_percent = 40\n", "x.toml"); },
                         {"x.toml:2:", "drive.road.grade_percent", "must be in [-30, 30]"}));
}

TEST(ExperimentConfigTest, SetOverridesTakeTomlOrPlainStrings) {
  const Experiment e =
      ParseExperiment("trials = 5\n[drive]\nduration_s = 60\n", "x.toml",
                      {"drive.duration_s=30", "drive.manoeuvre.name=circle", "trials=9",
                       "mounting.yaw_deg={ distribution = 'uniform', min = -10, max = 10 }"});
  EXPECT_EQ(e.trials, 9);
  EXPECT_DOUBLE_EQ(e.points[0].config.drive.duration_s, 30.0);
  EXPECT_EQ(e.points[0].config.drive.manoeuvre.name, "circle");
  EXPECT_DOUBLE_EQ(e.points[0].config.mounting.yaw.min, -10 * kDeg);
}

TEST(ExperimentConfigTest, KeyUnitsComeFromTheFieldList) {
  EXPECT_EQ(ExperimentKeyUnit("imu.velocity_white_sigma_mps"), "m/s");
  EXPECT_EQ(ExperimentKeyUnit("mounting.roll_deg"), "deg");
  EXPECT_EQ(ExperimentKeyUnit("mounting.roll_deg.std"), "deg");
  EXPECT_EQ(ExperimentKeyUnit("drive.duration_s"), "s");
  EXPECT_EQ(ExperimentKeyUnit("trials_per_drive"), "1");
  EXPECT_EQ(ExperimentKeyUnit("drive.manoeuvre.name"), "");
  EXPECT_EQ(ExperimentKeyUnit("no.such.key"), "");
}

// Every shipped experiment parses (and so names only known keys with valid values).
TEST(ExperimentConfigTest, ShippedExperimentsParse) {
  const std::string dir = testing::SourceDir();
  for (const char* name : {"default", "velocity_noise_sweep", "manoeuvres", "duration_sweep",
                           "vehicles", "initial_error", "kinematic_control", "plan_example",
                           "weave_plan", "lot_weave_plan", "proving_ground_weave_plan"}) {
    SCOPED_TRACE(name);
    const Experiment e = LoadExperiment(dir + "/experiments/configs/" + name + ".toml");
    EXPECT_EQ(e.name, name);
    EXPECT_GE(e.TotalTrials(), 100);
  }
}

// Writes a resolved JSON object back as TOML (the file's keys and units), for the round trip below.
void ToToml(const nlohmann::json& j, const std::string& prefix, std::string* out) {
  for (const auto& [k, v] : j.items()) {
    const std::string key = prefix + k;
    if (v.is_object() && !v.contains("distribution")) {
      ToToml(v, key + ".", out);
      continue;
    }
    std::string value;
    if (v.is_object()) {
      value = "{ ";
      for (const auto& [dk, dv] : v.items()) {
        value +=
            dk + " = " + (dv.is_string() ? "\"" + dv.get<std::string>() + "\"" : dv.dump()) + ", ";
      }
      value.resize(value.size() - 2);
      value += " }";
    } else if (v == "inf") {
      value = "inf";
    } else {
      value = v.dump();
    }
    *out += key + " = " + value + "\n";
  }
}

// The reader and the writer come from one field list: a resolved config read back gives itself, for
// every key.
TEST(ExperimentConfigTest, ResolvedConfigRoundTripsThroughTheReader) {
  const Experiment e = ParseExperiment(R"(
[drive]
backend = "kinematic"
terrain = "bumpy"
[drive.road]
grade_percent = 4.5
crossfall_percent = -2
[mounting]
roll_deg = { distribution = "normal", mean = 180, std = 2 }
lever_arm_z_m = { distribution = "uniform", min = -0.5, max = 1.5 }
[nominal]
mode = "none"
[estimator]
robust = true
max_iterations = 17
)",
                                       "x.toml");
  std::string text;
  ToToml(e.points[0].resolved, "", &text);
  const Experiment back = ParseExperiment(text, "back.toml");
  EXPECT_EQ(back.points[0].resolved, e.points[0].resolved) << text;
  // ... and the key reference lists every key the writer writes.
  const std::string doc = DescribeExperimentKeys();
  std::function<void(const nlohmann::json&, const std::string&)> check =
      [&](const nlohmann::json& j, const std::string& prefix) {
        for (const auto& [k, v] : j.items()) {
          if (v.is_object() && !v.contains("distribution")) {
            check(v, prefix + k + ".");
          } else {
            EXPECT_NE(doc.find("`" + prefix + k + "`"), std::string::npos) << prefix + k;
          }
        }
      };
  check(e.points[0].resolved, "");
}

}  // namespace
}  // namespace vfe::experiments
