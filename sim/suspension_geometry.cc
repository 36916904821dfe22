#include "sim/suspension_geometry.h"

#include <cmath>
#include <stdexcept>

#include "sim/vehicle_model_info.h"

namespace vfe::sim {

SuspensionGeometry ReadSuspensionGeometry(const mjModel* m, const std::string& model_name) {
  SuspensionGeometry g;
  g.roll_centre_height_front_m = RequireNumeric(m, "vfe_roll_centre_height_front_m", model_name);
  g.roll_centre_height_rear_m = RequireNumeric(m, "vfe_roll_centre_height_rear_m", model_name);
  g.anti_dive_front = RequireNumeric(m, "vfe_anti_dive_front", model_name);
  g.anti_squat_rear = RequireNumeric(m, "vfe_anti_squat_rear", model_name);
  g.cg_height_m = RequireNumeric(m, "vfe_cg_height_m", model_name);
  return g;
}

void ApplySuspensionGeometry(mjModel* m, const std::string& model_name) {
  const SuspensionGeometry g = ReadSuspensionGeometry(m, model_name);
  const double wheelbase = RequireNumeric(m, "vfe_wheelbase_m", model_name);
  const double track = RequireNumeric(m, "vfe_track_m", model_name);
  const double brake_front = RequireNumeric(m, "vfe_brake_front_fraction", model_name);
  const char* const prefix[kNumWheels] = {"fl", "fr", "rl", "rr"};
  double s_z[kNumWheels];
  for (int w = 0; w < kNumWheels; ++w) {
    const bool front = w == kFrontLeft || w == kFrontRight;
    const double side = (w == kFrontLeft || w == kRearLeft) ? 1.0 : -1.0;  // +1 left
    const double h_rc = front ? g.roll_centre_height_front_m : g.roll_centre_height_rear_m;
    const double share = front ? brake_front : 1.0 - brake_front;
    const double anti = front ? g.anti_dive_front : g.anti_squat_rear;
    // Front view: s is perpendicular to the line from the contact patch (y = side t/2) to the roll
    // centre (y = 0, z = h_rc): s ~ (side h_rc, t/2), the wheel moves outwards in bump.
    const double s_y = side * h_rc / (0.5 * track);
    // Side view: s is perpendicular to the force line rising towards the vehicle's centre at
    // tan = anti h_cg / (share L): the front wheel moves forwards in bump, the rear one backwards.
    const double tan_side = share > 0.0 ? anti * g.cg_height_m / (share * wheelbase) : 0.0;
    const double s_x = (front ? 1.0 : -1.0) * tan_side;
    const double norm = std::sqrt(s_x * s_x + s_y * s_y + 1.0);
    const int joint = mj_name2id(m, mjOBJ_JOINT, (std::string(prefix[w]) + "_susp").c_str());
    if (joint < 0 || m->jnt_type[joint] != mjJNT_SLIDE) {
      throw std::runtime_error("vehicle model '" + model_name + "': needs slide joint '" +
                               prefix[w] + "_susp'");
    }
    mjtNum* axis = m->jnt_axis + 3 * joint;
    if (std::abs(axis[0]) > 1e-12 || std::abs(axis[1]) > 1e-12 || axis[2] <= 0.0) {
      throw std::runtime_error("vehicle model '" + model_name + "': slide joint '" + prefix[w] +
                               "_susp' must have axis=\"0 0 1\" (the code tilts it)");
    }
    axis[0] = s_x / norm;
    axis[1] = s_y / norm;
    axis[2] = 1.0 / norm;
    s_z[w] = 1.0 / norm;
    const double scale = s_z[w] * s_z[w];
    m->jnt_stiffness[joint] *= scale;
    m->dof_damping[m->jnt_dofadr[joint]] *= scale;
    m->qpos_spring[m->jnt_qposadr[joint]] /= s_z[w];
  }
  // Anti-roll bars: tendons on the left-right travel difference; the travel is 1 / s_z per unit of
  // vertical motion, so their stiffness scales with s_z^2 (left and right share the tilt's s_z).
  for (const char* name : {"arb_front", "arb_rear"}) {
    const int tendon = mj_name2id(m, mjOBJ_TENDON, name);
    if (tendon < 0) continue;
    const double sz = name[4] == 'f' ? s_z[kFrontLeft] : s_z[kRearLeft];
    m->tendon_stiffness[tendon] *= sz * sz;
  }
}

}  // namespace vfe::sim
