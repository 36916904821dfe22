// The manoeuvres a driver knows, named once: the enum, its names in files and on the command line,
// and which of them a single-manoeuvre drive ([drive.manoeuvre]) or a drive-plan segment
// ([[drive.segments]], sim/drive_plan.h) may use.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace vfe::sim {

enum class ManoeuvreKind {
  kStraight,
  kCircle,
  kFigureEight,
  kSlalom,
  kLaneChange,
  kMultiLine,
  kRandom,
  kStop,
  kAccelerate,
  kBrake,
  kUTurn,  // half a lap between two straight-joined segments (sim/drive_plan.h)
};

// The file name of a manoeuvre: "straight", "circle", "figure-eight", "slalom", "lane-change",
// "multi-line", "random", "stop", "accelerate", "brake", "u-turn".
const char* ManoeuvreName(ManoeuvreKind kind);

// The manoeuvre named `name`, or nothing for an unknown name.
std::optional<ManoeuvreKind> ParseManoeuvreKind(const std::string& name);

// Names allowed in ManoeuvreConfig::name (every manoeuvre except stop, accelerate, brake and
// u-turn).
const std::vector<const char*>& SingleManoeuvreNames();

// Names allowed in a drive-plan segment (every manoeuvre except random).
const std::vector<const char*>& SegmentManoeuvreNames();

// "a, b, c": the names joined for messages and help texts.
std::string JoinNames(const std::vector<const char*>& names);

// The manoeuvres that turn on radius_m (circle, figure-eight, multi-line, u-turn).
bool TurnsOnRadius(ManoeuvreKind kind);

// The manoeuvres shaped by amplitude_m and wavelength_m (slalom, lane-change).
bool HasLateralOffset(ManoeuvreKind kind);

}  // namespace vfe::sim
