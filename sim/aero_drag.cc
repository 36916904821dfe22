#include "sim/aero_drag.h"

#include <cmath>

namespace vfe::sim {

void ApplyAeroDrag(mjData* d, const VehicleModelInfo& vehicle) {
  mjtNum* xfrc = d->xfrc_applied + 6 * vehicle.chassis_body;  // force; the torque is the caller's
  // The free joint's linear velocity, of the body origin in W; the centre of mass's differs by w x
  // r (below 1 % of the speed in a turn), left out.
  const mjtNum* v_W = d->qvel + vehicle.free_qvel;
  const double speed = std::sqrt(v_W[0] * v_W[0] + v_W[1] * v_W[1] + v_W[2] * v_W[2]);
  const double k = 0.5 * kAirDensityKgpm3 * vehicle.params.drag_area_m2 * speed;
  for (int i = 0; i < 3; ++i) xfrc[i] = -k * v_W[i];
}

}  // namespace vfe::sim
