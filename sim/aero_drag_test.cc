// The aerodynamic drag (sim/aero_drag.h): coasting from 30 m/s, the car decelerates by rho C_d A
// v^2 / 2 more than with the drag left out, over the mass it accelerates (m + the wheels' spin
// inertia over r^2), less the wheel bearings' viscous drag at the lower mean speed.
#include "sim/aero_drag.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_vehicle.h"
#include "sim/tyre_forces.h"

namespace vfe::sim {
namespace {

constexpr double kGravity = 9.81;

struct Coast {
  double v_end_mps = 0.0, v_mean_mps = 0.0, v2_mean_m2ps2 = 0.0;
};

// Coasts `coast_s` from `v0_mps` with the wheels free, straight ahead, the drag of `vehicle`
// (the scene's but for its drag area).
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
    const mjModel* m = scene->model.get();
    const double mass = m->body_subtreemass[v.chassis_body];
    const double r =
        v.tyre.unloaded_radius_m - mass * kGravity / 4.0 / v.tyre.vertical_stiffness_npm;
    double spin_inertia = 0.0, bearing_damping = 0.0;
    for (int w = 0; w < kNumWheels; ++w) {
      spin_inertia += m->body_inertia[3 * v.wheel_body[w] + 1];
      bearing_damping += m->dof_damping[v.spin_qvel[w]];
    }
    const double aero_n = 0.5 * kAirDensityKgpm3 * v.params.drag_area_m2 * with.v2_mean_m2ps2;
    const double bearing_n = bearing_damping / (r * r) * (without.v_mean_mps - with.v_mean_mps);
    const double expected_mps2 = (aero_n - bearing_n) / (mass + spin_inertia / (r * r));
    const double measured_mps2 = (without.v_end_mps - with.v_end_mps) / coast_s;
    EXPECT_NEAR(measured_mps2 / expected_mps2, 1.0, 0.02)
        << "measured " << measured_mps2 << " m/s^2, expected " << expected_mps2;
    // the drag per unit mass, c_d = rho C_d A / 2m, within the estimator's prior 2.6e-4 +- 1.3e-4
    const double c_d = 0.5 * kAirDensityKgpm3 * v.params.drag_area_m2 / mass;
    EXPECT_NEAR(c_d, 2.6e-4, 1.3e-4);
    RecordProperty(std::string(name) + "_drag_deceleration_ratio",
                   std::to_string(measured_mps2 / expected_mps2));
  }
}

}  // namespace
}  // namespace vfe::sim
