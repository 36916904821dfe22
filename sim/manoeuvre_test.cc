// Manoeuvre paths and speed profiles: geometry checked against the closed-form shapes of
// sim/manoeuvre.h.
#include "sim/manoeuvre.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/drive_simulator.h"

namespace vfe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Index of the first path point at or beyond x (for paths along +x), as a search hint.
std::size_t IndexAtX(const ManoeuvrePath& path, double x) {
  std::size_t i = 0;
  while (i + 1 < path.points().size() && path.points()[i].x < x) ++i;
  return i > 0 ? i - 1 : 0;
}

ManoeuvreConfig Named(const std::string& name) {
  ManoeuvreConfig c;
  c.name = name;
  return c;
}

TEST(ManoeuvreTest, CircleLiesOnItsRadiusBothWays) {
  for (int direction : {1, -1}) {
    ManoeuvreConfig c = Named("circle");
    c.direction = direction;
    const Manoeuvre m = MakeManoeuvre(c, 30.0, 2.0, 1);
    for (const PathPoint& p : m.path.points()) {
      ASSERT_NEAR(std::hypot(p.x, p.y - direction * c.radius_m), c.radius_m, 1e-9);
      ASSERT_DOUBLE_EQ(p.curvature, direction / c.radius_m);
    }
    EXPECT_GT(m.path.length_m(), 1.2 * c.speed_mps * 32.0);  // long enough for the drive
  }
}

TEST(ManoeuvreTest, FigureEightReturnsThroughTheOriginAndSwitchesSide) {
  ManoeuvreConfig c = Named("figure-eight");
  const Manoeuvre m = MakeManoeuvre(c, 60.0, 2.0, 1);
  const double lap = 2.0 * kPi * c.radius_m;
  const PathPoint half = m.path.At(0.5 * lap);
  EXPECT_NEAR(half.y, 2.0 * c.radius_m, 1e-3);  // top of the left lobe
  const PathPoint crossing = m.path.At(lap);
  EXPECT_NEAR(crossing.x, 0.0, 1e-3);
  EXPECT_NEAR(crossing.y, 0.0, 1e-3);
  EXPECT_NEAR(std::remainder(crossing.heading, 2.0 * kPi), 0.0, 1e-9);
  const PathPoint other = m.path.At(1.5 * lap);
  EXPECT_NEAR(other.y, -2.0 * c.radius_m, 1e-3);  // bottom of the right lobe
  EXPECT_LT(other.curvature, 0.0);
}

TEST(ManoeuvreTest, MultiLineMakesOppositePasses) {
  ManoeuvreConfig c = Named("multi-line");
  c.direction = -1;
  const Manoeuvre m = MakeManoeuvre(c, 100.0, 2.0, 1);
  const PathPoint back = m.path.At(c.line_length_m + kPi * c.radius_m + 0.5 * c.line_length_m);
  EXPECT_NEAR(back.x, 0.5 * c.line_length_m, 1e-3);
  EXPECT_NEAR(back.y, -2.0 * c.radius_m, 1e-3);
  EXPECT_NEAR(std::cos(back.heading), -1.0, 1e-9);  // driving the other way
}

TEST(ManoeuvreTest, SlalomAndLaneChangeOffsets) {
  ManoeuvreConfig c = Named("slalom");
  const Manoeuvre slalom = MakeManoeuvre(c, 30.0, 2.0, 1);
  EXPECT_NEAR(slalom.path.points().front().heading, 0.0, 1e-12);  // faded in: starts straight
  double max_y = 0.0;
  for (const PathPoint& p : slalom.path.points()) max_y = std::max(max_y, p.y);
  EXPECT_NEAR(max_y, c.amplitude_m, 1e-3);
  // Curvature of y = A sin(k x) at its crest: A k^2 / (1 + 0)^1.5.
  const double k = 2.0 * kPi / c.wavelength_m;
  const double x_crest = 2.25 * c.wavelength_m;
  const PathProjection crest =
      slalom.path.Project(x_crest, c.amplitude_m, IndexAtX(slalom.path, x_crest));
  EXPECT_NEAR(crest.lateral_error_m, 0.0, 1e-4);
  EXPECT_NEAR(crest.curvature, -c.amplitude_m * k * k, 1e-3 * c.amplitude_m * k * k + 1e-6);

  c = Named("lane-change");
  c.direction = -1;
  const Manoeuvre lane = MakeManoeuvre(c, 30.0, 2.0, 1);
  const double shift = 0.5 * c.wavelength_m;
  const double x_hold = 20.0 + shift + 7.5, x_back = 20.0 + 2.0 * shift + 15.0 + 10.0;
  EXPECT_NEAR(
      lane.path.Project(x_hold, -c.amplitude_m, IndexAtX(lane.path, x_hold)).lateral_error_m, 0.0,
      1e-6);
  EXPECT_NEAR(lane.path.Project(x_back, 0.0, IndexAtX(lane.path, x_back)).lateral_error_m, 0.0,
              1e-6);
}

// The stored heading is the direction of the stored positions, and the stored curvature (averaged
// over the window, which may straddle a curvature step) is the rate of change of the heading along
// s.
TEST(ManoeuvreTest, StoredCurvatureMatchesGeometry) {
  for (const char* name : {"random", "lane-change", "slalom", "figure-eight"}) {
    const Manoeuvre m = MakeManoeuvre(Named(name), 30.0, 2.0, 5);
    const auto& pts = m.path.points();
    for (std::size_t i = 10; i + 10 < pts.size(); i += 37) {
      const PathPoint& a = pts[i - 10];
      const PathPoint& b = pts[i + 10];
      const double chord_heading =
          std::atan2(pts[i + 1].y - pts[i - 1].y, pts[i + 1].x - pts[i - 1].x);
      EXPECT_NEAR(std::remainder(chord_heading - pts[i].heading, 2.0 * kPi), 0.0, 2e-3)
          << name << " " << i;
      const double kappa = std::remainder(b.heading - a.heading, 2.0 * kPi) / (b.s - a.s);
      // Trapezoidal integral of the curvature over the window; a curvature step inside the window
      // may be off by one step's share.
      double integral = 0.0, max_jump = 0.0;
      for (std::size_t j = i - 10; j < i + 10; ++j) {
        integral += 0.5 * (pts[j].curvature + pts[j + 1].curvature) * (pts[j + 1].s - pts[j].s);
        max_jump = std::max(max_jump, std::abs(pts[j + 1].curvature - pts[j].curvature));
      }
      const double tolerance = 2e-4 + max_jump * 0.1 / (b.s - a.s);
      EXPECT_NEAR(kappa, integral / (b.s - a.s), tolerance) << name << " " << i;
    }
  }
}

TEST(ManoeuvreTest, RandomIsSmoothBoundedAndSeeded) {
  const ManoeuvreConfig c = Named("random");
  const Manoeuvre a = MakeManoeuvre(c, 60.0, 2.0, 11), b = MakeManoeuvre(c, 60.0, 2.0, 11);
  const Manoeuvre other = MakeManoeuvre(c, 60.0, 2.0, 12);
  ASSERT_EQ(a.path.points().size(), b.path.points().size());
  double max_kappa = 0.0, diff = 0.0;
  for (std::size_t i = 0; i < a.path.points().size(); ++i) {
    EXPECT_EQ(a.path.points()[i].x, b.path.points()[i].x);
    max_kappa = std::max(max_kappa, std::abs(a.path.points()[i].curvature));
  }
  for (std::size_t i = 0; i < std::min(a.path.points().size(), other.path.points().size()); ++i) {
    diff = std::max(diff, std::abs(a.path.points()[i].y - other.path.points()[i].y));
  }
  EXPECT_GT(diff, 1.0);
  const double v_max = a.speed.max_speed_mps();
  EXPECT_LE(v_max, 1.25 * c.speed_mps + 1e-12);
  EXPECT_LE(max_kappa * v_max * v_max, 3.0 + 1e-9);  // lateral acceleration bound at top speed
  EXPECT_LE(max_kappa, 1.0 / c.radius_m + 1e-12);
  for (double t = 0.0; t < 60.0; t += 0.5) {
    EXPECT_GE(a.speed.SpeedAt(t), 0.75 * c.speed_mps - 1e-9);
    EXPECT_LT(std::abs(a.speed.AccelerationAt(t)), 1.0);  // smooth: periods >= 15 s
  }
}

TEST(ManoeuvreTest, StraightSpeedCycle) {
  const ManoeuvreConfig c = Named("straight");
  const Manoeuvre m = MakeManoeuvre(c, 40.0, 2.0, 1);
  EXPECT_DOUBLE_EQ(m.speed.SpeedAt(3.0), c.speed_mps);
  EXPECT_NEAR(m.speed.AccelerationAt(7.0), -c.accel_mps2, 1e-9);  // braking after 6 s of cruise
  const double ramp = 0.6 * c.speed_mps / c.accel_mps2;
  EXPECT_NEAR(m.speed.SpeedAt(6.0 + ramp + 1.5), 0.4 * c.speed_mps, 1e-9);
  EXPECT_NEAR(m.speed.AccelerationAt(6.0 + ramp + 3.0 + 1.0), c.accel_mps2, 1e-9);
  for (const PathPoint& p : m.path.points()) ASSERT_EQ(p.y, 0.0);
}

TEST(ManoeuvrePathTest, ProjectionSignAndLaps) {
  const Manoeuvre m = MakeManoeuvre(Named("circle"), 60.0, 2.0, 1);  // left circle about (0, 25)
  const PathProjection inside =
      m.path.Project(0.0, 1.0, 0);  // 1 m towards the centre: left of the path
  EXPECT_NEAR(inside.lateral_error_m, 1.0, 1e-3);
  // The local search follows laps: from a hint on the second lap the projection stays on the second
  // lap.
  const double lap = 2.0 * kPi * 25.0;
  const PathProjection second = m.path.Project(0.0, -0.5, static_cast<std::size_t>(lap / 0.1) - 5);
  EXPECT_NEAR(second.s, lap, 0.2);
  EXPECT_NEAR(second.lateral_error_m, -0.5, 1e-3);
}

TEST(ManoeuvreTest, InvalidFieldsAreNamed) {
  ManoeuvreConfig c = Named("lane-change");
  c.amplitude_m = -2.0;
  try {
    ValidateManoeuvreConfig(c);
    FAIL();
  } catch (const DriveConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("manoeuvre.amplitude_m = -2"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vfe::sim
