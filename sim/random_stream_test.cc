#include "sim/random_stream.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace vfe::sim {
namespace {

TEST(RandomStream, Mix64HasNoCollisionsOnConsecutiveInputs) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t x = 0; x < 100000; ++x) seen.insert(Mix64(x));
  EXPECT_EQ(seen.size(), 100000u);  // a bijection cannot collide; this catches a broken mix
}

TEST(RandomStream, DistinctKeysGiveDistinctSeeds) {
  std::set<std::uint64_t> seeds;
  int keys = 0;
  for (std::uint64_t master : {0ULL, 1ULL, 12345ULL}) {
    for (std::uint64_t point = 0; point < 10; ++point) {
      for (std::uint64_t trial = 0; trial < 50; ++trial) {
        for (RandomPurpose purpose :
             {RandomPurpose::kDrive, RandomPurpose::kMounting, RandomPurpose::kNominal,
              RandomPurpose::kVelocityWhite, RandomPurpose::kGyroWhite, RandomPurpose::kGyroBias,
              RandomPurpose::kGyroBiasWalk, RandomPurpose::kVelocityMarkov}) {
          seeds.insert(StreamSeed(master, point, trial, purpose));
          ++keys;
        }
      }
    }
  }
  EXPECT_EQ(seeds.size(), static_cast<std::size_t>(keys));
  // The key is ordered: swapping point and trial is a different stream.
  EXPECT_NE(StreamSeed(1, 2, 3, RandomPurpose::kDrive), StreamSeed(1, 3, 2, RandomPurpose::kDrive));
}

TEST(RandomStream, SameKeySameSequence) {
  NormalStream a(7, 1, 2, RandomPurpose::kGyroWhite), b(7, 1, 2, RandomPurpose::kGyroWhite);
  NormalStream c(7, 1, 3, RandomPurpose::kGyroWhite);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.Next();
    ASSERT_EQ(x, b.Next());
    differ += x != c.Next();
  }
  EXPECT_EQ(differ, 1000);
}

// Moments and tails of 10^6 draws against N(0, 1): standard errors 0.001 (mean), 0.0014
// (variance, sqrt(2 / n)), 0.0033 (E[x^4] / 3, sqrt(96 / n) / 3), 0.0002 (P(|x| > 2)); the
// tolerances are 4.5-7 of them.
TEST(RandomStream, NormalStreamIsStandardNormal) {
  NormalStream stream(2024, 0, 0, RandomPurpose::kVelocityWhite);
  const int n = 1000000;
  double s1 = 0, s2 = 0, s4 = 0, outside2 = 0, lag1 = 0, previous = 0;
  for (int i = 0; i < n; ++i) {
    const double x = stream.Next();
    ASSERT_TRUE(std::isfinite(x));
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
    outside2 += std::abs(x) > 2.0;
    lag1 += x * previous;  // includes the pairs made by one Box-Muller step
    previous = x;
  }
  EXPECT_NEAR(s1 / n, 0.0, 0.005);
  EXPECT_NEAR(s2 / n, 1.0, 0.007);
  EXPECT_NEAR(s4 / n / 3.0, 1.0, 0.015);
  EXPECT_NEAR(outside2 / n, 0.04550026, 0.001);
  EXPECT_NEAR(lag1 / n, 0.0, 0.005);
}

// Streams of different purposes, and of neighbouring trials, are uncorrelated (|r| < 5 / sqrt(n)).
TEST(RandomStream, DifferentKeysAreUncorrelated) {
  const int n = 200000;
  NormalStream a(1, 0, 0, RandomPurpose::kVelocityWhite), b(1, 0, 0, RandomPurpose::kGyroWhite),
      c(1, 0, 1, RandomPurpose::kVelocityWhite);
  double ab = 0, ac = 0;
  for (int i = 0; i < n; ++i) {
    const double x = a.Next();
    ab += x * b.Next();
    ac += x * c.Next();
  }
  EXPECT_NEAR(ab / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(ac / n, 0.0, 5 / std::sqrt(n));
}

}  // namespace
}  // namespace vfe::sim
