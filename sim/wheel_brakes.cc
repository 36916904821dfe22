#include "sim/wheel_brakes.h"

#include <algorithm>

namespace vfe::sim {

void ApplyWheelTorques(const mjModel* m, mjData* d, const VehicleModelInfo& vehicle,
                       const WheelTorques& torques) {
  const double dt = m->opt.timestep;
  for (int w = 0; w < kNumWheels; ++w) {
    const int dof = vehicle.spin_qvel[w];
    const int body = vehicle.wheel_body[w];
    const mjtNum* R = d->xmat + 9 * body;
    const mjtNum* tyre_torque = d->xfrc_applied + 6 * body + 3;  // about the wheel's centre
    const double tyre_spin_torque =
        tyre_torque[0] * R[1] + tyre_torque[1] * R[4] + tyre_torque[2] * R[7];
    const double inertia = d->qM[m->dof_Madr[dof]];
    const double drive = torques.drive_nm[w];
    // Spin at the end of the step without the brake; the brake removes as much of it as it can.
    const double spin_free = d->qvel[dof] + dt * (drive + tyre_spin_torque) / inertia;
    const double capacity = std::max(0.0, torques.brake_nm[w]);
    const double brake = std::clamp(-inertia * spin_free / dt, -capacity, capacity);
    d->ctrl[vehicle.torque_actuator[w]] = drive + brake;
  }
}

}  // namespace vfe::sim
