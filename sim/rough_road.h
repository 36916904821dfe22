// A road roughness that does not repeat, made from one periodic tile (the ISO 8608 tile of
// sim/iso8608_road.h, the undulating road of sim/mujoco_terrain.h).
//
// Why: a periodic tile repeats under a straight drive every period (64 m: 6.4 s at 10 m/s), and a
// few plane waves repeat their direction everywhere, so the NHC violations a rough road causes
// would not average out over a drive as they do on a real road: on the 64 m tile the estimator's
// lever-arm error across drives was 3-8 times the sigma that the HAC covariance (correctly, for a
// road whose roughness is a stationary random field) reports.
//
// Construction (overlap-add of randomly placed copies, as in texture synthesis): a square grid of
// nodes kRoughRoadCellM apart; node (i, j) carries a copy of the tile turned by an angle theta_ij
// and shifted by o_ij, both uniform and drawn from a hash of (seed, i, j), so every stretch of road
// is a different, independently oriented piece of the tile. Between nodes the copies are blended
// with the weights w_i(a) w_j(b), w_0(a) = cos(pi s(a) / 2), w_1(a) = sin(pi s(a) / 2) (a the
// fractional cell coordinate, s(a) = 3 a^2 - 2 a^3): sum w^2 = 1, so the height's variance (and,
// for wavelengths well below the cell, its spectrum) is the tile's, and every weight is
// continuously differentiable, so the slopes are continuous:
//   h(p) = sum_ij w_i(a) w_j(b) T(R(theta_ij) p + o_ij).
// The tile is isotropic, so turned copies have the same statistics; wavelengths near and above
// the cell length lose some power to the blending (docs/vehicle_dynamics.md, "Rough roads").
#pragma once

#include <cstdint>
#include <functional>

namespace vfe::sim {

inline constexpr double kRoughRoadCellM = 32.0;
// A drive starts at a point of the road drawn uniformly from a square of this side
// (sim/mujoco_drive.cc): about 10^5 different cells, so different drives see different road.
inline constexpr double kRoughRoadOriginRangeM = 10000.0;

// Height of a periodic tile at (x, y) and its slopes dh/dx, dh/dy.
using RoadTileFunction = std::function<double(double x, double y, double* dh_dx, double* dh_dy)>;

class RoughRoad {
 public:
  // `period_m`: the tile's period (the shifts o_ij are uniform over one period in x and y).
  RoughRoad(RoadTileFunction tile, double period_m, std::uint64_t seed);

  // Height above the road's mean at (x, y) (road coordinates, m) and its slopes.
  double HeightAndSlope(double x, double y, double* dh_dx, double* dh_dy) const;

 private:
  struct Placement {
    double cos_theta, sin_theta, ox, oy;
  };
  Placement PlacementAt(long long i, long long j) const;

  RoadTileFunction tile_;
  double period_m_;
  std::uint64_t seed_;
};

}  // namespace vfe::sim
