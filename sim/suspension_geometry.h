// Suspension kinematics of the slide-joint corners: each wheel's slide axis is tilted so that the
// line through the contact patch perpendicular to it (the direction in which the linkage, not the
// spring, carries the tyre's force) passes
//  - in the front view through the roll centre on the centre line at height h_rc (front or rear),
//  - in the side view through a point whose slope from the contact patch gives the configured
//    anti-dive (front, braking) and anti-squat (rear, braking anti-lift; a rear-driven axle's
//    anti-squat under drive, the drive torque reacting at the upright) percentage.
// Both are the classic force-line definitions (W. F. Milliken and D. L. Milliken, "Race Car Vehicle
// Dynamics", SAE 1995, ch. 17 and 18; T. D. Gillespie, "Fundamentals of Vehicle Dynamics", SAE
// 1992, ch. 7), for forces at the contact patch (outboard brakes):
//   tan(front-view angle) = h_rc / (t / 2),
//   tan(side-view angle) = anti * h_cg / (share * L),  share = the axle's share of the braking
//   force.
// A slide along the unit axis s = (s_x, s_y, s_z) moves the wheel vertically by s_z per unit of
// travel, so the spring, damper and anti-roll-bar stiffnesses of the model (given as vertical wheel
// rates, models/README.md) are scaled by s_z^2 and the static spring deflection by 1 / s_z.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

namespace vfe::sim {

struct SuspensionGeometry {
  double roll_centre_height_front_m = 0.0;
  double roll_centre_height_rear_m = 0.0;
  double anti_dive_front = 0.0;  // fraction (0.2 = 20 %)
  double anti_squat_rear = 0.0;
  double cg_height_m = 0.0;  // whole vehicle, for the anti percentages
};

// Reads vfe_roll_centre_height_front_m, vfe_roll_centre_height_rear_m, vfe_anti_dive_front,
// vfe_anti_squat_rear, vfe_cg_height_m; throws std::runtime_error naming the model and entry.
SuspensionGeometry ReadSuspensionGeometry(const mjModel* m, const std::string& model_name);

// Tilts the four `<w>_susp` slide axes of a freshly compiled model (axis along the body z in the
// MJCF) and rescales their stiffness, damping, spring reference and the anti-roll-bar tendons.
void ApplySuspensionGeometry(mjModel* m, const std::string& model_name);

}  // namespace vfe::sim
