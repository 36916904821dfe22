// The non-repeating rough road (sim/rough_road.h): its slopes are the derivatives of its height,
// it keeps the tile's height variance and (ISO 8608 class C) the class's profile PSD, it does not
// repeat with the tile's period, and its seed reproduces it.
#include "sim/rough_road.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "sim/iso8608_road.h"
#include "sim/mujoco_terrain.h"

namespace vfe::sim {
namespace {

RoughRoad Bumpy(std::uint64_t seed) {
  return RoughRoad(BumpyRoadHeightAndSlope, kBumpyRoadPeriodM, seed);
}

double Height(const RoughRoad& road, double x, double y) {
  double sx = 0.0, sy = 0.0;
  return road.HeightAndSlope(x, y, &sx, &sy);
}

TEST(RoughRoadTest, SlopesAreTheDerivativesOfTheHeight) {
  const RoughRoad road = Bumpy(1);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coordinate(-5000.0, 5000.0);
  for (int k = 0; k < 200; ++k) {
    // Every fourth point on a cell boundary, where the blending weights switch cells.
    double x = coordinate(rng), y = coordinate(rng);
    if (k % 4 == 0) x = kRoughRoadCellM * std::round(x / kRoughRoadCellM);
    double sx = 0.0, sy = 0.0;
    road.HeightAndSlope(x, y, &sx, &sy);
    const double h = 1e-5;
    EXPECT_NEAR(sx, (Height(road, x + h, y) - Height(road, x - h, y)) / (2.0 * h), 1e-7) << x;
    EXPECT_NEAR(sy, (Height(road, x, y + h) - Height(road, x, y - h)) / (2.0 * h), 1e-7) << y;
  }
}

// Along a 4 km line: the tile repeats after one period (correlation 1), the rough road does not.
TEST(RoughRoadTest, DoesNotRepeatWithTheTilesPeriod) {
  const RoughRoad road = Bumpy(2);
  double tile_same = 0.0, tile_sq = 0.0, same = 0.0, sq = 0.0;
  for (double x = 0.0; x < 4000.0; x += 0.5) {
    const double y = 0.3 * x + 11.0;
    const double t = BumpyRoadHeight(x, y), h = Height(road, x, y);
    tile_same += t * BumpyRoadHeight(x + kBumpyRoadPeriodM, y);
    tile_sq += t * t;
    same += h * Height(road, x + kBumpyRoadPeriodM, y);
    sq += h * h;
  }
  EXPECT_NEAR(tile_same / tile_sq, 1.0, 1e-9);
  EXPECT_LT(std::abs(same / sq), 0.1);
  EXPECT_NEAR(std::sqrt(sq / tile_sq), 1.0, 0.1);  // the blend keeps the tile's variance
}

// The ISO 8608 class C road's profile PSD (parallel lines 4096 m long, 1/16 m spacing) against
// G_d(n) in octave bands from 0.125 to 8 cycles/m: the blending changes the spectrum only at
// wavelengths near the cell length.
TEST(RoughRoadTest, IsoRoadKeepsTheClassPsd) {
  auto tile = std::make_shared<const Iso8608Road>('C', 42);
  const RoughRoad road([tile](double x, double y, double* sx,
                              double* sy) { return tile->HeightAndSlope(x, y, sx, sy); },
                       kIsoRoadPeriodM, 5);
  constexpr int kN = 65536;
  constexpr double kDx = 1.0 / 16.0;
  const double dn = 1.0 / (kN * kDx);
  Eigen::FFT<double> fft;
  std::vector<double> psd(kN / 2, 0.0), line(kN);
  std::vector<std::complex<double>> spectrum;
  const int lines = 8;
  for (int l = 0; l < lines; ++l) {
    for (int i = 0; i < kN; ++i) line[i] = Height(road, i * kDx, 150.0 * l);
    fft.fwd(spectrum, line);
    for (int k = 1; k < kN / 2; ++k)
      psd[k] += 2.0 * std::norm(spectrum[k] / double(kN)) / dn / lines;
  }
  for (double lo = 0.125; lo < 8.0; lo *= 2.0) {
    double measured = 0.0, expected = 0.0;
    for (int k = 1; k < kN / 2; ++k) {
      const double n = k * dn;
      if (n < lo || n >= 2.0 * lo) continue;
      measured += psd[k];
      expected += Iso8608Psd('C', n);
    }
    EXPECT_NEAR(measured / expected, 1.0, 0.15) << "band " << lo << "-" << 2 * lo << " cycles/m";
  }
}

TEST(RoughRoadTest, SeedReproducesTheRoad) {
  const RoughRoad a = Bumpy(7), a_again = Bumpy(7), b = Bumpy(8);
  double differ = 0.0;
  for (double x = 0.0; x < 500.0; x += 1.3) {
    EXPECT_EQ(Height(a, x, -x), Height(a_again, x, -x));
    differ = std::max(differ, std::abs(Height(a, x, -x) - Height(b, x, -x)));
  }
  EXPECT_GT(differ, 0.01);
}

}  // namespace
}  // namespace vfe::sim
