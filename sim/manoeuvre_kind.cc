#include "sim/manoeuvre_kind.h"

#include <array>
#include <cstddef>

namespace vfe::sim {
namespace {

// In enum order.
constexpr std::array<const char*, 11> kNames = {
    "straight", "circle", "figure-eight", "slalom", "lane-change", "multi-line",
    "random",   "stop",   "accelerate",   "brake",  "u-turn"};

}  // namespace

const char* ManoeuvreName(ManoeuvreKind kind) { return kNames[static_cast<std::size_t>(kind)]; }

std::optional<ManoeuvreKind> ParseManoeuvreKind(const std::string& name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<ManoeuvreKind>(i);
  }
  return std::nullopt;
}

const std::vector<const char*>& SingleManoeuvreNames() {
  static const std::vector<const char*> names(
      kNames.begin(), kNames.begin() + 1 + static_cast<std::size_t>(ManoeuvreKind::kRandom));
  return names;
}

const std::vector<const char*>& SegmentManoeuvreNames() {
  static const std::vector<const char*> names = [] {
    std::vector<const char*> all;
    for (std::size_t i = 0; i < kNames.size(); ++i) {
      if (static_cast<ManoeuvreKind>(i) != ManoeuvreKind::kRandom) all.push_back(kNames[i]);
    }
    return all;
  }();
  return names;
}

std::string JoinNames(const std::vector<const char*>& names) {
  std::string text;
  for (const char* name : names) text += std::string(text.empty() ? "" : ", ") + name;
  return text;
}

bool TurnsOnRadius(ManoeuvreKind kind) {
  return kind == ManoeuvreKind::kCircle || kind == ManoeuvreKind::kFigureEight ||
         kind == ManoeuvreKind::kMultiLine || kind == ManoeuvreKind::kUTurn;
}

bool HasLateralOffset(ManoeuvreKind kind) {
  return kind == ManoeuvreKind::kSlalom || kind == ManoeuvreKind::kLaneChange;
}

}  // namespace vfe::sim
