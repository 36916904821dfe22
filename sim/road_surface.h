// The road surface as the tyres see it: height and unit normal below a point, read from the
// terrain's road geom, a MuJoCo plane (its own plane equation). A terrain with the custom text
// `vfe_road_roughness` adds a roughness that does not repeat (sim/rough_road.h) to its plane,
// relative to the mocap body `terrain_tile` (whose position the drive's seed picks): "bumpy" the
// undulating road of sim/mujoco_terrain.h, "iso8608 A" .. "iso8608 D" ISO 8608 roughness
// (sim/iso8608_road.h). The tyre model (sim/tyre_forces.h) uses it instead of MuJoCo contacts;
// MuJoCo shows the plane.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>

#include "sim/rough_road.h"

namespace vfe::sim {

struct RoadPoint {
  double z_m = 0.0;                                // road height in W below (x, y)
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  // unit normal, pointing up
};

class RoadSurface {
 public:
  RoadSurface() = default;
  // Reads geom `road` of a compiled scene (the plane carries the drive's grade and crossfall
  // already: TiltRoad, sim/mujoco_terrain.h); throws std::runtime_error naming `scene_name` if it
  // is missing, not a static plane, or its roughness is unknown or lacks the mocap body.
  RoadSurface(const mjModel* m, const std::string& scene_name);

  // The road under (x, y) in W. `d` supplies the mocap position of the roughness' origin.
  RoadPoint At(const mjData* d, double x, double y) const;

 private:
  Eigen::Vector3d plane_point_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d plane_normal_W_ = Eigen::Vector3d::UnitZ();
  int tile_mocap_ = -1;
  std::shared_ptr<const RoughRoad> roughness_;  // null: the plane alone
};

}  // namespace vfe::sim
