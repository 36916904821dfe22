// The MJCF models: they compile for every vehicle x terrain, carry the vehicle frame where
// CONVENTIONS.md puts Vo, rest on the suspension at its design deflection, touch the road with one
// contact per tyre, and the bumpy road is the function the code says it is.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_terrain.h"
#include "sim/mujoco_vehicle.h"
#include "sim/tyre_forces.h"

namespace vfe::sim {
namespace {

const char* const kVehicles[] = {"car", "suv"};
const char* const kTerrains[] = {"flat", "banked", "grade", "bumpy"};

TEST(MujocoModelTest, EverySceneCompilesWithItsVehicleFrame) {
  for (const char* vehicle : kVehicles) {
    for (const char* terrain : kTerrains) {
      SCOPED_TRACE(std::string(vehicle) + " on " + terrain);
      const auto scene = GetMujocoScene(vehicle, terrain, 0.005);
      ASSERT_NE(scene->model, nullptr);
      EXPECT_DOUBLE_EQ(scene->model->opt.timestep, 0.005);
      EXPECT_EQ(scene->model->opt.cone, mjCONE_ELLIPTIC);
      EXPECT_GE(scene->vehicle.vehicle_frame_site, 0);
      // Vo is the rear-axle centre: the rear wheels sit symmetrically at x = 0 relative to it.
      const auto& p = scene->vehicle.p_VoWheel_V;
      EXPECT_DOUBLE_EQ(p[kRearLeft].x(), 0.0);
      EXPECT_DOUBLE_EQ(p[kRearLeft].y(), -p[kRearRight].y());
      EXPECT_NEAR(p[kFrontLeft].x() - p[kRearLeft].x(), scene->vehicle.params.wheelbase_m, 1e-12);
      EXPECT_NEAR(p[kFrontLeft].y() - p[kFrontRight].y(), scene->vehicle.params.track_m, 1e-12);
      // Wheel centres at static ride height are one loaded tyre radius (radius - 14/15 mm
      // deflection) above Vo.
      EXPECT_NEAR(p[kRearLeft].z(), scene->vehicle.params.wheel_radius_m - 0.0145, 0.001);
      EXPECT_EQ(scene->vehicle.terrain_tile_mocap >= 0, std::string(terrain) == "bumpy");
    }
  }
}

TEST(MujocoModelTest, SceneIsLoadedOnceAndSharedAcrossThreads) {
  std::vector<const MujocoScene*> seen(4, nullptr);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&seen, i] { seen[i] = GetMujocoScene("car", "flat", 0.004).get(); });
  }
  for (auto& t : threads) t.join();
  for (int i = 1; i < 4; ++i) EXPECT_EQ(seen[i], seen[0]);
  EXPECT_NE(GetMujocoScene("car", "flat", 0.002).get(),
            seen[0]);  // the timestep is part of the key
}

TEST(MujocoModelTest, UnknownVehicleFileFailsWithItsPath) {
  try {
    GetMujocoScene("no_such_vehicle", "flat", 0.005);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_vehicle.xml"), std::string::npos) << e.what();
  }
}

// CONVENTIONS.md: MuJoCo quaternions are (w, x, y, z), as Eigen's constructor takes them (coeffs()
// is x, y, z, w).
TEST(MujocoModelTest, QuaternionConventionMatchesEigen) {
  const auto scene = GetMujocoScene("car", "flat", 0.005);
  MjDataPtr data(mj_makeData(scene->model.get()));
  mjtNum* q = data->qpos + scene->vehicle.free_qpos + 3;
  const Eigen::Quaterniond expected =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()));
  q[0] = expected.w();
  q[1] = expected.x();
  q[2] = expected.y();
  q[3] = expected.z();
  mj_forward(scene->model.get(), data.get());
  const VehicleState s = ReadVehicleState(scene->model.get(), data.get(), scene->vehicle);
  EXPECT_LT((s.R_WV - expected.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-12);
}

class SettledCarTest : public ::testing::TestWithParam<const char*> {};

// After settling, Vo (the site) is at road height and the car rests at its design static deflection
// (springref), carried by the tyre model alone: MuJoCo makes no contacts (the tyre geoms collide
// with nothing, sim/tyre_forces.h), and the four tyre loads add up to the vehicle's weight.
TEST_P(SettledCarTest, RestsOnItsTyresAtDesignRideHeight) {
  const auto scene = GetMujocoScene(GetParam(), "flat", 0.005);
  const mjModel* m = scene->model.get();
  MjDataPtr data(mj_makeData(m));
  PlaceVehicle(*scene, data.get(), 3.0, -2.0, 0.7, 0.0, 0.0);
  SettleVehicle(*scene, data.get(), 3.0, 0.0, 0.0);
  mj_forward(m, data.get());
  const VehicleState s = ReadVehicleState(m, data.get(), scene->vehicle);
  // Vo at road height: the site sits one static tyre deflection above the unloaded-tyre bottom
  // (models/README.md).
  EXPECT_NEAR(s.p_WVo_W.z(), 0.0, 0.001);
  EXPECT_NEAR(s.p_WVo_W.x(), 3.0, 0.02);
  EXPECT_NEAR(s.p_WVo_W.y(), -2.0, 0.02);
  EXPECT_LT(s.v_V.norm(), 1e-3);
  EXPECT_LT(s.w_V.norm(), 1e-3);
  // Level: pitch and roll below 0.1 deg (front/rear tyre penetrations differ by a millimetre or
  // so).
  EXPECT_LT(std::abs(s.R_WV(2, 0)), 2e-3);
  EXPECT_LT(std::abs(s.R_WV(2, 1)), 2e-3);
  for (int w = 0; w < kNumWheels; ++w) {
    EXPECT_NEAR(data->qpos[scene->vehicle.susp_qpos[w]], 0.0, 0.01) << "wheel " << w;
  }
  EXPECT_EQ(data->ncon, 0);
  std::array<TyreState, kNumWheels> tyres;
  mj_step1(m, data.get());
  ApplyTyreForces(m, data.get(), scene->vehicle, scene->road, m->opt.timestep, &tyres);
  double load = 0.0;
  for (const TyreState& t : tyres) load += t.fz_n;
  // Weight from the model's own masses and gravity; 0.5 % for the residual heave velocity.
  const double weight = mj_getTotalmass(m) * -m->opt.gravity[2];
  EXPECT_NEAR(load, weight, 0.005 * weight);
}

INSTANTIATE_TEST_SUITE_P(Vehicles, SettledCarTest, ::testing::Values("car", "suv"));

// The bumpy road under the tyres: 25 mm RMS about the plane, its normal the gradient of its
// height, and it does not repeat with the tile's period (sim/rough_road.h).
TEST(MujocoTerrainTest, BumpyRoadIsTheNonRepeatingUndulatingRoad) {
  const auto scene = GetMujocoScene("car", "bumpy", 0.005);
  MjDataPtr data(mj_makeData(scene->model.get()));
  const int tile = scene->vehicle.terrain_tile_mocap;
  ASSERT_GE(tile, 0);
  data->mocap_pos[3 * tile] = 5.0;
  data->mocap_pos[3 * tile + 1] = -7.0;
  double sum_sq = 0.0, sum_shifted = 0.0, max_normal_error = 0.0;
  int n = 0;
  for (double x = -400.0; x <= 400.0; x += 3.7) {
    for (double y = -400.0; y <= 400.0; y += 29.0) {
      const RoadPoint p = scene->road.At(data.get(), x, y);
      const double h = 1e-4;
      const double sx =
          (scene->road.At(data.get(), x + h, y).z_m - scene->road.At(data.get(), x - h, y).z_m) /
          (2.0 * h);
      const double sy =
          (scene->road.At(data.get(), x, y + h).z_m - scene->road.At(data.get(), x, y - h).z_m) /
          (2.0 * h);
      const Eigen::Vector3d n_fd = Eigen::Vector3d(-sx, -sy, 1.0).normalized();
      max_normal_error = std::max(max_normal_error, (p.n_W - n_fd).norm());
      sum_sq += p.z_m * p.z_m;
      sum_shifted += p.z_m * scene->road.At(data.get(), x + kBumpyRoadPeriodM, y).z_m;
      ++n;
    }
  }
  EXPECT_LT(max_normal_error, 1e-6);
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.025, 0.005);  // RMS of the road, 25 mm by design
  EXPECT_LT(std::abs(sum_shifted / sum_sq), 0.15);   // one tile period on: uncorrelated
}

// The engine's warning counters become an exception (an inline model with room for one contact
// only).
TEST(MujocoWarningTest, ContactOverflowThrows) {
  const char* xml = R"(<mujoco><size nconmax="1"/><worldbody><geom type="plane" size="1 1 1"/>
    <body pos="0 0 0.1"><joint type="free"/><geom type="box" size="0.2 0.2 0.2"/></body></worldbody></mujoco>)";
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  ASSERT_EQ(mj_makeEmptyFileVFS(vfs.get(), "box.xml", static_cast<int>(std::strlen(xml))), 0);
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "box.xml")], xml, std::strlen(xml));
  char error[512];
  MjModelPtr m(mj_loadXML("box.xml", vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  ASSERT_NE(m, nullptr) << error;
  MjDataPtr d(mj_makeData(m.get()));
  mj_step(m.get(), d.get());
  EXPECT_THROW(ThrowOnMujocoWarning(d.get(), "box test"), std::runtime_error);
}

}  // namespace
}  // namespace vfe::sim
