// The Monte Carlo engine of `vfe sweep`: every trial of every sweep point of an experiment, in
// parallel, into an HDF5 results file (experiments/results/results_file.h).
//
// Work is split into drive groups: trials [g * trials_per_drive, (g + 1) * trials_per_drive) of a
// point share one simulated drive, seeded by (master seed, point, g, kDrive); OpenMP threads take
// whole groups (dynamic schedule). Each trial draws its mounting (kMounting), its nominal
// (kNominal) and its IMU errors (sim::MakeImuLog) from streams of (master seed, point, trial,
// purpose), so a trial's result depends only on its key: any thread count and any shard split give
// the same rows. Each row is written once, into its final slot of the file (the shard's trials in
// (point, trial) order), so a finished file holds its rows sorted without a rewrite and the
// datasets are bit-identical too.
//
// Rows are written in batches by one thread at a time and the file is flushed after each batch. A
// cancel flag (set by SIGINT/SIGTERM in the CLI) stops new trials; the trials in flight finish and
// are written, so an interrupted file holds every completed trial (the slots of the others are not
// written yet and readers skip them), and a resumed run fills the rest.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "experiments/results/results_file.h"
#include "experiments/sweep/experiment_config.h"
#include "sim/drive.h"
#include "sim/imu_model.h"

namespace vfe::experiments {

struct RunProgress {
  std::int64_t done = 0;   // trials of this shard on disk (earlier runs included)
  std::int64_t total = 0;  // trials of this shard
  std::int64_t done_this_run = 0;
  double elapsed_s = 0.0;  // wall time of this run
};

struct RunOptions {
  std::string output_path;
  int threads = 0;  // 0: the OpenMP default (OMP_NUM_THREADS or the core count)
  // this process runs shard K of N (1-based): drive groups with index % N == K - 1
  int shard_index = 1;
  int shard_count = 1;
  // continue the file at output_path: skip its trials (it must be the same experiment)
  bool resume = false;
  // stop after this many new trials (>= 0), as if interrupted (tests)
  std::int64_t max_new_trials = -1;
  const std::atomic<bool>* cancel = nullptr;  // when it becomes true no new trial starts
  // called after each written batch, one call at a time
  std::function<void(const RunProgress&)> progress;
  int batch_rows = 64;            // rows per write at most...
  double flush_interval_s = 2.0;  // ... or this long after the previous write
};

struct RunSummary {
  std::int64_t trials_run = 0;      // in this run
  std::int64_t trials_in_file = 0;  // after this run
  std::int64_t trials_total = 0;    // of this shard
  bool complete = false;            // every trial of the experiment is in the file
  bool shard_complete = false;      // every trial of this shard is in the file
  bool interrupted = false;
  // The disk holding the file filled up: the run stopped before a write could fail, the file is
  // closed, valid and resumable (--resume), its rows in the order written.
  bool disk_full = false;
  std::int64_t free_bytes = -1;  // free bytes when it stopped
  int threads = 1;
  std::int64_t drives_simulated = 0;
  double wall_s = 0.0, cpu_s = 0.0;  // of this run (process CPU time)
  // summed over threads: simulating, making IMU logs, solving
  double drive_s = 0.0, imu_s = 0.0, solve_s = 0.0;
};

// --resume on a file that holds another experiment (resolved config, seed, trial count or shard
// differ).
struct ResumeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Runs (or resumes) the experiment. Throws ConfigError for a config the simulator rejects,
// std::runtime_error for file problems, ResumeError when --resume meets a file of a different
// experiment.
RunSummary RunExperiment(const Experiment& experiment, const RunOptions& options);

// Merges shard files of one experiment into `output_path` (sorted; complete when every trial is
// present). Throws std::runtime_error when the shards come from different experiments or disagree
// on a trial, IncompleteMergeError when trials are missing (unless allow_incomplete).
struct MergeOptions {
  bool allow_incomplete = false;  // write a partial merge (`complete` = 0) instead of refusing it
  // Write /trials as HDF5 virtual datasets that map the shard files' rows (in shard order) instead
  // of copying them (experiments/results/virtual_index.h); /points is computed as for a copy.
  bool virtual_index = false;
};
struct MergeSummary {
  std::int64_t trials = 0, trials_total = 0;
  bool complete = false;
};
// The shards do not hold every trial; what() lists the missing shards
// (experiments/sweep/shard_coverage.h).
struct IncompleteMergeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
MergeSummary MergeResults(const std::string& output_path,
                          const std::vector<std::string>& shard_paths,
                          const MergeOptions& options = {});

// The pieces of one trial, for tests and tools: the true mounting and the nominal of (point,
// trial).
// The mounting at the mean of every distribution (rpy and lever arm).
sim::Mounting MeanMounting(const MountingConfig& config);
sim::Mounting DrawTrueMounting(const MountingConfig& config, std::uint64_t master_seed,
                               std::uint64_t point, std::uint64_t trial);
// How well the point's nominal lever arm is known, per axis of B (EstimatorOptions::
// nominal_lever_arm_sigma_m): truth_plus_error, the RMS of its error; truth_mean, the truth's
// standard deviation; none, inf (not stated).
Eigen::Vector3d NominalLeverArmSigma(const PointConfig& config);
std::optional<sim::Mounting> DrawNominal(const PointConfig& config, const sim::Mounting& truth,
                                         std::uint64_t master_seed, std::uint64_t point,
                                         std::uint64_t trial);

// Provenance header of the results file of an experiment (version, git revision, date, config,
// sweep).
ResultsHeader MakeResultsHeader(const Experiment& experiment, int shard_index, int shard_count);

}  // namespace vfe::experiments
