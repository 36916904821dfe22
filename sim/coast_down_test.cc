// Coast-down tests of the resistances that act on a car rolling free: the aerodynamic drag
// (sim/aero_drag.h) and the tyres' rolling resistance (sim/tyre_forces.cc,
// PacejkaTyreParams::rolling_resistance). Each coasts the same car twice, with the resistance and
// without it, and compares the difference in deceleration with the force over the mass it
// accelerates (m + the wheels' spin inertia over r^2), less the wheel bearings' viscous drag at the
// lower mean speed.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/aero_drag.h"
#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_vehicle.h"
#include "sim/tyre_forces.h"

namespace vfe::sim {
namespace {

constexpr double kGravity = 9.81;

struct Coast {
  double v_end_mps = 0.0, v_mean_mps = 0.0, v2_mean_m2ps2 = 0.0;
};

// Coasts `coast_s` from `v0_mps` with the wheels free, straight ahead, with the tyres and drag of
// `vehicle` (the scene's but for those).
Coast CoastFrom(const MujocoScene& scene, const VehicleModelInfo& vehicle, double v0_mps,
                double coast_s) {
  const mjModel* m = scene.model.get();
  MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();
  PlaceVehicle(scene, d, 0.0, 0.0, 0.0, 0.0, 0.0);
  SettleVehicle(scene, d, 2.0, 0.0, 0.0);
  LaunchVehicle(scene, d, v0_mps, 0.0);
  const WheelTorques free_wheels;
  const long steps = std::lround(coast_s / m->opt.timestep);
  Coast c;
  for (long i = 0; i < steps; ++i) {
    mj_step1(m, d);
    ApplyTyreForces(m, d, vehicle, scene.road, m->opt.timestep);
    ApplyAeroDrag(d, vehicle);
    ApplyWheelTorques(m, d, vehicle, free_wheels);
    mj_step2(m, d);
    mj_forward(m, d);
    c.v_end_mps = ReadVehicleState(m, d, vehicle).v_V.x();
    c.v_mean_mps += c.v_end_mps / steps;
    c.v2_mean_m2ps2 += c.v_end_mps * c.v_end_mps / steps;
  }
  return c;
}

// The deceleration a resistance of `force_n` adds over `coast_s`, measured (coasts `with` and
// `without` it) over expected, and the car's mass.
struct Deceleration {
  double measured_over_expected = 0.0, measured_mps2 = 0.0, expected_mps2 = 0.0, mass_kg = 0.0;
};
Deceleration CompareCoasts(const MujocoScene& scene, const Coast& with, const Coast& without,
                           double force_n, double coast_s) {
  const mjModel* m = scene.model.get();
  const VehicleModelInfo& v = scene.vehicle;
  Deceleration out;
  out.mass_kg = m->body_subtreemass[v.chassis_body];
  const double r =
      v.tyre.unloaded_radius_m - out.mass_kg * kGravity / 4.0 / v.tyre.vertical_stiffness_npm;
  double spin_inertia = 0.0, bearing_damping = 0.0;
  for (int w = 0; w < kNumWheels; ++w) {
    spin_inertia += m->body_inertia[3 * v.wheel_body[w] + 1];
    bearing_damping += m->dof_damping[v.spin_qvel[w]];
  }
  const double bearing_n = bearing_damping / (r * r) * (without.v_mean_mps - with.v_mean_mps);
  out.expected_mps2 = (force_n - bearing_n) / (out.mass_kg + spin_inertia / (r * r));
  out.measured_mps2 = (without.v_end_mps - with.v_end_mps) / coast_s;
  out.measured_over_expected = out.measured_mps2 / out.expected_mps2;
  return out;
}

TEST(AeroDragTest, CoastingAt30MpsLosesTheDragForce) {
  for (const char* name : {"car", "suv"}) {
    SCOPED_TRACE(name);
    const auto scene = GetMujocoScene(name, "flat", 0.005);
    const VehicleModelInfo& v = scene->vehicle;
    ASSERT_GT(v.params.drag_area_m2, 0.0);
    VehicleModelInfo no_drag = v;
    no_drag.params.drag_area_m2 = 0.0;
    const double coast_s = 2.0;
    const Coast with = CoastFrom(*scene, v, 30.0, coast_s),
                without = CoastFrom(*scene, no_drag, 30.0, coast_s);
    const double aero_n = 0.5 * kAirDensityKgpm3 * v.params.drag_area_m2 * with.v2_mean_m2ps2;
    const Deceleration d = CompareCoasts(*scene, with, without, aero_n, coast_s);
    EXPECT_NEAR(d.measured_over_expected, 1.0, 0.02)
        << "measured " << d.measured_mps2 << " m/s^2, expected " << d.expected_mps2;
    // the drag per unit mass, c_d = rho C_d A / 2m, within the estimator's prior 2.6e-4 +- 1.3e-4
    const double c_d = 0.5 * kAirDensityKgpm3 * v.params.drag_area_m2 / d.mass_kg;
    EXPECT_NEAR(c_d, 2.6e-4, 1.3e-4);
    RecordProperty(std::string(name) + "_drag_deceleration_ratio",
                   std::to_string(d.measured_over_expected));
  }
}

// At 10 m/s without drag, the rolling resistance adds g (f_r0 + f_r1 v) of deceleration, and f_r is
// a passenger-car tyre's (0.010-0.015, Gillespie ch. 4; the estimator's prior for a_0,
// VehicleDynamicsOptions, holds g times that range).
TEST(RollingResistanceTest, CoastingAt10MpsLosesTheRollingResistance) {
  for (const char* name : {"car", "suv"}) {
    SCOPED_TRACE(name);
    const auto scene = GetMujocoScene(name, "flat", 0.005);
    VehicleModelInfo rolling = scene->vehicle;
    ASSERT_GT(rolling.tyre.rolling_resistance, 0.0);
    rolling.params.drag_area_m2 = 0.0;
    VehicleModelInfo none = rolling;
    none.tyre.rolling_resistance = 0.0;
    none.tyre.rolling_resistance_per_mps = 0.0;
    const double coast_s = 2.0;
    const Coast with = CoastFrom(*scene, rolling, 10.0, coast_s),
                without = CoastFrom(*scene, none, 10.0, coast_s);
    const double f_r =
        rolling.tyre.rolling_resistance + rolling.tyre.rolling_resistance_per_mps * with.v_mean_mps;
    const double mass = scene->model->body_subtreemass[rolling.chassis_body];
    const Deceleration d = CompareCoasts(*scene, with, without, f_r * mass * kGravity, coast_s);
    EXPECT_NEAR(d.measured_over_expected, 1.0, 0.05)
        << "measured " << d.measured_mps2 << " m/s^2, expected " << d.expected_mps2;
    EXPECT_GE(f_r, 0.010);
    EXPECT_LE(f_r, 0.015);
    RecordProperty(std::string(name) + "_rolling_deceleration_ratio",
                   std::to_string(d.measured_over_expected));
  }
}

}  // namespace
}  // namespace vfe::sim
