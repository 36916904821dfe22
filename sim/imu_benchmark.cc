// The cost of one Monte Carlo trial's IMU data made from a stored drive, against simulating the
// drive (issue 4, "Performance"). Trials that differ only in mounting or noise reuse the motion,
// which is exact because the IMU is massless. Reference: the car on flat, figure-eight 10 m/s
// R 25 m, 60 s recorded at 100 Hz.
//   BM_SimulateReferenceDrive  the MuJoCo drive (settle + lead-in + recording; model load excluded)
//   BM_SimulateKinematicDrive  the kinematic control case of the same length
//   BM_IdealImuLog             the mounting alone (rigid-body kinematics)
//   BM_TrialFromStoredDrive    MakeImuLog with the default errors (white velocity and gyro noise),
//                              with every error source on (plus a time offset and 50 Hz output),
//                              and with errors disabled
// Counter `fraction_of_simulation`: the wall time of one iteration over the wall time of one
// simulation of the reference drive, measured once in the same process.
#include <benchmark/benchmark.h>

#include <chrono>

#include "sim/drive_simulator.h"
#include "sim/imu_model.h"
#include "sim/kinematic_drive.h"

namespace vfe::sim {
namespace {

using Clock = std::chrono::steady_clock;

DriveConfig ReferenceConfig() {
  DriveConfig config;  // defaults: car, flat, dt 5 ms, 100 Hz samples, 10 m/s, R 25 m
  config.manoeuvre.name = "figure-eight";
  config.duration_s = 60.0;
  return config;
}

// One drive and the wall time it took, shared by the benchmarks below.
struct StoredDrive {
  Drive drive;
  double simulate_s = 0.0;
};

const StoredDrive& ReferenceDrive() {
  static const StoredDrive stored = [] {
    SimulateDrive(ReferenceConfig(), 1);  // load and compile the model outside the timing
    StoredDrive s;
    const Clock::time_point start = Clock::now();
    s.drive = SimulateDrive(ReferenceConfig(), 1);
    s.simulate_s = std::chrono::duration<double>(Clock::now() - start).count();
    return s;
  }();
  return stored;
}

// Wall time per iteration since `start`, over the wall time of one simulation of the drive.
void SetFractionOfSimulation(benchmark::State& state, Clock::time_point start) {
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  state.counters["fraction_of_simulation"] =
      elapsed_s / static_cast<double>(state.iterations()) / ReferenceDrive().simulate_s;
}

Mounting TestMounting() {
  Mounting mounting;
  mounting.R_VB << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // IMU x-axis to the vehicle's left (yaw +90 deg)
  mounting.l_B = Eigen::Vector3d(-1.2, 0.3, -0.8);
  return mounting;
}

void BM_SimulateReferenceDrive(benchmark::State& state) {
  ReferenceDrive();
  const Clock::time_point start = Clock::now();
  for (auto _ : state) benchmark::DoNotOptimize(SimulateDrive(ReferenceConfig(), 1));
  SetFractionOfSimulation(state, start);  // ~1: a check of the stored measurement
}
BENCHMARK(BM_SimulateReferenceDrive)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_SimulateKinematicDrive(benchmark::State& state) {
  DriveConfig config = ReferenceConfig();
  config.backend = "kinematic";
  ReferenceDrive();
  const Clock::time_point start = Clock::now();
  for (auto _ : state) benchmark::DoNotOptimize(SimulateKinematicDrive(config));
  SetFractionOfSimulation(state, start);
}
BENCHMARK(BM_SimulateKinematicDrive)->Unit(benchmark::kMillisecond);

void BM_IdealImuLog(benchmark::State& state) {
  const Drive& drive = ReferenceDrive().drive;
  const Mounting mounting = TestMounting();
  const Clock::time_point start = Clock::now();
  for (auto _ : state) benchmark::DoNotOptimize(IdealImuLog(drive, mounting));
  SetFractionOfSimulation(state, start);
}
BENCHMARK(BM_IdealImuLog)->Unit(benchmark::kMillisecond);

void BM_TrialFromStoredDrive(benchmark::State& state, ImuErrorModel errors) {
  const Drive& drive = ReferenceDrive().drive;
  const Mounting mounting = TestMounting();
  std::uint64_t trial = 0;
  const Clock::time_point start = Clock::now();
  for (auto _ : state) {
    benchmark::DoNotOptimize(MakeImuLog(drive, mounting, errors, 1, 0, trial++));
  }
  SetFractionOfSimulation(state, start);
}

ImuErrorModel EveryError() {
  ImuErrorModel e;
  e.rate_hz = 50.0;
  e.gyro_bias_sigma_radps = 1e-3;
  e.gyro_bias_walk_radps_per_sqrt_s = 1e-5;
  e.velocity_markov_sigma_mps = 0.02;
  e.velocity_markov_tau_s = 10.0;
  e.time_offset_s = 0.013;
  return e;
}

ImuErrorModel Disabled() {
  ImuErrorModel e;
  e.enabled = false;
  return e;
}

BENCHMARK_CAPTURE(BM_TrialFromStoredDrive, default_errors, ImuErrorModel())
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrialFromStoredDrive, every_error, EveryError())
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrialFromStoredDrive, errors_disabled, Disabled())
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vfe::sim

BENCHMARK_MAIN();
