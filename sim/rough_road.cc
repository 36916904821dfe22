#include "sim/rough_road.h"

#include <cmath>
#include <utility>

namespace vfe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", OOPSLA
// 2014): a bijective mix, so distinct (seed, i, j) give independent-looking placements.
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double Unit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

}  // namespace

RoughRoad::RoughRoad(RoadTileFunction tile, double period_m, std::uint64_t seed)
    : tile_(std::move(tile)), period_m_(period_m), seed_(seed) {}

RoughRoad::Placement RoughRoad::PlacementAt(long long i, long long j) const {
  std::uint64_t h =
      Mix(seed_ ^ Mix(static_cast<std::uint64_t>(i) ^ Mix(static_cast<std::uint64_t>(j))));
  const double theta = 2.0 * kPi * Unit(h);
  h = Mix(h);
  const double ox = period_m_ * Unit(h);
  h = Mix(h);
  const double oy = period_m_ * Unit(h);
  return {std::cos(theta), std::sin(theta), ox, oy};
}

double RoughRoad::HeightAndSlope(double x, double y, double* dh_dx, double* dh_dy) const {
  const double u = x / kRoughRoadCellM, v = y / kRoughRoadCellM;
  const double fu = std::floor(u), fv = std::floor(v);
  const double a = u - fu, b = v - fv;
  const long long i0 = static_cast<long long>(fu), j0 = static_cast<long long>(fv);
  // The blending weights w_0 = cos(pi/2 s(a)), w_1 = sin(pi/2 s(a)) along x (index di) and y
  // (dj), with the smoothstep s(a) = 3 a^2 - 2 a^3, whose zero end slopes make every node's weight
  // continuously differentiable across the cell boundaries; and their derivatives.
  const double q = 0.5 * kPi;
  const double sa = a * a * (3.0 - 2.0 * a), sb = b * b * (3.0 - 2.0 * b);
  const double dsa = 6.0 * a * (1.0 - a) / kRoughRoadCellM,
               dsb = 6.0 * b * (1.0 - b) / kRoughRoadCellM;
  const double wx[2] = {std::cos(q * sa), std::sin(q * sa)};
  const double wy[2] = {std::cos(q * sb), std::sin(q * sb)};
  const double dwx[2] = {-q * dsa * wx[1], q * dsa * wx[0]};
  const double dwy[2] = {-q * dsb * wy[1], q * dsb * wy[0]};
  double h = 0.0, sx = 0.0, sy = 0.0;
  for (int di = 0; di < 2; ++di) {
    for (int dj = 0; dj < 2; ++dj) {
      const Placement p = PlacementAt(i0 + di, j0 + dj);
      // Tile coordinates R(theta) (x, y) + o and the tile's slopes turned back: grad_p = R^T
      // grad_q.
      const double tx = p.cos_theta * x - p.sin_theta * y + p.ox;
      const double ty = p.sin_theta * x + p.cos_theta * y + p.oy;
      double gx = 0.0, gy = 0.0;
      const double t = tile_(tx, ty, &gx, &gy);
      const double w = wx[di] * wy[dj];
      h += w * t;
      sx += dwx[di] * wy[dj] * t + w * (p.cos_theta * gx + p.sin_theta * gy);
      sy += wx[di] * dwy[dj] * t + w * (-p.sin_theta * gx + p.cos_theta * gy);
    }
  }
  *dh_dx = sx;
  *dh_dy = sy;
  return h;
}

}  // namespace vfe::sim
