// The terrains of models/terrain_*.xml as far as code needs them: the undulating road's tile
// ("bumpy", made non-repeating by sim/rough_road.h) and the drive's grade and crossfall.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "sim/road_slope.h"

namespace vfe::sim {

// The undulating road's tile repeats with this period in x and in y.
inline constexpr double kBumpyRoadPeriodM = 64.0;

// Height of the undulating road's tile above its mean at (x, y), m: a fixed sum of plane waves
// with wavelengths 4-32 m in many directions (RMS 0.025 m), periodic with kBumpyRoadPeriodM. The
// road the tyres drive on is RoughRoad's non-repeating arrangement of it (sim/road_surface.h).
double BumpyRoadHeight(double x, double y);
// The same height and its slopes dh/dx, dh/dy (the road normal is (-dh/dx, -dh/dy, 1) normalised).
double BumpyRoadHeightAndSlope(double x, double y, double* dh_dx, double* dh_dy);

// Names accepted for DriveConfig::terrain, and whether a name is one of them.
bool IsKnownTerrain(const std::string& name);
// Whether the terrain carries a roughness (bumpy, ISO 8608 classes): where on it a drive runs,
// and so the drive, depends on the drive's seed.
bool IsRoughTerrain(const std::string& name);

// The mean slope a named terrain's road has of its own (models/terrain_*.xml): `grade` 6 %,
// `banked` tan(4 deg) = 6.99 % crossfall, every other terrain level on average.
RoadSlope TerrainSlope(const std::string& name);

// Adds a drive's grade and crossfall (sim/road_slope.h) to a freshly compiled model's road: a plane
// geom `road` is turned (and shifted in height) so that it is the plane z = z_terrain + s_x x + s_y
// y. No-op for a level slope.
void TiltRoad(mjModel* m, const RoadSlope& slope);

}  // namespace vfe::sim
