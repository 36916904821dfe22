// Drive plans: a drive as a sequence of segments (DriveSegment, sim/drive_config.h), each a
// manoeuvre with its parameters, chained into one reference path and one speed profile that both
// backends drive (sim/mujoco_drive.h follows them with the driver, sim/kinematic_drive.h moves
// along them exactly).
//
// Speed: piecewise linear in time, continuous, changing only at each segment's accel_mps2. A plan
// starts at its first segment's speed_mps (at standstill when the first segment is accelerate or
// stop). A cruise segment (straight, circle, figure-eight, slalom, lane-change, multi-line) entered
// at another speed ramps to its speed_mps at its start, then holds it (a straight too: the single
// straight manoeuvre's brake-and-accelerate cycle is written with brake and accelerate segments);
// accelerate and brake change the speed to speed_mps on a straight line; stop brakes to standstill
// on a straight line, then stands for duration_s.
//
// Path: each segment's own shape (sim/manoeuvre_geometry.h) from where the last one ended, heading
// and curvature continuous at the joins: where the curvature differs across a join, a clothoid
// (curvature linear in arc length, over the distance covered in |delta curvature| /
// kJoinCurvatureRatePerMS seconds, at least 5 m/s) replaces the first metres of the later segment
// (the last metres of the earlier one when the later is a slalom or lane-change). Segment lengths,
// so durations, are those of the segments: a figure-eight of count laps at speed v lasts
// count * 4 pi R / v (plus the ramp of a speed change). Within a segment the shape is the
// single manoeuvre's (a figure-eight's own curvature steps included); a slalom fades in over its
// first wavelength and out over its last.
//
// Time: t = 0 at the start of the first segment; the drive is [0, duration_s]. The path starts
// kDriveLeadInS earlier (W's origin, heading +x) with the first segment's shape, so a one-segment
// cruise plan has the path of the single manoeuvre with the same parameters; a plan that starts
// with a slalom or lane-change leads in on a line (the single manoeuvre weaves in its lead-in), so
// that the drive holds the whole count and every later segment is driven in its own time span.
//
// U-turn: half a lap on radius_m between two segments that end and begin straight (lines, slalom,
// lane-change); its length is half the lap plus what its join clothoids take from the turn, so the
// passes it joins are parallel (test DrivePlanTest.UTurnsTurnHalfALapBetweenTheirNeighbours).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "sim/drive_config.h"
#include "sim/manoeuvre.h"

namespace vfe::sim {

// Driving before t = 0 (the MuJoCo launch transient decays in it; sim/mujoco_drive.h).
inline constexpr double kDriveLeadInS = 2.0;
// Curvature rate of the join clothoids, 1/(m s).
inline constexpr double kJoinCurvatureRatePerMS = 0.025;
// accel_mps2 of a cruise's entry ramp and of stop when the segment does not give it.
inline constexpr double kDefaultPlanAccelMps2 = 1.5;

// What a plan may ask of the vehicle (the limits of single manoeuvres by default).
struct VehicleLimits {
  double max_speed_mps = 40.0;
  double max_lateral_accel_mps2 = 8.0;       // v^2 / radius_m on circle, figure-eight, multi-line
  double max_longitudinal_accel_mps2 = 6.0;  // accel_mps2
};

// A bad segment: the message is "segments[INDEX].KEY = VALUE: requirement (MANOEUVRE)"; segment and
// key say where, for a reader that knows the file (experiments/sweep/drive_segments_toml.h).
struct DriveSegmentError : DriveConfigError {
  DriveSegmentError(std::size_t segment, std::string key, const std::string& message)
      : DriveConfigError(message), segment(segment), key(std::move(key)) {}
  std::size_t segment;  // 0-based index in the plan
  std::string key;      // e.g. "radius_m", "manoeuvre"; "" for the segments list itself
};

// The keys of a DriveSegment a manoeuvre uses ("manoeuvre" first), required or optional:
// straight: speed_mps, duration_s, accel_mps2?; circle, figure-eight: speed_mps, radius_m,
// count | duration_s, direction?, accel_mps2?; u-turn: speed_mps, radius_m, direction?,
// accel_mps2?; multi-line: those of circle and line_length_m; slalom,
// lane-change: speed_mps, amplitude_m, wavelength_m, count, direction?, accel_mps2?; stop:
// duration_s, accel_mps2?; accelerate, brake: speed_mps, accel_mps2.
struct SegmentKeys {
  std::vector<std::string> required;
  std::vector<std::string> optional;
  bool count_or_duration = false;  // exactly one of count and duration_s
};
SegmentKeys DriveSegmentKeys(ManoeuvreKind kind);

// Checks every segment (names, ranges, the keys each manoeuvre needs, speeds and accelerations
// within `limits`, every speed change possible within its segment); throws DriveSegmentError.
void ValidateDriveSegments(const std::vector<DriveSegment>& segments,
                           const VehicleLimits& limits = {});

// Where and when one segment is driven.
struct SegmentSpan {
  std::size_t index = 0;  // in the plan
  ManoeuvreKind manoeuvre = ManoeuvreKind::kStraight;
  double begin_s = 0.0, end_s = 0.0;  // drive time
  // Arc length of the plan path (DrivePlan::path) at begin_s and end_s, m.
  double begin_arc_m = 0.0, end_arc_m = 0.0;
  double entry_speed_mps = 0.0, exit_speed_mps = 0.0;
};

// A speed-profile knot: the speed is linear in time between knots.
struct SpeedKnot {
  double t = 0.0;  // s
  double speed_mps = 0.0;
};

// A built plan: the path, the speed over time and the spans of the segments.
struct DrivePlan {
  std::vector<DriveSegment> segments;
  std::vector<SegmentSpan> spans;  // one per segment, in order, end_s of one = begin_s of the next
  double duration_s = 0.0;         // spans.back().end_s
  // From the lead-in start (arc 0, W's origin, heading +x) to past the end of the drive (the last
  // segment's shape continues, or a line, for the path follower's look-ahead).
  ManoeuvrePath path;
  double lead_in_m = 0.0;        // arc length at t = 0
  std::vector<SpeedKnot> speed;  // from t = 0 to duration_s; constant outside

  double SpeedAt(double t) const;         // m/s
  double AccelerationAt(double t) const;  // m/s^2 (the later piece's at a knot)
  double ArcAt(double t) const;           // path arc length at drive time t, m
  // The segment driven at t (the later one at a join; the first before 0, the last after the end).
  std::size_t SegmentAt(double t) const;
};

// Validates (ValidateDriveSegments) and builds the plan.
DrivePlan BuildDrivePlan(const std::vector<DriveSegment>& segments,
                         const VehicleLimits& limits = {});

// The plan's duration: the sum of its segments' durations, s (validates).
double DrivePlanDuration(const std::vector<DriveSegment>& segments,
                         const VehicleLimits& limits = {});

// One sample of the planned motion of Vo.
struct PlanSample {
  double t = 0.0;                // drive time, s
  double x_m = 0.0, y_m = 0.0;   // position in W
  double heading_rad = 0.0;      // from W's x-axis towards its y-axis
  double curvature_per_m = 0.0;  // positive turning left
  double speed_mps = 0.0;
  double lateral_accel_mps2 = 0.0;  // speed^2 * curvature
  double longitudinal_accel_mps2 = 0.0;
  std::size_t segment = 0;  // SegmentAt(t)
};

// The planned motion every step_s from 0 to duration_s (the end included): the path to draw on a
// map, with the segment of every sample. Use plan.spans for the segments' time spans.
std::vector<PlanSample> SamplePlan(const DrivePlan& plan, double step_s);

// The plan as the MuJoCo driver's manoeuvre: the path and the speed sampled every 0.05 s.
Manoeuvre PlanManoeuvre(const DrivePlan& plan);

// "straight 10 m/s 5 s, accelerate to 15 m/s at 1.5 m/s^2, figure-eight 2 left-first R 25 m ...":
// one phrase per segment (for descriptions and instruction cards).
std::string DescribeSegment(const DriveSegment& segment);

}  // namespace vfe::sim
