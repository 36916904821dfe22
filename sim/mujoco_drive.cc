#include "sim/mujoco_drive.h"

#include <cmath>
#include <random>
#include <sstream>

#include "sim/aero_drag.h"
#include "sim/drive_plan.h"
#include "sim/driver.h"
#include "sim/manoeuvre.h"
#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_terrain.h"
#include "sim/mujoco_vehicle.h"
#include "sim/random_stream.h"
#include "sim/tyre_forces.h"
#include "sim/wheel_brakes.h"

namespace vfe::sim {
namespace {

std::string Describe(const DriveConfig& c) {
  const ManoeuvreConfig& m = c.manoeuvre;
  std::ostringstream out;
  out << c.vehicle << " on " << c.terrain;
  if (!c.road.IsLevel())
    out << " (grade " << c.road.grade_percent << " %, crossfall " << c.road.crossfall_percent
        << " %)";
  out << ", ";
  if (!c.segments.empty()) {
    out << "plan:";
    for (std::size_t i = 0; i < c.segments.size(); ++i)
      out << (i ? "; " : " ") << DescribeSegment(c.segments[i]);
  } else {
    const ManoeuvreKind kind = *SingleManoeuvreKind(m.name);
    out << m.name << " " << m.speed_mps << " m/s";
    if (TurnsOnRadius(kind)) out << " R " << m.radius_m << " m";
    if (TurnsOnRadius(kind) || HasLateralOffset(kind))
      out << (m.direction > 0 ? " left" : " right");
    if (HasLateralOffset(kind)) {
      out << " A " << m.amplitude_m << " m, wavelength " << m.wavelength_m << " m";
    }
  }
  out << ", " << c.duration_s << " s (mujoco, dt " << c.timestep_s << " s)";
  return out.str();
}

DriverInput MakeDriverInput(const VehicleState& s, const mjData* d, const VehicleModelInfo& v,
                            double t) {
  DriverInput in;
  in.t = t;
  in.x = s.p_WVo_W.x();
  in.y = s.p_WVo_W.y();
  in.heading = std::atan2(s.R_WV(1, 0), s.R_WV(0, 0));
  in.speed_mps = s.v_V.x();
  for (int w = 0; w < kNumWheels; ++w) in.wheel_spin_radps[w] = d->qvel[v.spin_qvel[w]];
  return in;
}

// Steering servos now; the wheel torques after the tyre forces (the brakes need them).
WheelTorques ApplySteering(const DriverCommand& cmd, const VehicleModelInfo& v, mjData* d) {
  d->ctrl[v.steer_actuator[0]] = cmd.steer_left_rad;
  d->ctrl[v.steer_actuator[1]] = cmd.steer_right_rad;
  WheelTorques torques;
  for (int w = 0; w < kNumWheels; ++w) {
    const bool braking = cmd.brake_capacity_nm[w] > 0.0;
    torques.drive_nm[w] = braking ? 0.0 : cmd.wheel_torque_nm[w];
    torques.brake_nm[w] = cmd.brake_capacity_nm[w];
  }
  return torques;
}

}  // namespace

Drive SimulateMujocoDrive(const DriveConfig& config, std::uint64_t seed) {
  if (!config.segments.empty()) {
    const DrivePlan plan = BuildDrivePlan(config.segments);
    DriveConfig planned = config;
    planned.duration_s = plan.duration_s;
    return SimulateMujocoDrive(planned, PlanManoeuvre(plan), seed);
  }
  return SimulateMujocoDrive(
      config, MakeManoeuvre(config.manoeuvre, config.duration_s, kLeadInS, seed), seed);
}

Drive SimulateMujocoDrive(const DriveConfig& config, const Manoeuvre& manoeuvre,
                          std::uint64_t seed) {
  const std::shared_ptr<const MujocoScene> scene =
      GetMujocoScene(config.vehicle, config.terrain, config.timestep_s, config.road);
  const mjModel* m = scene->model.get();
  const VehicleModelInfo& vehicle = scene->vehicle;
  MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();

  Driver driver(vehicle.params, manoeuvre);

  // Road roughness under the path: the seed picks where on the (non-repeating) rough road the
  // drive starts.
  RandomEngine terrain_rng = MakeStream(seed, 0, 1, RandomPurpose::kDrive);
  std::uniform_real_distribution<double> tile_offset(0.0, kRoughRoadOriginRangeM);
  const double offset_x = tile_offset(terrain_rng), offset_y = tile_offset(terrain_rng);

  const double steer0 = driver.InitialSteer();
  const std::array<double, 2> wheels0 =
      AckermannSteer(steer0, vehicle.params.wheelbase_m, vehicle.params.track_m);
  PlaceVehicle(*scene, d, 0.0, 0.0, 0.0, wheels0[0], wheels0[1], offset_x, offset_y);
  SettleVehicle(*scene, d, kSettleS, wheels0[0], wheels0[1]);
  const double v0 = manoeuvre.speed.SpeedAt(0.0);
  LaunchVehicle(*scene, d, v0, v0 * manoeuvre.path.points().front().curvature);

  const double dt = m->opt.timestep;
  const long steps_per_sample = std::lround(config.sample_period_s / dt);
  const long num_samples =
      static_cast<long>(std::floor(config.duration_s / config.sample_period_s + 1e-9)) + 1;
  const long lead_in_steps = std::lround(kLeadInS / dt);
  const long total_steps = lead_in_steps + (num_samples - 1) * steps_per_sample + 1;

  Drive drive;
  drive.description = Describe(config);
  drive.sample_period_s = steps_per_sample * dt;
  drive.states.reserve(num_samples);
  const std::string context =
      scene->name + " (" + (config.segments.empty() ? config.manoeuvre.name : "plan") + ")";
  for (long step = 0; step < total_steps; ++step) {
    // Manoeuvre time: 0 at the first recorded sample; negative during the lead-in.
    const double t = static_cast<double>(step - lead_in_steps) * dt;
    mj_step1(m, d);
    VehicleState state = ReadVehicleState(m, d, vehicle);
    state.t = t;
    if (step >= lead_in_steps && (step - lead_in_steps) % steps_per_sample == 0)
      drive.states.push_back(state);
    if (step + 1 == total_steps) break;
    const DriverCommand command = driver.Update(MakeDriverInput(state, d, vehicle, t), dt);
    if (!drive.states.empty() && drive.states.back().t == t)
      drive.states.back().steer_rad = command.bicycle_steer_rad;
    const WheelTorques torques = ApplySteering(command, vehicle, d);
    ApplyTyreForces(m, d, vehicle, scene->road, dt);
    ApplyAeroDrag(d, vehicle);
    ApplyWheelTorques(m, d, vehicle, torques);
    mj_step2(m, d);
    ThrowOnMujocoWarning(d, context);
  }
  return drive;
}

}  // namespace vfe::sim
