// The driver's control laws, exercised on their own: Ackermann geometry, PI anti-windup, brake
// split, steering sign.
#include "sim/driver.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vfe::sim {
namespace {

VehicleParams Car() {
  VehicleParams p;
  p.mass_kg = 1500.0;
  p.wheelbase_m = 2.7;
  p.track_m = 1.55;
  p.wheel_radius_m = 0.32;
  p.max_steer_rad = 0.6;
  p.max_steer_rate_radps = 1.0;
  p.max_drive_torque_nm = 2500.0;
  p.drive_front_fraction = 1.0;
  p.max_brake_torque_nm = 5000.0;
  p.brake_front_fraction = 0.65;
  return p;
}

Manoeuvre Straight(double speed) {
  ManoeuvreConfig c;
  c.name = "circle";  // constant speed; the path is replaced below
  c.speed_mps = speed;
  c.radius_m = 1000.0;
  Manoeuvre m = MakeManoeuvre(c, 60.0, 0.0, 1);
  m.path = PathFromCurvature(1000.0, 0.1, [](double) { return 0.0; });
  return m;
}

// Both front wheels' axes pass through the turn centre on the rear-axle line, at R = L / tan(delta)
// from Vo.
TEST(DriverTest, AckermannWheelAxesMeetOnTheRearAxle) {
  const double L = 2.7, t = 1.55;
  for (double delta : {0.05, 0.3, -0.2}) {
    const auto [left, right] = AckermannSteer(delta, L, t);
    const double R = L / std::tan(delta);
    // A wheel at (L, y) steered by a: its axis meets the rear-axle line (x = 0) at y + L / tan(a).
    EXPECT_NEAR(0.5 * t + L / std::tan(left), R, 1e-9);
    EXPECT_NEAR(-0.5 * t + L / std::tan(right), R, 1e-9);
    EXPECT_GT(std::abs(delta > 0 ? left : right),
              std::abs(delta > 0 ? right : left));  // inner wheel steers more
  }
  const auto straight = AckermannSteer(0.0, L, t);
  EXPECT_EQ(straight[0], 0.0);
  EXPECT_EQ(straight[1], 0.0);
}

// While the drive torque is saturated the speed integral does not grow: once the speed is reached
// the command returns to (near) zero at once instead of overshooting.
TEST(DriverTest, SpeedIntegralDoesNotWindUpWhileSaturated) {
  const Manoeuvre m = Straight(20.0);
  Driver driver(Car(), m);
  DriverInput in;
  in.speed_mps = 5.0;  // far below target: kp * 15 m/s alone saturates the drive
  for (int i = 0; i < 4000; ++i) {
    in.t = 0.005 * i;
    const DriverCommand cmd = driver.Update(in, 0.005);
    ASSERT_NEAR(cmd.wheel_torque_nm[kFrontLeft] + cmd.wheel_torque_nm[kFrontRight], 2500.0, 1e-9);
    ASSERT_EQ(cmd.wheel_torque_nm[kRearLeft], 0.0);  // front-wheel drive
  }
  in.speed_mps = 20.0;
  const DriverCommand cmd = driver.Update(in, 0.005);
  EXPECT_LT(std::abs(cmd.wheel_torque_nm[kFrontLeft]), 0.02 * 2500.0);
}

TEST(DriverTest, BrakesAllWheelsWithFrontShare) {
  const Manoeuvre m = Straight(10.0);
  Driver driver(Car(), m);
  DriverInput in;
  in.speed_mps = 14.0;
  in.wheel_spin_radps = {40.0, 40.0, 40.0, 40.0};
  const DriverCommand cmd = driver.Update(in, 0.005);
  ASSERT_LT(cmd.wheel_torque_nm[kFrontLeft], 0.0);
  EXPECT_NEAR(cmd.wheel_torque_nm[kFrontLeft] / cmd.wheel_torque_nm[kRearLeft], 0.65 / 0.35, 1e-9);
  // kp 1/s * 4 m/s * m r = 1920 Nm of braking in total.
  double total = 0.0;
  for (double t : cmd.wheel_torque_nm) total += t;
  EXPECT_NEAR(total, -1500.0 * 0.32 * 4.0, 1e-6);
  // A stopped wheel gets no brake torque that could spin it backwards.
  in.wheel_spin_radps = {0.0, 0.0, 0.0, 0.0};
  for (double t : driver.Update(in, 0.005).wheel_torque_nm) EXPECT_EQ(t, 0.0);
}

TEST(DriverTest, SteersBackTowardsThePathWithinRateLimit) {
  const Manoeuvre m = Straight(10.0);
  Driver driver(Car(), m);
  DriverInput in;
  in.speed_mps = 10.0;
  in.x = 20.0;
  in.y = 1.0;  // 1 m left of the path, heading along it
  const DriverCommand first = driver.Update(in, 0.005);
  EXPECT_LT(first.bicycle_steer_rad, 0.0);                    // steer right
  EXPECT_NEAR(first.bicycle_steer_rad, -1.0 * 0.005, 1e-12);  // rate limit 1 rad/s
  EXPECT_NEAR(driver.lateral_error_m(), 1.0, 1e-9);
  DriverCommand cmd;
  for (int i = 0; i < 400; ++i) cmd = driver.Update(in, 0.005);
  // Settled command: kappa = -e / Lp^2 - integral, Lp = 8 m at 10 m/s; the integral adds to it over
  // 2 s.
  EXPECT_LT(cmd.bicycle_steer_rad, std::atan(-2.7 * 1.0 / 64.0));
  EXPECT_GT(cmd.bicycle_steer_rad, -0.6);
}

}  // namespace
}  // namespace vfe::sim
