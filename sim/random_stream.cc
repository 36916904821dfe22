#include "sim/random_stream.h"

namespace vfe::sim {

std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t StreamSeed(std::uint64_t master_seed, std::uint64_t point, std::uint64_t trial, RandomPurpose purpose) {
  std::uint64_t h = Mix64(master_seed);
  h = Mix64(h ^ point);
  h = Mix64(h ^ trial);
  return Mix64(h ^ static_cast<std::uint64_t>(purpose));
}

}  // namespace vfe::sim
