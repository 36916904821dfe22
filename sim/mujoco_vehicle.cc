#include "sim/mujoco_vehicle.h"

#include <cmath>
#include <stdexcept>

#include "sim/aero_drag.h"
#include "sim/mujoco_terrain.h"
#include "sim/tyre_forces.h"

namespace vfe::sim {

VehicleState ReadVehicleState(const mjModel* m, const mjData* d, const VehicleModelInfo& vehicle) {
  const int site = vehicle.vehicle_frame_site;
  VehicleState s;
  s.t = d->time;
  for (int i = 0; i < 3; ++i) {
    s.p_WVo_W(i) = d->site_xpos[3 * site + i];
    for (int j = 0; j < 3; ++j)
      s.R_WV(i, j) = d->site_xmat[9 * site + 3 * i + j];  // row-major, local -> world
  }
  mjtNum velocity[6];  // [angular; linear], in the site frame
  mj_objectVelocity(m, d, mjOBJ_SITE, site, velocity, 1);
  s.w_V = Eigen::Vector3d(velocity[0], velocity[1], velocity[2]);
  s.v_V = Eigen::Vector3d(velocity[3], velocity[4], velocity[5]);
  return s;
}

void StepVehicle(const MujocoScene& scene, mjData* d, const WheelTorques& torques) {
  const mjModel* m = scene.model.get();
  mj_step1(m, d);
  ApplyTyreForces(m, d, scene.vehicle, scene.road, m->opt.timestep);
  ApplyAeroDrag(d, scene.vehicle);
  ApplyWheelTorques(m, d, scene.vehicle, torques);
  mj_step2(m, d);
}

WheelTorques HoldingBrakes(const VehicleModelInfo& vehicle) {
  WheelTorques torques;
  torques.brake_nm.fill(0.25 * vehicle.params.max_brake_torque_nm);
  return torques;
}

void ThrowOnMujocoWarning(const mjData* d, const std::string& context) {
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number > 0) {
      throw std::runtime_error("MuJoCo warning in " + context +
                               " at t = " + std::to_string(d->time) +
                               " s: " + mju_warningText(i, d->warning[i].lastinfo));
    }
  }
}

void PlaceVehicle(const MujocoScene& scene, mjData* d, double x, double y, double heading,
                  double steer_left, double steer_right, double tile_offset_x,
                  double tile_offset_y) {
  const mjModel* m = scene.model.get();
  const VehicleModelInfo& v = scene.vehicle;
  mj_resetData(m, d);
  if (v.terrain_tile_mocap >= 0) {
    d->mocap_pos[3 * v.terrain_tile_mocap] = x + tile_offset_x;
    d->mocap_pos[3 * v.terrain_tile_mocap + 1] = y + tile_offset_y;
  }
  mj_kinematics(m, d);

  // Ground heights under the four wheels (wheel centre positions rotated by the heading).
  const double c = std::cos(heading), s = std::sin(heading);
  double h[kNumWheels];
  for (int w = 0; w < kNumWheels; ++w) {
    const Eigen::Vector3d& p = v.p_VoWheel_V[w];
    h[w] = scene.road.At(d, x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()).z_m;
  }
  const double wheelbase = v.p_VoWheel_V[kFrontLeft].x() - v.p_VoWheel_V[kRearLeft].x();
  const double track = v.p_VoWheel_V[kFrontLeft].y() - v.p_VoWheel_V[kFrontRight].y();
  const double slope_x =
      0.5 * ((h[kFrontLeft] + h[kFrontRight]) - (h[kRearLeft] + h[kRearRight])) / wheelbase;
  const double slope_y =
      0.5 * ((h[kFrontLeft] + h[kRearLeft]) - (h[kFrontRight] + h[kRearRight])) / track;
  // R_WV = Rz(heading) Ry(pitch) Rx(roll): nose up on an uphill slope is a negative rotation about
  // y (ISO 8855).
  const double pitch = -std::atan(slope_x),
               roll = std::atan(slope_y * std::cos(std::atan(slope_x)));
  mjtNum q_heading[4], q_pitch[4], q_roll[4], q_tmp[4];
  const mjtNum z_axis[3] = {0, 0, 1}, y_axis[3] = {0, 1, 0}, x_axis[3] = {1, 0, 0};
  mju_axisAngle2Quat(q_heading, z_axis, heading);
  mju_axisAngle2Quat(q_pitch, y_axis, pitch);
  mju_axisAngle2Quat(q_roll, x_axis, roll);
  mju_mulQuat(q_tmp, q_heading, q_pitch);
  mjtNum* qpos = d->qpos + v.free_qpos;
  mju_mulQuat(qpos + 3, q_tmp, q_roll);
  qpos[0] = x;
  qpos[1] = y;
  // Vo on the road: the tyres start at their static deflection (the site's height above the chassis
  // origin, models/README.md), so settling moves the car by millimetres only.
  qpos[2] = 0.5 * (h[kRearLeft] + h[kRearRight]) - m->site_pos[3 * v.vehicle_frame_site + 2];
  d->qpos[v.steer_qpos[0]] = steer_left;
  d->qpos[v.steer_qpos[1]] = steer_right;
  mj_forward(m, d);
}

void SettleVehicle(const MujocoScene& scene, mjData* d, double duration_s, double steer_left,
                   double steer_right) {
  const mjModel* m = scene.model.get();
  const int steps = static_cast<int>(std::lround(duration_s / m->opt.timestep));
  const WheelTorques brakes = HoldingBrakes(scene.vehicle);
  d->ctrl[scene.vehicle.steer_actuator[0]] = steer_left;
  d->ctrl[scene.vehicle.steer_actuator[1]] = steer_right;
  for (int i = 0; i < steps; ++i) StepVehicle(scene, d, brakes);
  ThrowOnMujocoWarning(d, scene.name + " (settling)");
}

void LaunchVehicle(const MujocoScene& scene, mjData* d, double speed, double yaw_rate) {
  const mjModel* m = scene.model.get();
  const VehicleModelInfo& v = scene.vehicle;
  mj_kinematics(m, d);
  const mjtNum* R = d->xmat + 9 * v.chassis_body;  // chassis = V (checked in ReadVehicleModelInfo)
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0.0;
  for (int i = 0; i < kTyreUserdataSize; ++i) d->userdata[i] = 0.0;  // tread deflections relaxed
  mjtNum* qvel = d->qvel + v.free_qvel;
  for (int i = 0; i < 3; ++i)
    qvel[i] = R[3 * i] * speed;  // world velocity of the chassis origin Vo: speed * x_V
  qvel[5] = yaw_rate;            // angular velocity in the body frame
  for (int w = 0; w < kNumWheels; ++w) {
    // Each wheel rolls at the speed of its centre: v_x - yaw_rate * y_wheel.
    d->qvel[v.spin_qvel[w]] = (speed - yaw_rate * v.p_VoWheel_V[w].y()) / v.params.wheel_radius_m;
  }
  mj_forward(m, d);
}

}  // namespace vfe::sim
