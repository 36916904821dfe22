// One `vfe estimate` run: read a log (imu_log_io.h), check it has enough motion, call vfe::Solve,
// keep what the output needs (estimate_output.h).
#pragma once

#include <cstddef>
#include <string>

#include "estimator/nhc_estimator.h"
#include "experiments/io/imu_log_io.h"

namespace vfe {

struct EstimateRun {
  std::string path;
  ImuLogReadReport read;     // rows read and skipped
  EstimatorOptions options;  // as used
  EstimatorSummary summary;
  std::size_t samples_slow = 0;  // samples with |v_B| < options.min_speed_mps
  double read_seconds = 0.0;     // wall time of reading and parsing the file
  double solve_seconds = 0.0;    // wall time of vfe::Solve
};

// Number of samples with |v_B| >= min_speed_mps: those that carry angle information.
std::size_t CountMovingSamples(const ImuLog& log, double min_speed_mps);

// Throws ImuLogError naming `path` if fewer than options.min_samples samples move at
// options.min_speed_mps or more.
void CheckEnoughMotion(const ImuLog& log, const EstimatorOptions& options, const std::string& path);

// Reads PATH, checks the motion and solves. Throws ImuLogError on bad input: the reader's errors,
// too few moving samples, and a Solve that ends in Status::kNotEnoughMotion or kBadInput. Any other
// status is a result (returned).
EstimateRun EstimateFromFile(const std::string& path, const EstimatorOptions& options,
                             const ImuLogReadOptions& read_options = {});

// As EstimateFromFile on a log already in memory (`path` names it in messages; read is left empty
// but for path).
EstimateRun EstimateFromLog(const ImuLog& log, const std::string& path,
                            const EstimatorOptions& options);

}  // namespace vfe
