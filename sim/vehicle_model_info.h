// What the driver and the simulation loop need to know about a vehicle model: its geometry and
// limits (the `vfe_*` <numeric> entries of models/<vehicle>.xml) and the indices of its joints,
// actuators and sites.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <string>

#include "sim/pacejka_tyre.h"

namespace vfe::sim {

// Wheel order everywhere: front left, front right, rear left, rear right.
enum Wheel : int { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };
inline constexpr int kNumWheels = 4;

struct VehicleParams {
  double mass_kg = 0.0;
  double wheelbase_m = 0.0;
  double track_m = 0.0;
  double wheel_radius_m = 0.0;
  double max_steer_rad = 0.0;  // road-wheel angle limit of the bicycle-model steer command
  double max_steer_rate_radps = 0.0;
  double max_drive_torque_nm = 0.0;  // total over the driven wheels
  // share of the drive torque on the front axle (1 = FWD, 0 = RWD)
  double drive_front_fraction = 0.0;
  double max_brake_torque_nm = 0.0;  // total over all wheels
  double brake_front_fraction = 0.0;
  // C_d A, m^2: the aerodynamic drag's area (sim/aero_drag.h)
  double drag_area_m2 = 0.0;
};

struct VehicleModelInfo {
  VehicleParams params;
  int chassis_body = -1;
  int vehicle_frame_site = -1;  // V at Vo
  int free_qpos = -1;           // qpos address of the chassis free joint (x y z qw qx qy qz)
  int free_qvel = -1;           // qvel address (v_W of the body origin, then w in the body frame)
  PacejkaTyreParams tyre;       // the `vfe_tyre_*` numerics (all four tyres alike)
  std::array<int, kNumWheels> wheel_body{};
  std::array<int, kNumWheels> spin_qvel{};
  std::array<int, kNumWheels> susp_qpos{};
  std::array<int, 2> steer_qpos{};  // front left, front right
  std::array<int, kNumWheels> torque_actuator{};
  std::array<int, 2> steer_actuator{};
  // wheel centres at static ride height, in V
  std::array<Eigen::Vector3d, kNumWheels> p_VoWheel_V{};
  // mocap index of the road roughness' origin (body terrain_tile), -1 if the road is a plane only
  int terrain_tile_mocap = -1;
};

// The single value of the model's <numeric name=NAME>; throws std::runtime_error naming
// `model_name` and NAME when it is missing or has another size.
double RequireNumeric(const mjModel* m, const std::string& name, const std::string& model_name);

// Reads the vehicle's names and `vfe_*` numerics from a compiled model; throws std::runtime_error
// naming `model_name` and the missing element.
VehicleModelInfo ReadVehicleModelInfo(const mjModel* m, const std::string& model_name);

}  // namespace vfe::sim
