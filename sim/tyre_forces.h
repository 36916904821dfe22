// The tyres of a MuJoCo vehicle: per wheel, the vertical load from a radial spring against the road
// surface, the Magic Formula forces with transient slip (sim/pacejka_tyre.h), applied to the wheel
// body through mjData::xfrc_applied. MuJoCo's own contacts play no part: the tyre geoms collide
// with nothing (models/README.md), MuJoCo integrates the multibody under these forces.
//
// Why a radial spring and not MuJoCo's contact force for F_z: the load is then known when the
// forces are computed (the contact force of the same step exists only after the constraint solve,
// mj_step2), it does not depend on the soft-constraint parameters (solref/solimp) that also shaped
// the old friction creep, and the road can be any function of (x, y) at the cost of one evaluation
// per wheel (no heightfield collision, which cost 5x a flat step).
//
// State: the contact-point deflections (u, v) of the transient model, per wheel, are kept in
// mjData::userdata[2 w], [2 w + 1] (wheel order of sim/vehicle_model_info.h), so they are reset by
// mj_resetData and copied with the rest of the state. The scene reserves kTyreUserdataSize.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <string>

#include "sim/pacejka_tyre.h"
#include "sim/road_surface.h"
#include "sim/vehicle_model_info.h"

namespace vfe::sim {

inline constexpr int kTyreUserdataSize = 2 * kNumWheels;

// Reads the `vfe_tyre_*` numerics of a vehicle model (models/README.md lists them); throws
// std::runtime_error naming the model and the missing entry.
PacejkaTyreParams ReadTyreParams(const mjModel* m, const std::string& model_name);

struct TyreState {
  double fz_n = 0.0, fx_n = 0.0, fy_n = 0.0;  // load and road-plane forces
  double kappa = 0.0, alpha_rad = 0.0;        // transient slips the forces came from
  double vx_mps = 0.0;                        // forward speed of the wheel centre
};

// Computes the tyre forces for the current positions and velocities (after mj_step1 or
// mj_forward), advances the deflection states over dt, and writes the forces into xfrc_applied of
// the wheel bodies. `out` (optional) receives each tyre's state.
void ApplyTyreForces(const mjModel* m, mjData* d, const VehicleModelInfo& vehicle,
                     const RoadSurface& road, double dt,
                     std::array<TyreState, kNumWheels>* out = nullptr);

}  // namespace vfe::sim
