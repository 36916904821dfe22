// Accuracy of the default physics timestep (5 ms) against a 0.5 ms reference on the reference drive
// (car, flat, figure-eight 10 m/s R 25 m): RMS differences of the gyro-relevant w_V, of v_V, and of
// the NHC components (v_V.y, v_V.z), each relative to the reference's RMS. The numbers are quoted
// in models/README.md; the bounds here guard them.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "sim/drive_simulator.h"

namespace vfe::sim {
namespace {

struct RmsDifference {
  double w_percent = 0.0, v_percent = 0.0, nhc_percent = 0.0;
};

RmsDifference Compare(const Drive& test, const Drive& ref) {
  double dw = 0.0, w = 0.0, dv = 0.0, v = 0.0, dn = 0.0, n = 0.0;
  EXPECT_EQ(test.states.size(), ref.states.size());
  for (std::size_t i = 0; i < test.states.size(); ++i) {
    const VehicleState& a = test.states[i];
    const VehicleState& b = ref.states[i];
    dw += (a.w_V - b.w_V).squaredNorm();
    w += b.w_V.squaredNorm();
    dv += (a.v_V - b.v_V).squaredNorm();
    v += b.v_V.squaredNorm();
    dn += (a.v_V.tail<2>() - b.v_V.tail<2>()).squaredNorm();
    n += b.v_V.tail<2>().squaredNorm();
  }
  return {100.0 * std::sqrt(dw / w), 100.0 * std::sqrt(dv / v), 100.0 * std::sqrt(dn / n)};
}

RmsDifference DefaultAgainstReference(const std::string& terrain, double duration_s) {
  DriveConfig config;  // defaults: car, figure-eight 10 m/s R 25 m, dt 5 ms, 100 Hz
  config.terrain = terrain;
  config.duration_s = duration_s;
  const Drive coarse = SimulateDrive(config, 1);
  config.timestep_s = 0.0005;
  const Drive reference = SimulateDrive(config, 1);
  const RmsDifference d = Compare(coarse, reference);
  std::cout << terrain << ", dt 5 ms vs 0.5 ms: w_V " << d.w_percent << " %, v_V " << d.v_percent
            << " %, NHC (v_V.y, v_V.z) " << d.nhc_percent << " % RMS difference\n";
  ::testing::Test::RecordProperty(terrain + "_w_percent", std::to_string(d.w_percent));
  ::testing::Test::RecordProperty(terrain + "_v_percent", std::to_string(d.v_percent));
  ::testing::Test::RecordProperty(terrain + "_nhc_percent", std::to_string(d.nhc_percent));
  return d;
}

// Bounds about three times the values measured when they were written (models/README.md).
TEST(MujocoTimestepAccuracyTest, FlatRoad) {
  const RmsDifference d = DefaultAgainstReference("flat", 30.0);
  EXPECT_LT(d.w_percent, 2.0);
  EXPECT_LT(d.v_percent, 0.1);
  EXPECT_LT(d.nhc_percent, 3.0);
}

TEST(MujocoTimestepAccuracyTest, BumpyRoad) {
  const RmsDifference d = DefaultAgainstReference("bumpy", 10.0);
  EXPECT_LT(d.w_percent, 10.0);
  EXPECT_LT(d.v_percent, 1.0);
  EXPECT_LT(d.nhc_percent, 20.0);
}

}  // namespace
}  // namespace vfe::sim
