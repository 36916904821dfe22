// Drive plans (sim/drive_plan.h): durations and speed profiles from the segments, continuous
// heading and curvature at the joins, speed changes within their acceleration, standstill in a
// stop, both backends driving the plan, one segment equal to the single manoeuvre, named errors.
#include "sim/drive_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/drive_simulator.h"

namespace vfe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

DriveSegment Segment(ManoeuvreKind kind) {
  DriveSegment s;
  s.manoeuvre = kind;
  return s;
}

// straight 8 m/s 10 s; accelerate to 10 m/s at 2 m/s^2; figure-eight 10 m/s R 25 m, 1 lap;
// brake to 5 m/s at 3 m/s^2; stop (1.5 m/s^2) for 5 s.
std::vector<DriveSegment> FivePartPlan() {
  DriveSegment straight = Segment(ManoeuvreKind::kStraight);
  straight.speed_mps = 8.0;
  straight.duration_s = 10.0;
  DriveSegment accelerate = Segment(ManoeuvreKind::kAccelerate);
  accelerate.speed_mps = 10.0;
  accelerate.accel_mps2 = 2.0;
  DriveSegment eight = Segment(ManoeuvreKind::kFigureEight);
  eight.speed_mps = 10.0;
  eight.radius_m = 25.0;
  eight.count = 1;
  DriveSegment brake = Segment(ManoeuvreKind::kBrake);
  brake.speed_mps = 5.0;
  brake.accel_mps2 = 3.0;
  DriveSegment stop = Segment(ManoeuvreKind::kStop);
  stop.duration_s = 5.0;
  return {straight, accelerate, eight, brake, stop};
}

// The five-part plan's segment durations, from their definitions.
std::vector<double> FivePartDurations() {
  return {10.0, 2.0 / 2.0, 4.0 * kPi * 25.0 / 10.0, 5.0 / 3.0, 5.0 / 1.5 + 5.0};
}

// The five-part plan's speed at t, from the segment definitions.
double FivePartSpeed(double t) {
  const std::vector<double> d = FivePartDurations();
  double t0 = 0.0;
  if (t < (t0 += d[0])) return 8.0;
  if (t < (t0 += d[1])) return 8.0 + 2.0 * (t - (t0 - d[1]));
  if (t < (t0 += d[2])) return 10.0;
  if (t < (t0 += d[3])) return 10.0 - 3.0 * (t - (t0 - d[3]));
  const double stop_begin = t0;
  return std::max(0.0, 5.0 - 1.5 * (t - stop_begin));
}

DriveConfig PlanConfig(const std::string& backend) {
  DriveConfig c;
  c.backend = backend;
  c.segments = FivePartPlan();
  c.kinematic.roll_rate_amplitude_radps = 0.0;
  c.kinematic.pitch_rate_amplitude_radps = 0.0;
  return c;
}

TEST(DrivePlanTest, DurationAndSpansAreTheSegments) {
  const DrivePlan plan = BuildDrivePlan(FivePartPlan());
  const std::vector<double> d = FivePartDurations();
  ASSERT_EQ(plan.spans.size(), d.size());
  double t0 = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_NEAR(plan.spans[i].begin_s, t0, 1e-9) << i;
    EXPECT_NEAR(plan.spans[i].end_s - plan.spans[i].begin_s, d[i], 1e-9) << i;
    t0 += d[i];
  }
  EXPECT_NEAR(plan.duration_s, t0, 1e-9);
  EXPECT_NEAR(DrivePlanDuration(FivePartPlan()), t0, 1e-9);
  // The figure-eight covers its two circles.
  EXPECT_NEAR(plan.spans[2].end_arc_m - plan.spans[2].begin_arc_m, 4.0 * kPi * 25.0, 1e-9);
  EXPECT_NEAR(plan.lead_in_m, kDriveLeadInS * 8.0, 1e-12);
  for (double t = 0.0; t <= plan.duration_s; t += 0.01)
    ASSERT_NEAR(plan.SpeedAt(t), FivePartSpeed(t), 1e-9) << t;
}

TEST(DrivePlanTest, HeadingAndCurvatureAreContinuousAtTheJoins) {
  const DrivePlan plan = BuildDrivePlan(FivePartPlan());
  const std::vector<PathPoint>& points = plan.path.points();
  // The figure-eight's own switch from the left to the right circle is its shape, not a join.
  const double switch_arc = plan.spans[2].begin_arc_m + 2.0 * kPi * 25.0;
  double max_curvature_step = 0.0, max_heading_step = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double ds = points[i].s - points[i - 1].s;
    ASSERT_GT(ds, 0.0);
    ASSERT_LE(ds, 0.1 + 1e-9);
    ASSERT_NEAR(std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y), ds, 1e-4);
    max_heading_step =
        std::max(max_heading_step, std::abs(points[i].heading - points[i - 1].heading));
    if (std::abs(points[i].s - switch_arc) < 1.0) continue;
    max_curvature_step =
        std::max(max_curvature_step, std::abs(points[i].curvature - points[i - 1].curvature));
  }
  // A clothoid at 10 m/s: 0.025 / 10 per m, so 2.5e-4 per 0.1 m step; a step to 1/25 would be 0.04.
  EXPECT_LT(max_curvature_step, 1e-3);
  EXPECT_LT(max_heading_step, 0.1 / 25.0 + 1e-9);
  // Each join of different curvatures has its clothoid: from the straight (accelerate) to the left
  // circle over the distance driven at 10 m/s in 0.04 / kJoinCurvatureRatePerMS s (16 m).
  const double join = plan.spans[2].begin_arc_m;
  const double clothoid_m = 10.0 * (1.0 / 25.0) / kJoinCurvatureRatePerMS;
  EXPECT_NEAR(plan.path.At(join - 1e-6).curvature, 0.0, 1e-12);
  EXPECT_NEAR(plan.path.At(join + 0.5 * clothoid_m).curvature, 0.5 / 25.0, 1e-9);
  EXPECT_NEAR(plan.path.At(join + clothoid_m + 0.05).curvature, 1.0 / 25.0, 1e-12);
}

TEST(DrivePlanTest, KinematicBackendDrivesThePlanExactly) {
  const DriveConfig c = PlanConfig("kinematic");
  const Drive drive = SimulateDrive(c, 1);
  const DrivePlan plan = BuildDrivePlan(c.segments);
  ASSERT_EQ(drive.states.size(),
            static_cast<std::size_t>(std::floor(plan.duration_s / c.sample_period_s + 1e-9)) + 1);
  EXPECT_NEAR(drive.states.back().t, plan.duration_s, c.sample_period_s);
  const double stand_begin = plan.spans[4].begin_s + 5.0 / 1.5;
  const Eigen::Vector3d p_stop = drive.states.back().p_WVo_W;
  for (std::size_t i = 0; i < drive.states.size(); ++i) {
    const VehicleState& s = drive.states[i];
    ASSERT_NEAR(s.v_V.x(), FivePartSpeed(s.t), 1e-9) << s.t;
    ASSERT_EQ(s.v_V.y(), 0.0);
    if (i > 0) {
      // Speed changes within their segment's acceleration (3 m/s^2 at most).
      const double accel = (s.v_V.x() - drive.states[i - 1].v_V.x()) / c.sample_period_s;
      ASSERT_LE(std::abs(accel), 3.0 + 1e-6) << s.t;
    }
    if (s.t > stand_begin) {
      ASSERT_EQ(s.v_V.x(), 0.0) << s.t;
      ASSERT_LT((s.p_WVo_W - p_stop).norm(), 1e-12) << s.t;
    }
    // The position and heading are the plan path's.
    const PathPoint p = plan.path.At(plan.ArcAt(s.t));
    ASSERT_NEAR(s.p_WVo_W.x(), p.x, 1e-4) << s.t;
    ASSERT_NEAR(s.p_WVo_W.y(), p.y, 1e-4) << s.t;
    ASSERT_EQ(s.p_WVo_W.z(), 0.0);
    const double heading = std::atan2(s.R_WV(1, 0), s.R_WV(0, 0));
    ASSERT_NEAR(std::remainder(heading - p.heading, 2.0 * kPi), 0.0, 1e-6) << s.t;
    // The yaw rate is the speed times the path's curvature: between the curvatures at the ends of
    // the path step it is on (they differ in a clothoid and where the figure-eight switches).
    const std::vector<PathPoint>& points = plan.path.points();
    const auto next =
        std::upper_bound(points.begin(), points.end(), plan.ArcAt(s.t),
                         [](double value, const PathPoint& q) { return value < q.s; });
    ASSERT_TRUE(next != points.begin() && next != points.end());
    const double k0 = std::prev(next)->curvature, k1 = next->curvature;
    ASSERT_GE(s.w_V.z(), s.v_V.x() * std::min(k0, k1) - 1e-12) << s.t;
    ASSERT_LE(s.w_V.z(), s.v_V.x() * std::max(k0, k1) + 1e-12) << s.t;
  }
}

// The largest lateral offset of a drive from `path`, over the samples for which `count` is true.
template <typename Count>
double MaxOffset(const Drive& drive, const ManoeuvrePath& path, double start_arc_m, Count count) {
  std::size_t hint = 0;
  while (path.points()[hint].s < start_arc_m) ++hint;
  double max_offset = 0.0;
  for (const VehicleState& s : drive.states) {
    const PathProjection proj = path.Project(s.p_WVo_W.x(), s.p_WVo_W.y(), hint);
    hint = proj.index;
    if (count(s.t)) max_offset = std::max(max_offset, std::abs(proj.lateral_error_m));
  }
  return max_offset;
}

TEST(DrivePlanTest, MujocoBackendDrivesThePlan) {
  const DriveConfig c = PlanConfig("mujoco");
  const Drive drive = SimulateDrive(c, 1);
  const DrivePlan plan = BuildDrivePlan(c.segments);
  ASSERT_EQ(drive.states.size(),
            static_cast<std::size_t>(std::floor(plan.duration_s / c.sample_period_s + 1e-9)) + 1);
  const double stand_begin = plan.spans[4].begin_s + 5.0 / 1.5;
  double max_speed_error = 0.0, distance_m = 0.0;
  for (std::size_t i = 0; i < drive.states.size(); ++i) {
    const VehicleState& s = drive.states[i];
    max_speed_error = std::max(max_speed_error, std::abs(s.v_V.x() - FivePartSpeed(s.t)));
    if (i > 0) distance_m += (s.p_WVo_W - drive.states[i - 1].p_WVo_W).norm();
    // Stands still once the stop has braked (1 s to settle on the brakes).
    if (s.t > stand_begin + 1.0) {
      ASSERT_LT(std::abs(s.v_V.x()), 0.05) << s.t;
    }
  }
  const double max_offset =
      MaxOffset(drive, plan.path, plan.lead_in_m, [](double) { return true; });
  // Within 3 s of a join of the plan.
  const double join_offset = MaxOffset(drive, plan.path, plan.lead_in_m, [&](double t) {
    for (const SegmentSpan& span : plan.spans) {
      if (span.index > 0 && std::abs(t - span.begin_s) < 3.0) return true;
    }
    return false;
  });
  // The single figure-eight at the same speed and radius: the offset after its own switch from one
  // circle to the other.
  DriveConfig single;
  single.manoeuvre.speed_mps = 10.0;
  single.manoeuvre.radius_m = 25.0;
  single.duration_s = 4.0 * kPi * 25.0 / 10.0;
  const Drive eight = SimulateDrive(single, 1);
  const double eight_offset =
      MaxOffset(eight, MakeManoeuvre(single.manoeuvre, single.duration_s, kDriveLeadInS, 1).path,
                kDriveLeadInS * 10.0, [](double) { return true; });
  std::printf(
      "speed error %.3f m/s, offset %.3f m (%.3f m near joins; single figure-eight %.3f m), "
      "distance %.2f of %.2f m\n",
      max_speed_error, max_offset, join_offset, eight_offset, distance_m,
      plan.ArcAt(plan.duration_s) - plan.ArcAt(0.0));
  EXPECT_LT(max_speed_error, 0.25);
  EXPECT_LT(max_offset, eight_offset + 0.05);
  EXPECT_LT(join_offset, 0.75);
  EXPECT_NEAR(distance_m, plan.ArcAt(plan.duration_s) - plan.ArcAt(0.0), 0.01 * distance_m);
}

TEST(DrivePlanTest, OneSegmentIsTheSingleManoeuvre) {
  DriveSegment eight = Segment(ManoeuvreKind::kFigureEight);
  eight.speed_mps = 10.0;
  eight.radius_m = 20.0;
  eight.direction = -1;
  eight.count = 1;
  DriveConfig plan_config;
  plan_config.segments = {eight};
  plan_config.duration_s = DrivePlanDuration(plan_config.segments);
  DriveConfig single;
  single.manoeuvre.name = "figure-eight";
  single.manoeuvre.speed_mps = 10.0;
  single.manoeuvre.radius_m = 20.0;
  single.manoeuvre.direction = -1;
  single.duration_s = 4.0 * kPi * 20.0 / 10.0;
  EXPECT_DOUBLE_EQ(plan_config.duration_s, single.duration_s);
  const Drive a = SimulateDrive(plan_config, 7), b = SimulateDrive(single, 7);
  ASSERT_EQ(a.states.size(), b.states.size());
  for (std::size_t i = 0; i < a.states.size(); ++i) {
    ASSERT_EQ(a.states[i].t, b.states[i].t);
    ASSERT_EQ(a.states[i].p_WVo_W, b.states[i].p_WVo_W) << i;
    ASSERT_EQ(a.states[i].R_WV, b.states[i].R_WV) << i;
    ASSERT_EQ(a.states[i].v_V, b.states[i].v_V) << i;
    ASSERT_EQ(a.states[i].w_V, b.states[i].w_V) << i;
  }
}

// The error is a DriveSegmentError for `segment` and `key`, and its message says so.
void ExpectSegmentError(const std::vector<DriveSegment>& segments, std::size_t segment,
                        const std::string& key, const std::string& words = "") {
  try {
    BuildDrivePlan(segments);
    ADD_FAILURE() << "no error for segments[" << segment << "]." << key;
  } catch (const DriveSegmentError& e) {
    EXPECT_EQ(e.segment, segment) << e.what();
    EXPECT_EQ(e.key, key) << e.what();
    const std::string message = e.what();
    EXPECT_NE(message.find("segments[" + std::to_string(segment) + "]." + key), std::string::npos)
        << message;
    EXPECT_NE(message.find(words), std::string::npos) << message;
  }
}

TEST(DrivePlanTest, BadSegmentsNameTheSegmentAndTheKey) {
  std::vector<DriveSegment> plan = FivePartPlan();
  plan[2].radius_m = std::nan("");
  ExpectSegmentError(plan, 2, "radius_m", "missing");
  plan = FivePartPlan();
  plan[2].radius_m = 2.0;
  ExpectSegmentError(plan, 2, "radius_m", "[5, 1000]");
  plan = FivePartPlan();
  plan[0].speed_mps = 45.0;
  ExpectSegmentError(plan, 0, "speed_mps", "max_speed_mps = 40");
  plan = FivePartPlan();
  plan[1].speed_mps = 20.0;
  plan[2].speed_mps = 20.0;  // 16 m/s^2 on 25 m
  ExpectSegmentError(plan, 2, "speed_mps", "lateral acceleration");
  plan = FivePartPlan();
  plan[2].duration_s = 30.0;
  ExpectSegmentError(plan, 2, "duration_s", "not both");
  plan = FivePartPlan();
  plan[2].count = 0;
  ExpectSegmentError(plan, 2, "count", "missing");
  plan = FivePartPlan();
  plan[3].speed_mps = 11.0;
  ExpectSegmentError(plan, 3, "speed_mps", "below the entry speed 10");
  plan = FivePartPlan();
  plan[1].accel_mps2 = std::nan("");
  ExpectSegmentError(plan, 1, "accel_mps2", "missing");
  plan = FivePartPlan();
  plan[1].accel_mps2 = 9.0;
  ExpectSegmentError(plan, 1, "accel_mps2", "max_longitudinal_accel_mps2");
  plan = FivePartPlan();
  plan[0].radius_m = 30.0;
  ExpectSegmentError(plan, 0, "radius_m", "not a parameter");
  plan = FivePartPlan();
  plan[4].manoeuvre = ManoeuvreKind::kRandom;
  ExpectSegmentError(plan, 4, "manoeuvre", "cannot be a plan segment");
  // A straight too short for its entry ramp.
  plan = FivePartPlan();
  plan[1].speed_mps = 20.0;
  plan[1].accel_mps2 = 6.0;
  plan[2].manoeuvre = ManoeuvreKind::kStraight;
  plan[2].radius_m = std::nan("");
  plan[2].count = 0;
  plan[2].speed_mps = 2.0;
  plan[2].accel_mps2 = 1.0;
  plan[2].duration_s = 5.0;  // 18 s needed
  ExpectSegmentError(plan, 2, "duration_s", "too short for the speed change");
  try {
    BuildDrivePlan({});
    ADD_FAILURE() << "no error for an empty plan";
  } catch (const DriveSegmentError& e) {
    EXPECT_EQ(e.key, "");
    EXPECT_STREQ(e.what(), "segments: a plan needs a segment");
  }
}

// Every shape chained: circle, slalom, lane-change, multi-line, circle the other way. Position and
// heading continuous everywhere, curvature continuous across every join (the shapes' own steps, a
// lane change's or a multi-line's, lie away from the joins), and both backends drive it.
TEST(DrivePlanTest, EveryShapeJoinsSmoothly) {
  DriveSegment circle = Segment(ManoeuvreKind::kCircle);
  circle.speed_mps = 8.0;
  circle.radius_m = 20.0;
  circle.duration_s = 10.0;  // ends part-way round
  DriveSegment slalom = Segment(ManoeuvreKind::kSlalom);
  slalom.speed_mps = 8.0;
  slalom.amplitude_m = 1.5;
  slalom.wavelength_m = 30.0;
  slalom.count = 3;
  DriveSegment lane_change = Segment(ManoeuvreKind::kLaneChange);
  lane_change.speed_mps = 10.0;  // entered at 8 m/s: ramps up
  lane_change.amplitude_m = 3.0;
  lane_change.wavelength_m = 40.0;
  lane_change.direction = -1;
  lane_change.count = 1;
  DriveSegment multi_line = Segment(ManoeuvreKind::kMultiLine);
  multi_line.speed_mps = 10.0;
  multi_line.radius_m = 20.0;
  multi_line.line_length_m = 50.0;
  multi_line.count = 1;
  DriveSegment right = circle;
  right.direction = -1;
  right.speed_mps = 10.0;
  const std::vector<DriveSegment> segments = {circle, slalom, lane_change, multi_line, right};
  const DrivePlan plan = BuildDrivePlan(segments);
  const std::vector<PathPoint>& points = plan.path.points();
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double ds = points[i].s - points[i - 1].s;
    ASSERT_GT(ds, 0.0) << i;
    ASSERT_LE(ds, 0.11) << i;  // 0.1 m, along x in the slalom and lane change
    ASSERT_NEAR(std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y), ds, 1e-4)
        << i;
    ASSERT_LT(std::abs(points[i].heading - points[i - 1].heading), 0.02) << i;
  }
  for (std::size_t k = 1; k < plan.spans.size(); ++k) {
    const double join = plan.spans[k].begin_arc_m;
    double max_step = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) {
      if (std::abs(points[i].s - join) < 12.0)
        max_step = std::max(max_step, std::abs(points[i].curvature - points[i - 1].curvature));
    }
    EXPECT_LT(max_step, 2e-3) << "join " << k << " at " << join << " m";
  }
  // The slalom at one speed: its arc length is its speed times its duration.
  EXPECT_NEAR(plan.spans[1].end_arc_m - plan.spans[1].begin_arc_m,
              8.0 * (plan.spans[1].end_s - plan.spans[1].begin_s), 1e-9);
  DriveConfig c;
  c.backend = "kinematic";
  c.segments = segments;
  const Drive kinematic = SimulateDrive(c, 1);
  EXPECT_NEAR(kinematic.states.back().t, plan.duration_s, c.sample_period_s);
  c.backend = "mujoco";
  const Drive mujoco = SimulateDrive(c, 1);
  const double offset = MaxOffset(mujoco, plan.path, plan.lead_in_m, [](double) { return true; });
  // Measured 1.06 m: after the multi-line's own step onto its U-turn, and in the last circle
  // (5 m/s^2), not at the joins.
  EXPECT_LT(offset, 1.2);
}

// A cruise entered at another speed ramps to its own at its accel_mps2 (1.5 m/s^2 by default),
// within its length.
TEST(DrivePlanTest, CruiseEnteredAtAnotherSpeedRampsAtItsStart) {
  DriveSegment straight = Segment(ManoeuvreKind::kStraight);
  straight.speed_mps = 10.0;
  straight.duration_s = 10.0;
  DriveSegment circle = Segment(ManoeuvreKind::kCircle);
  circle.speed_mps = 6.0;
  circle.radius_m = 25.0;
  circle.count = 1;
  const DrivePlan plan = BuildDrivePlan({straight, circle});
  const double ramp_s = 4.0 / 1.5, ramp_m = 8.0 * ramp_s;
  EXPECT_NEAR(plan.spans[1].end_s - plan.spans[1].begin_s,
              ramp_s + (2.0 * kPi * 25.0 - ramp_m) / 6.0, 1e-9);
  EXPECT_NEAR(plan.SpeedAt(10.0 + 0.5 * ramp_s), 8.0, 1e-12);
  EXPECT_NEAR(plan.AccelerationAt(10.0 + 0.5 * ramp_s), -1.5, 1e-12);
  EXPECT_NEAR(plan.ArcAt(plan.duration_s) - plan.ArcAt(10.0), 2.0 * kPi * 25.0, 1e-9);
  circle.count = 0;
  circle.duration_s = 2.0;  // shorter than the ramp
  ExpectSegmentError({straight, circle}, 1, "duration_s", "too short for the speed change");
}

// A u-turn turns by half a lap, its join clothoids included, between lines (straight, accelerate,
// brake) and slaloms on either side: the passes it joins are parallel. Without the clothoids'
// share in its length a half lap on R 18.6 m at 8.5 m/s turned 124 deg between two slaloms.
TEST(DrivePlanTest, UTurnsTurnHalfALapBetweenTheirNeighbours) {
  DriveSegment line = Segment(ManoeuvreKind::kStraight);
  line.speed_mps = 8.5;
  line.duration_s = 5.0;
  DriveSegment weave = Segment(ManoeuvreKind::kSlalom);
  weave.speed_mps = 8.5;
  weave.amplitude_m = 0.15;
  weave.wavelength_m = 11.0;
  weave.count = 3;
  DriveSegment left = Segment(ManoeuvreKind::kUTurn);
  left.speed_mps = 8.5;
  left.radius_m = 18.6;
  DriveSegment right = left;
  right.direction = -1;
  DriveSegment faster = Segment(ManoeuvreKind::kAccelerate);
  faster.speed_mps = 13.0;
  faster.accel_mps2 = 2.0;
  DriveSegment slower = Segment(ManoeuvreKind::kBrake);
  slower.speed_mps = 8.5;
  slower.accel_mps2 = 2.0;
  const auto heading = [](const DrivePlan& plan, double arc) { return plan.path.At(arc).heading; };
  const auto turn = [&](const DrivePlan& plan, std::size_t i) {
    const SegmentSpan& next = plan.spans[i + 1];
    // a line's clothoid is carved from its start, a slalom's own path begins straight
    const double after = heading(
        plan, HasLateralOffset(next.manoeuvre) ? next.begin_arc_m + 1e-6 : next.end_arc_m - 1e-6);
    const double d = after - heading(plan, plan.spans[i - 1].end_arc_m - 1e-6);
    return std::atan2(std::sin(d), std::cos(d));
  };
  const std::vector<std::vector<DriveSegment>> plans = {
      {line, left, line},
      {weave, right, weave},
      {weave, left, faster, slower, right, weave, right, line}};
  for (const std::vector<DriveSegment>& segments : plans) {
    const DrivePlan plan = BuildDrivePlan(segments);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      if (segments[i].manoeuvre != ManoeuvreKind::kUTurn) continue;
      SCOPED_TRACE(DescribeSegment(segments[i]) + " after " + DescribeSegment(segments[i - 1]) +
                   ", before " + DescribeSegment(segments[i + 1]));
      EXPECT_NEAR(std::abs(turn(plan, i)), kPi, 2e-3);
      // towards its side: half-way along its span it has turned 0.3-0.7 of the half lap that way
      // (an exit clothoid carved from the next line turns after the span)
      const double mid = 0.5 * (plan.spans[i].begin_arc_m + plan.spans[i].end_arc_m);
      const double d = heading(plan, mid) - heading(plan, plan.spans[i - 1].end_arc_m - 1e-6);
      const double half_way = std::atan2(std::sin(d), std::cos(d)) * segments[i].direction;
      EXPECT_GT(half_way, 0.3 * kPi);
      EXPECT_LT(half_way, 0.7 * kPi);
    }
  }
  // A u-turn entered at its speed written two ways (9.2 after a brake, 9.1999999999999993 as a
  // turn rounds it): one speed, no ramp, a finite path (the ramp of 1e-15 s made every position
  // after it NaN, which the design's area check then passed).
  DriveSegment to_9_2 = slower;
  to_9_2.speed_mps = 9.2000000000000011;
  DriveSegment at_9_2 = left;
  at_9_2.speed_mps = 9.1999999999999993;
  at_9_2.radius_m = 21.2;
  DriveSegment long_line = line;
  long_line.duration_s = 30.0;  // a ramp of 1e-15 s after 34 s is below the time's resolution
  const DrivePlan rounded = BuildDrivePlan({long_line, faster, to_9_2, at_9_2, line});
  for (const PlanSample& p : SamplePlan(rounded, 0.5)) {
    ASSERT_TRUE(std::isfinite(p.x_m) && std::isfinite(p.y_m)) << p.t;
  }
  EXPECT_EQ(DescribeSegment(left), "u-turn 8.5 m/s R 18.6 m left");
  ExpectSegmentError({left, line}, 0, "manoeuvre", "it is the first segment");
  ExpectSegmentError({line, left}, 1, "manoeuvre", "it is the last segment");
  DriveSegment circle = Segment(ManoeuvreKind::kCircle);
  circle.speed_mps = 8.5;
  circle.radius_m = 20.0;
  circle.count = 1;
  ExpectSegmentError({circle, left, line}, 1, "manoeuvre", "the one before is a circle");
  DriveSegment tight = left;
  tight.radius_m = 9.1;  // 7.9 m/s^2, within the 8 m/s^2 limit, but 37 m clothoids on a 29 m arc
  ExpectSegmentError({weave, tight, weave}, 1, "radius_m", "too small for a u-turn at 8.5 m/s");
}

// A plan that starts with a slalom leads in on a line and weaves its whole count within its span:
// its local path once began at the lead-in's start, so the drive lost the first 2 s of weave and
// every later shape was driven 2 s early against its span.
TEST(DrivePlanTest, AFirstSlalomLeadsInOnALine) {
  DriveSegment weave = Segment(ManoeuvreKind::kSlalom);
  weave.speed_mps = 10.0;
  weave.amplitude_m = 0.5;
  weave.wavelength_m = 20.0;
  weave.count = 3;
  DriveSegment line = Segment(ManoeuvreKind::kStraight);
  line.speed_mps = 10.0;
  line.duration_s = 5.0;
  const DrivePlan plan = BuildDrivePlan({weave, line});
  const SegmentSpan& span = plan.spans[0];
  EXPECT_NEAR(span.begin_arc_m, 20.0, 1e-12);
  double largest_in_lead = 0.0, largest_in_span = 0.0, largest_after = 0.0;
  for (const PathPoint& p : plan.path.points()) {
    const double k = std::abs(p.curvature);
    if (p.s < span.begin_arc_m) largest_in_lead = std::max(largest_in_lead, k);
    if (p.s > span.begin_arc_m && p.s < span.end_arc_m)
      largest_in_span = std::max(largest_in_span, k);
    if (p.s > span.end_arc_m) largest_after = std::max(largest_after, k);
  }
  EXPECT_EQ(largest_in_lead, 0.0);
  EXPECT_GT(largest_in_span, 0.5 * 0.5 * std::pow(2.0 * kPi / 20.0, 2));  // A k^2 = 0.049 / m
  EXPECT_LT(largest_after, 1e-9);
}

TEST(DrivePlanTest, SampledPathCarriesTheSegments) {
  const DrivePlan plan = BuildDrivePlan(FivePartPlan());
  const std::vector<PlanSample> samples = SamplePlan(plan, 0.5);
  ASSERT_GE(samples.size(), 2u);
  EXPECT_EQ(samples.front().t, 0.0);
  EXPECT_DOUBLE_EQ(samples.back().t, plan.duration_s);
  EXPECT_EQ(samples.front().segment, 0u);
  EXPECT_EQ(samples.back().segment, 4u);
  for (const PlanSample& s : samples) {
    const SegmentSpan& span = plan.spans[s.segment];
    ASSERT_GE(s.t, span.begin_s - 1e-12);
    ASSERT_LE(s.t, span.end_s + 1e-12);
    ASSERT_NEAR(s.speed_mps, FivePartSpeed(s.t), 1e-9);
    ASSERT_LE(std::abs(s.lateral_accel_mps2), 10.0 * 10.0 / 25.0 + 1e-9);
  }
  // The straight runs along +x from 16 m (the lead-in) to 96 m.
  EXPECT_NEAR(samples.front().x_m, 16.0, 1e-9);
  EXPECT_NEAR(samples[20].x_m, 16.0 + 80.0, 1e-9);  // t = 10 s
  EXPECT_NEAR(samples[20].y_m, 0.0, 1e-12);
  EXPECT_EQ(DescribeSegment(plan.segments[2]), "figure-eight 10 m/s R 25 m left-first, 1 lap");
}

}  // namespace
}  // namespace vfe::sim
