// A scalar random draw described as a value (after Drake's common/schema/stochastic.h): fixed,
// normal or uniform. Experiments use it for the spread of the true mounting and for the nominal's
// error. Sampling takes an explicit generator (sim/random_stream.h), so every draw belongs to a
// seeded stream of (master seed, point, trial, purpose).
#pragma once

#include <string>

#include "sim/random_stream.h"

namespace vfe::experiments {

struct Distribution {
  enum class Kind { kFixed, kNormal, kUniform };
  Kind kind = Kind::kFixed;
  double value = 0.0;  // kFixed
  double mean = 0.0;   // kNormal
  double std = 0.0;    // kNormal, >= 0
  double min = 0.0;    // kUniform
  double max = 0.0;    // kUniform, >= min

  static Distribution Fixed(double value);
  static Distribution Normal(double mean, double std);
  static Distribution Uniform(double min, double max);

  double Mean() const;
  // The standard deviation: 0 (kFixed), std (kNormal), (max - min) / sqrt(12) (kUniform).
  double StdDev() const;
  // One draw. Consumes no engine output for kFixed, one for kUniform and two for kNormal
  // (Box-Muller on 53-bit uniforms, written out so the numbers do not depend on the standard
  // library).
  double Sample(sim::RandomEngine& engine) const;
  // e.g. "fixed 0", "normal(mean 0, std 2)", "uniform(-5, 5)"; values multiplied by `scale` first
  // (rad -> deg).
  std::string Describe(double scale = 1.0) const;
};

const char* DistributionKindName(Distribution::Kind kind);  // "fixed", "normal", "uniform"

// A uniform draw in [0, 1) from the top 53 bits of one engine output.
double UniformUnit(sim::RandomEngine& engine);

}  // namespace vfe::experiments
