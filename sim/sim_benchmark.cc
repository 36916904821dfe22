// Benchmarks of the simulation (issue 4, "Performance"):
//  - BM_SimulateDrive: whole MuJoCo drives (settle + lead-in + recorded drive); counters
//  `real_time_factor`
//    (simulated seconds per wall second) and `us_per_step` (wall time per physics step, everything
//    included).
//  - BM_PhysicsStep: one mj_step of the rolling reference car, MuJoCo alone.
//  - BM_ImuLogFromStoredDrive: one Monte Carlo trial's IMU data made from a stored drive (mounting
//  + sensor errors),
//    the cost that trials differing only in mounting or noise pay instead of a simulation.
#include <benchmark/benchmark.h>

#include "sim/drive_simulator.h"
#include "sim/imu_model.h"
#include "sim/mujoco_drive.h"
#include "sim/mujoco_model_cache.h"
#include "sim/mujoco_vehicle.h"

namespace vfe::sim {
namespace {

DriveConfig ReferenceDrive(const std::string& vehicle, const std::string& terrain,
                           const std::string& manoeuvre) {
  DriveConfig c;  // defaults: dt 5 ms, 100 Hz samples, figure-eight 10 m/s R 25 m
  c.vehicle = vehicle;
  c.terrain = terrain;
  c.manoeuvre.name = manoeuvre;
  c.duration_s = 60.0;
  return c;
}

void BM_SimulateDrive(benchmark::State& state, const std::string& vehicle,
                      const std::string& terrain, const std::string& manoeuvre) {
  const DriveConfig config = ReferenceDrive(vehicle, terrain, manoeuvre);
  SimulateDrive(config, 1);  // load the model outside the timing
  for (auto _ : state) benchmark::DoNotOptimize(SimulateDrive(config, 1));
  const double simulated_s = config.duration_s + kSettleS + kLeadInS;
  state.counters["real_time_factor"] =
      benchmark::Counter(simulated_s, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["us_per_step"] = benchmark::Counter(
      simulated_s / config.timestep_s * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_SimulateDrive, car_flat_figure_eight, "car", "flat", "figure-eight")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateDrive, car_flat_random, "car", "flat", "random")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateDrive, car_banked_lane_change, "car", "banked", "lane-change")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateDrive, car_bumpy_figure_eight, "car", "bumpy", "figure-eight")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateDrive, suv_flat_figure_eight, "suv", "flat", "figure-eight")
    ->Unit(benchmark::kMillisecond);

void BM_PhysicsStep(benchmark::State& state) {
  const auto scene = GetMujocoScene("car", "flat", 0.005);
  const mjModel* m = scene->model.get();
  MjDataPtr data(mj_makeData(m));
  PlaceVehicle(*scene, data.get(), 0.0, 0.0, 0.0, 0.0, 0.0);
  SettleVehicle(*scene, data.get(), 2.0, 0.0, 0.0);
  LaunchVehicle(*scene, data.get(), 10.0, 0.0);
  for (auto _ : state) mj_step(m, data.get());  // straight rolling on a plane: no path, no warnings
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

void BM_ImuLogFromStoredDrive(benchmark::State& state) {
  const Drive drive = SimulateDrive(ReferenceDrive("car", "flat", "figure-eight"), 1);
  Mounting mounting;
  mounting.l_B = Eigen::Vector3d(-1.2, 0.3, -0.8);
  const ImuErrorModel errors;  // defaults: white noise on velocity and gyro at 100 Hz
  std::uint64_t trial = 0;
  for (auto _ : state) benchmark::DoNotOptimize(MakeImuLog(drive, mounting, errors, 1, 0, trial++));
  state.counters["drive_s_per_s"] =
      benchmark::Counter(drive.states.back().t, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ImuLogFromStoredDrive)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vfe::sim

BENCHMARK_MAIN();
