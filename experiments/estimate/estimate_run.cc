#include "experiments/estimate/estimate_run.h"

#include <chrono>
#include <cstdio>

namespace vfe {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::size_t CountMovingSamples(const ImuLog& log, double min_speed_mps) {
  std::size_t n = 0;
  for (const ImuSample& s : log) n += s.v_B.norm() >= min_speed_mps;
  return n;
}

void CheckEnoughMotion(const ImuLog& log, const EstimatorOptions& options,
                       const std::string& path) {
  const std::size_t moving = CountMovingSamples(log, options.min_speed_mps);
  if (moving < static_cast<std::size_t>(options.min_samples)) {
    char problem[256];
    std::snprintf(
        problem, sizeof problem,
        "too few moving samples: %zu of %zu have speed |v_B| >= %g m/s (--min-speed-mps), the "
        "estimator needs at least %d",
        moving, log.size(), options.min_speed_mps, options.min_samples);
    throw ImuLogError(path, -1, 0, "", problem);
  }
}

EstimateRun EstimateFromLog(const ImuLog& log, const std::string& path,
                            const EstimatorOptions& options) {
  EstimateRun run;
  run.path = path;
  run.read.path = path;
  run.options = options;
  CheckEnoughMotion(log, options, path);
  run.samples_slow = log.size() - CountMovingSamples(log, options.min_speed_mps);
  const auto start = std::chrono::steady_clock::now();
  run.summary = Solve(options, log);
  run.solve_seconds = SecondsSince(start);
  if (run.summary.status == Status::kNotEnoughMotion || run.summary.status == Status::kBadInput) {
    throw ImuLogError(path, -1, 0, "",
                      std::string(StatusName(run.summary.status)) + ": " + run.summary.message);
  }
  return run;
}

EstimateRun EstimateFromFile(const std::string& path, const EstimatorOptions& options,
                             const ImuLogReadOptions& read_options) {
  const auto start = std::chrono::steady_clock::now();
  ImuLogReadReport read;
  const ImuLog log = ReadImuLog(path, read_options, &read);
  const double read_seconds = SecondsSince(start);
  EstimateRun run = EstimateFromLog(log, path, options);
  run.read = read;
  run.read_seconds = read_seconds;
  return run;
}

}  // namespace vfe
