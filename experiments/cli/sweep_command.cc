// `vfe sweep EXPERIMENT.toml -o OUT.h5` (the Monte Carlo engine, experiments/sweep/monte_carlo.h)
// and `vfe merge OUT.h5 SHARDS...`. Only argument parsing, signals and progress printing live here.
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "experiments/cli/commands.h"
#include "experiments/sweep/experiment_config.h"
#include "experiments/sweep/monte_carlo.h"

namespace vfe::cli {
namespace {

std::atomic<bool> g_cancel{false};

// First SIGINT/SIGTERM: stop starting trials (those in flight finish and are written). Second:
// default action.
void OnSignal(int signal) {
  if (g_cancel.exchange(true)) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  const char message[] =
      "\nvfe sweep: interrupted: finishing the trials in flight and closing the file "
      "(press again to abort)\n";
  ssize_t ignored = write(STDERR_FILENO, message, sizeof message - 1);
  (void)ignored;
}

void InstallSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::string Duration(double s) {
  char text[32];
  if (!std::isfinite(s)) return "?";
  if (s < 90) {
    std::snprintf(text, sizeof text, "%.0f s", s);
  } else if (s < 5400) {
    std::snprintf(text, sizeof text, "%d min %02d s", static_cast<int>(s) / 60,
                  static_cast<int>(s) % 60);
  } else if (s < 3 * 86400) {
    std::snprintf(text, sizeof text, "%.1f h", s / 3600);
  } else {
    std::snprintf(text, sizeof text, "%.0f days", s / 86400);
  }
  return text;
}

// A bar on a terminal (stderr), plain lines every 10 s otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool tty) : tty_(tty) {}
  void operator()(const experiments::RunProgress& p) {
    const double rate = p.elapsed_s > 0 ? p.done_this_run / p.elapsed_s : 0.0;
    const double eta = rate > 0 ? (p.total - p.done) / rate : INFINITY;
    const double fraction = p.total > 0 ? static_cast<double>(p.done) / p.total : 1.0;
    if (!warned_ && std::isfinite(eta) && eta > kLongRunS && p.elapsed_s >= 1.0) {
      // Once, from the first rate measured over a second: a run that long was probably not meant.
      std::fprintf(stderr,
                   "%svfe sweep: warning: at %.1f trials/s the remaining %lld trials take about "
                   "%s; Ctrl-C stops cleanly (finish later with --resume)\n",
                   tty_ ? "\n" : "", rate, static_cast<long long>(p.total - p.done),
                   Duration(eta).c_str());
      warned_ = true;
    }
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(fraction * kWidth);
      std::string bar(filled, '#');
      bar += std::string(kWidth - filled, '.');
      std::fprintf(stderr, "\r[%s] %lld/%lld trials  %.1f trials/s  ETA %s   ", bar.c_str(),
                   static_cast<long long>(p.done), static_cast<long long>(p.total), rate,
                   Duration(eta).c_str());
      std::fflush(stderr);
      drew_ = true;
    } else if (p.elapsed_s - last_line_s_ >= 10.0 || p.done == p.total) {
      std::fprintf(stderr, "vfe sweep: %lld/%lld trials (%.0f%%), %.1f trials/s, ETA %s\n",
                   static_cast<long long>(p.done), static_cast<long long>(p.total), 100 * fraction,
                   rate, Duration(eta).c_str());
      last_line_s_ = p.elapsed_s;
    }
  }
  void Finish() {
    if (drew_) std::fprintf(stderr, "\n");
  }

 private:
  static constexpr double kLongRunS = 12 * 3600.0;  // projected run time that earns a warning
  bool tty_;
  bool warned_ = false;
  bool drew_ = false;
  double last_line_s_ = -1e9;
};

void ParseShard(const std::string& text, int* k, int* n) {
  if (text.empty()) return;
  char slash = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", k, &slash, n, &rest) != 3 || slash != '/' || *n < 1 ||
      *k < 1 || *k > *n) {
    throw UsageError("--shard " + text + ": expected K/N with 1 <= K <= N, e.g. 2/4");
  }
}

// Creates the directory a results file goes to (e.g. out/), so `-o out/x.h5` works in a fresh
// clone.
void CreateParentDirectory(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!parent.empty()) std::filesystem::create_directories(parent, error);
  if (error)
    throw UsageError(path + ": cannot create directory " + parent.string() + ": " +
                     error.message());
}

struct SweepArgs {
  std::string experiment, output, shard;
  std::vector<std::string> sets;
  long long trials = 0, seed = -1;
  int threads = 0;
  bool resume = false, list_keys = false, force = false;
};

// --trials and --threads: an integer >= 1, said so (CLI::PositiveNumber prints the range up to
// DBL_MAX).
const CLI::Validator kAtLeastOne(
    [](std::string& text) {
      long long value = 0;
      char rest = 0;
      if (std::sscanf(text.c_str(), "%lld%c", &value, &rest) != 1 || value < 1) {
        return "'" + text + "': expected an integer >= 1";
      }
      return std::string();
    },
    "INT>=1");

// The command that runs the same experiment into the same file again (add --resume to finish it).
std::string SameCommand(const SweepArgs& a, const std::string& output_path) {
  std::string again = "vfe sweep " + a.experiment + " -o " + output_path;
  if (a.trials > 0) again += " --trials " + std::to_string(a.trials);
  if (a.seed >= 0) again += " --seed " + std::to_string(a.seed);
  for (const std::string& set : a.sets) again += " --set '" + set + "'";
  if (!a.shard.empty()) again += " --shard " + a.shard;
  return again;
}

void RunSweep(const SweepArgs& a) {
  if (a.list_keys) {
    std::fputs(experiments::DescribeExperimentKeys().c_str(), stdout);
    return;
  }
  if (a.experiment.empty())
    throw UsageError(
        "sweep: the experiment file is required (e.g. experiments/configs/default.toml)");
  struct stat experiment_stat {};
  if (stat(a.experiment.c_str(), &experiment_stat) == 0 && S_ISDIR(experiment_stat.st_mode)) {
    throw UsageError("sweep: " + a.experiment + " is a directory; give one experiment file, e.g. " +
                     a.experiment + "/default.toml");
  }
  std::vector<std::string> overrides = a.sets;
  if (a.trials > 0) overrides.push_back("trials=" + std::to_string(a.trials));
  if (a.seed >= 0) overrides.push_back("seed=" + std::to_string(a.seed));
  experiments::Experiment experiment;
  try {
    experiment = experiments::LoadExperiment(a.experiment, overrides);
  } catch (const experiments::ConfigError& e) {
    throw UsageError(e.what());
  }
  experiments::RunOptions options;
  ParseShard(a.shard, &options.shard_index, &options.shard_count);
  options.output_path = a.output;
  if (options.output_path.empty()) {
    options.output_path =
        "out/" + experiment.name +
        (options.shard_count > 1 ? "_shard" + std::to_string(options.shard_index) + "of" +
                                       std::to_string(options.shard_count)
                                 : "") +
        ".h5";
  }
  CreateParentDirectory(options.output_path);
  struct stat output_stat {};
  if (!a.resume && !a.force && stat(options.output_path.c_str(), &output_stat) == 0) {
    throw UsageError("sweep: " + options.output_path +
                     " exists; pass --resume to finish the run it holds, --force to overwrite it, "
                     "or choose another -o");
  }
  if (!a.resume || stat(options.output_path.c_str(), &output_stat) != 0)
    CheckOutput(options.output_path, "-o");  // a new file: its directory must take it
  options.threads = a.threads;
  options.resume = a.resume;
  options.cancel = &g_cancel;
  const bool tty = isatty(STDERR_FILENO);
  options.batch_rows = tty ? 16 : 64;
  options.flush_interval_s = tty ? 0.5 : 2.0;
  ProgressPrinter printer(tty);
  options.progress = [&printer](const experiments::RunProgress& p) { printer(p); };
  InstallSignalHandlers();
  std::fprintf(stderr, "vfe sweep: %s: %zu sweep point%s x %lld trials%s -> %s\n",
               experiment.name.c_str(), experiment.points.size(),
               experiment.points.size() == 1 ? "" : "s", static_cast<long long>(experiment.trials),
               options.shard_count > 1 ? (" (shard " + a.shard + ")").c_str() : "",
               options.output_path.c_str());
  experiments::RunSummary s;
  try {
    s = experiments::RunExperiment(experiment, options);
  } catch (const experiments::ConfigError& e) {
    printer.Finish();
    throw UsageError(e.what());
  } catch (const experiments::ResumeError& e) {
    throw UsageError(e.what());
  } catch (const std::runtime_error& e) {
    // A write that failed (the disk filled up faster than the free-space check saw, an I/O
    // error): say what the file holds now and how to go on.
    printer.Finish();
    struct stat st {};
    const bool exists = stat(options.output_path.c_str(), &st) == 0;
    throw std::runtime_error(
        std::string(e.what()) + "\nvfe sweep: " +
        (exists ? options.output_path +
                      " holds the trials of the last successful write if it still opens (vfe "
                      "report shows them); free space, then finish with: " +
                      SameCommand(a, options.output_path) +
                      " --resume (if it does not open, add --force instead of --resume)"
                : "nothing was written; free space, then run the same command again"));
  }
  printer.Finish();
  const double rate = s.wall_s > 0 ? s.trials_run / s.wall_s : 0.0;
  std::fprintf(stderr,
               "vfe sweep: %lld trials run in %.1f s (%.1f trials/s, %d thread%s, CPU %.1f s; "
               "simulation %.0f%%, "
               "IMU %.0f%%, estimator %.0f%% of thread time; %lld drives)\n",
               static_cast<long long>(s.trials_run), s.wall_s, rate, s.threads,
               s.threads == 1 ? "" : "s", s.cpu_s,
               100 * s.drive_s / std::max(1e-9, s.drive_s + s.imu_s + s.solve_s),
               100 * s.imu_s / std::max(1e-9, s.drive_s + s.imu_s + s.solve_s),
               100 * s.solve_s / std::max(1e-9, s.drive_s + s.imu_s + s.solve_s),
               static_cast<long long>(s.drives_simulated));
  const std::string again = SameCommand(a, options.output_path);
  if (s.disk_full) {
    std::fprintf(stderr,
                 "vfe: failed: %s: %s: the disk is full (%.0f kB free, less than the next write "
                 "needs); the sweep stopped before a write could fail\n"
                 "vfe sweep: %lld of %lld trials are in %s (closed, valid: vfe report reads it); "
                 "free space, then finish with: %s --resume\n",
                 options.output_path.c_str(), std::strerror(ENOSPC),
                 s.free_bytes >= 0 ? s.free_bytes / 1024.0 : 0.0,
                 static_cast<long long>(s.trials_in_file), static_cast<long long>(s.trials_total),
                 options.output_path.c_str(), again.c_str());
    std::fflush(stderr);
    std::exit(1);
  }
  if (s.interrupted) {
    std::printf("Partial results (%lld of %lld trials) in %s; finish with: %s --resume\n",
                static_cast<long long>(s.trials_in_file), static_cast<long long>(s.trials_total),
                options.output_path.c_str(), again.c_str());
    std::fflush(stdout);
    std::exit(130);
  }
  std::printf("Results: %s (%lld trials%s)\n", options.output_path.c_str(),
              static_cast<long long>(s.trials_in_file),
              s.complete ? "" : ", one shard: merge the shards with vfe merge");
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Run a Monte Carlo experiment (TOML) into an HDF5 results file (layout: docs/results.md)");
  sweep->add_option("experiment", args->experiment,
                    "experiment file, e.g. experiments/configs/default.toml");
  sweep->add_option("-o,--output", args->output, "results file")
      ->default_str("out/<experiment name>.h5");
  sweep->add_option("--trials", args->trials, "trials per sweep point (overrides `trials`)")
      ->check(kAtLeastOne)
      ->default_str("the file's trials");
  sweep->add_option("--threads", args->threads, "OpenMP threads")
      ->check(kAtLeastOne)
      ->default_str("all cores");
  sweep->add_option("--seed", args->seed, "master seed (overrides `seed`)")
      ->default_str("the file's seed")
      ->check(CLI::NonNegativeNumber);
  sweep
      ->add_option("--set", args->sets,
                   "override a key: --set imu.rate_hz=50 (repeatable; TOML values)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sweep->add_flag("--resume", args->resume,
                  "finish an interrupted run in the existing output file");
  sweep->add_flag("--force", args->force, "overwrite an existing output file");
  sweep->add_option("--shard", args->shard,
                    "run only shard K of N (K/N) of the drive groups; merge with vfe merge");
  sweep->add_flag("--list-keys", args->list_keys,
                  "print every experiment key with unit and default, and exit");
  sweep->callback([args] { RunSweep(*args); });

  auto merge_out = std::make_shared<std::string>();
  auto merge_in = std::make_shared<std::vector<std::string>>();
  auto merge_options = std::make_shared<experiments::MergeOptions>();
  CLI::App* merge =
      app.add_subcommand("merge", "Merge the shard files of one experiment into one results file");
  merge->add_option("output", *merge_out, "merged results file")->required();
  merge->add_option("shards", *merge_in, "shard files (vfe sweep --shard K/N)")->required();
  merge->add_flag("--allow-incomplete", merge_options->allow_incomplete,
                  "write a partial file when trials are missing (without it: refuse, naming "
                  "the missing shards)");
  merge->add_flag("--virtual", merge_options->virtual_index,
                  "write /trials as HDF5 virtual datasets over the shard files (no copy; the "
                  "shards must stay in place; docs/cluster.md)");
  merge->callback([merge_out, merge_in, merge_options] {
    experiments::MergeSummary s;
    CreateParentDirectory(*merge_out);
    try {
      s = experiments::MergeResults(*merge_out, *merge_in, *merge_options);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    } catch (const experiments::IncompleteMergeError& e) {
      throw UsageError(e.what());
    }
    std::printf("Results: %s (%lld of %lld trials%s%s)\n", merge_out->c_str(),
                static_cast<long long>(s.trials), static_cast<long long>(s.trials_total),
                s.complete ? "" : "; incomplete: shards missing",
                merge_options->virtual_index ? "; virtual /trials over the shard files" : "");
  });
}

}  // namespace vfe::cli
