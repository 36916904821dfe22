// Grade and crossfall as road properties (sim/road_slope.h): the named sloped terrains are the flat
// road with a slope, a slope adds to every terrain (planes, the bumpy and
// ISO 8608 roughness), MuJoCo's road plane is turned with it, and a car coasting up a grade loses
// the gravity component along the road.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/aero_drag.h"
#include "sim/drive_simulator.h"
#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_terrain.h"
#include "sim/mujoco_vehicle.h"

namespace vfe::sim {
namespace {

constexpr double kGravity = 9.81;

// The road heights and normals of two scenes agree at points all over a 200 m square (after
// `shift_z_m(x, y)` is added to the first).
template <typename Shift>
void ExpectSameRoad(const MujocoScene& a, const MujocoScene& b, Shift shift_z_m, double tol) {
  MjDataPtr da(mj_makeData(a.model.get())), db(mj_makeData(b.model.get()));
  for (double x = -100.0; x <= 100.0; x += 12.5) {
    for (double y = -100.0; y <= 100.0; y += 7.5) {
      const RoadPoint pa = a.road.At(da.get(), x, y), pb = b.road.At(db.get(), x, y);
      EXPECT_NEAR(pa.z_m + shift_z_m(x, y), pb.z_m, tol) << x << ", " << y;
      EXPECT_NEAR((pa.n_W - pb.n_W).norm(), 0.0, tol) << x << ", " << y;
    }
  }
}

// Terrain names in existing configs stay valid: `grade` is the flat road with a 6 % grade and
// `banked` the flat road with a crossfall of tan(4 deg) = 6.99 %. To 1e-5 m over 100 m: the
// terrain files' euler angles reach the plane's normal with single-precision rounding (4e-8).
// TerrainSlope, which the experiments' estimator considers, states those slopes.
TEST(RoadSlopeTest, NamedSlopedTerrainsAreTheFlatRoadWithASlope) {
  const auto none = [](double, double) { return 0.0; };
  EXPECT_NEAR(TerrainSlope("grade").grade_percent, 6.0, 1e-12);
  EXPECT_NEAR(TerrainSlope("banked").crossfall_percent, 100.0 * std::tan(4.0 * M_PI / 180.0), 1e-4);
  for (const char* terrain : {"grade", "banked"})
    ExpectSameRoad(*GetMujocoScene("car", terrain, 0.005),
                   *GetMujocoScene("car", "flat", 0.005, TerrainSlope(terrain)), none, 1e-5);
  for (const char* terrain : {"flat", "bumpy", "iso-a", "iso-d"})
    EXPECT_TRUE(TerrainSlope(terrain).IsLevel()) << terrain;
}

// A slope adds the plane s_x x + s_y y to the road of every terrain, and the normal tilts with it
// (the rough roads' normals: the sum of the slopes).
TEST(RoadSlopeTest, SlopeAddsToEveryTerrain) {
  const RoadSlope slope{4.0, -2.5};
  const auto plane = [&](double x, double y) { return slope.DzDx() * x + slope.DzDy() * y; };
  for (const char* terrain : {"flat", "banked", "bumpy", "iso-c"}) {
    SCOPED_TRACE(terrain);
    const auto level = GetMujocoScene("car", terrain, 0.005);
    const auto sloped = GetMujocoScene("car", terrain, 0.005, slope);
    MjDataPtr dl(mj_makeData(level->model.get())), ds(mj_makeData(sloped->model.get()));
    for (double x = -60.0; x <= 60.0; x += 3.7) {
      for (double y = -40.0; y <= 40.0; y += 2.9) {
        const RoadPoint pl = level->road.At(dl.get(), x, y), ps = sloped->road.At(ds.get(), x, y);
        ASSERT_NEAR(ps.z_m, pl.z_m + plane(x, y), 1e-9) << x << ", " << y;
        // Slopes from the normals: dz/dx = -n_x / n_z.
        EXPECT_NEAR(-ps.n_W.x() / ps.n_W.z(), -pl.n_W.x() / pl.n_W.z() + slope.DzDx(), 1e-9);
        EXPECT_NEAR(-ps.n_W.y() / ps.n_W.z(), -pl.n_W.y() / pl.n_W.z() + slope.DzDy(), 1e-9);
      }
    }
  }
}

// MuJoCo's road plane (what a viewer shows and any MuJoCo contact would meet) is the tyres' road.
TEST(RoadSlopeTest, MujocoRoadPlaneIsTurnedWithTheSlope) {
  const auto scene = GetMujocoScene("car", "banked", 0.005, RoadSlope{-5.0, 3.0});
  const mjModel* m = scene->model.get();
  MjDataPtr data(mj_makeData(m));
  mj_forward(m, data.get());
  const int geom = mj_name2id(m, mjOBJ_GEOM, "road");
  const mjtNum* R = data->geom_xmat + 9 * geom;
  const Eigen::Vector3d n_geom(R[2], R[5], R[8]);
  const Eigen::Vector3d p_geom(data->geom_xpos[3 * geom], data->geom_xpos[3 * geom + 1],
                               data->geom_xpos[3 * geom + 2]);
  for (double x : {-50.0, 0.0, 80.0}) {
    for (double y : {-30.0, 10.0}) {
      const RoadPoint r = scene->road.At(data.get(), x, y);
      EXPECT_NEAR((r.n_W - n_geom).norm(), 0.0, 1e-12);
      EXPECT_NEAR(n_geom.dot(Eigen::Vector3d(x, y, r.z_m) - p_geom), 0.0, 1e-9);
    }
  }
}

// Speed of Vo along the car's x axis after a coast of `coast_s` from 15 m/s with the wheels free
// and the steering straight, heading +x; also the mean speed.
struct Coast {
  double v_end_mps = 0.0, v_mean_mps = 0.0, v2_mean_m2ps2 = 0.0;
};
Coast CoastFrom15Mps(const MujocoScene& scene, double coast_s) {
  const mjModel* m = scene.model.get();
  MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();
  PlaceVehicle(scene, d, 0.0, 0.0, 0.0, 0.0, 0.0);
  SettleVehicle(scene, d, 2.0, 0.0, 0.0);
  LaunchVehicle(scene, d, 15.0, 0.0);
  const WheelTorques free_wheels;
  const long steps = std::lround(coast_s / m->opt.timestep);
  Coast c;
  for (long i = 0; i < steps; ++i) {
    StepVehicle(scene, d, free_wheels);
    mj_forward(m, d);
    c.v_end_mps = ReadVehicleState(m, d, scene.vehicle).v_V.x();
    c.v_mean_mps += c.v_end_mps / steps;
    c.v2_mean_m2ps2 += c.v_end_mps * c.v_end_mps / steps;
  }
  return c;
}

// Coasting up a 8 % grade, the car decelerates by g sin(theta) more than on the flat road, less the
// share of the wheels' spin inertia (m + 4 I_spin / r^2 is accelerated), corrected for the wheel
// bearings' viscous drag and the aerodynamic drag (sim/aero_drag.h) at the lower mean speed.
// Within 2 %: the grade force is m g sin(theta).
TEST(RoadSlopeTest, CoastingUpAGradeLosesTheGravityComponent) {
  const auto flat = GetMujocoScene("car", "flat", 0.005);
  const auto grade = GetMujocoScene("car", "flat", 0.005, RoadSlope{8.0, 0.0});
  const double coast_s = 3.0;
  const Coast on_flat = CoastFrom15Mps(*flat, coast_s), on_grade = CoastFrom15Mps(*grade, coast_s);
  const mjModel* m = flat->model.get();
  const VehicleModelInfo& v = flat->vehicle;
  const double mass = m->body_subtreemass[v.chassis_body];
  // The rolling radius: the loaded radius at the static load.
  const double r = v.tyre.unloaded_radius_m - mass * kGravity / 4.0 / v.tyre.vertical_stiffness_npm;
  double spin_inertia = 0.0, bearing_damping = 0.0;
  for (int w = 0; w < kNumWheels; ++w) {
    spin_inertia += m->body_inertia[3 * v.wheel_body[w] + 1];
    bearing_damping += m->dof_damping[v.spin_qvel[w]];
  }
  const double theta = std::atan(0.08);
  const double drag_n = bearing_damping / (r * r) * (on_flat.v_mean_mps - on_grade.v_mean_mps) +
                        0.5 * kAirDensityKgpm3 * v.params.drag_area_m2 *
                            (on_flat.v2_mean_m2ps2 - on_grade.v2_mean_m2ps2);
  const double expected_mps2 =
      (mass * kGravity * std::sin(theta) - drag_n) / (mass + spin_inertia / (r * r));
  const double measured_mps2 = (on_flat.v_end_mps - on_grade.v_end_mps) / coast_s;
  EXPECT_NEAR(measured_mps2 / expected_mps2, 1.0, 0.02)
      << "measured " << measured_mps2 << " m/s^2, expected " << expected_mps2;
  RecordProperty("grade_deceleration_ratio", std::to_string(measured_mps2 / expected_mps2));
}

// A sloped drive is reproducible: the same config and seed give the same drive, and the slope
// changes it.
TEST(RoadSlopeTest, SlopedDrivesAreReproducible) {
  DriveConfig c;
  c.duration_s = 3.0;
  c.terrain = "iso-b";
  c.road = RoadSlope{3.0, -2.0};
  const Drive a = SimulateDrive(c, 7), b = SimulateDrive(c, 7);
  ASSERT_EQ(a.states.size(), b.states.size());
  for (std::size_t i = 0; i < a.states.size(); ++i) {
    ASSERT_EQ(a.states[i].p_WVo_W, b.states[i].p_WVo_W) << i;
    ASSERT_EQ(a.states[i].v_V, b.states[i].v_V) << i;
  }
  c.road = RoadSlope{};
  const Drive level = SimulateDrive(c, 7);
  EXPECT_GT((level.states.back().p_WVo_W - a.states.back().p_WVo_W).norm(), 0.01);
}

TEST(RoadSlopeTest, SlopesBeyondThirtyPercentAreRefusedWithTheirKey) {
  DriveConfig c;
  c.road.grade_percent = 31.0;
  try {
    SimulateDrive(c, 1);
    FAIL() << "no error";
  } catch (const DriveConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("road.grade_percent = 31"), std::string::npos) << e.what();
  }
  c.road = RoadSlope{0.0, -40.0};
  EXPECT_THROW(SimulateDrive(c, 1), DriveConfigError);
}

}  // namespace
}  // namespace vfe::sim
