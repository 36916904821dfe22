#include "experiments/design/plan_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "experiments/design/design_spec.h"
#include "experiments/sweep/drive_segments_toml.h"
#include "experiments/testing/source_tree.h"
#include "sim/manoeuvre_kind.h"

namespace vfe::experiments {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Peak lateral acceleration of a cruise (m/s^2): v^2 / R on turns; A (2 pi v / lambda)^2 on a
// slalom; 2 pi^2 A v^2 / lambda^2 on a lane change (a cosine step over half the wavelength).
double PeakLateralAccel(const sim::DriveSegment& s) {
  const double v = s.speed_mps;
  switch (s.manoeuvre) {
    case sim::ManoeuvreKind::kCircle:
    case sim::ManoeuvreKind::kFigureEight:
    case sim::ManoeuvreKind::kUTurn:
      return v * v / s.radius_m;
    case sim::ManoeuvreKind::kSlalom:
      return s.amplitude_m * std::pow(2.0 * kPi * v / s.wavelength_m, 2);
    case sim::ManoeuvreKind::kLaneChange:
      return 2.0 * kPi * kPi * s.amplitude_m * v * v / (s.wavelength_m * s.wavelength_m);
    default:
      return 0.0;
  }
}

// Every plan the search can propose, rounded for the driver as `vfe design` writes it, keeps the
// design's lateral-acceleration limit. (The slalom's amplitude floor of 0.5 m once went past it on
// short wavelengths at speed: 11 m/s^2 at 15 m/s on 20 m against a 4 m/s^2 limit.)
TEST(PlanSearch, EveryProposedCruiseKeepsTheLateralAccelerationLimit) {
  const DesignSpec spec =
      LoadDesignSpec(vfe::testing::SourceDir() + "/experiments/configs/design_default.toml");
  const double limit = spec.limits.max_lateral_accel_mps2;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (const std::vector<BlockKind>& blocks : DesignTemplates(spec)) {
    const int n = ParameterCount(blocks);
    for (int draw = 0; draw < 200; ++draw) {
      std::vector<double> u(static_cast<std::size_t>(n));
      // the corners of the unit cube first (draws 0 and 1), then uniform draws
      for (double& x : u) x = draw < 2 ? static_cast<double>(draw) : unit(rng);
      for (const sim::DriveSegment& s : RoundedForDriver(TemplateSegments(spec, blocks, u))) {
        EXPECT_LE(PeakLateralAccel(s), limit * (1.0 + 1e-9))
            << sim::ManoeuvreName(s.manoeuvre) << " at " << s.speed_mps << " m/s, radius "
            << s.radius_m << " m, amplitude " << s.amplitude_m << " m, wavelength "
            << s.wavelength_m << " m";
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

// Every weave course the search can propose, rounded for the driver, is a plan (its u-turns fit
// their speed) whose turns balance and whose five passes are parallel: the first, third and fifth
// one way, the second and fourth the other, each pass and u-turn at one speed.
TEST(PlanSearch, AWeaveCourseFoldsItsPassesBesideEachOther) {
  const DesignSpec spec =
      LoadDesignSpec(vfe::testing::SourceDir() + "/experiments/configs/design_default.toml");
  const std::vector<BlockKind> course = {BlockKind::kWeaveCourse};
  ASSERT_EQ(ParameterCount(course), 6);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int draw = 0; draw < 100; ++draw) {
    std::vector<double> u(6);
    for (double& x : u) x = draw < 2 ? static_cast<double>(draw) : unit(rng);
    const std::vector<sim::DriveSegment> segments =
        RoundedForDriver(TemplateSegments(spec, course, u));
    int turn_sum = 0, u_turns = 0;
    for (const sim::DriveSegment& s : segments) {
      if (s.manoeuvre != sim::ManoeuvreKind::kUTurn) continue;
      turn_sum += s.direction;
      ++u_turns;
      EXPECT_EQ(s.speed_mps, segments.front().speed_mps);
    }
    EXPECT_EQ(u_turns, 4);
    EXPECT_EQ(turn_sum, 0);
    const sim::DrivePlan plan = sim::BuildDrivePlan(segments, spec.limits);
    std::vector<double> pass_heading;  // at the end of each weave pass (its base direction)
    for (const sim::SegmentSpan& span : plan.spans) {
      if (span.manoeuvre == sim::ManoeuvreKind::kSlalom)
        pass_heading.push_back(plan.path.At(span.end_arc_m - 1e-6).heading);
      // every span but the brakes (entered at the top speed) is entered at the course's speed
      if (span.manoeuvre != sim::ManoeuvreKind::kBrake)
        EXPECT_NEAR(span.entry_speed_mps, segments.front().speed_mps, 1e-9);
    }
    ASSERT_EQ(pass_heading.size(), 3u);
    for (const double h : pass_heading) {
      // the weave passes run one way (u-turns rounded to 0.1 m turn within 0.5 deg of a half lap)
      EXPECT_NEAR(std::remainder(h - pass_heading[0], 2.0 * kPi), 0.0, 0.02) << draw;
    }
  }
}

// A weave course's second and fourth passes are speed passes (accelerate to the top speed, brake
// back) when the top speed is at least 1 m/s above the course's, and cruises of 2-8 s at the
// course's speed otherwise: a squat fitted from speed passes carries a car's pitch gain under the
// drive resistance into the pitch at cruise (docs/design.md, "Cruise passes").
TEST(PlanSearch, AWeaveCoursesSecondAndFourthPassesAccelerateOrCruise) {
  const DesignSpec spec =
      LoadDesignSpec(vfe::testing::SourceDir() + "/experiments/configs/design_default.toml");
  const std::vector<BlockKind> course = {BlockKind::kWeaveCourse};
  const auto count = [](const std::vector<sim::DriveSegment>& segments, sim::ManoeuvreKind kind) {
    return std::count_if(segments.begin(), segments.end(),
                         [&](const sim::DriveSegment& s) { return s.manoeuvre == kind; });
  };
  // top speed u[3] = 0: the course's own; the cruise's length u[4] = 0.5: 5 s
  const std::vector<sim::DriveSegment> cruising =
      TemplateSegments(spec, course, {1.0, 0.18, 1.0, 0.0, 0.0, 0.5});
  EXPECT_EQ(count(cruising, sim::ManoeuvreKind::kAccelerate), 0);
  EXPECT_EQ(count(cruising, sim::ManoeuvreKind::kBrake), 0);
  ASSERT_EQ(count(cruising, sim::ManoeuvreKind::kStraight), 2);
  for (const sim::DriveSegment& s : cruising) {
    if (s.manoeuvre != sim::ManoeuvreKind::kStraight) continue;
    EXPECT_EQ(s.speed_mps, cruising.front().speed_mps);
    EXPECT_EQ(s.duration_s, 5.0);
  }
  // top speed u[3] = 1: the limit
  const std::vector<sim::DriveSegment> passing =
      TemplateSegments(spec, course, {1.0, 0.18, 1.0, 0.0, 1.0, 0.5});
  EXPECT_EQ(count(passing, sim::ManoeuvreKind::kStraight), 0);
  ASSERT_EQ(count(passing, sim::ManoeuvreKind::kAccelerate), 2);
  ASSERT_EQ(count(passing, sim::ManoeuvreKind::kBrake), 2);
  for (const sim::DriveSegment& s : passing) {
    if (s.manoeuvre == sim::ManoeuvreKind::kAccelerate)
      EXPECT_EQ(s.speed_mps, spec.limits.max_speed_mps);
    if (s.manoeuvre == sim::ManoeuvreKind::kBrake)
      EXPECT_EQ(s.speed_mps, passing.front().speed_mps);
  }
}

// The plan `vfe design` finds on the vehicle-dynamics area, shipped as
// proving_ground_weave_plan.toml (README "Designing the drive"), is still what README says of it:
// inside the 250 m x 120 m area, every turn within the lateral limit, every target predicted met
// with the design's margin, in 50 s; yaw binds. (The lot's plan, lot_weave_plan.toml, no longer
// meets the pitch target since the tyres' rolling resistance: its speed passes fit K_z, whose
// product with this car's pitch gain under the resistance, 1.7, puts pitch 0.031 deg off.)
TEST(PlanSearch, TheProvingGroundWeavePlanFitsTheAreaAndReachesTheDefaultTargets) {
  const std::string configs = vfe::testing::SourceDir() + "/experiments/configs/";
  const DesignSpec spec = LoadDesignSpec(configs + "design_proving_ground.toml");
  const std::vector<sim::DriveSegment> segments =
      LoadDriveSegments(configs + "proving_ground_weave_plan.toml");
  for (const sim::DriveSegment& s : segments)
    EXPECT_LE(PeakLateralAccel(s), spec.limits.max_lateral_accel_mps2);
  const Candidate c = EvaluatePlan(spec, segments);
  ASSERT_TRUE(c.valid) << c.error;
  EXPECT_LT(c.area_excess_m, 0.5);  // the design's tolerance (its path is sampled every 0.5 s)
  EXPECT_LE(c.worst_ratio, 1.0);
  EXPECT_GT(c.worst_ratio, 0.9) << "yaw binds";
  EXPECT_LT(c.duration_s, 51.0);
  EXPECT_TRUE(c.Feasible(spec));
}

}  // namespace
}  // namespace vfe::experiments
