// The subcommands of the `vfe` executable. Each Add*Command registers its options and callback on
// the app; the callbacks only parse arguments and call the libraries. A callback reports bad user
// input by throwing UsageError (exit status 2, message printed as "vfe: error: ..."), and a
// finished run that must end with another status by throwing ExitStatus (e.g. 3: `vfe estimate`'s
// result is not usable; its output is already written).
#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace vfe::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Thrown by a command whose result is not usable (exit status 3, after its output is written).
struct ExitStatus {
  int code;
};

// Before any work: a UsageError (exit status 2) with the OS reason unless a file can be written at
// path (vfe::CheckOutputWritable, experiments/io/output_file.h); `option` names the flag.
void CheckOutput(const std::string& path, const std::string& option);

void AddEstimateCommand(CLI::App& app);
void AddImportCommand(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);  // sweep and merge
void AddReportCommand(CLI::App& app);
void AddSlurmCommand(CLI::App& app);  // experiments/sweep/slurm_script.h
void AddDynamicsCoefficientsCommand(CLI::App& app);
void AddPredictCommand(CLI::App& app);  // experiments/sweep/predict.h
void AddDesignCommand(CLI::App& app);   // experiments/design/plan_search.h

}  // namespace vfe::cli
