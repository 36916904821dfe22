// Aerodynamic drag on the vehicle body: F = -rho C_d A |v| v / 2, v the chassis's velocity
// relative to still air, applied at the chassis's centre of mass (its xfrc_applied; the centre of
// pressure of a passenger car is near the centre of mass's height, so the drag's pitching moment
// about the contact patches is the inertial force's under an equal deceleration, which the
// estimator's squat term assumes; docs/vehicle_dynamics.md).
#pragma once

#include <mujoco/mujoco.h>

#include "sim/vehicle_model_info.h"

namespace vfe::sim {

// Air at 20 deg C and sea level, kg/m^3.
inline constexpr double kAirDensityKgpm3 = 1.204;

// Sets the chassis's applied force (the first three components of its d->xfrc_applied; the torque
// is left as the caller set it) to the drag at the current velocity (after mj_step1; before
// mj_step2).
void ApplyAeroDrag(mjData* d, const VehicleModelInfo& vehicle);

}  // namespace vfe::sim
