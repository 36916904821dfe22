// The unit and the allowed range of a numeric field of an experiment file (experiment_config.h)
// and of `vfe simulate`'s options (drive_fields.h).
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace vfe::experiments {

inline constexpr double kFieldInf = std::numeric_limits<double>::infinity();

// The unit of a key as the user writes it, and the factor to SI: value_SI = value_in_file * scale.
struct Unit {
  const char* name;
  double scale;
};
inline constexpr Unit kOne{"1", 1.0}, kSeconds{"s", 1.0}, kMeters{"m", 1.0}, kMps{"m/s", 1.0},
    kMps2{"m/s^2", 1.0}, kRadps{"rad/s", 1.0}, kRad{"rad", 1.0}, kHz{"Hz", 1.0},
    kDeg{"deg", 3.14159265358979323846 / 180.0}, kRadpsPerSqrtS{"rad/s/sqrt(s)", 1.0},
    kS2pm{"s^2/m", 1.0}, kS4pm2{"s^4/m^2", 1.0}, kS2{"s^2", 1.0}, kPercent{"%", 1.0},
    kPercentAsFraction{"%", 0.01}, kPerMetre{"1/m", 1.0};

// Allowed values of a number, in the file's unit.
struct Range {
  double lo = -kFieldInf, hi = kFieldInf;
  bool lo_open = true, hi_open = true;  // an open infinite end excludes infinity itself
  bool Contains(double x) const {
    if (std::isnan(x)) return false;
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string Describe() const {
    auto num = [](double v) {
      char text[32];
      std::snprintf(text, sizeof text, "%g", v);
      return std::string(text);
    };
    if (lo == -kFieldInf && hi == kFieldInf) return hi_open ? "must be finite" : "must be a number";
    if (hi == kFieldInf)
      return std::string(lo_open ? "must be > " : "must be >= ") + num(lo) +
             (hi_open ? "" : " (inf allowed)");
    return "must be in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
           (hi_open ? ")" : "]");
  }
};
inline constexpr Range kAnyFinite{};
inline constexpr Range kPositive{0.0, kFieldInf, true, true};
inline constexpr Range kPositiveOrInf{0.0, kFieldInf, true, false};
inline constexpr Range kNonNegative{0.0, kFieldInf, false, true};
inline constexpr Range kAtLeastOne{1.0, kFieldInf, false, true};
inline constexpr Range kAngleDeg{-360.0, 360.0, false, false};
inline constexpr Range kRoadSlopePercent{-30.0, 30.0, false, false};

}  // namespace vfe::experiments
