// An experiment: what every Monte Carlo trial of `vfe sweep` needs, read from a TOML file, and its
// sweep points.
//
// One field list (VisitFields in experiment_config.cc) drives the TOML reader, the resolved-config
// JSON written to the results file, and the key reference (`vfe sweep --list-keys`,
// docs/experiments.md), so they cannot drift. Inside the structs every quantity is SI (rad, m, s);
// the file's angle keys end in `_deg` and are converted at the edge. A `[sweep]` table maps dotted
// keys to lists; the experiment is the Cartesian product of the lists (first key slowest), one
// sweep point per combination.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/nhc_estimator.h"
#include "experiments/sweep/distribution.h"
#include "sim/drive_config.h"
#include "sim/enum_names.h"
#include "sim/imu_model.h"

namespace vfe::experiments {

// Bad experiment input. The message names the file, line and key: "default.toml:12:3: imu.rate_hz:
// must be > 0".
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The true mounting of each trial, drawn from these distributions around their means (stream
// kMounting): R_BV = euler312(roll, pitch, yaw) (CONVENTIONS.md, mounting angles), l_B = p_BoVo_B.
struct MountingConfig {
  Distribution roll, pitch, yaw;                       // rad
  Distribution lever_arm_x, lever_arm_y, lever_arm_z;  // m, components in B
};

// The nominal given to the estimator (also the centre of its priors), per trial (stream kNominal):
//   "truth_plus_error": R_VB_nominal = R3(e3) R2(e2) R1(e1) R_VB_true with e = (roll, pitch, yaw
//                       errors) about the V axes (-e the truth's prior angles, prior_angles.h),
//                       l_B_nominal = l_B_true + lever-arm errors;
//   "truth_mean":       the mean of the mounting distributions (the errors are ignored);
//   "none":             no nominal rotation: the estimator initialises itself from the data, l_B
//   from 0.
enum class NominalMode { kTruthPlusError, kTruthMean, kNone };
// The names of NominalMode in the experiment file (key nominal.mode).
inline constexpr EnumNames<NominalMode, 3> kNominalModeNames = {{
    {NominalMode::kTruthPlusError, "truth_plus_error"},
    {NominalMode::kTruthMean, "truth_mean"},
    {NominalMode::kNone, "none"},
}};

struct NominalConfig {
  NominalMode mode = NominalMode::kTruthPlusError;
  // Default: roll error ~ N(0, 1 deg), the same as the default roll prior, so that the prior is
  // honest.
  Distribution roll_error = Distribution::Normal(0.0, 0.0174532925199432957);
  Distribution pitch_error, yaw_error;                                   // rad
  Distribution lever_arm_x_error, lever_arm_y_error, lever_arm_z_error;  // m
};

// The estimator's defaults but for the road's cross slope and grade: a simulated road's slope is
// the config's own, so VehicleDynamicsOptions::road_crossfall_sigma and road_grade_sigma are 0
// beyond it (ResolvedEstimatorOptions adds its magnitude; set
// estimator.vehicle_dynamics.road_crossfall_sigma_percent and road_grade_sigma_percent to study a
// road whose slope is not the config's).
inline EstimatorOptions ExperimentEstimatorDefaults() {
  EstimatorOptions o;
  o.vehicle.road_crossfall_sigma = 0.0;
  o.vehicle.road_grade_sigma = 0.0;
  return o;
}

struct EstimatorConfig {
  // nominal_R_VB / nominal_l_B are set per trial
  EstimatorOptions options = ExperimentEstimatorDefaults();
  // true: options.noise.velocity_sigma_mps = sqrt(white^2 + markov^2) and gyro_sigma_radps = white
  // sigma of [imu], i.e. the estimator is told the truth about the sensor (ignored when imu.enabled
  // is false).
  bool noise_from_imu = true;
};

// Everything of one sweep point (every key here can be swept).
struct PointConfig {
  int trials_per_drive = 10;  // trials that share one simulated drive (the IMU is massless)
  sim::DriveConfig drive;
  sim::ImuErrorModel imu;
  MountingConfig mounting;
  NominalConfig nominal;
  EstimatorConfig estimator;
};

// The estimator options of a point with the noise model resolved (noise_from_imu) and the simulated
// road's slope magnitude in the cross slope's and grade's sigma; nominal not set.
EstimatorOptions ResolvedEstimatorOptions(const PointConfig& config);

struct SweepAxis {
  std::string key;              // dotted key, e.g. "imu.velocity_white_sigma_mps"
  bool numeric = true;          // every value is a number (integers included)
  std::vector<double> numbers;  // numeric: the values as written (in the key's own unit, e.g. deg)
  // every axis: the values as text ("circle", "0.05", "{ std = 2 }")
  std::vector<std::string> texts;
};

struct SweepPoint {
  PointConfig config;
  // e.g. "drive.manoeuvre.name=circle, drive.duration_s=60"; "base" without a sweep
  std::string label;
  // Per sweep axis, the index of this point's value in the axis (the one decoding of the grid).
  std::vector<std::size_t> axis_index;
  nlohmann::json resolved;  // the point's full config, keys and units as in the file (inf as "inf")
};

// The most trials one run (all sweep points) may hold: the sweep enumerates its trials without
// storing them, but each costs CPU time and about 1 kB of results file.
constexpr std::int64_t kMaxTrialsPerRun = 100000000;

struct Experiment {
  std::string source;                  // file path (or a name for text parsed in memory)
  std::string name;                    // `name` key, default the file stem
  std::string description;             // `description` key
  std::string text;                    // the file's text, verbatim
  std::vector<std::string> overrides;  // --set key=value, as given
  std::int64_t trials = 100;           // per sweep point
  std::uint64_t seed = 1;              // master seed
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;  // Cartesian product of the axes, first axis slowest

  std::string ResolvedConfigJson() const;  // JSON array of every point's resolved config
  std::int64_t TotalTrials() const { return trials * static_cast<std::int64_t>(points.size()); }
};

// Parses an experiment. `overrides` are "key=value" strings (--set): value is TOML ("0.05",
// "'circle'", "[1, 2]"); text that is not valid TOML is taken as a string, so
// `drive.manoeuvre.name=circle` works. Throws ConfigError.
Experiment ParseExperiment(const std::string& text, const std::string& source,
                           const std::vector<std::string>& overrides = {});
Experiment LoadExperiment(const std::string& path, const std::vector<std::string>& overrides = {});

// The unit of a dotted key as written in the file ("deg", "m/s", "1" for integers, "" for strings
// and booleans); a distribution's parts (`mounting.roll_deg.std`) have the distribution's unit.
// Empty for an unknown key.
std::string ExperimentKeyUnit(const std::string& key);

// Markdown table of every key: key, type, unit, default, meaning (the reference in
// docs/experiments.md).
std::string DescribeExperimentKeys();

}  // namespace vfe::experiments
