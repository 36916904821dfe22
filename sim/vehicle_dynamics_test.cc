// Validation of the MuJoCo vehicles against vehicle-dynamics facts (issue 4): steady-state circle
// yaw rate, roll gradient, ride frequency and damping, and the NHC violation at Vo versus lateral
// acceleration. The design values come from the calculation in models/README.md, not from these
// simulations.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/drive_simulator.h"
#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_vehicle.h"

namespace vfe::sim {
namespace {

constexpr double kGravity = 9.81;
constexpr double kRadToDeg = 57.29577951308232;

DriveConfig CircleConfig(const std::string& vehicle, double speed, double radius, int direction,
                         double duration) {
  DriveConfig c;
  c.vehicle = vehicle;
  c.terrain = "flat";
  c.duration_s = duration;
  c.manoeuvre.name = "circle";
  c.manoeuvre.speed_mps = speed;
  c.manoeuvre.radius_m = radius;
  c.manoeuvre.direction = direction;
  return c;
}

struct SteadyState {
  double speed = 0.0, yaw_rate = 0.0, roll = 0.0, lateral_accel = 0.0, nhc_rms = 0.0;
};

// Means over the samples with t >= from_s (after the tracker's integral has settled).
SteadyState Average(const Drive& drive, double from_s) {
  SteadyState a;
  int n = 0;
  for (const VehicleState& s : drive.states) {
    if (s.t < from_s) continue;
    a.speed += s.v_V.norm();
    a.yaw_rate += s.w_V.z();
    a.roll += std::atan2(s.R_WV(2, 1), s.R_WV(2, 2));
    a.lateral_accel += s.v_V.norm() * s.w_V.z();
    a.nhc_rms += s.v_V.y() * s.v_V.y() + s.v_V.z() * s.v_V.z();
    ++n;
  }
  a.speed /= n;
  a.yaw_rate /= n;
  a.roll /= n;
  a.lateral_accel /= n;
  a.nhc_rms = std::sqrt(a.nhc_rms / n);
  return a;
}

class CircleYawRateTest : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

// Steady state on a circle of radius R: the yaw rate is v / R (within 2 %, issue 4), v the speed of
// Vo, whose path the driver holds on the circle. Both directions: the sign follows the turn.
TEST_P(CircleYawRateTest, YawRateIsSpeedOverRadius) {
  const auto [vehicle, direction] = GetParam();
  const double v = 10.0, radius = 30.0;
  const Drive drive = SimulateDrive(CircleConfig(vehicle, v, radius, direction, 25.0), 1);
  const SteadyState a = Average(drive, 15.0);
  EXPECT_NEAR(a.speed, v, 0.02 * v);
  EXPECT_NEAR(a.yaw_rate / (direction * a.speed / radius), 1.0, 0.02);
}

INSTANTIATE_TEST_SUITE_P(VehiclesAndDirections, CircleYawRateTest,
                         ::testing::Combine(::testing::Values("car", "suv"),
                                            ::testing::Values(1, -1)));

// Roll gradient (deg/g) from two steady-state circles: the slope of body roll against lateral
// acceleration. The body rolls towards the outside of the turn: left turns (a_y > 0) give positive
// roll (left side up). Design (models/README.md): car 5 deg/g (stated range 3-7), SUV 7 deg/g
// (stated range 5-9).
struct RollCase {
  const char* vehicle;
  double min_deg_per_g, max_deg_per_g;
};
class RollGradientTest : public ::testing::TestWithParam<RollCase> {};

TEST_P(RollGradientTest, RollGradientInStatedRange) {
  const RollCase& rc = GetParam();
  const double radius = 30.0;
  const SteadyState slow =
      Average(SimulateDrive(CircleConfig(rc.vehicle, 5.0, radius, 1, 15.0), 1), 8.0);
  const SteadyState fast =
      Average(SimulateDrive(CircleConfig(rc.vehicle, 12.0, radius, 1, 15.0), 1), 8.0);
  const double gradient_deg_per_g =
      kRadToDeg * (fast.roll - slow.roll) / ((fast.lateral_accel - slow.lateral_accel) / kGravity);
  EXPECT_GT(gradient_deg_per_g, rc.min_deg_per_g);
  EXPECT_LT(gradient_deg_per_g, rc.max_deg_per_g);
  EXPECT_GT(fast.roll, 0.0);
  RecordProperty("roll_gradient_deg_per_g", std::to_string(gradient_deg_per_g));
}

INSTANTIATE_TEST_SUITE_P(Vehicles, RollGradientTest,
                         ::testing::Values(RollCase{"car", 3.0, 7.0}, RollCase{"suv", 5.0, 9.0}),
                         [](const auto& info) { return std::string(info.param.vehicle); });

// Ride frequency and damping from a bump: the car rolls straight at 10 m/s with free wheels (no
// drive, no brakes: nothing slows it), its body is given an upward velocity (the wheels stay on the
// road, as after a short bump), and the free heave oscillation of the sprung mass's centre of mass
// is measured: damped period from its zero crossings, damping ratio from the logarithmic decrement
// of successive extremes. Rolling, because the raised roll centres and the anti-dive/anti-squat
// geometry move the contact patches sideways and fore-aft with the suspension travel: at rest the
// tyres' tread springs (and locked brakes) resist that and stiffen heave (a real effect of a parked
// car), while rolling they relax within a relaxation length. Design (models/README.md): car 1.2 Hz,
// zeta 0.3; SUV 1.1 Hz, zeta 0.28. Issue 4: frequency within 20 %.
struct RideCase {
  const char* vehicle;
  double design_hz, design_zeta;
};
class RideFrequencyTest : public ::testing::TestWithParam<RideCase> {};

TEST_P(RideFrequencyTest, HeaveFrequencyAndDampingMatchDesign) {
  const RideCase& rc = GetParam();
  const auto scene = GetMujocoScene(rc.vehicle, "flat", 0.005);
  const mjModel* m = scene->model.get();
  MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();
  PlaceVehicle(*scene, d, 0.0, 0.0, 0.0, 0.0, 0.0);
  SettleVehicle(*scene, d, 3.0, 0.0, 0.0);
  LaunchVehicle(*scene, d, 10.0, 0.0);
  const WheelTorques rolling;  // free wheels
  for (int i = 0; i < 400; ++i)
    StepVehicle(*scene, d, rolling);  // 2 s: the launch transient decays
  mj_forward(m, d);
  const int body = scene->vehicle.chassis_body;
  const double z_rest = d->xipos[3 * body + 2];
  const double bump_velocity = 0.3;  // m/s
  d->qvel[scene->vehicle.free_qvel + 2] += bump_velocity;
  for (const char* joint : {"fl_susp", "fr_susp", "rl_susp", "rr_susp"}) {
    // The suspension extends at the same vertical rate (the slide's axis is tilted by the
    // suspension geometry: its vertical component is axis_z), so the wheels keep still on the road.
    const int j = mj_name2id(m, mjOBJ_JOINT, joint);
    d->qvel[m->jnt_dofadr[j]] -= bump_velocity / m->jnt_axis[3 * j + 2];
  }
  std::vector<double> t, z;
  for (int i = 0; i < static_cast<int>(4.0 / m->opt.timestep); ++i) {
    StepVehicle(*scene, d, rolling);
    t.push_back(d->time);
    z.push_back(d->xipos[3 * body + 2] - z_rest);
  }
  ThrowOnMujocoWarning(d, "ride test");
  // Extremes of the heave (parabolic interpolation of the peak time); successive extremes are half
  // a damped period apart and their ratio is exp(-pi zeta / sqrt(1 - zeta^2)).
  std::vector<double> peak_t, peak_z;
  for (std::size_t i = 1; i + 1 < z.size(); ++i) {
    const bool is_max = z[i] > z[i - 1] && z[i] >= z[i + 1],
               is_min = z[i] < z[i - 1] && z[i] <= z[i + 1];
    if (!(is_max || is_min) || std::abs(z[i]) < 1e-4) continue;
    const double curvature = z[i - 1] - 2.0 * z[i] + z[i + 1];
    const double shift = 0.5 * (z[i - 1] - z[i + 1]) / curvature;  // in steps
    peak_t.push_back(t[i] + shift * (t[i + 1] - t[i]));
    peak_z.push_back(z[i]);
  }
  ASSERT_GE(peak_t.size(), 3u);
  ASSERT_GT(peak_z[0], 0.0);
  ASSERT_LT(peak_z[1], 0.0);
  const double damped_hz = 1.0 / (peak_t[2] - peak_t[0]);
  const double delta = std::log(std::abs(peak_z[0] / peak_z[1]));
  const double zeta = delta / std::sqrt(M_PI * M_PI + delta * delta);
  const double natural_hz = damped_hz / std::sqrt(1.0 - zeta * zeta);
  EXPECT_NEAR(natural_hz, rc.design_hz, 0.2 * rc.design_hz);
  EXPECT_NEAR(zeta, rc.design_zeta, 0.1);
  RecordProperty("ride_hz", std::to_string(natural_hz));
  RecordProperty("ride_zeta", std::to_string(zeta));
}

INSTANTIATE_TEST_SUITE_P(Vehicles, RideFrequencyTest,
                         ::testing::Values(RideCase{"car", 1.2, 0.3}, RideCase{"suv", 1.1, 0.28}),
                         [](const auto& info) { return std::string(info.param.vehicle); });

// The NHC violation at Vo is near zero at low lateral acceleration and grows with it (tyre slip at
// the rear axle).
TEST(NhcViolationTest, SmallAtLowLateralAccelerationAndGrowing) {
  const double radius = 40.0;
  const SteadyState gentle =
      Average(SimulateDrive(CircleConfig("car", 4.0, radius, 1, 12.0), 1), 6.0);
  const SteadyState medium =
      Average(SimulateDrive(CircleConfig("car", 9.0, radius, 1, 12.0), 1), 6.0);
  const SteadyState hard =
      Average(SimulateDrive(CircleConfig("car", 14.0, radius, 1, 12.0), 1), 6.0);
  ASSERT_LT(gentle.lateral_accel, 0.5);
  ASSERT_GT(hard.lateral_accel, 4.5);
  // Near zero: below the typical INS velocity noise (0.02 m/s, CONVENTIONS.md) at 0.04 g.
  EXPECT_LT(gentle.nhc_rms, 0.02);
  EXPECT_GT(medium.nhc_rms, 2.0 * gentle.nhc_rms);
  EXPECT_GT(hard.nhc_rms, 1.5 * medium.nhc_rms);
  RecordProperty("nhc_rms_mps", std::to_string(gentle.nhc_rms) + " " +
                                    std::to_string(medium.nhc_rms) + " " +
                                    std::to_string(hard.nhc_rms));
}

}  // namespace
}  // namespace vfe::sim
