// One compiled MuJoCo model per (vehicle, terrain, timestep, road slope), loaded on first use and
// shared read-only by all threads (MuJoCo's documented pattern: one mjModel, one mjData per
// thread).
//
// The scene is composed at load time: models/<vehicle>.xml and models/terrain_<terrain>.xml are
// each a complete MJCF document; their top-level sections are spliced into one <mujoco> element
// after a <compiler angle="radian"> and an <option> carrying the timestep (SI units and radians
// throughout).
#pragma once

#include <memory>
#include <string>

#include "sim/mujoco_handles.h"
#include "sim/road_slope.h"
#include "sim/road_surface.h"
#include "sim/vehicle_model_info.h"

namespace vfe::sim {

struct MujocoScene {
  std::string name;  // "<vehicle> on <terrain>"
  MjModelPtr model;
  VehicleModelInfo vehicle;
  RoadSurface road;  // what the tyres drive on (sim/tyre_forces.h)
};

// Directory of the MJCF files: $VFE_MODELS_DIR if set, else $VFE_SOURCE_DIR/models, else the
// build-time path.
std::string ModelsDir();

// Names accepted for DriveConfig::vehicle.
bool IsKnownVehicle(const std::string& name);

// The MJCF text of a scene (for inspection and tests). Throws std::runtime_error if a file cannot
// be read.
std::string ComposeSceneXml(const std::string& vehicle, const std::string& terrain,
                            double timestep_s);

// The shared scene; thread-safe. Throws std::runtime_error with MuJoCo's compiler message on a bad
// model. `slope` adds a grade and crossfall to the terrain's road (sim/road_slope.h); each slope is
// its own scene.
std::shared_ptr<const MujocoScene> GetMujocoScene(const std::string& vehicle,
                                                  const std::string& terrain, double timestep_s,
                                                  const RoadSlope& slope = {});

}  // namespace vfe::sim
