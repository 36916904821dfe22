// The fields of a simulated drive (sim::DriveConfig) and of the IMU model (sim::ImuErrorModel): ONE
// list for the experiment file's [drive] and [imu] tables (experiment_config.cc: reader, resolved
// JSON, key reference) and for `vfe simulate` (experiments/cli/simulate_command.cc: its options,
// their checks and the JSON echo of the settings), so the two cannot drift.
//
// An archive implements Table, Number, Integer, Boolean and Choice (as in experiment_config.cc) and
// Flag(flag, own_parsing): the `vfe simulate` option of the next field. Without a Flag call it is
// "--" + the key with '-' for '_'; Flag(nullptr): the field is no option of `vfe simulate` (nor in
// its echo); own_parsing = kOwnParsing: the command defines and parses that option itself.
#pragma once

#include "experiments/sweep/field_types.h"
#include "sim/drive_backend.h"
#include "sim/drive_config.h"
#include "sim/imu_model.h"
#include "sim/manoeuvre_kind.h"

namespace vfe::experiments {

inline constexpr bool kOwnParsing = true;

template <typename Archive>
void VisitDriveFields(Archive& a, sim::DriveConfig& d) {
  a.Choice("backend", d.backend, NamesOf(sim::kDriveBackendNames),
           "mujoco: the MuJoCo vehicle model; kinematic: the control case, NHC exact at Vo (no "
           "MuJoCo)");
  a.Choice("vehicle", d.vehicle, {"car", "suv"}, "vehicle model (mujoco backend)");
  a.Choice("terrain", d.terrain,
           {"flat", "banked", "grade", "bumpy", "iso-a", "iso-b", "iso-c", "iso-d"},
           "road (mujoco backend; iso-a..iso-d: ISO 8608 random roughness classes)");
  a.Table(
      "road", "grade and crossfall added to the terrain (mujoco backend, sim/road_slope.h)", [&] {
        a.Number("grade_percent", d.road.grade_percent, kPercent, kRoadSlopePercent,
                 "longitudinal slope, rise over run x 100, rising towards W's +x");
        a.Number("crossfall_percent", d.road.crossfall_percent, kPercent, kRoadSlopePercent,
                 "cross slope, rise over run x 100, rising towards W's +y (falls to the right of a "
                 "car heading +x)");
      });
  a.Number("duration_s", d.duration_s, kSeconds, kPositive, "length of the drive");
  a.Number("timestep_s", d.timestep_s, kSeconds, kPositive, "physics step (mujoco backend)");
  a.Number("sample_period_s", d.sample_period_s, kSeconds, kPositive,
           "recorded drive sample period");
  a.Table("manoeuvre", "what the driver does", [&] {
    sim::ManoeuvreConfig& m = d.manoeuvre;
    a.Flag("--manoeuvre");
    a.Choice("name", m.name, sim::SingleManoeuvreNames(),
             "manoeuvre (mujoco backend; the kinematic backend uses only speed_mps)");
    a.Number("speed_mps", m.speed_mps, kMps, kPositive, "target (cruise) speed");
    a.Number("radius_m", m.radius_m, kMeters, kPositive, "circle / figure-eight radius");
    a.Number("amplitude_m", m.amplitude_m, kMeters, kNonNegative,
             "slalom / lane-change lateral amplitude");
    a.Number("wavelength_m", m.wavelength_m, kMeters, kPositive,
             "slalom period, lane-change length");
    // `vfe simulate --direction` also takes left and right (simulate_command.cc)
    a.Flag("--direction", kOwnParsing);
    a.Integer("direction", m.direction, -1, 1, "+1 left (counter-clockwise), -1 right");
    a.Number("accel_mps2", m.accel_mps2, kMps2, kNonNegative,
             "straight: speed-change acceleration");
    a.Number("line_length_m", m.line_length_m, kMeters, kPositive,
             "multi-line: length of each pass");
  });
  a.Table("kinematic", "the kinematic backend's sinusoidal motion (sim/kinematic_drive.h)", [&] {
    sim::KinematicConfig& k = d.kinematic;
    a.Number("yaw_rate_amplitude_radps", k.yaw_rate_amplitude_radps, kRadps, kNonNegative,
             "yaw-rate amplitude");
    a.Number("yaw_rate_period_s", k.yaw_rate_period_s, kSeconds, kPositive, "yaw-rate period");
    a.Number("pitch_rate_amplitude_radps", k.pitch_rate_amplitude_radps, kRadps, kNonNegative,
             "pitch-rate amplitude");
    a.Number("pitch_rate_period_s", k.pitch_rate_period_s, kSeconds, kPositive,
             "pitch-rate period");
    a.Number("roll_rate_amplitude_radps", k.roll_rate_amplitude_radps, kRadps, kNonNegative,
             "roll-rate amplitude");
    a.Number("roll_rate_period_s", k.roll_rate_period_s, kSeconds, kPositive, "roll-rate period");
    a.Number("speed_amplitude_mps", k.speed_amplitude_mps, kMps, kNonNegative,
             "speed = speed_mps + amplitude sin(2 pi t / period)");
    a.Number("speed_period_s", k.speed_period_s, kSeconds, kPositive, "speed-variation period");
    // the kinematic truth's vehicle terms are no options of `vfe simulate`
    a.Flag(nullptr);
    a.Number("K_y", k.K_y, kS2pm, kAnyFinite, "truth: rear-tyre slip, v_y(Vo) = -K_y v a_y");
    a.Flag(nullptr);
    a.Number("K_z", k.K_z, kS2pm, kAnyFinite,
             "truth: squat/dive pitch, v_z(Vo) = K_z v (a_x + drive_resistance_mps2)");
    a.Flag(nullptr);
    a.Number("drive_resistance_mps2", k.drive_resistance_mps2, kMps2, kAnyFinite,
             "truth: drive resistance of the squat term");
    a.Flag(nullptr);
    a.Number("tyre_saturation", k.tyre_saturation, kOne, kNonNegative,
             "truth: the slip's saturation kappa, -K_y v a_y (1 + kappa (a_y / g)^2)");
    a.Flag(nullptr);
    a.Number("rear_load_transfer_s2pm", k.rear_load_transfer_s2pm, kS2pm, kNonNegative,
             "truth: the slip's rear load transfer eps, q = 1 + eps a_x (sample_moments.cc)");
  });
}

template <typename Archive>
void VisitImuFields(Archive& a, sim::ImuErrorModel& m) {
  a.Number("rate_hz", m.rate_hz, kHz, kPositive, "output rate (the drive is resampled)");
  a.Flag("--velocity-noise-mps");
  a.Number("velocity_white_sigma_mps", m.velocity_white_sigma_mps, kMps, kNonNegative,
           "white velocity noise per axis, per sample");
  a.Flag("--gyro-noise-radps");
  a.Number("gyro_white_sigma_radps", m.gyro_white_sigma_radps, kRadps, kNonNegative,
           "white gyro noise per axis, per sample (ARW density x sqrt(rate))");
  a.Flag("--gyro-bias-radps");
  a.Number("gyro_bias_sigma_radps", m.gyro_bias_sigma_radps, kRadps, kNonNegative,
           "constant gyro bias per axis, drawn per trial");
  a.Number("gyro_bias_walk_radps_per_sqrt_s", m.gyro_bias_walk_radps_per_sqrt_s, kRadpsPerSqrtS,
           kNonNegative, "gyro bias random-walk density");
  a.Number("velocity_markov_sigma_mps", m.velocity_markov_sigma_mps, kMps, kNonNegative,
           "first-order Gauss-Markov velocity error, steady-state sigma per axis");
  a.Number("velocity_markov_tau_s", m.velocity_markov_tau_s, kSeconds, kPositive,
           "its correlation time");
  a.Number("time_offset_s", m.time_offset_s, kSeconds, kAnyFinite,
           "gyro time stamp minus velocity time stamp");
  // `vfe simulate --no-noise` sets it false
  a.Flag("--no-noise", kOwnParsing);
  a.Boolean("enabled", m.enabled, "false: no sensor error of any kind");
}

}  // namespace vfe::experiments
