// Runs a drive: the MuJoCo vehicle through a manoeuvre, or the kinematic control case.
#pragma once

#include <cstdint>
#include <stdexcept>

#include "sim/drive.h"
#include "sim/drive_config.h"

namespace vfe::sim {

// Thrown for a config that names an unknown vehicle/terrain/manoeuvre or has out-of-range values.
struct DriveConfigError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Simulates one drive. Thread-safe: MuJoCo models are loaded once per (vehicle, terrain) and shared
// read-only; each call uses its own mjData. `seed` feeds the random parts of the drive (random
// manoeuvre, road roughness).
Drive SimulateDrive(const DriveConfig& config, std::uint64_t seed);

}  // namespace vfe::sim
