// [[drive.segments]] in experiment files: read into the sweep point's drive, its duration the
// plan's, written back to the resolved config, and bad plans named by file, line, segment and key.
#include "experiments/sweep/drive_segments_toml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "experiments/sweep/experiment_config.h"
#include "experiments/testing/source_tree.h"
#include "sim/drive_plan.h"

namespace vfe::experiments {
namespace {

constexpr double kPi = 3.14159265358979323846;

const char* const kPlan = R"(
[drive]
backend = "kinematic"

[[drive.segments]]
manoeuvre = "straight"
speed_mps = 10
duration_s = 5

[[drive.segments]]
manoeuvre = "figure-eight"
speed_mps = 10
radius_m = 20
direction = "right"
count = 2

[[drive.segments]]
manoeuvre = "stop"
duration_s = 3
)";

// The message of the ConfigError `text` raises, or "" without one.
std::string ErrorOf(const std::string& text) {
  try {
    ParseExperiment(text, "plan.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DriveSegmentsTomlTest, SegmentsBecomeThePointsDriveAndDuration) {
  const Experiment e = ParseExperiment(kPlan, "plan.toml");
  ASSERT_EQ(e.points.size(), 1u);
  const sim::DriveConfig& d = e.points[0].config.drive;
  ASSERT_EQ(d.segments.size(), 3u);
  EXPECT_EQ(d.segments[1].manoeuvre, sim::ManoeuvreKind::kFigureEight);
  EXPECT_EQ(d.segments[1].direction, -1);
  EXPECT_EQ(d.segments[1].count, 2);
  EXPECT_TRUE(std::isnan(d.segments[1].duration_s));
  const double expected = 5.0 + 2.0 * 4.0 * kPi * 20.0 / 10.0 + 10.0 / 1.5 + 3.0;
  EXPECT_NEAR(d.duration_s, expected, 1e-9);
  const nlohmann::json& resolved = e.points[0].resolved["drive"]["segments"];
  ASSERT_EQ(resolved.size(), 3u);
  EXPECT_EQ(resolved[1]["manoeuvre"], "figure-eight");
  EXPECT_EQ(resolved[1]["direction"], "right");
  EXPECT_EQ(resolved[1]["count"], 2);
  EXPECT_FALSE(resolved[1].contains("duration_s"));
  EXPECT_EQ(resolved[2], nlohmann::json({{"manoeuvre", "stop"}, {"duration_s", 3.0}}));
  // Without segments the resolved drive has none (results of single-manoeuvre files unchanged).
  EXPECT_FALSE(ParseExperiment("", "x.toml").points[0].resolved["drive"].contains("segments"));
}

TEST(DriveSegmentsTomlTest, BadPlansNameFileLineSegmentAndKey) {
  const std::string plan = kPlan;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string text = plan;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  // Line numbers: kPlan starts with a newline, so line 1 is empty.
  EXPECT_EQ(ErrorOf(replace("\"figure-eight\"", "\"donut\"")),
            "plan.toml:11:13: drive.segments[1].manoeuvre: unknown manoeuvre \"donut\"; expected "
            "one of straight, circle, figure-eight, slalom, lane-change, multi-line, stop, "
            "accelerate, brake, u-turn");
  EXPECT_EQ(ErrorOf(replace("radius_m = 20\n", "")),
            "plan.toml:10:1: drive.segments[1].radius_m: missing (figure-eight)");
  EXPECT_EQ(ErrorOf(replace("radius_m = 20", "radius_m = 2")),
            "plan.toml:13:12: drive.segments[1].radius_m = 2: must be in [5, 1000] m "
            "(figure-eight)");
  EXPECT_NE(ErrorOf(replace("speed_mps = 10\nduration_s = 5", "speed_mps = 41\nduration_s = 5"))
                .find("plan.toml:7:13: drive.segments[0].speed_mps = 41: must be in [1, 40] m/s "
                      "(the vehicle's limit max_speed_mps = 40)"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(replace("count = 2", "count = 2.5")),
            "plan.toml:15:9: drive.segments[1].count: must be an integer in [1, 10000]");
  EXPECT_EQ(ErrorOf(replace("direction = \"right\"", "direction = \"up\"")),
            "plan.toml:14:13: drive.segments[1].direction: must be \"left\" (+1) or \"right\" "
            "(-1)");
  EXPECT_EQ(ErrorOf(replace("duration_s = 3", "duration_s = 3\nradius_m = 9")),
            "plan.toml:20:12: drive.segments[2].radius_m = 9: not a parameter of this manoeuvre "
            "(stop)");
  EXPECT_EQ(ErrorOf(replace("duration_s = 3", "duration_s = 3\nspeed = 9")),
            "plan.toml:20:9: drive.segments[2].speed: unknown key; a segment has manoeuvre, "
            "speed_mps, radius_m, direction, amplitude_m, wavelength_m, line_length_m, "
            "accel_mps2, count, duration_s");
  EXPECT_EQ(ErrorOf(replace("backend = \"kinematic\"", "backend = \"kinematic\"\nduration_s = 9")),
            "plan.toml:4:14: drive.duration_s: not used with [[drive.segments]] (the plan lasts "
            "the sum of its segments' durations)");
  EXPECT_EQ(ErrorOf(plan + "[drive.manoeuvre]\nname = \"circle\"\n"),
            "plan.toml:20:1: drive.manoeuvre: not used with [[drive.segments]] (the segments are "
            "the manoeuvres)");
  EXPECT_EQ(ErrorOf("[drive]\nsegments = [1, 2]\n"),
            "plan.toml:2:12: drive.segments: must be [[drive.segments]] tables (an array of "
            "tables)");
  try {
    ParseExperiment(kPlan, "plan.toml", {"drive.duration_s=30"});
    ADD_FAILURE() << "no error for --set drive.duration_s";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set drive.duration_s=30: drive.duration_s: not used"),
              std::string::npos)
        << e.what();
  }
}

TEST(DriveSegmentsTomlTest, PlanFilesAndTheShippedExample) {
  const std::string path = ::testing::TempDir() + "/drive_segments_plan.toml";
  {
    std::ofstream out(path);
    out << "[[drive.segments]]\nmanoeuvre = \"circle\"\nspeed_mps = 8\nradius_m = 30\n"
           "duration_s = 20\n";
  }
  const std::vector<sim::DriveSegment> segments = LoadDriveSegments(path);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].manoeuvre, sim::ManoeuvreKind::kCircle);
  EXPECT_DOUBLE_EQ(sim::DrivePlanDuration(segments), 20.0);
  std::remove(path.c_str());
  try {
    LoadDriveSegments(testing::SourceDir() + "/experiments/configs/default.toml");
    ADD_FAILURE() << "no error for a file without segments";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("default.toml: drive.segments: missing"),
              std::string::npos)
        << e.what();
  }
  const std::vector<sim::DriveSegment> example =
      LoadDriveSegments(testing::SourceDir() + "/experiments/configs/plan_example.toml");
  EXPECT_EQ(example.size(), 6u);
  const Experiment e =
      LoadExperiment(testing::SourceDir() + "/experiments/configs/plan_example.toml");
  EXPECT_NEAR(e.points[0].config.drive.duration_s, sim::DrivePlanDuration(example), 1e-12);
}

}  // namespace
}  // namespace vfe::experiments
