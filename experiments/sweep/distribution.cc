#include "experiments/sweep/distribution.h"

#include <cmath>
#include <cstdio>

namespace vfe::experiments {

Distribution Distribution::Fixed(double value) {
  Distribution d;
  d.value = value;
  return d;
}

Distribution Distribution::Normal(double mean, double std) {
  Distribution d;
  d.kind = Kind::kNormal;
  d.mean = mean;
  d.std = std;
  return d;
}

Distribution Distribution::Uniform(double min, double max) {
  Distribution d;
  d.kind = Kind::kUniform;
  d.min = min;
  d.max = max;
  return d;
}

double Distribution::Mean() const {
  switch (kind) {
    case Kind::kNormal:
      return mean;
    case Kind::kUniform:
      return 0.5 * (min + max);
    case Kind::kFixed:
    default:
      return value;
  }
}

double Distribution::StdDev() const {
  switch (kind) {
    case Kind::kNormal:
      return std;
    case Kind::kUniform:
      return (max - min) / std::sqrt(12.0);
    case Kind::kFixed:
    default:
      return 0.0;
  }
}

double UniformUnit(sim::RandomEngine& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

double Distribution::Sample(sim::RandomEngine& engine) const {
  switch (kind) {
    case Kind::kNormal: {
      // Box-Muller: u1 in (0, 1] keeps the log finite.
      const double u1 = 1.0 - UniformUnit(engine);
      const double u2 = UniformUnit(engine);
      const double n = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
      return mean + std * n;
    }
    case Kind::kUniform:
      return min + (max - min) * UniformUnit(engine);
    case Kind::kFixed:
    default:
      return value;
  }
}

const char* DistributionKindName(Distribution::Kind kind) {
  switch (kind) {
    case Distribution::Kind::kNormal:
      return "normal";
    case Distribution::Kind::kUniform:
      return "uniform";
    case Distribution::Kind::kFixed:
    default:
      return "fixed";
  }
}

std::string Distribution::Describe(double scale) const {
  char text[128];
  switch (kind) {
    case Kind::kNormal:
      std::snprintf(text, sizeof text, "normal(mean %.6g, std %.6g)", mean * scale, std * scale);
      break;
    case Kind::kUniform:
      std::snprintf(text, sizeof text, "uniform(%.6g, %.6g)", min * scale, max * scale);
      break;
    case Kind::kFixed:
    default:
      std::snprintf(text, sizeof text, "%.6g", value * scale);
      break;
  }
  return text;
}

}  // namespace vfe::experiments
