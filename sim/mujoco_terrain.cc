#include "sim/mujoco_terrain.h"

#include <cmath>
#include <random>
#include <vector>

namespace vfe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRoadRmsM = 0.025;

struct PlaneWave {
  double kx = 0.0, ky = 0.0;  // wave numbers, rad/m (integer multiples of 2 pi / period: periodic)
  double amplitude_m = 0.0;
  double phase_rad = 0.0;
};

// A fixed set of waves (fixed generator seed: the road is part of the model, the same on every
// run).
std::vector<PlaneWave> MakeWaves() {
  std::mt19937_64 rng(0x5eedb0adULL);
  std::uniform_int_distribution<int> index(-16, 16);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  std::vector<PlaneWave> waves;
  double sum_sq = 0.0;
  while (waves.size() < 24) {
    const int nx = index(rng), ny = index(rng);
    const double n = std::hypot(nx, ny);
    if (n < 2.0 || n > 16.0) continue;  // wavelengths 64/16 = 4 m to 64/2 = 32 m
    PlaneWave w;
    w.kx = 2.0 * kPi * nx / kBumpyRoadPeriodM;
    w.ky = 2.0 * kPi * ny / kBumpyRoadPeriodM;
    w.amplitude_m = kBumpyRoadPeriodM / n;  // amplitude proportional to wavelength (scaled below)
    w.phase_rad = phase(rng);
    sum_sq += 0.5 * w.amplitude_m * w.amplitude_m;
    waves.push_back(w);
  }
  const double scale = kRoadRmsM / std::sqrt(sum_sq);
  for (PlaneWave& w : waves) w.amplitude_m *= scale;
  return waves;
}

const std::vector<PlaneWave>& Waves() {
  static const std::vector<PlaneWave> waves = MakeWaves();
  return waves;
}

}  // namespace

double BumpyRoadHeight(double x, double y) {
  double h = 0.0;
  for (const PlaneWave& w : Waves())
    h += w.amplitude_m * std::cos(w.kx * x + w.ky * y + w.phase_rad);
  return h;
}

double BumpyRoadHeightAndSlope(double x, double y, double* dh_dx, double* dh_dy) {
  double h = 0.0, sx = 0.0, sy = 0.0;
  for (const PlaneWave& w : Waves()) {
    const double phase = w.kx * x + w.ky * y + w.phase_rad;
    h += w.amplitude_m * std::cos(phase);
    const double slope = -w.amplitude_m * std::sin(phase);
    sx += slope * w.kx;
    sy += slope * w.ky;
  }
  *dh_dx = sx;
  *dh_dy = sy;
  return h;
}

bool IsKnownTerrain(const std::string& name) {
  return name == "flat" || name == "banked" || name == "grade" || name == "bumpy" ||
         name == "iso-a" || name == "iso-b" || name == "iso-c" || name == "iso-d";
}

bool IsRoughTerrain(const std::string& name) {
  return name == "bumpy" || name == "iso-a" || name == "iso-b" || name == "iso-c" ||
         name == "iso-d";
}

RoadSlope TerrainSlope(const std::string& name) {
  if (name == "grade") return {6.0, 0.0};
  if (name == "banked") return {0.0, 100.0 * std::tan(0.0698132)};  // the file's euler angle
  return {};
}

void TiltRoad(mjModel* m, const RoadSlope& slope) {
  const int geom = mj_name2id(m, mjOBJ_GEOM, "road");
  if (slope.IsLevel() || geom < 0 || m->geom_type[geom] != mjGEOM_PLANE) return;
  // The plane's own slopes from its normal (the frame's z axis), plus the added ones.
  mjtNum R[9];
  mju_quat2Mat(R, m->geom_quat + 4 * geom);
  const double nx = R[2], ny = R[5], nz = R[8];
  const double sx = -nx / nz + slope.DzDx(), sy = -ny / nz + slope.DzDy();
  mjtNum n[3] = {-sx, -sy, 1.0};
  mju_normalize3(n);
  // The shortest rotation from +z to n: about z x n = (-n_y, n_x, 0) by acos(n_z).
  mjtNum axis[3] = {-n[1], n[0], 0.0};
  const double sin_angle = mju_normalize3(axis);
  mjtNum* q = m->geom_quat + 4 * geom;
  if (sin_angle < 1e-15) {
    q[0] = 1.0;
    q[1] = q[2] = q[3] = 0.0;
  } else {
    mju_axisAngle2Quat(q, axis, std::atan2(sin_angle, n[2]));
  }
  // The added plane is zero at W's origin, so the point of the geom rises by its value there.
  mjtNum* p = m->geom_pos + 3 * geom;
  p[2] += slope.DzDx() * p[0] + slope.DzDy() * p[1];
}

}  // namespace vfe::sim
