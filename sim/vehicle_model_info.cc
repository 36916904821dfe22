#include "sim/vehicle_model_info.h"

#include <stdexcept>

#include "sim/tyre_forces.h"

namespace vfe::sim {
namespace {

const char* const kWheelPrefix[kNumWheels] = {"fl", "fr", "rl", "rr"};

int RequireId(const mjModel* m, mjtObj type, const std::string& name,
              const std::string& model_name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    throw std::runtime_error("vehicle model '" + model_name + "': missing element '" + name + "'");
  }
  return id;
}

}  // namespace

double RequireNumeric(const mjModel* m, const std::string& name, const std::string& model_name) {
  const int id = RequireId(m, mjOBJ_NUMERIC, name, model_name);
  if (m->numeric_size[id] != 1) {
    throw std::runtime_error("vehicle model '" + model_name + "': numeric '" + name +
                             "' must have one value");
  }
  return m->numeric_data[m->numeric_adr[id]];
}

VehicleModelInfo ReadVehicleModelInfo(const mjModel* m, const std::string& model_name) {
  VehicleModelInfo info;
  VehicleParams& p = info.params;
  p.mass_kg = RequireNumeric(m, "vfe_mass_kg", model_name);
  p.wheelbase_m = RequireNumeric(m, "vfe_wheelbase_m", model_name);
  p.track_m = RequireNumeric(m, "vfe_track_m", model_name);
  p.wheel_radius_m = RequireNumeric(m, "vfe_wheel_radius_m", model_name);
  p.max_steer_rad = RequireNumeric(m, "vfe_max_steer_rad", model_name);
  p.max_steer_rate_radps = RequireNumeric(m, "vfe_max_steer_rate_radps", model_name);
  p.max_drive_torque_nm = RequireNumeric(m, "vfe_max_drive_torque_nm", model_name);
  p.drive_front_fraction = RequireNumeric(m, "vfe_drive_front_fraction", model_name);
  p.max_brake_torque_nm = RequireNumeric(m, "vfe_max_brake_torque_nm", model_name);
  p.brake_front_fraction = RequireNumeric(m, "vfe_brake_front_fraction", model_name);
  p.drag_area_m2 = RequireNumeric(m, "vfe_drag_area_m2", model_name);

  info.tyre = ReadTyreParams(m, model_name);

  info.chassis_body = RequireId(m, mjOBJ_BODY, "chassis", model_name);
  info.vehicle_frame_site = RequireId(m, mjOBJ_SITE, "vehicle_frame", model_name);
  if (m->site_bodyid[info.vehicle_frame_site] != info.chassis_body) {
    throw std::runtime_error("vehicle model '" + model_name +
                             "': site 'vehicle_frame' must be in body 'chassis'");
  }
  const int free_joint = RequireId(m, mjOBJ_JOINT, "chassis_free", model_name);
  if (m->jnt_type[free_joint] != mjJNT_FREE) {
    throw std::runtime_error("vehicle model '" + model_name +
                             "': joint 'chassis_free' must be a free joint");
  }
  info.free_qpos = m->jnt_qposadr[free_joint];
  info.free_qvel = m->jnt_dofadr[free_joint];

  // The vehicle frame site relative to the chassis body: V is expected to coincide with the chassis
  // frame (models/README.md); wheel centres are stored relative to Vo in V.
  const mjtNum* q = m->site_quat + 4 * info.vehicle_frame_site;
  if (q[0] != 1.0 || q[1] != 0.0 || q[2] != 0.0 || q[3] != 0.0) {
    throw std::runtime_error("vehicle model '" + model_name +
                             "': site 'vehicle_frame' must have the chassis body's orientation");
  }
  Eigen::Vector3d p_ChassisVo(m->site_pos[3 * info.vehicle_frame_site],
                              m->site_pos[3 * info.vehicle_frame_site + 1],
                              m->site_pos[3 * info.vehicle_frame_site + 2]);
  for (int w = 0; w < kNumWheels; ++w) {
    const std::string prefix = kWheelPrefix[w];
    const int spin = RequireId(m, mjOBJ_JOINT, prefix + "_spin", model_name);
    const int susp = RequireId(m, mjOBJ_JOINT, prefix + "_susp", model_name);
    info.spin_qvel[w] = m->jnt_dofadr[spin];
    info.wheel_body[w] = RequireId(m, mjOBJ_BODY, prefix + "_wheel", model_name);
    info.susp_qpos[w] = m->jnt_qposadr[susp];
    info.torque_actuator[w] = RequireId(m, mjOBJ_ACTUATOR, prefix + "_torque", model_name);
    const int upright = RequireId(m, mjOBJ_BODY, prefix + "_upright", model_name);
    info.p_VoWheel_V[w] = Eigen::Vector3d(m->body_pos[3 * upright], m->body_pos[3 * upright + 1],
                                          m->body_pos[3 * upright + 2]) -
                          p_ChassisVo;
  }
  for (int s = 0; s < 2; ++s) {
    const std::string prefix = kWheelPrefix[s];
    info.steer_qpos[s] = m->jnt_qposadr[RequireId(m, mjOBJ_JOINT, prefix + "_steer", model_name)];
    info.steer_actuator[s] = RequireId(m, mjOBJ_ACTUATOR, prefix + "_steer_servo", model_name);
  }
  const int tile = mj_name2id(m, mjOBJ_BODY, "terrain_tile");
  if (tile >= 0) info.terrain_tile_mocap = m->body_mocapid[tile];
  return info;
}

}  // namespace vfe::sim
