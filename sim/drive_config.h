// Everything that defines one simulated drive. Plain struct with defaults; experiments/ parses and
// writes it.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/manoeuvre_kind.h"
#include "sim/road_slope.h"

namespace vfe::sim {

// Thrown for a config that names an unknown vehicle/terrain/manoeuvre or has out-of-range values.
struct DriveConfigError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct ManoeuvreConfig {
  // One of SingleManoeuvreNames() (sim/manoeuvre_kind.h).
  std::string name = "figure-eight";
  double speed_mps = 10.0;       // target (cruise) speed
  double radius_m = 25.0;        // circle / figure-eight radius
  double amplitude_m = 2.0;      // slalom / lane-change lateral amplitude (lane offset)
  double wavelength_m = 40.0;    // slalom cone spacing x 2, lane-change length
  int direction = 1;             // +1 left (counter-clockwise), -1 right
  double accel_mps2 = 1.5;       // straight: acceleration / braking magnitude in speed changes
  double line_length_m = 200.0;  // multi-line: length of each pass
};

// One segment of a drive plan (sim/drive_plan.h). NaN (or count 0) marks a parameter not given;
// which ones a manoeuvre needs is DriveSegmentKeys (sim/drive_plan.h).
struct DriveSegment {
  ManoeuvreKind manoeuvre = ManoeuvreKind::kStraight;
  // Cruise speed; accelerate / brake: the target speed. Not used by stop (its target is 0).
  double speed_mps = std::numeric_limits<double>::quiet_NaN();
  double radius_m = std::numeric_limits<double>::quiet_NaN();  // circle, figure-eight, multi-line
  double amplitude_m = std::numeric_limits<double>::quiet_NaN();    // slalom, lane-change
  double wavelength_m = std::numeric_limits<double>::quiet_NaN();   // slalom, lane-change
  double line_length_m = std::numeric_limits<double>::quiet_NaN();  // multi-line
  int direction = 1;  // +1 left (counter-clockwise) first, -1 right
  // Speed changes: accelerate / brake (required), stop and the entry ramp of a cruise (1.5 m/s^2
  // when not given), m/s^2 (a magnitude).
  double accel_mps2 = std::numeric_limits<double>::quiet_NaN();
  // Laps (circle, figure-eight, multi-line: a stadium lap of two passes), wavelengths (slalom),
  // double lane changes; 0: not given.
  int count = 0;
  // Cruise time (the alternative to count; straight needs it), or the standstill of stop, s.
  double duration_s = std::numeric_limits<double>::quiet_NaN();
};

struct KinematicConfig {
  // The kinematic backend: NHC hold exactly at Vo; the motion has sinusoidal rates.
  double yaw_rate_amplitude_radps = 0.3;
  double yaw_rate_period_s = 20.0;
  double pitch_rate_amplitude_radps = 0.02;
  double pitch_rate_period_s = 3.0;
  double roll_rate_amplitude_radps = 0.05;
  double roll_rate_period_s = 2.0;
  double speed_amplitude_mps = 2.0;  // speed = speed_mps + amplitude * sin(2 pi t / speed_period_s)
  double speed_period_s = 30.0;
  // Vehicle-dynamics violations added to the truth at Vo (docs/vehicle_terms.md), s^2/m:
  // v_y(Vo) = -K_y v a_y with a_y = v w_z (rear-tyre slip), v_z(Vo) = K_z v (a_x + a_r) (squat/dive
  // pitch under the tyres' longitudinal force: the acceleration plus the drive resistance a_r,
  // m/s^2, that the tyres push against at constant speed; the estimator's default a_r).
  double K_y = 0.0;
  double K_z = 0.0;
  double drive_resistance_mps2 = 0.15;
  // The tyres' saturation kappa and the rear load transfer eps of the slip: -K_y v a_y q^-p (1 +
  // kappa (a_y / (g q))^2), q = 1 + eps a_x, the estimator's default law
  // (VehicleDynamicsOptions::tyre_saturation, rear_load_transfer_s2pm).
  double tyre_saturation = 0.45;
  double rear_load_transfer_s2pm = 0.05;  // s^2/m
};

struct DriveConfig {
  std::string backend = "mujoco";  // "mujoco" or "kinematic"
  std::string vehicle = "car";     // "car", "suv"
  std::string terrain = "flat";    // "flat", "banked", "grade", "bumpy", "iso-a" .. "iso-d"
  RoadSlope road;                  // grade and crossfall added to the terrain (mujoco backend)
  // With segments: the plan's duration (DrivePlanDuration, sim/drive_plan.h); the simulators use
  // the plan's.
  double duration_s = 120.0;
  double timestep_s = 0.005;      // physics step
  double sample_period_s = 0.01;  // recorded drive sample period (100 Hz)
  ManoeuvreConfig manoeuvre;      // not used when segments is non-empty
  KinematicConfig kinematic;
  // A drive plan: non-empty replaces manoeuvre (sim/drive_plan.h).
  std::vector<DriveSegment> segments;
};

}  // namespace vfe::sim
