// Operations on one vehicle in one mjData: reading the motion of V at Vo, placing the car on the
// terrain, letting it settle on its suspension, and launching it at speed.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "sim/drive.h"
#include "sim/mujoco_model_cache.h"
#include "sim/wheel_brakes.h"

namespace vfe::sim {

// The motion of the site vehicle_frame (V at Vo) from MuJoCo's own kinematics: p_WVo_W = site_xpos,
// R_WV = site_xmat, and [w_V; v_V] = mj_objectVelocity(site, local frame), the spatial velocity of
// the site in W expressed in V. Needs positions and velocities computed for the current state
// (after mj_step1 or mj_forward).
VehicleState ReadVehicleState(const mjModel* m, const mjData* d, const VehicleModelInfo& vehicle);

// One physics step with the tyre forces: mj_step1, ApplyTyreForces (sim/tyre_forces.h),
// ApplyWheelTorques (sim/wheel_brakes.h), mj_step2. The steering controls are whatever the caller
// set before. Every simulation of a vehicle steps with this or with the same calls (the drive loop
// puts its driver between mj_step1 and the tyres).
void StepVehicle(const MujocoScene& scene, mjData* d, const WheelTorques& torques);

// All four brakes at a quarter of the vehicle's brake torque each, no drive.
WheelTorques HoldingBrakes(const VehicleModelInfo& vehicle);

// Throws std::runtime_error("MuJoCo warning in <context>: <text>") if any warning counter of d is
// non-zero.
void ThrowOnMujocoWarning(const mjData* d, const std::string& context);

// Resets d and places the car with Vo at (x, y) on the terrain, heading `heading` (rad), its body
// aligned with the plane through the road heights under the four wheels (the tyres' road,
// sim/road_surface.h), the suspension at its static deflection and the front wheels at
// `steer_left`, `steer_right`. The terrain tile is centred at (x, y) + tile_offset.
void PlaceVehicle(const MujocoScene& scene, mjData* d, double x, double y, double heading,
                  double steer_left, double steer_right, double tile_offset_x = 0.0,
                  double tile_offset_y = 0.0);

// Steps for duration_s with the brakes on and the steering held, so the car comes to rest on its
// suspension.
void SettleVehicle(const MujocoScene& scene, mjData* d, double duration_s, double steer_left,
                   double steer_right);

// Gives the settled car the motion of rolling at `speed` (m/s) along its x-axis while yawing at
// `yaw_rate` (rad/s, about its z-axis): chassis velocity and wheel spin rates, suspension at rest.
void LaunchVehicle(const MujocoScene& scene, mjData* d, double speed, double yaw_rate);

}  // namespace vfe::sim
