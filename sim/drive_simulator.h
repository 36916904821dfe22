// Runs a drive: the MuJoCo vehicle through a manoeuvre or a drive plan (config.segments,
// sim/drive_plan.h), or the kinematic control case.
#pragma once

#include <cstdint>

#include "sim/drive.h"
#include "sim/drive_config.h"

namespace vfe::sim {

// Simulates one drive. Thread-safe: MuJoCo models are loaded once per (vehicle, terrain) and shared
// read-only; each call uses its own mjData. `seed` feeds the random parts of the drive (random
// manoeuvre, road roughness).
Drive SimulateDrive(const DriveConfig& config, std::uint64_t seed);

// Whether SimulateDrive's drive depends on its seed: the MuJoCo car on a rough road (bumpy, ISO
// 8608; the seed picks where on the road it drives) or a random manoeuvre. Drives of other configs
// are identical for every seed.
bool DriveDependsOnSeed(const DriveConfig& config);

}  // namespace vfe::sim
