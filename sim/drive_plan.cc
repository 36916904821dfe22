#include "sim/drive_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "sim/manoeuvre_geometry.h"

namespace vfe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPathStepM = 0.1;  // as single manoeuvres (sim/manoeuvre.cc)
constexpr double kMaxPlanDurationS = 3600.0;
constexpr int kMaxCount = 10000;
constexpr double kSameSpeedMps = 1e-9;

bool Given(double value) { return !std::isnan(value); }

std::string Num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

bool IsCruise(ManoeuvreKind kind) {
  return kind != ManoeuvreKind::kStop && kind != ManoeuvreKind::kAccelerate &&
         kind != ManoeuvreKind::kBrake;
}

double AccelOf(const DriveSegment& s) {
  return Given(s.accel_mps2) ? s.accel_mps2 : kDefaultPlanAccelMps2;
}

// The speed the plan starts at: the first segment's cruise speed, standstill for accelerate and
// stop (and brake, which then fails validation).
double StartSpeed(const DriveSegment& first) {
  return IsCruise(first.manoeuvre) ? first.speed_mps : 0.0;
}

// The length of the clothoid that joins two shapes at a curvature step dk (1/m), entered at
// speed_mps, before the cap at half the carved piece: what the joint covers in dk /
// kJoinCurvatureRatePerMS seconds, at least at 5 m/s.
double JoinClothoidM(double speed_mps, double dk) {
  return std::max(speed_mps, 5.0) * dk / kJoinCurvatureRatePerMS;
}

// Whether a manoeuvre's path starts and ends straight (curvature 0 at its joins): the lines, and
// slalom and lane-change, which fade in and out.
bool JoinsStraight(ManoeuvreKind kind) {
  return !TurnsOnRadius(kind) && kind != ManoeuvreKind::kRandom;
}

// Timing of one segment.
struct SegmentTiming {
  double entry_speed_mps = 0.0, speed_mps = 0.0;  // at entry, after the ramp
  double ramp_s = 0.0, ramp_m = 0.0;              // the speed change
  double duration_s = 0.0, length_m = 0.0;        // the whole segment
};

// Arc length of one count of a cruise with a count, m (slalom and lane-change: their local path).
double CountLengthM(const DriveSegment& s);

// A local slalom / lane-change path of `count` periods along +x.
ManoeuvrePath OffsetShape(const DriveSegment& s) {
  const double sign = s.direction;
  double x_end = 0.0;
  if (s.manoeuvre == ManoeuvreKind::kSlalom) {
    x_end = s.count * s.wavelength_m;
  } else {
    x_end = s.count * LaneChangeCycleM(s.wavelength_m);
  }
  auto offset = [&](double x) {
    if (s.manoeuvre == ManoeuvreKind::kLaneChange)
      return LaneChangeOffset(x, sign * s.amplitude_m, s.wavelength_m);
    // Faded in over the first wavelength and out over the last.
    const double w = s.wavelength_m;
    const auto [fi, dfi, ddfi] = CosineStep(x / w);
    const auto [fo, dfo, ddfo] = CosineStep((x_end - x) / w);
    const double f = fi * fo;
    const double df = dfi / w * fo - fi * dfo / w;
    const double ddf = ddfi / (w * w) * fo - 2.0 * dfi / w * dfo / w + fi * ddfo / (w * w);
    return SlalomOffset(x, sign * s.amplitude_m, w, {f, df, ddf});
  };
  const int n = std::max(1, static_cast<int>(std::ceil(x_end / kPathStepM - 1e-9)));
  std::vector<PathPoint> points;
  double s_m = 0.0, prev_x = 0.0, prev_y = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double x = x_end * i / n;
    const auto [y, dy, ddy] = offset(x);
    s_m += std::hypot(x - prev_x, y - prev_y);
    PathPoint p;
    p.s = s_m;
    p.x = x;
    p.y = y;
    p.heading = std::atan(dy);
    p.curvature = ddy / std::pow(1.0 + dy * dy, 1.5);
    points.push_back(p);
    prev_x = x;
    prev_y = y;
  }
  return ManoeuvrePath(std::move(points));
}

double CountLengthM(const DriveSegment& s) {
  if (HasLateralOffset(s.manoeuvre)) return OffsetShape(s).length_m();
  double lap = 0.0;
  for (const PathSegment& piece :
       ManoeuvrePattern(s.manoeuvre, s.radius_m, s.direction, s.line_length_m)) {
    lap += piece.length_m;
  }
  // A multi-line lap is two passes, each a line and a U-turn.
  return s.count * (s.manoeuvre == ManoeuvreKind::kMultiLine ? 2.0 * lap : lap);
}

[[noreturn]] void Fail(std::size_t index, const DriveSegment& s, const std::string& key,
                       const std::string& value, const std::string& requirement) {
  throw DriveSegmentError(index, key,
                          "segments[" + std::to_string(index) + "]." + key +
                              (value.empty() ? "" : " = " + value) + ": " + requirement + " (" +
                              ManoeuvreName(s.manoeuvre) + ")");
}

// Checks the keys and ranges of one segment, on its own.
void ValidateSegmentFields(std::size_t i, const DriveSegment& s, const VehicleLimits& limits) {
  if (s.manoeuvre == ManoeuvreKind::kRandom) {
    Fail(i, s, "manoeuvre", "\"random\"",
         "cannot be a plan segment; one of " + JoinNames(SegmentManoeuvreNames()));
  }
  const SegmentKeys keys = DriveSegmentKeys(s.manoeuvre);
  auto uses = [&](const std::string& key) {
    return std::count(keys.required.begin(), keys.required.end(), key) +
               std::count(keys.optional.begin(), keys.optional.end(), key) >
           0;
  };
  const struct {
    const char* key;
    bool given;
    double value;
  } fields[] = {{"speed_mps", Given(s.speed_mps), s.speed_mps},
                {"radius_m", Given(s.radius_m), s.radius_m},
                {"amplitude_m", Given(s.amplitude_m), s.amplitude_m},
                {"wavelength_m", Given(s.wavelength_m), s.wavelength_m},
                {"line_length_m", Given(s.line_length_m), s.line_length_m},
                {"accel_mps2", Given(s.accel_mps2), s.accel_mps2},
                {"count", s.count != 0, static_cast<double>(s.count)},
                {"duration_s", Given(s.duration_s), s.duration_s}};
  for (const auto& f : fields) {
    const bool either = keys.count_or_duration &&
                        (std::string(f.key) == "count" || std::string(f.key) == "duration_s");
    if (f.given && !uses(f.key) && !either)
      Fail(i, s, f.key, Num(f.value), "not a parameter of this manoeuvre");
  }
  for (const std::string& key : keys.required) {
    for (const auto& f : fields) {
      if (key == f.key && !f.given) Fail(i, s, key, "", "missing");
    }
  }
  if (keys.count_or_duration) {
    const bool count = s.count != 0, duration = Given(s.duration_s);
    if (count == duration) {
      Fail(i, s, count ? "duration_s" : "count", "",
           count ? "give count or duration_s, not both" : "missing (give count or duration_s)");
    }
  }
  if (s.direction != 1 && s.direction != -1)
    Fail(i, s, "direction", std::to_string(s.direction), "must be +1 (left) or -1 (right)");
  if (Given(s.speed_mps)) {
    const double v = s.speed_mps;
    const std::string limit = "the vehicle's limit max_speed_mps = " + Num(limits.max_speed_mps);
    if (IsCruise(s.manoeuvre) && !(v >= 1.0 && v <= limits.max_speed_mps))
      Fail(i, s, "speed_mps", Num(v),
           "must be in [1, " + Num(limits.max_speed_mps) + "] m/s (" + limit + ")");
    if (!IsCruise(s.manoeuvre) && !(v >= 0.0 && v <= limits.max_speed_mps))
      Fail(i, s, "speed_mps", Num(v),
           "must be in [0, " + Num(limits.max_speed_mps) + "] m/s (" + limit + ")");
  }
  if (Given(s.radius_m) && !(s.radius_m >= 5.0 && s.radius_m <= 1000.0))
    Fail(i, s, "radius_m", Num(s.radius_m), "must be in [5, 1000] m");
  if (Given(s.amplitude_m) && !(s.amplitude_m > 0.0 && s.amplitude_m <= 10.0))
    Fail(i, s, "amplitude_m", Num(s.amplitude_m), "must be in (0, 10] m");
  if (Given(s.wavelength_m) && !(s.wavelength_m >= 10.0 && s.wavelength_m <= 1000.0))
    Fail(i, s, "wavelength_m", Num(s.wavelength_m), "must be in [10, 1000] m");
  if (Given(s.line_length_m) && !(s.line_length_m >= 10.0 && s.line_length_m <= 10000.0))
    Fail(i, s, "line_length_m", Num(s.line_length_m), "must be in [10, 10000] m");
  if (Given(s.accel_mps2) &&
      !(s.accel_mps2 > 0.0 && s.accel_mps2 <= limits.max_longitudinal_accel_mps2)) {
    Fail(i, s, "accel_mps2", Num(s.accel_mps2),
         "must be in (0, " + Num(limits.max_longitudinal_accel_mps2) +
             "] m/s^2 (the vehicle's limit max_longitudinal_accel_mps2)");
  }
  if (s.count < 0 || s.count > kMaxCount)
    Fail(i, s, "count", std::to_string(s.count), "must be in [1, 10000]");
  if (Given(s.duration_s) && !(s.duration_s > 0.0 && s.duration_s <= kMaxPlanDurationS))
    Fail(i, s, "duration_s", Num(s.duration_s), "must be in (0, 3600] s");
}

// A u-turn turns by exactly half a lap from the straight before it to the straight after it, its
// join clothoids (BuildDrivePlan) included: each replaces the arc it is carved from by a turn of
// half as much. The entry clothoid L_e is carved from the u-turn; the exit clothoid L_x from the
// u-turn when the next segment is a slalom or lane-change (local paths), else from the next
// segment. With curvature k = 1 / R, the turn over the u-turn's length L and its clothoids is
// k (L - L_e / 2 - L_x / 2) or k (L - L_e / 2 + L_x / 2); L follows from turn = pi. Neither
// clothoid carved from the u-turn may take more than half the piece it is carved from (the cap of
// BuildDrivePlan), else the radius is too small for the speed.
void UTurnLengths(const std::vector<DriveSegment>& segments, std::vector<SegmentTiming>& timings) {
  const std::size_t n = segments.size();
  for (std::size_t i = 0; i < n; ++i) {
    const DriveSegment& s = segments[i];
    if (s.manoeuvre != ManoeuvreKind::kUTurn) continue;
    const std::string joins =
        "a u-turn joins two segments that end and begin straight (straight, accelerate, brake, "
        "stop, slalom, lane-change)";
    if (i == 0 || !JoinsStraight(segments[i - 1].manoeuvre)) {
      Fail(i, s, "manoeuvre", "\"u-turn\"",
           joins + (i == 0 ? "; it is the first segment"
                           : "; the one before is a " +
                                 std::string(ManoeuvreName(segments[i - 1].manoeuvre))));
    }
    if (i + 1 == n || !JoinsStraight(segments[i + 1].manoeuvre)) {
      Fail(i, s, "manoeuvre", "\"u-turn\"",
           joins + (i + 1 == n ? "; it is the last segment"
                               : "; the one after is a " +
                                     std::string(ManoeuvreName(segments[i + 1].manoeuvre))));
    }
    SegmentTiming& t = timings[i];
    const double k = 1.0 / s.radius_m;
    const double entry_m = JoinClothoidM(t.entry_speed_mps, k);
    const double exit_m = JoinClothoidM(t.speed_mps, k);
    const bool exit_carved_here = HasLateralOffset(segments[i + 1].manoeuvre);
    // the next segment's line, at least the 100 m of the tail when it is the last
    const double next_m = timings[i + 1].length_m + (i + 2 == n ? 100.0 : 0.0);
    const double exit_taken = exit_carved_here ? exit_m : std::min(exit_m, 0.5 * next_m);
    const double length =
        kPi * s.radius_m + 0.5 * entry_m + (exit_carved_here ? 0.5 : -0.5) * exit_taken;
    if (entry_m > 0.5 * length || (exit_carved_here && exit_m > 0.5 * (length - entry_m))) {
      Fail(i, s, "radius_m", Num(s.radius_m),
           "too small for a u-turn at " + Num(s.speed_mps) + " m/s: its join clothoids (" +
               Num(entry_m) + " m, " + Num(exit_m) + " m at " + Num(kJoinCurvatureRatePerMS) +
               " 1/(m s)) would take more than half its arc; a larger radius_m or a lower "
               "speed_mps");
    }
    if (length < t.ramp_m) {
      Fail(i, s, "speed_mps", Num(s.speed_mps),
           "the speed change into the u-turn (" + Num(t.ramp_m) +
               " m) is longer than the u-turn (" + Num(length) + " m)");
    }
    t.length_m = length;
    t.duration_s = t.ramp_s + (length - t.ramp_m) / t.speed_mps;
  }
}

// Validates every segment and times them in order.
std::vector<SegmentTiming> TimeSegments(const std::vector<DriveSegment>& segments,
                                        const VehicleLimits& limits) {
  if (segments.empty()) throw DriveSegmentError(0, "", "segments: a plan needs a segment");
  std::vector<SegmentTiming> timings;
  double v_in = 0.0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const DriveSegment& s = segments[i];
    ValidateSegmentFields(i, s, limits);
    if (i == 0) v_in = StartSpeed(s);
    SegmentTiming t;
    t.entry_speed_mps = v_in;
    t.speed_mps = s.manoeuvre == ManoeuvreKind::kStop ? 0.0 : s.speed_mps;
    const double a = AccelOf(s), dv = t.speed_mps - v_in;
    // Speeds that differ in the last bits only (9.2 written as 9.2000000000000011 and as
    // 9.1999999999999993) are one speed: a ramp of 1e-15 s put two speed knots at one time, and
    // the arc length through them was NaN.
    t.ramp_s = std::abs(dv) > kSameSpeedMps ? std::abs(dv) / a : 0.0;
    t.ramp_m = 0.5 * (v_in + t.speed_mps) * t.ramp_s;
    const std::string change = "from " + Num(v_in) + " to " + Num(t.speed_mps) + " m/s at " +
                               Num(a) + " m/s^2 (" + Num(t.ramp_s) + " s, " + Num(t.ramp_m) + " m)";
    if (s.manoeuvre == ManoeuvreKind::kAccelerate && !(dv > kSameSpeedMps))
      Fail(i, s, "speed_mps", Num(s.speed_mps), "must be above the entry speed " + Num(v_in));
    if (s.manoeuvre == ManoeuvreKind::kBrake && !(dv < -kSameSpeedMps))
      Fail(i, s, "speed_mps", Num(s.speed_mps), "must be below the entry speed " + Num(v_in));
    if (TurnsOnRadius(s.manoeuvre)) {
      const double v_max = std::max(v_in, t.speed_mps);
      if (v_max * v_max / s.radius_m > limits.max_lateral_accel_mps2) {
        Fail(i, s, v_max > t.speed_mps ? "radius_m" : "speed_mps",
             Num(v_max > t.speed_mps ? s.radius_m : s.speed_mps),
             "gives " + Num(v_max * v_max / s.radius_m) + " m/s^2 lateral acceleration at " +
                 Num(v_max) + " m/s, above the vehicle's limit max_lateral_accel_mps2 = " +
                 Num(limits.max_lateral_accel_mps2));
      }
    }
    if (!IsCruise(s.manoeuvre)) {
      t.length_m = t.ramp_m;
      t.duration_s = t.ramp_s + (s.manoeuvre == ManoeuvreKind::kStop ? s.duration_s : 0.0);
    } else if (s.manoeuvre == ManoeuvreKind::kUTurn) {
      t.length_m = kPi * s.radius_m;  // lengthened for its join clothoids below (UTurnLengths)
      t.duration_s = t.ramp_s + (t.length_m - t.ramp_m) / t.speed_mps;
    } else if (s.count != 0) {
      t.length_m = CountLengthM(s);
      if (t.length_m < t.ramp_m) {
        Fail(i, s, "count", std::to_string(s.count),
             "gives " + Num(t.length_m) + " m, too short for the speed change " + change);
      }
      t.duration_s = t.ramp_s + (t.length_m - t.ramp_m) / t.speed_mps;
    } else {
      if (s.duration_s < t.ramp_s) {
        Fail(i, s, "duration_s", Num(s.duration_s), "too short for the speed change " + change);
      }
      t.duration_s = s.duration_s;
      t.length_m = t.ramp_m + t.speed_mps * (s.duration_s - t.ramp_s);
    }
    timings.push_back(t);
    v_in = t.speed_mps;
  }
  UTurnLengths(segments, timings);
  double total_s = 0.0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    total_s += timings[i].duration_s;
    if (total_s > kMaxPlanDurationS) {
      Fail(i, segments[i], "duration_s", Num(timings[i].duration_s),
           "makes the plan last " + Num(total_s) + " s, more than 3600 s");
    }
  }
  return timings;
}

// A segment's shape on the path: arcs and lines, or a local offset path; with the clothoids of its
// joins.
struct Shape {
  std::vector<PathSegment> pieces;     // arc-and-line shapes
  std::optional<ManoeuvrePath> local;  // slalom, lane-change
  double lead_line_m = 0.0;  // a line before the local path: the lead-in when it is the first
  double entry_clothoid_m = 0.0, entry_curvature = 0.0;  // from entry_curvature to the shape's
  double exit_clothoid_m = 0.0, exit_curvature = 0.0;    // from the shape's to exit_curvature
  double length_m = 0.0;

  double BeginCurvature() const {
    if (local) return local->points().front().curvature;
    return pieces.empty() ? 0.0 : pieces.front().curvature;
  }
  double EndCurvature() const {
    if (local) return local->points().back().curvature;
    return pieces.empty() ? 0.0 : pieces.back().curvature;
  }
};

// The pieces of an arc-and-line shape of length_m: the pattern repeated and cut at length_m, or,
// with `whole`, repeated in whole pieces until at least length_m.
std::vector<PathSegment> RepeatPattern(const std::vector<PathSegment>& pattern, double length_m,
                                       bool whole) {
  std::vector<PathSegment> pieces;
  double total = 0.0;
  while (total < length_m) {
    for (const PathSegment& piece : pattern) {
      if (!whole && total + piece.length_m >= length_m) {
        pieces.push_back({length_m - total, piece.curvature});
        return pieces;
      }
      pieces.push_back(piece);
      total += piece.length_m;
    }
  }
  return pieces;
}

// Removes length_m from the front (or the back) of the pieces.
void TrimPieces(std::vector<PathSegment>& pieces, double length_m, bool front) {
  PathSegment& piece = front ? pieces.front() : pieces.back();
  piece.length_m -= length_m;
}

}  // namespace

SegmentKeys DriveSegmentKeys(ManoeuvreKind kind) {
  SegmentKeys keys;
  switch (kind) {
    case ManoeuvreKind::kStraight:
      keys.required = {"manoeuvre", "speed_mps", "duration_s"};
      keys.optional = {"accel_mps2"};
      break;
    case ManoeuvreKind::kCircle:
    case ManoeuvreKind::kFigureEight:
      keys.required = {"manoeuvre", "speed_mps", "radius_m"};
      keys.optional = {"direction", "accel_mps2"};
      keys.count_or_duration = true;
      break;
    case ManoeuvreKind::kUTurn:
      keys.required = {"manoeuvre", "speed_mps", "radius_m"};
      keys.optional = {"direction", "accel_mps2"};
      break;
    case ManoeuvreKind::kMultiLine:
      keys.required = {"manoeuvre", "speed_mps", "radius_m", "line_length_m"};
      keys.optional = {"direction", "accel_mps2"};
      keys.count_or_duration = true;
      break;
    case ManoeuvreKind::kSlalom:
    case ManoeuvreKind::kLaneChange:
      keys.required = {"manoeuvre", "speed_mps", "amplitude_m", "wavelength_m", "count"};
      keys.optional = {"direction", "accel_mps2"};
      break;
    case ManoeuvreKind::kStop:
      keys.required = {"manoeuvre", "duration_s"};
      keys.optional = {"accel_mps2"};
      break;
    case ManoeuvreKind::kAccelerate:
    case ManoeuvreKind::kBrake:
      keys.required = {"manoeuvre", "speed_mps", "accel_mps2"};
      break;
    case ManoeuvreKind::kRandom:
      keys.required = {"manoeuvre"};
      break;
  }
  return keys;
}

void ValidateDriveSegments(const std::vector<DriveSegment>& segments, const VehicleLimits& limits) {
  TimeSegments(segments, limits);
}

double DrivePlanDuration(const std::vector<DriveSegment>& segments, const VehicleLimits& limits) {
  double total_s = 0.0;
  for (const SegmentTiming& t : TimeSegments(segments, limits)) total_s += t.duration_s;
  return total_s;
}

DrivePlan BuildDrivePlan(const std::vector<DriveSegment>& segments, const VehicleLimits& limits) {
  const std::vector<SegmentTiming> timings = TimeSegments(segments, limits);
  DrivePlan plan;
  plan.segments = segments;
  const std::size_t n = segments.size();

  // Time spans and speed knots.
  plan.lead_in_m = kDriveLeadInS * timings.front().entry_speed_mps;
  plan.speed.push_back({0.0, timings.front().entry_speed_mps});
  double t0 = 0.0, arc0 = plan.lead_in_m, driven_m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const SegmentTiming& t = timings[i];
    SegmentSpan span;
    span.index = i;
    span.manoeuvre = segments[i].manoeuvre;
    span.begin_s = t0;
    span.end_s = t0 + t.duration_s;
    span.begin_arc_m = arc0;
    span.end_arc_m = arc0 + t.length_m;
    span.entry_speed_mps = t.entry_speed_mps;
    span.exit_speed_mps = t.speed_mps;
    plan.spans.push_back(span);
    if (t.ramp_s > 0.0) plan.speed.push_back({t0 + t.ramp_s, t.speed_mps});
    if (t.duration_s > t.ramp_s) plan.speed.push_back({span.end_s, t.speed_mps});
    t0 = span.end_s;
    arc0 = span.end_arc_m;
    driven_m += t.length_m;
  }
  plan.duration_s = t0;

  // Shapes, the first one lengthened by the lead-in, the last one continued past the end.
  const double tail_m = 100.0 + 0.2 * (plan.lead_in_m + driven_m);
  std::vector<Shape> shapes(n);
  for (std::size_t i = 0; i < n; ++i) {
    const DriveSegment& s = segments[i];
    Shape& shape = shapes[i];
    shape.length_m = timings[i].length_m + (i == 0 ? plan.lead_in_m : 0.0);
    const bool last = i + 1 == n;
    if (HasLateralOffset(s.manoeuvre)) {
      shape.local = OffsetShape(s);
      // The lead-in on a line, so that the drive holds the whole count.
      if (i == 0) shape.lead_line_m = plan.lead_in_m;
      if (last) shape.pieces = {{tail_m, 0.0}};  // drawn after the local path
      continue;
    }
    if (shape.length_m <= 0.0 && !last) continue;
    const bool line = !TurnsOnRadius(s.manoeuvre);
    const double line_m = line ? shape.length_m + (last ? tail_m : 0.0) : s.line_length_m;
    const std::vector<PathSegment> pattern =
        ManoeuvrePattern(s.manoeuvre, s.radius_m, s.direction, line_m);
    shape.pieces = RepeatPattern(pattern, shape.length_m + (last ? tail_m : 0.0), last);
  }

  // Clothoids at the joins of consecutive shapes with a length.
  auto has_length = [&](std::size_t i) { return shapes[i].local || !shapes[i].pieces.empty(); };
  std::optional<std::size_t> previous;
  for (std::size_t i = 0; i < n; ++i) {
    if (!has_length(i)) continue;
    if (previous) {
      Shape& a = shapes[*previous];
      Shape& b = shapes[i];
      const double ka = a.EndCurvature();
      const double kb = b.BeginCurvature();
      const double dk = std::abs(kb - ka);
      if (dk > 1e-6) {
        double length = JoinClothoidM(plan.spans[i].entry_speed_mps, dk);
        if (!b.local) {
          length = std::min(length, 0.5 * b.pieces.front().length_m);
          TrimPieces(b.pieces, length, true);
          b.entry_clothoid_m = length;
          b.entry_curvature = ka;
        } else if (!a.local) {  // a slalom or lane-change starts straight: carve from a
          length = std::min(length, 0.5 * a.pieces.back().length_m);
          TrimPieces(a.pieces, length, false);
          a.exit_clothoid_m = length;
          a.exit_curvature = kb;
        }
      }
    }
    previous = i;
  }

  // The path.
  std::optional<double> first_curvature;
  for (std::size_t i = 0; i < n && !first_curvature; ++i) {
    if (has_length(i)) first_curvature = shapes[i].BeginCurvature();
  }
  PathBuilder builder(first_curvature.value_or(0.0));
  for (const Shape& shape : shapes) {
    if (shape.entry_clothoid_m > 0.0) {
      builder.AddClothoid(shape.entry_clothoid_m, shape.entry_curvature, shape.BeginCurvature(),
                          kPathStepM);
    }
    if (shape.lead_line_m > 0.0) builder.AddArcs({{shape.lead_line_m, 0.0}}, kPathStepM);
    if (shape.local) builder.AddLocalPath(*shape.local);
    builder.AddArcs(shape.pieces, kPathStepM);
    if (shape.exit_clothoid_m > 0.0) {
      builder.AddClothoid(shape.exit_clothoid_m, shape.EndCurvature(), shape.exit_curvature,
                          kPathStepM);
    }
  }
  plan.path = std::move(builder).Build();
  return plan;
}

namespace {

// Index of the speed piece [knot k, knot k + 1] holding t (clamped to the pieces).
std::size_t KnotBefore(const std::vector<SpeedKnot>& knots, double t) {
  const auto it = std::upper_bound(knots.begin(), knots.end(), t,
                                   [](double value, const SpeedKnot& k) { return value < k.t; });
  const std::size_t i = it == knots.begin() ? 0 : static_cast<std::size_t>(it - knots.begin()) - 1;
  return std::min(i, knots.size() >= 2 ? knots.size() - 2 : 0);
}

}  // namespace

double DrivePlan::SpeedAt(double t) const {
  if (t <= speed.front().t) return speed.front().speed_mps;
  if (t >= speed.back().t) return speed.back().speed_mps;
  const std::size_t k = KnotBefore(speed, t);
  const SpeedKnot &a = speed[k], &b = speed[k + 1];
  return a.speed_mps + (b.speed_mps - a.speed_mps) * (t - a.t) / (b.t - a.t);
}

double DrivePlan::AccelerationAt(double t) const {
  if (t < speed.front().t || t >= speed.back().t || speed.size() < 2) return 0.0;
  const std::size_t k = KnotBefore(speed, t);
  const SpeedKnot &a = speed[k], &b = speed[k + 1];
  return (b.speed_mps - a.speed_mps) / (b.t - a.t);
}

double DrivePlan::ArcAt(double t) const {
  if (t <= 0.0) return lead_in_m + speed.front().speed_mps * t;
  double arc = lead_in_m;
  for (std::size_t k = 0; k + 1 < speed.size(); ++k) {
    const SpeedKnot &a = speed[k], &b = speed[k + 1];
    const double tau = std::min(t, b.t) - a.t;
    const double accel = (b.speed_mps - a.speed_mps) / (b.t - a.t);
    arc += a.speed_mps * tau + 0.5 * accel * tau * tau;
    if (t <= b.t) return arc;
  }
  return arc + speed.back().speed_mps * (t - speed.back().t);
}

std::size_t DrivePlan::SegmentAt(double t) const {
  std::size_t i = 0;
  while (i + 1 < spans.size() && t >= spans[i + 1].begin_s) ++i;
  return i;
}

std::vector<PlanSample> SamplePlan(const DrivePlan& plan, double step_s) {
  std::vector<PlanSample> samples;
  const long n = static_cast<long>(std::floor(plan.duration_s / step_s + 1e-9));
  std::size_t hint = 0;
  for (long i = 0; i <= n + 1; ++i) {
    const double t = i <= n ? i * step_s : plan.duration_s;
    if (i == n + 1 && std::abs(samples.back().t - t) < 1e-9) break;
    const double arc = plan.ArcAt(t);
    const PathPoint p = plan.path.At(arc, hint);
    while (hint + 2 < plan.path.points().size() && plan.path.points()[hint + 1].s < arc) ++hint;
    PlanSample sample;
    sample.t = t;
    sample.x_m = p.x;
    sample.y_m = p.y;
    sample.heading_rad = p.heading;
    sample.curvature_per_m = p.curvature;
    sample.speed_mps = plan.SpeedAt(t);
    sample.lateral_accel_mps2 = sample.speed_mps * sample.speed_mps * p.curvature;
    sample.longitudinal_accel_mps2 = plan.AccelerationAt(t);
    sample.segment = plan.SegmentAt(t);
    samples.push_back(sample);
  }
  return samples;
}

Manoeuvre PlanManoeuvre(const DrivePlan& plan) {
  // As sim/manoeuvre.cc samples a single manoeuvre's speed.
  const double speed_step_s = 0.05;
  const std::size_t n_speed = static_cast<std::size_t>(plan.duration_s / speed_step_s) + 2;
  std::vector<double> speeds(n_speed);
  for (std::size_t i = 0; i < n_speed; ++i) speeds[i] = plan.SpeedAt(i * speed_step_s);
  Manoeuvre m;
  m.path = plan.path;
  m.speed = SpeedProfile(speed_step_s, std::move(speeds));
  return m;
}

std::string DescribeSegment(const DriveSegment& s) {
  std::string text = ManoeuvreName(s.manoeuvre);
  const std::string side = s.direction > 0 ? "left" : "right";
  switch (s.manoeuvre) {
    case ManoeuvreKind::kAccelerate:
    case ManoeuvreKind::kBrake:
      return text + " to " + Num(s.speed_mps) + " m/s at " + Num(s.accel_mps2) + " m/s^2";
    case ManoeuvreKind::kStop:
      return text + " " + Num(s.duration_s) + " s";
    default:
      break;
  }
  text += " " + Num(s.speed_mps) + " m/s";
  if (TurnsOnRadius(s.manoeuvre)) {
    text += " R " + Num(s.radius_m) + " m " + side +
            (s.manoeuvre == ManoeuvreKind::kFigureEight ? "-first" : "");
  }
  if (s.manoeuvre == ManoeuvreKind::kMultiLine) text += ", lines " + Num(s.line_length_m) + " m";
  if (HasLateralOffset(s.manoeuvre)) {
    text +=
        " A " + Num(s.amplitude_m) + " m " + side + ", wavelength " + Num(s.wavelength_m) + " m";
  }
  if (s.manoeuvre == ManoeuvreKind::kUTurn) return text;
  if (s.count != 0) {
    const char* unit = s.manoeuvre == ManoeuvreKind::kSlalom       ? " wavelength"
                       : s.manoeuvre == ManoeuvreKind::kLaneChange ? " double lane change"
                                                                   : " lap";
    text += ", " + std::to_string(s.count) + unit + (s.count == 1 ? "" : "s");
  } else {
    text += ", " + Num(s.duration_s) + " s";
  }
  return text;
}

}  // namespace vfe::sim
