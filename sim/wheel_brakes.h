// Drive and brake torques on the wheels' spin joints. The brakes act as dry friction: a brake can
// stop its wheel but never spin it backwards, and a stopped wheel stays stopped while its capacity
// holds (the tyre then holds the car through its deflection spring, sim/pacejka_tyre.h: no creep at
// standstill). Computed explicitly per step (Karnopp's stick-slip friction): the torque that would
// bring the wheel's spin to zero by the end of the step, from the spin joint's own inertia (the
// diagonal of MuJoCo's mass matrix) and the tyre and drive torques on it, limited to the capacity.
// A viscous brake model (torque proportional to spin) would be unstable with MuJoCo's explicit
// actuator forces at dt = 5 ms for any fade speed that holds a car on a slope.
#pragma once

#include <mujoco/mujoco.h>

#include <array>

#include "sim/vehicle_model_info.h"

namespace vfe::sim {

struct WheelTorques {
  std::array<double, kNumWheels> drive_nm{};  // signed, about the spin axis (forward > 0)
  std::array<double, kNumWheels> brake_nm{};  // brake capacity, >= 0
};

// Sets the wheel motors' controls (d->ctrl) to drive + brake. Call after ApplyTyreForces in the
// same step (it reads the tyre torques from xfrc_applied), before mj_step2.
void ApplyWheelTorques(const mjModel* m, mjData* d, const VehicleModelInfo& vehicle,
                       const WheelTorques& torques);

}  // namespace vfe::sim
