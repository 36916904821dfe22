// `vfe report RESULTS.h5 -o DIR`: a thin front to the Python package analysis/vfe_report, which
// writes DIR/index.html, DIR/summary.csv and DIR/summary.json from a `vfe sweep` results file
// (docs/results.md). It runs `/usr/bin/python3 -m vfe_report RESULTS.h5 -o DIR`
// with PYTHONPATH pointing at the source tree's analysis/ directory (python_tool.h).
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "experiments/cli/commands.h"
#include "experiments/cli/python_tool.h"

namespace vfe::cli {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::string results;
  std::string output_dir;
  int max_histograms = -1;  // -1: the package's default
};

}  // namespace

void AddReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report",
                                     "Write an HTML accuracy report (DIR/index.html, summary.csv, "
                                     "summary.json) from a `vfe sweep` "
                                     "results file");
  cmd->add_option("results", args->results, "HDF5 results file of `vfe sweep`")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output_dir, "output directory (created if missing)")
      ->required();
  cmd->add_option("--max-histograms", args->max_histograms,
                  "draw error histograms for the first N sweep points")
      ->default_str("24")
      ->check(CLI::Range(0, 1000000));
  cmd->callback([args]() {
    std::error_code ec;
    if (fs::exists(args->output_dir, ec) && !fs::is_directory(args->output_dir, ec)) {
      throw UsageError("-o " + args->output_dir +
                       ": exists and is not a directory (the report is a directory: index.html, "
                       "summary.csv, summary.json and the figures); choose a directory");
    }
    const fs::path analysis_dir = FindAnalysisDir();
    const std::string python = PythonInterpreter();
    std::vector<std::string> argv = {python,        "-m", "vfe_report",
                                     args->results, "-o", args->output_dir};
    if (args->max_histograms >= 0) {
      argv.insert(argv.end(), {"--max-histograms", std::to_string(args->max_histograms)});
    }
    const int status = RunPython(argv, analysis_dir.string());
    if (status == 2) {
      throw UsageError("the report generator stopped on " + args->results +
                       " (its message is above)");
    }
    if (status == 127) {
      throw std::runtime_error("cannot run " + python +
                               " (set VFE_PYTHON to a Python 3 with numpy, " +
                               "h5py and matplotlib)");
    }
    if (status != 0) {
      throw std::runtime_error("the report generator (" + python + " -m vfe_report, from " +
                               analysis_dir.string() + ") exited with status " +
                               std::to_string(status));
    }
  });
}

}  // namespace vfe::cli
