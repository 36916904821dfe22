#include "sim/random_stream.h"

#include <cmath>

namespace vfe::sim {

std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t StreamSeed(std::uint64_t master_seed, std::uint64_t point, std::uint64_t trial,
                         RandomPurpose purpose) {
  std::uint64_t h = Mix64(master_seed);
  h = Mix64(h ^ point);
  h = Mix64(h ^ trial);
  return Mix64(h ^ static_cast<std::uint64_t>(purpose));
}

namespace {

// Uniform in (0, 1]: (k + 1) 2^-53 with k the top 53 bits of a draw, so that log() is finite.
double UniformOpenClosed(RandomEngine& engine) {
  return (static_cast<double>(engine() >> 11) + 1.0) * 0x1.0p-53;
}

}  // namespace

double NormalStream::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double radius = std::sqrt(-2.0 * std::log(UniformOpenClosed(engine_)));
  const double angle = kTwoPi * UniformOpenClosed(engine_);
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

}  // namespace vfe::sim
