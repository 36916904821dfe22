// The tyres' rolling resistance (sim/tyre_forces.cc, PacejkaTyreParams::rolling_resistance):
// coasting from 10 m/s with the wheels free and no aerodynamic drag, the car decelerates by
// g (f_r0 + f_r1 v) more than with the rolling resistance left out, over the mass it accelerates
// (m + the wheels' spin inertia over r^2), less the wheel bearings' viscous drag at the lower mean
// speed; and f_r is a passenger-car tyre's (0.010-0.015, Gillespie ch. 4; the estimator's prior
// for a_0, VehicleDynamicsOptions, holds g times that range).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_vehicle.h"
#include "sim/tyre_forces.h"

namespace vfe::sim {
namespace {

constexpr double kGravity = 9.81;

struct Coast {
  double v_end_mps = 0.0, v_mean_mps = 0.0;
};

// Coasts `coast_s` from `v0_mps` with the wheels free, straight ahead, no aerodynamic drag.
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
    ApplyWheelTorques(m, d, vehicle, free_wheels);
    mj_step2(m, d);
    mj_forward(m, d);
    c.v_end_mps = ReadVehicleState(m, d, vehicle).v_V.x();
    c.v_mean_mps += c.v_end_mps / steps;
  }
  return c;
}

TEST(RollingResistanceTest, CoastingAt10MpsLosesTheRollingResistance) {
  for (const char* name : {"car", "suv"}) {
    SCOPED_TRACE(name);
    const auto scene = GetMujocoScene(name, "flat", 0.005);
    const VehicleModelInfo& v = scene->vehicle;
    ASSERT_GT(v.tyre.rolling_resistance, 0.0);
    VehicleModelInfo none = v;
    none.tyre.rolling_resistance = 0.0;
    none.tyre.rolling_resistance_per_mps = 0.0;
    const double coast_s = 2.0;
    const Coast with = CoastFrom(*scene, v, 10.0, coast_s),
                without = CoastFrom(*scene, none, 10.0, coast_s);
    const mjModel* m = scene->model.get();
    const double mass = m->body_subtreemass[v.chassis_body];
    const double r =
        v.tyre.unloaded_radius_m - mass * kGravity / 4.0 / v.tyre.vertical_stiffness_npm;
    double spin_inertia = 0.0, bearing_damping = 0.0;
    for (int w = 0; w < kNumWheels; ++w) {
      spin_inertia += m->body_inertia[3 * v.wheel_body[w] + 1];
      bearing_damping += m->dof_damping[v.spin_qvel[w]];
    }
    const double f_r =
        v.tyre.rolling_resistance + v.tyre.rolling_resistance_per_mps * with.v_mean_mps;
    const double rolling_n = f_r * mass * kGravity;
    const double bearing_n = bearing_damping / (r * r) * (without.v_mean_mps - with.v_mean_mps);
    const double expected_mps2 = (rolling_n - bearing_n) / (mass + spin_inertia / (r * r));
    const double measured_mps2 = (without.v_end_mps - with.v_end_mps) / coast_s;
    EXPECT_NEAR(measured_mps2 / expected_mps2, 1.0, 0.05)
        << "measured " << measured_mps2 << " m/s^2, expected " << expected_mps2;
    EXPECT_GE(f_r, 0.010);
    EXPECT_LE(f_r, 0.015);
    RecordProperty(std::string(name) + "_rolling_deceleration_ratio",
                   std::to_string(measured_mps2 / expected_mps2));
  }
}

}  // namespace
}  // namespace vfe::sim
