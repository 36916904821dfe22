// Reproducible random streams: one generator per purpose, seeded from (master seed, sweep point,
// trial, purpose), so that every draw is independent of thread count, scheduling and shard split.
#pragma once

#include <cstdint>
#include <random>

namespace vfe::sim {

enum class RandomPurpose : std::uint64_t {
  kDrive = 1,     // random manoeuvres, road roughness
  kMounting = 2,  // true mounting drawn around its mean
  kNominal = 3,   // nominal given to the estimator
  kVelocityWhite = 10,
  kGyroWhite = 11,
  kGyroBias = 12,
  kGyroBiasWalk = 13,
  kVelocityMarkov = 14,
};

// SplitMix64 finaliser: a bijective 64-bit mix.
std::uint64_t Mix64(std::uint64_t x);

// A 64-bit seed from the key (master, point, trial, purpose); distinct keys give unrelated seeds.
std::uint64_t StreamSeed(std::uint64_t master_seed, std::uint64_t point, std::uint64_t trial,
                         RandomPurpose purpose);

using RandomEngine = std::mt19937_64;
inline RandomEngine MakeStream(std::uint64_t master_seed, std::uint64_t point, std::uint64_t trial,
                               RandomPurpose purpose) {
  return RandomEngine(StreamSeed(master_seed, point, trial, purpose));
}

// Standard normal draws from one stream. The transform is written out here (Box-Muller on 53-bit
// uniforms) instead of std::normal_distribution, whose algorithm differs between standard
// libraries, so a (seed, purpose) gives the same numbers with any compiler. Each pair of engine
// outputs gives two draws; the draw sequence depends only on the stream's seed and on how many
// draws were taken before.
class NormalStream {
 public:
  NormalStream(std::uint64_t master_seed, std::uint64_t point, std::uint64_t trial,
               RandomPurpose purpose)
      : engine_(MakeStream(master_seed, point, trial, purpose)) {}
  explicit NormalStream(RandomEngine engine) : engine_(engine) {}

  double Next();  // one N(0, 1) draw

 private:
  RandomEngine engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace vfe::sim
