// SimulateDrive with the MuJoCo backend: every manoeuvre on every terrain runs without engine
// warnings and follows its path; the output is sampled as configured; identical seeds give
// identical drives; bad configs are rejected with the field's name.
#include "sim/drive_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace vfe::sim {
namespace {

const char* const kManoeuvres[] = {"straight",    "circle",     "figure-eight", "slalom",
                                   "lane-change", "multi-line", "random"};
const char* const kTerrains[] = {"flat", "banked", "grade", "bumpy"};

DriveConfig ShortDrive(const std::string& manoeuvre, const std::string& terrain,
                       double duration_s = 8.0) {
  DriveConfig c;
  c.terrain = terrain;
  c.duration_s = duration_s;
  c.manoeuvre.name = manoeuvre;
  return c;
}

class EveryManoeuvreTest : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

// Short drives (8 s) keep the suite fast; SimulateDrive throws on any MuJoCo warning.
TEST_P(EveryManoeuvreTest, RunsWithoutWarningsAndDrivesForward) {
  const auto [manoeuvre, terrain] = GetParam();
  const DriveConfig config = ShortDrive(manoeuvre, terrain);
  Drive drive;
  ASSERT_NO_THROW(drive = SimulateDrive(config, 7));
  ASSERT_EQ(drive.states.size(), 801u);  // 8 s at 100 Hz, both ends included
  EXPECT_DOUBLE_EQ(drive.sample_period_s, 0.01);
  EXPECT_NE(drive.description.find(manoeuvre), std::string::npos);
  double min_speed = 1e9, max_abs_nhc = 0.0;
  for (std::size_t i = 0; i < drive.states.size(); ++i) {
    const VehicleState& s = drive.states[i];
    EXPECT_NEAR(s.t, 0.01 * i, 1e-9);
    EXPECT_LT((s.R_WV.transpose() * s.R_WV - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    min_speed = std::min(min_speed, s.v_V.x());
    max_abs_nhc = std::max(max_abs_nhc, std::hypot(s.v_V.y(), s.v_V.z()));
  }
  // The car keeps moving forward (straight brakes to 40 % of 10 m/s) and stays a car: the NHC
  // violation stays a small fraction of the speed (bumpy: vertical motion over 25 mm RMS
  // undulation).
  EXPECT_GT(min_speed, 3.0);
  EXPECT_LT(max_abs_nhc, 1.0);
}

INSTANTIATE_TEST_SUITE_P(ManoeuvresAndTerrains, EveryManoeuvreTest,
                         ::testing::Combine(::testing::ValuesIn(kManoeuvres),
                                            ::testing::ValuesIn(kTerrains)),
                         [](const auto& info) {
                           std::string name =
                               std::string(std::get<0>(info.param)) + "_" + std::get<1>(info.param);
                           for (char& ch : name) {
                             if (ch == '-') ch = '_';
                           }
                           return name;
                         });

TEST(DriveSimulatorTest, SuvRunsTheHardestCases) {
  for (const char* manoeuvre : {"lane-change", "random"}) {
    DriveConfig c = ShortDrive(manoeuvre, "bumpy");
    c.vehicle = "suv";
    EXPECT_NO_THROW(SimulateDrive(c, 3)) << manoeuvre;
  }
}

// The driver tracks the path: a right-hand circle stays on radius 25 m about (0, -25).
TEST(DriveSimulatorTest, RightCircleFollowsItsPath) {
  DriveConfig c = ShortDrive("circle", "flat", 15.0);
  c.manoeuvre.direction = -1;
  const Drive drive = SimulateDrive(c, 1);
  for (const VehicleState& s : drive.states) {
    if (s.t < 5.0) continue;
    EXPECT_NEAR(std::hypot(s.p_WVo_W.x(), s.p_WVo_W.y() + 25.0), 25.0, 0.25) << "t = " << s.t;
    EXPECT_LT(s.w_V.z(), 0.0);
  }
}

// Straight: speed follows the cycle of braking to 40 % and accelerating back at accel_mps2.
TEST(DriveSimulatorTest, StraightBrakesAndAccelerates) {
  DriveConfig c = ShortDrive("straight", "flat", 20.0);
  const Drive drive = SimulateDrive(c, 1);
  double min_speed = 1e9, max_speed = 0.0, max_lateral = 0.0;
  for (const VehicleState& s : drive.states) {
    min_speed = std::min(min_speed, s.v_V.x());
    max_speed = std::max(max_speed, s.v_V.x());
    max_lateral = std::max(max_lateral, std::abs(s.p_WVo_W.y()));
  }
  EXPECT_NEAR(min_speed, 4.0, 0.5);
  EXPECT_NEAR(max_speed, 10.0, 0.5);
  EXPECT_LT(max_lateral, 0.05);
}

TEST(DriveSimulatorTest, IdenticalSeedsGiveIdenticalDrives) {
  for (const char* terrain : {"flat", "bumpy"}) {
    const DriveConfig c = ShortDrive("random", terrain, 5.0);
    const Drive a = SimulateDrive(c, 42), b = SimulateDrive(c, 42), other = SimulateDrive(c, 43);
    ASSERT_EQ(a.states.size(), b.states.size());
    double max_diff = 0.0, max_other_diff = 0.0;
    for (std::size_t i = 0; i < a.states.size(); ++i) {
      max_diff =
          std::max({max_diff, (a.states[i].p_WVo_W - b.states[i].p_WVo_W).cwiseAbs().maxCoeff(),
                    (a.states[i].v_V - b.states[i].v_V).cwiseAbs().maxCoeff(),
                    (a.states[i].w_V - b.states[i].w_V).cwiseAbs().maxCoeff()});
      max_other_diff =
          std::max(max_other_diff, (a.states[i].w_V - other.states[i].w_V).cwiseAbs().maxCoeff());
    }
    EXPECT_EQ(max_diff, 0.0) << terrain;  // bit-identical
    EXPECT_GT(max_other_diff, 1e-3) << terrain;
  }
}

// DriveDependsOnSeed (what vfe predict solves several drives for) says what the simulator does:
// two seeds give different drives exactly where it says so.
TEST(DriveSimulatorTest, DriveDependsOnSeedSaysWhetherSeedsGiveDifferentDrives) {
  std::vector<DriveConfig> configs;
  for (const char* terrain : {"flat", "banked", "grade", "bumpy", "iso-a", "iso-c"})
    configs.push_back(ShortDrive("figure-eight", terrain, 4.0));
  configs.push_back(ShortDrive("random", "flat", 4.0));
  DriveConfig kinematic = ShortDrive("random", "bumpy", 4.0);
  kinematic.backend = "kinematic";
  configs.push_back(kinematic);
  for (const DriveConfig& c : configs) {
    const Drive a = SimulateDrive(c, 42), b = SimulateDrive(c, 43);
    ASSERT_EQ(a.states.size(), b.states.size()) << c.terrain;
    double max_diff = 0.0;
    for (std::size_t i = 0; i < a.states.size(); ++i)
      max_diff = std::max({max_diff, (a.states[i].v_V - b.states[i].v_V).cwiseAbs().maxCoeff(),
                           (a.states[i].w_V - b.states[i].w_V).cwiseAbs().maxCoeff()});
    EXPECT_EQ(max_diff > 0.0, DriveDependsOnSeed(c))
        << c.backend << " " << c.manoeuvre.name << " on " << c.terrain << ": " << max_diff;
  }
}

// One shared mjModel, one mjData per call: drives run concurrently give the same results as run
// alone.
TEST(DriveSimulatorTest, ConcurrentDrivesMatchSerialOnes) {
  const DriveConfig config = ShortDrive("random", "bumpy", 3.0);
  std::vector<Drive> parallel(3);
  std::vector<std::thread> threads;
  for (int i = 0; i < 3; ++i) {
    threads.emplace_back([&parallel, &config, i] { parallel[i] = SimulateDrive(config, 100 + i); });
  }
  for (auto& t : threads) t.join();
  for (int i = 0; i < 3; ++i) {
    const Drive serial = SimulateDrive(config, 100 + i);
    ASSERT_EQ(serial.states.size(), parallel[i].states.size());
    for (std::size_t k = 0; k < serial.states.size(); ++k) {
      ASSERT_EQ(serial.states[k].p_WVo_W, parallel[i].states[k].p_WVo_W) << i << " " << k;
      ASSERT_EQ(serial.states[k].w_V, parallel[i].states[k].w_V) << i << " " << k;
    }
  }
}

TEST(DriveSimulatorTest, SamplePeriodIsAMultipleOfTheTimestep) {
  DriveConfig c = ShortDrive("circle", "flat", 2.0);
  c.sample_period_s = 0.02;
  const Drive drive = SimulateDrive(c, 1);
  EXPECT_EQ(drive.states.size(), 101u);
  EXPECT_DOUBLE_EQ(drive.sample_period_s, 0.02);
  c.sample_period_s = 0.012;
  EXPECT_THROW(SimulateDrive(c, 1), DriveConfigError);
}

TEST(DriveSimulatorTest, KinematicBackendIsDispatched) {
  DriveConfig c =
      ShortDrive("circle", "no-such-terrain", 2.0);  // the kinematic backend ignores the terrain
  c.backend = "kinematic";
  const Drive drive = SimulateDrive(c, 1);
  ASSERT_FALSE(drive.states.empty());
  for (const VehicleState& s : drive.states) EXPECT_EQ(s.v_V.y(), 0.0);
}

void ExpectConfigError(const DriveConfig& c, const std::string& field) {
  try {
    SimulateDrive(c, 1);
    FAIL() << "expected DriveConfigError for " << field;
  } catch (const DriveConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(DriveSimulatorTest, BadConfigsNameTheField) {
  DriveConfig c = ShortDrive("circle", "flat", 2.0);
  DriveConfig bad = c;
  bad.backend = "bullet";
  ExpectConfigError(bad, "backend");
  bad = c;
  bad.vehicle = "truck";
  ExpectConfigError(bad, "vehicle");
  bad = c;
  bad.terrain = "ice";
  ExpectConfigError(bad, "terrain");
  bad = c;
  bad.manoeuvre.name = "donut";
  ExpectConfigError(bad, "manoeuvre.name");
  bad = c;
  bad.manoeuvre.direction = 0;
  ExpectConfigError(bad, "manoeuvre.direction");
  bad = c;
  bad.manoeuvre.radius_m = -1.0;
  ExpectConfigError(bad, "manoeuvre.radius_m");
  bad = c;
  bad.manoeuvre.speed_mps = 30.0;  // 36 m/s^2 on 25 m
  ExpectConfigError(bad, "manoeuvre.speed_mps");
  bad = c;
  bad.timestep_s = 0.05;
  ExpectConfigError(bad, "timestep_s");
  bad = c;
  bad.duration_s = 0.0;
  ExpectConfigError(bad, "duration_s");
  bad = ShortDrive("slalom", "flat");
  bad.manoeuvre.wavelength_m = 1.0;
  ExpectConfigError(bad, "manoeuvre.wavelength_m");
  bad = ShortDrive("straight", "flat");
  bad.manoeuvre.accel_mps2 = 0.0;
  ExpectConfigError(bad, "manoeuvre.accel_mps2");
  bad = ShortDrive("multi-line", "flat");
  bad.manoeuvre.line_length_m = std::nan("");
  ExpectConfigError(bad, "manoeuvre.line_length_m");
}

}  // namespace
}  // namespace vfe::sim
