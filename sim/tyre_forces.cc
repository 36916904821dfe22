#include "sim/tyre_forces.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/vehicle_model_info.h"

namespace vfe::sim {
namespace {

// One step of the deflection ODE  ds/dt = slip_velocity - |V_x| s / sigma  with the inputs held
// over dt: its exact solution (so the fast decay at speed cannot overshoot), plain accumulation at
// standstill.
double AdvanceDeflection(double s, double slip_velocity, double abs_vx, double sigma, double dt) {
  const double rate = abs_vx / sigma;
  if (rate * dt < 1e-9) return s + slip_velocity * dt;
  const double s_steady = slip_velocity / rate;
  return s_steady + (s - s_steady) * std::exp(-rate * dt);
}

}  // namespace

PacejkaTyreParams ReadTyreParams(const mjModel* m, const std::string& model_name) {
  PacejkaTyreParams p;
  auto get = [&](const char* key) {
    return RequireNumeric(m, std::string("vfe_tyre_") + key, model_name);
  };
  p.nominal_load_n = get("nominal_load_n");
  p.pky1 = get("pky1");
  p.pky2 = get("pky2");
  p.pcy1 = get("pcy1");
  p.pdy1 = get("pdy1");
  p.pdy2 = get("pdy2");
  p.pey1 = get("pey1");
  p.pkx1 = get("pkx1");
  p.pcx1 = get("pcx1");
  p.pdx1 = get("pdx1");
  p.pdx2 = get("pdx2");
  p.pex1 = get("pex1");
  p.rbx1 = get("rbx1");
  p.rbx2 = get("rbx2");
  p.rby1 = get("rby1");
  p.rby2 = get("rby2");
  p.trail0_m = get("trail0_m");
  p.trail_b = get("trail_b");
  p.relaxation_length_x_m = get("relaxation_length_x_m");
  p.relaxation_length_y_m = get("relaxation_length_y_m");
  p.low_speed_damping_x_nspm = get("low_speed_damping_x_nspm");
  p.low_speed_damping_y_nspm = get("low_speed_damping_y_nspm");
  p.low_speed_blend_mps = get("low_speed_blend_mps");
  p.rolling_resistance = get("rolling_resistance");
  p.rolling_resistance_per_mps = get("rolling_resistance_per_mps");
  p.unloaded_radius_m = get("unloaded_radius_m");
  p.vertical_stiffness_npm = get("vertical_stiffness_npm");
  p.vertical_damping_nspm = get("vertical_damping_nspm");
  if (!(p.nominal_load_n > 0 && p.relaxation_length_x_m > 0 && p.relaxation_length_y_m > 0 &&
        p.low_speed_blend_mps > 0 && p.unloaded_radius_m > 0 && p.vertical_stiffness_npm > 0)) {
    throw std::runtime_error("vehicle model '" + model_name +
                             "': vfe_tyre_nominal_load_n, relaxation lengths, "
                             "low_speed_blend_mps, unloaded_radius_m and vertical_stiffness_npm "
                             "must be > 0");
  }
  if (!(p.rolling_resistance >= 0 && p.rolling_resistance < 0.1 &&
        p.rolling_resistance_per_mps >= 0 && p.rolling_resistance_per_mps < 0.01)) {
    throw std::runtime_error("vehicle model '" + model_name +
                             "': vfe_tyre_rolling_resistance must be in [0, 0.1) and "
                             "vfe_tyre_rolling_resistance_per_mps in [0, 0.01) s/m");
  }
  return p;
}

void ApplyTyreForces(const mjModel* m, mjData* d, const VehicleModelInfo& vehicle,
                     const RoadSurface& road, double dt, std::array<TyreState, kNumWheels>* out) {
  const PacejkaTyreParams& p = vehicle.tyre;
  for (int w = 0; w < kNumWheels; ++w) {
    const int body = vehicle.wheel_body[w];
    const Eigen::Map<const Eigen::Vector3d> p_centre(d->xipos + 3 * body);
    const mjtNum* R = d->xmat + 9 * body;
    const Eigen::Vector3d spin_axis(R[1], R[4], R[7]);  // the wheel's y axis in W
    mjtNum* xfrc = d->xfrc_applied + 6 * body;
    std::fill(xfrc, xfrc + 6, 0.0);
    double* u = d->userdata + 2 * w;  // longitudinal deflection
    double* v = u + 1;                // lateral deflection
    TyreState state;

    // Road below the wheel centre, treated as its tangent plane there.
    const RoadPoint road_point = road.At(d, p_centre.x(), p_centre.y());
    const Eigen::Vector3d& n = road_point.n_W;
    const double distance = (p_centre.z() - road_point.z_m) * n.z();
    const double deflection = p.unloaded_radius_m - distance;
    if (deflection <= 0.0) {  // airborne: no force, the tread relaxes
      *u = *v = 0.0;
      if (out) (*out)[w] = state;
      continue;
    }
    const Eigen::Vector3d p_contact = p_centre - distance * n;
    const Eigen::Vector3d e_x = spin_axis.cross(n).normalized();  // heading in the road plane
    const Eigen::Vector3d e_y = n.cross(e_x);

    mjtNum velocity[6];  // [angular; linear] of the wheel at its centre of mass, in W
    mj_objectVelocity(m, d, mjOBJ_BODY, body, velocity, 0);
    const Eigen::Vector3d w_wheel(velocity[0], velocity[1], velocity[2]);
    const Eigen::Vector3d v_centre(velocity[3], velocity[4], velocity[5]);
    const Eigen::Vector3d v_tread = v_centre + w_wheel.cross(p_contact - p_centre);
    const double vx = e_x.dot(v_centre), abs_vx = std::abs(vx);
    const double vsx = e_x.dot(v_tread), vsy = e_y.dot(v_tread);

    // Vertical: radial spring and damper (deflection rate = approach speed along the normal).
    const double fz = std::max(
        0.0, p.vertical_stiffness_npm * deflection - p.vertical_damping_nspm * n.dot(v_centre));

    // Transient slip: advance the deflections, bounded where the tyre slides anyway (|kappa'| <= 1,
    // |tan alpha'| <= 1), then the slips they imply.
    const double sx = p.relaxation_length_x_m, sy = p.relaxation_length_y_m;
    const double u_old = *u, v_old = *v;
    *u = std::clamp(AdvanceDeflection(u_old, vsx, abs_vx, sx, dt), -sx, sx);
    *v = std::clamp(AdvanceDeflection(v_old, vsy, abs_vx, sy, dt), -sy, sy);
    state.kappa = -*u / sx;
    state.alpha_rad = std::atan(*v / sy);
    const TyreForce mf = MagicFormula(p, state.kappa, state.alpha_rad, fz);

    // Low speed: the deflection is a spring that holds the car still; damp it, fading the damping
    // out by low_speed_blend_mps (above it the |V_x| / sigma decay damps the tread).
    const double blend = std::max(0.0, 1.0 - abs_vx / p.low_speed_blend_mps);
    double fx = mf.fx_n - blend * p.low_speed_damping_x_nspm * (*u - u_old) / dt;
    double fy = mf.fy_n - blend * p.low_speed_damping_y_nspm * (*v - v_old) / dt;
    // Never more than the friction limit.
    const double limit = std::max(p.pdx1, p.pdy1) * fz;
    const double magnitude = std::hypot(fx, fy);
    if (magnitude > limit) {
      fx *= limit / magnitude;
      fy *= limit / magnitude;
    }
    // Self-aligning torque from the pneumatic trail (behind the contact centre when rolling
    // forwards), faded in with speed like the damping fades out.
    const double trail = mf.trail_m * (1.0 - blend) * (vx >= 0.0 ? 1.0 : -1.0);

    // Rolling resistance: a moment against the rolling, about the spin axis (faded in as the
    // trail is: at standstill the tread's spring holds the wheel).
    const double rolling_moment = (p.rolling_resistance + p.rolling_resistance_per_mps * abs_vx) *
                                  fz * distance * (1.0 - blend) * (vx >= 0.0 ? 1.0 : -1.0);

    const Eigen::Vector3d force = fx * e_x + fy * e_y + fz * n;
    const Eigen::Vector3d torque =
        (p_contact - p_centre).cross(force) - trail * fy * n - rolling_moment * spin_axis;
    for (int i = 0; i < 3; ++i) {
      xfrc[i] = force(i);
      xfrc[3 + i] = torque(i);
    }
    state.fz_n = fz;
    state.fx_n = fx;
    state.fy_n = fy;
    state.vx_mps = vx;
    if (out) (*out)[w] = state;
  }
}

}  // namespace vfe::sim
