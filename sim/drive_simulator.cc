#include "sim/drive_simulator.h"

#include <cmath>
#include <sstream>

#include "sim/drive_backend.h"
#include "sim/drive_plan.h"
#include "sim/kinematic_drive.h"
#include "sim/manoeuvre.h"
#include "sim/mujoco_drive.h"
#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_terrain.h"

namespace vfe::sim {
namespace {

// Steeper than any public road (mountain passes reach about 25 % grade).
constexpr double kMaxRoadSlopePercent = 30.0;

[[noreturn]] void Bad(const std::string& field, double value, const std::string& requirement) {
  std::ostringstream msg;
  msg << field << " = " << value << ": " << requirement;
  throw DriveConfigError(msg.str());
}

void ValidateMujocoConfig(const DriveConfig& c) {
  if (!IsKnownVehicle(c.vehicle))
    throw DriveConfigError("vehicle = '" + c.vehicle + "': unknown vehicle (car, suv)");
  if (!IsKnownTerrain(c.terrain)) {
    throw DriveConfigError(
        "terrain = '" + c.terrain +
        "': unknown terrain (flat, banked, grade, bumpy, iso-a, iso-b, iso-c, iso-d)");
  }
  if (!(std::abs(c.road.grade_percent) <= kMaxRoadSlopePercent)) {
    Bad("road.grade_percent", c.road.grade_percent,
        "must be in [-30, 30] % (rise over run x 100; the terrain 'grade' is 6 %)");
  }
  if (!(std::abs(c.road.crossfall_percent) <= kMaxRoadSlopePercent)) {
    Bad("road.crossfall_percent", c.road.crossfall_percent,
        "must be in [-30, 30] % (rise over run x 100 towards +y; the terrain 'banked' is 6.99 %)");
  }
  if (c.segments.empty() && !(c.duration_s > 0.0 && c.duration_s <= 3600.0)) {
    Bad("duration_s", c.duration_s,
        "must be in (0, 3600] s (the reference path is held in memory)");
  }
  if (!(c.timestep_s >= 1e-5 && c.timestep_s <= 0.01)) {
    Bad("timestep_s", c.timestep_s,
        "must be in [1e-5, 0.01] s (the tyre contacts need dt <= 10 ms)");
  }
  if (!(c.sample_period_s >= c.timestep_s && c.sample_period_s <= 10.0)) {
    Bad("sample_period_s", c.sample_period_s, "must be in [timestep_s, 10] s");
  }
  const double ratio = c.sample_period_s / c.timestep_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-6 * ratio) {
    Bad("sample_period_s", c.sample_period_s, "must be a whole multiple of timestep_s");
  }
  if (c.segments.empty()) {
    ValidateManoeuvreConfig(c.manoeuvre);
  } else {
    ValidateDriveSegments(c.segments);
  }
}

}  // namespace

Drive SimulateDrive(const DriveConfig& config, std::uint64_t seed) {
  if (ParseDriveBackend(config.backend) == DriveBackend::kKinematic)
    return SimulateKinematicDrive(config);
  ValidateMujocoConfig(config);
  return SimulateMujocoDrive(config, seed);
}

bool DriveDependsOnSeed(const DriveConfig& config) {
  if (ParseDriveBackend(config.backend) == DriveBackend::kKinematic) return false;
  const bool random = config.segments.empty() &&
                      SingleManoeuvreKind(config.manoeuvre.name) == ManoeuvreKind::kRandom;
  return IsRoughTerrain(config.terrain) || random;
}

}  // namespace vfe::sim
