#include "experiments/sweep/monte_carlo.h"

#include <omp.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "estimator/rotation.h"
#include "experiments/io/build_info.h"
#include "experiments/io/disk_space.h"
#include "experiments/results/point_statistics.h"
#include "experiments/results/virtual_index.h"
#include "experiments/results/whole_results_file.h"
#include "experiments/sweep/shard_coverage.h"
#include "sim/drive_simulator.h"
#include "sim/random_stream.h"

namespace vfe::experiments {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

bool FileExists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

DriveExample MakeDriveExample(const sim::Drive& drive) {
  DriveExample ex;
  ex.description = drive.description;
  const std::size_t stride = std::max<std::size_t>(1, drive.states.size() / 20000 + 1);
  for (std::size_t i = 0; i < drive.states.size(); i += stride) {
    const sim::VehicleState& s = drive.states[i];
    ex.t.push_back(s.t);
    ex.speed_mps.push_back(s.v_V.norm());
    ex.w_V.push_back(s.w_V);
    ex.nhc_violation_mps.emplace_back(s.v_V.y(), s.v_V.z());
  }
  return ex;
}

struct Group {
  std::int64_t point = 0, drive = 0;
  std::int64_t begin = 0, end = 0;  // its trials [begin, end) (some may be done already)
};

// The drive groups of one shard, enumerated by index without storing them, so that memory does not
// grow with the trial count: shard K of N takes the global group indices K-1, K-1+N, ... of the
// points' groups laid end to end. The shard's file holds its trials in (point, trial) order: Slot
// is a trial's row there.
class ShardGroups {
 public:
  ShardGroups(const Experiment& e, int shard_index, int shard_count)
      : e_(e), k_(shard_index - 1), n_(shard_count) {
    first_.push_back(0);
    for (const SweepPoint& p : e.points)
      first_.push_back(first_.back() + NumGroups(p.config, e.trials));
    // The shard's trials of each point: every group is full but the last of the point.
    trials_before_.push_back(0);
    for (std::size_t p = 0; p + 1 < first_.size(); ++p) {
      const std::int64_t per = e_.points[p].config.trials_per_drive;
      std::int64_t trials = (Before(first_[p + 1]) - Before(first_[p])) * per;
      const std::int64_t last = first_[p + 1] - 1;
      if (last >= first_[p] && last % n_ == k_) trials -= (last - first_[p] + 1) * per - e_.trials;
      trials_before_.push_back(trials_before_.back() + trials);
    }
  }
  std::int64_t size() const { return first_.back() > k_ ? (first_.back() - k_ + n_ - 1) / n_ : 0; }
  Group operator[](std::int64_t j) const {
    const std::int64_t global = k_ + j * n_;
    const std::int64_t p =
        std::upper_bound(first_.begin(), first_.end(), global) - first_.begin() - 1;
    const std::int64_t g = global - first_[p], per = e_.points[p].config.trials_per_drive;
    return {p, g, g * per, std::min<std::int64_t>(e_.trials, (g + 1) * per)};
  }
  // Whether trial t of point p falls in this shard.
  bool Holds(std::int64_t p, std::int64_t t) const {
    const std::int64_t global = first_[p] + t / e_.points[p].config.trials_per_drive;
    return t < e_.trials && global % n_ == k_;
  }
  // The trials of this shard.
  std::int64_t Trials() const { return trials_before_.back(); }
  // The row of trial t of point p (a trial of this shard) in the shard's file.
  std::int64_t Slot(std::int64_t p, std::int64_t t) const {
    const std::int64_t per = e_.points[p].config.trials_per_drive, g = t / per;
    return trials_before_[p] + (Before(first_[p] + g) - Before(first_[p])) * per + (t - g * per);
  }

 private:
  // The shard's groups among the global group indices below x.
  std::int64_t Before(std::int64_t x) const { return x > k_ ? (x - k_ + n_ - 1) / n_ : 0; }
  static std::int64_t NumGroups(const PointConfig& c, std::int64_t trials) {
    return (trials + c.trials_per_drive - 1) / c.trials_per_drive;
  }
  const Experiment& e_;
  std::int64_t k_, n_;
  std::vector<std::int64_t> first_;  // global index of each point's first group; last: the total
  // the shard's trials in the points before each point; last: the shard's total
  std::vector<std::int64_t> trials_before_;
};

// Collects rows from the worker threads and writes them in batches, each into its final slot of the
// file; one thread writes at a time. It keeps the rows written, for the statistics.
class RowSink {
 public:
  RowSink(ResultsWriter* writer, const ShardGroups& groups, const RunOptions& options,
          std::int64_t done_before, std::int64_t total)
      : writer_(writer),
        groups_(groups),
        options_(options),
        done_before_(done_before),
        total_(total),
        start_(Clock::now()),
        last_write_(start_) {}

  void Add(TrialRow row) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_slots_.push_back(groups_.Slot(row.point_index, row.trial_index));
    pending_.push_back(std::move(row));
    ++added_;
    if (static_cast<int>(pending_.size()) >= options_.batch_rows ||
        Seconds(last_write_, Clock::now()) >= options_.flush_interval_s) {
      WriteLocked();
    }
  }
  void Example(const DriveExample& example) {
    std::lock_guard<std::mutex> lock(mutex_);
    // t, speed, w_V (3), NHC violation (2): 7 doubles per sample
    if (RoomFor(static_cast<std::int64_t>(example.t.size()) * 7 * 8))
      writer_->WriteDriveExample(example);
  }
  void Flush() {
    std::lock_guard<std::mutex> lock(mutex_);
    WriteLocked();
  }
  // Reserves one new trial against max_new_trials; false when the limit is reached.
  bool Reserve() {
    if (options_.max_new_trials < 0) return true;
    return reserved_.fetch_add(1) < options_.max_new_trials;
  }
  std::int64_t added() const { return added_; }
  // The rows written (after Flush: every row of the run that is in the file).
  std::vector<TrialRow>& rows() { return rows_; }
  // The disk filled up: nothing more is written, the run stops as if interrupted.
  bool disk_full() const { return disk_full_; }
  std::int64_t free_bytes_at_stop() const { return free_bytes_at_stop_; }
  // Whether `bytes` more (plus the close reserve) fit beside the file; false stops the run.
  bool RoomFor(std::int64_t bytes) {
    if (disk_full_) return false;
    const std::int64_t free = FreeBytesBeside(options_.output_path);
    if (free < 0 || free >= bytes + kCloseReserveBytes) return true;
    free_bytes_at_stop_ = free;
    disk_full_ = true;
    return false;
  }

 private:
  void WriteLocked() {
    // Room for the batch and for one freshly compressed chunk of every column (HDF5 rewrites a
    // growing chunk elsewhere in the file); sizeof(TrialRow) bounds a row's bytes in the file.
    // Rows that do not fit are dropped: their trials run again on --resume.
    if (!pending_.empty() &&
        !RoomFor(static_cast<std::int64_t>(pending_.size() + kChunkRowsBound) * sizeof(TrialRow)))
      pending_.clear();
    if (!pending_.empty()) writer_->WriteRows(pending_slots_, pending_);
    written_ += static_cast<std::int64_t>(pending_.size());
    for (TrialRow& row : pending_) rows_.push_back(std::move(row));
    pending_.clear();
    pending_slots_.clear();
    last_write_ = Clock::now();
    if (options_.progress) {
      RunProgress p;
      p.done = done_before_ + written_;
      p.total = total_;
      p.done_this_run = written_;
      p.elapsed_s = Seconds(start_, last_write_);
      options_.progress(p);
    }
  }

  std::mutex mutex_;
  ResultsWriter* writer_;
  const ShardGroups& groups_;
  const RunOptions& options_;
  std::int64_t done_before_, total_;
  Clock::time_point start_, last_write_;
  std::vector<TrialRow> pending_, rows_;
  std::vector<std::int64_t> pending_slots_;
  std::int64_t added_ = 0, written_ = 0;
  std::atomic<std::int64_t> reserved_{0};
  std::atomic<bool> disk_full_{false};
  std::int64_t free_bytes_at_stop_ = -1;
  static constexpr std::size_t kChunkRowsBound = 256;  // rows per HDF5 chunk (results_file.cc)
};

}  // namespace

sim::Mounting MeanMounting(const MountingConfig& m) {
  sim::Mounting mean;
  mean.R_VB = R_VB_FromMountingRpy(Eigen::Vector3d(m.roll.Mean(), m.pitch.Mean(), m.yaw.Mean()));
  mean.l_B = Eigen::Vector3d(m.lever_arm_x.Mean(), m.lever_arm_y.Mean(), m.lever_arm_z.Mean());
  return mean;
}

sim::Mounting DrawTrueMounting(const MountingConfig& c, std::uint64_t master_seed,
                               std::uint64_t point, std::uint64_t trial) {
  sim::RandomEngine rng = sim::MakeStream(master_seed, point, trial, sim::RandomPurpose::kMounting);
  Eigen::Vector3d rpy;
  rpy.x() = c.roll.Sample(rng);
  rpy.y() = c.pitch.Sample(rng);
  rpy.z() = c.yaw.Sample(rng);
  sim::Mounting m;
  m.R_VB = R_VB_FromMountingRpy(rpy);
  m.l_B.x() = c.lever_arm_x.Sample(rng);
  m.l_B.y() = c.lever_arm_y.Sample(rng);
  m.l_B.z() = c.lever_arm_z.Sample(rng);
  return m;
}

Eigen::Vector3d NominalLeverArmSigma(const PointConfig& c) {
  const NominalConfig& n = c.nominal;
  const auto rms = [](const Distribution& d) { return std::hypot(d.Mean(), d.StdDev()); };
  switch (n.mode) {
    case NominalMode::kTruthPlusError:
      return {rms(n.lever_arm_x_error), rms(n.lever_arm_y_error), rms(n.lever_arm_z_error)};
    case NominalMode::kTruthMean:
      return {c.mounting.lever_arm_x.StdDev(), c.mounting.lever_arm_y.StdDev(),
              c.mounting.lever_arm_z.StdDev()};
    case NominalMode::kNone:
    default:
      return Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  }
}

std::optional<sim::Mounting> DrawNominal(const PointConfig& c, const sim::Mounting& truth,
                                         std::uint64_t master_seed, std::uint64_t point,
                                         std::uint64_t trial) {
  const NominalConfig& n = c.nominal;
  if (n.mode == NominalMode::kNone) return std::nullopt;
  if (n.mode == NominalMode::kTruthMean) return MeanMounting(c.mounting);
  sim::Mounting nominal;
  // truth_plus_error: R_VB_nominal = R3(e3) R2(e2) R1(e1) R_VB_true, e about the V axes: the truth
  // is then R1(-e1) R2(-e2) R3(-e3) R_VB_nominal, so -e are exactly its prior angles
  // (prior_angles.h) and e1 is the roll the estimator's roll prior holds. With euler312(e)
  // R_VB_true (roll between pitch and yaw) the nominal's pitch and yaw errors left a second-order
  // roll about V's x beside e1: about e2 e3, 4-6 deg of roll for initial_error.toml's 10 and 30 deg
  // against its roll prior's 2 deg, and yaw scattered 1.6-2.2 times its sigma.
  sim::RandomEngine rng = sim::MakeStream(master_seed, point, trial, sim::RandomPurpose::kNominal);
  Eigen::Vector3d e;
  e.x() = n.roll_error.Sample(rng);
  e.y() = n.pitch_error.Sample(rng);
  e.z() = n.yaw_error.Sample(rng);
  nominal.R_VB = R3(e.z()) * R2(e.y()) * R1(e.x()) * truth.R_VB;
  nominal.l_B.x() = truth.l_B.x() + n.lever_arm_x_error.Sample(rng);
  nominal.l_B.y() = truth.l_B.y() + n.lever_arm_y_error.Sample(rng);
  nominal.l_B.z() = truth.l_B.z() + n.lever_arm_z_error.Sample(rng);
  return nominal;
}

ResultsHeader MakeResultsHeader(const Experiment& e, int shard_index, int shard_count) {
  ResultsHeader h;
  h.vfe_version = VfeVersion();
  h.git_revision = GitRevision();
  h.created_utc = UtcNow();
  h.experiment_name = e.name;
  h.experiment_toml = e.text;
  h.resolved_config = e.ResolvedConfigJson();
  for (const std::string& o : e.overrides) h.overrides += (h.overrides.empty() ? "" : "\n") + o;
  h.shard = std::to_string(shard_index) + "/" + std::to_string(shard_count);
  h.master_seed = e.seed;
  h.trials_per_point = e.trials;
  h.n_points = static_cast<std::int64_t>(e.points.size());
  // Per point values of each axis, from the points' axis indices (ParseExperiment's grid).
  for (std::size_t k = 0; k < e.axes.size(); ++k) {
    const SweepAxis& a = e.axes[k];
    h.swept_keys.push_back(a.key);
    h.swept_units.push_back(ExperimentKeyUnit(a.key));
    std::vector<double> numbers;
    std::vector<std::string> texts;
    for (const SweepPoint& p : e.points) {
      if (a.numeric) numbers.push_back(a.numbers[p.axis_index[k]]);
      texts.push_back(a.texts[p.axis_index[k]]);
    }
    h.swept_numbers.push_back(a.numeric ? numbers : std::vector<double>{});
    h.swept_texts.push_back(a.numeric ? std::vector<std::string>{} : texts);
  }
  for (const SweepPoint& p : e.points) h.labels.push_back(p.label);
  return h;
}

RunSummary RunExperiment(const Experiment& experiment, const RunOptions& options) {
  const Clock::time_point start = Clock::now();
  const double cpu_start = ProcessCpuSeconds();
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count) {
    throw std::invalid_argument("shard must be K/N with 1 <= K <= N");
  }
  const ResultsHeader fresh =
      MakeResultsHeader(experiment, options.shard_index, options.shard_count);

  // The drive groups of this shard (enumerated, not stored).
  const ShardGroups groups(experiment, options.shard_index, options.shard_count);
  // Trials already on disk (--resume), and their rows for the statistics.
  std::set<std::pair<std::int64_t, std::int64_t>> done;
  std::vector<TrialRow> rows_before;
  double run_time_before_s = 0.0;
  ResultsWriter writer = [&] {
    if (options.resume && FileExists(options.output_path)) {
      ResultsContents existing = ReadResults(options.output_path);
      std::string why;
      if (!fresh.SameExperimentAs(existing.header, &why)) {
        throw ResumeError(options.output_path + ": cannot resume: " + why +
                          " (the file was made by a different experiment or options)");
      }
      if (existing.header.shard != fresh.shard) {
        throw ResumeError(options.output_path + ": cannot resume: the file is shard " +
                          existing.header.shard + ", this run is shard " + fresh.shard);
      }
      for (std::size_t i = 0; i < existing.rows.size(); ++i) {
        const TrialRow& r = existing.rows[i];
        // Each trial sits in its final slot (a file compacted by an older vfe does not).
        const bool known_point =
            r.point_index >= 0 &&
            r.point_index < static_cast<std::int64_t>(experiment.points.size());
        if (!known_point || !groups.Holds(r.point_index, r.trial_index) ||
            groups.Slot(r.point_index, r.trial_index) != existing.slots[i]) {
          throw ResumeError(options.output_path + ": cannot resume: trial (point " +
                            std::to_string(r.point_index) + ", trial " +
                            std::to_string(r.trial_index) + ") is not in its row " +
                            std::to_string(existing.slots[i]) +
                            " of this shard (an older vfe's file?); run it again with --force");
        }
        done.insert({r.point_index, r.trial_index});
      }
      rows_before = std::move(existing.rows);
      run_time_before_s = existing.header.run_time_s;
      return ResultsWriter::OpenForAppend(options.output_path);
    }
    try {
      ResultsWriter created = ResultsWriter::Create(options.output_path, fresh);
      WritePointStatistics(created, ComputePointStatistics({}, fresh.n_points));
      return created;
    } catch (const std::runtime_error&) {
      std::remove(options.output_path.c_str());  // a new file that failed to take its header
      throw;
    }
  }();

  const std::int64_t shard_total = groups.Trials();
  std::int64_t done_in_shard = 0;
  for (const auto& [point, trial] : done) done_in_shard += groups.Holds(point, trial) ? 1 : 0;

  RunSummary summary;
  summary.trials_total = shard_total;
  if (options.threads > 0) omp_set_num_threads(options.threads);
  RowSink sink(&writer, groups, options, done_in_shard, shard_total);
  std::atomic<bool> stop{false};
  std::mutex error_mutex;
  std::string error;
  bool config_error = false;
  double drive_s = 0.0, imu_s = 0.0, solve_s = 0.0;
  std::int64_t drives = 0;
  const std::int64_t n_groups = groups.size();
  const std::uint64_t seed = experiment.seed;

#pragma omp parallel reduction(+ : drive_s, imu_s, solve_s, drives)
  {
#pragma omp single
    summary.threads = omp_get_num_threads();
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t gi = 0; gi < n_groups; ++gi) {
      const Group group = groups[gi];
      auto cancelled = [&] {
        return stop.load() || sink.disk_full() ||
               (options.cancel != nullptr && options.cancel->load());
      };
      if (cancelled()) continue;
      bool all_done = true;  // a resumed run simulates only the drives it still needs
      for (std::int64_t t = group.begin; t < group.end && all_done; ++t)
        all_done = done.count({group.point, t}) > 0;
      if (all_done) continue;
      const std::uint64_t p = static_cast<std::uint64_t>(group.point);
      const PointConfig& config = experiment.points[p].config;
      try {
        const Clock::time_point t0 = Clock::now();
        const sim::Drive drive = sim::SimulateDrive(
            config.drive, sim::StreamSeed(seed, p, static_cast<std::uint64_t>(group.drive),
                                          sim::RandomPurpose::kDrive));
        drive_s += Seconds(t0, Clock::now());
        ++drives;
        EstimatorOptions base_options = ResolvedEstimatorOptions(config);
        // how well the trials' nominal lever arm is known (inf without a nominal)
        base_options.nominal_lever_arm_sigma_m = NominalLeverArmSigma(config);
        const sim::DriveExcitation excitation =
            sim::ComputeExcitation(drive, base_options.min_speed_mps);
        if (group.point == 0 && group.drive == 0) sink.Example(MakeDriveExample(drive));
        for (std::int64_t trial = group.begin; trial < group.end; ++trial) {
          if (done.count({group.point, trial})) continue;
          if (cancelled()) break;
          if (!sink.Reserve()) {
            stop = true;
            break;
          }
          const std::uint64_t t = static_cast<std::uint64_t>(trial);
          const sim::Mounting truth = DrawTrueMounting(config.mounting, seed, p, t);
          const std::optional<sim::Mounting> nominal = DrawNominal(config, truth, seed, p, t);
          EstimatorOptions estimator_options = base_options;
          if (nominal) {
            estimator_options.nominal_R_VB = nominal->R_VB;
            estimator_options.nominal_l_B = nominal->l_B;
          }
          const Clock::time_point t1 = Clock::now();
          const ImuLog log = sim::MakeImuLog(drive, truth, config.imu, seed, p, t);
          const Clock::time_point t2 = Clock::now();
          const EstimatorSummary result = Solve(estimator_options, log);
          imu_s += Seconds(t1, t2);
          solve_s += Seconds(t2, Clock::now());
          sink.Add(
              MakeTrialRow(group.point, trial, group.drive, truth, nominal, result, excitation));
        }
      } catch (const std::exception& e) {
        // A config the simulator or the IMU model rejects (std::invalid_argument) is the user's
        // error; anything else (a file write) is a failure.
        std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) {
          error = experiment.source + ": sweep point " + std::to_string(p) + " (" +
                  experiment.points[p].label + "): " + e.what();
          config_error = dynamic_cast<const std::invalid_argument*>(&e) != nullptr;
        }
        stop = true;
      }
    }
  }
  sink.Flush();
  if (!error.empty()) {
    writer.Close();
    if (config_error) throw ConfigError(error);
    throw std::runtime_error(error);
  }

  summary.drives_simulated = drives;
  summary.drive_s = drive_s;
  summary.imu_s = imu_s;
  summary.solve_s = solve_s;
  summary.shard_complete = done_in_shard + sink.added() == shard_total;
  summary.interrupted = !summary.shard_complete;
  // the rows of this run in the file (on a full disk, fewer than it ran)
  std::vector<TrialRow>& rows = sink.rows();
  summary.trials_run = static_cast<std::int64_t>(rows.size());
  summary.trials_in_file = static_cast<std::int64_t>(rows_before.size() + rows.size());
  summary.complete = summary.trials_in_file == experiment.TotalTrials();
  // The statistics of what the file holds (also after an interruption), from its rows in file
  // order, (point, trial); on a full disk the file stays as written (closed, valid, resumable; its
  // /points lag behind /trials).
  const std::int64_t points_bytes =
      static_cast<std::int64_t>(experiment.points.size() * sizeof(PointStatistics)) * 2;
  summary.disk_full = sink.disk_full() || !sink.RoomFor(points_bytes);
  summary.free_bytes = sink.free_bytes_at_stop();
  if (summary.disk_full) {
    summary.shard_complete = false;
    summary.interrupted = true;
    summary.complete = false;
  } else {
    rows.insert(rows.end(), std::make_move_iterator(rows_before.begin()),
                std::make_move_iterator(rows_before.end()));
    std::sort(rows.begin(), rows.end(), [](const TrialRow& a, const TrialRow& b) {
      return std::make_pair(a.point_index, a.trial_index) <
             std::make_pair(b.point_index, b.trial_index);
    });
    WritePointStatistics(writer, ComputePointStatistics(rows, experiment.points.size()));
    writer.SetRunTime(run_time_before_s + Seconds(start, Clock::now()));
    writer.SetComplete(summary.complete);
  }
  writer.Close();
  summary.wall_s = Seconds(start, Clock::now());
  summary.cpu_s = ProcessCpuSeconds() - cpu_start;
  return summary;
}

MergeSummary MergeResults(const std::string& output_path,
                          const std::vector<std::string>& shard_paths,
                          const MergeOptions& options) {
  if (shard_paths.empty()) throw std::invalid_argument("merge: no shard files");
  std::optional<ResultsHeader> header;
  std::optional<DriveExample> example;
  std::map<std::pair<std::int64_t, std::int64_t>, TrialRow> rows;
  // K -> file and the N of every input's shard attribute "K/N", to name what is missing.
  std::map<int, std::string> shard_files;
  std::set<int> shard_counts;
  std::vector<VirtualSource> sources;
  bool duplicates = false;
  for (const std::string& path : shard_paths) {
    if (path == output_path)
      throw std::invalid_argument("merge: the output " + path + " is also an input");
    ResultsContents c = ReadResults(path);
    int k = 1, n = 1;
    if (std::sscanf(c.header.shard.c_str(), "%d/%d", &k, &n) == 2) {
      shard_counts.insert(n);
      shard_files.emplace(k, path);
    }
    sources.push_back({path, c.slots_in_file});
    if (!header) {
      header = c.header;
    } else {
      std::string why;
      if (!header->SameExperimentAs(c.header, &why)) {
        throw std::runtime_error(path + ": not a shard of the same experiment as " +
                                 shard_paths[0] + ": " + why);
      }
      header->run_time_s += c.header.run_time_s;  // compute time of all shards
    }
    if (!example && c.example) example = std::move(c.example);
    for (TrialRow& r : c.rows) {
      if (r.point_index < 0) {  // the fill value of a virtual index's row (virtual_index.h)
        throw std::runtime_error(path +
                                 ": a row with point_index -1: a virtual index one of whose shard "
                                 "files is missing (h5dump -p -H -d /trials/error lists them)");
      }
      const auto key = std::make_pair(r.point_index, r.trial_index);
      if (rows.count(key)) {
        // A trial present twice must be the same result (same key, same streams): error otherwise.
        const TrialRow& other = rows.at(key);
        if (other.error != r.error || other.status != r.status) {
          throw std::runtime_error(path + ": trial (point " + std::to_string(key.first) +
                                   ", trial " + std::to_string(key.second) +
                                   ") differs from another shard's");
        }
        duplicates = true;
        continue;
      }
      rows.emplace(key, std::move(r));
    }
  }
  MergeSummary summary;
  summary.trials = static_cast<std::int64_t>(rows.size());
  summary.trials_total = header->trials_per_point * header->n_points;
  summary.complete = summary.trials == summary.trials_total;
  if (!summary.complete && !options.allow_incomplete) {
    std::string missing;
    if (shard_counts.size() == 1 && *shard_counts.begin() > 1) {
      const int n = *shard_counts.begin();
      std::set<std::pair<std::int64_t, std::int64_t>> present;
      for (const auto& entry : rows) present.insert(entry.first);
      missing = DescribeShardGaps(FindShardGaps(*header, n, present, shard_files), n);
    } else {
      missing = "  (the inputs are not the shards of one K/N split: no shard to name)\n";
    }
    throw IncompleteMergeError(
        "merge: the inputs hold " + std::to_string(summary.trials) + " of " +
        std::to_string(summary.trials_total) + " trials; missing:\n" + missing +
        "rerun each (vfe sweep ... --shard K/N --resume into its file) and merge again, or "
        "pass --allow-incomplete to write a partial file");
  }
  header->shard = "1/1";
  header->created_utc = UtcNow();
  std::vector<TrialRow> all;
  all.reserve(rows.size());
  for (auto& [key, r] : rows) all.push_back(std::move(r));
  if (options.virtual_index) {
    if (duplicates)
      throw std::invalid_argument(
          "merge --virtual: the inputs hold some trials twice; a virtual index maps every row of "
          "every input, so give each shard once");
    WriteVirtualResultsFile(output_path, *header, sources, all, example, summary.complete);
  } else {
    WriteResultsFile(output_path, *header, std::move(all), example, summary.complete);
  }
  return summary;
}

}  // namespace vfe::experiments
