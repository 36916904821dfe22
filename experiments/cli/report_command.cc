// `vfe report RESULTS.h5 -o DIR`: a thin front to the Python package analysis/vfe_report, which
// writes DIR/index.html, DIR/summary.csv and DIR/summary.json from a `vfe sweep` results file
// (docs/results.md). It runs `/usr/bin/python3 -m vfe_report RESULTS.h5 -o DIR`
// with PYTHONPATH pointing at the source tree's analysis/ directory.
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

namespace vfe::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDefaultPython = "/usr/bin/python3";

bool IsAnalysisDir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "vfe_report" / "__main__.py", ec);
}

// The analysis/ directory: $VFE_ANALYSIS_DIR if set; else the source tree the binary was built from
// (VFE_SOURCE_DIR, when the build passes it); else the first parent of the executable's directory
// holding analysis/vfe_report (build/bin/vfe inside the source tree).
fs::path FindAnalysisDir() {
  if (const char* env = std::getenv("VFE_ANALYSIS_DIR"); env != nullptr && *env != '\0') {
    if (!IsAnalysisDir(env)) {
      throw UsageError(std::string("VFE_ANALYSIS_DIR=") + env +
                       " does not hold the vfe_report package (vfe_report/__main__.py)");
    }
    return env;
  }
#ifdef VFE_SOURCE_DIR
  if (IsAnalysisDir(fs::path(VFE_SOURCE_DIR) / "analysis"))
    return fs::path(VFE_SOURCE_DIR) / "analysis";
#endif
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path dir = exe.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      if (IsAnalysisDir(dir / "analysis")) return dir / "analysis";
      if (dir == dir.root_path()) break;
    }
  }
  throw std::runtime_error(
      "cannot find the report generator analysis/vfe_report: run vfe from its build tree inside "
      "the "
      "source tree, or set VFE_ANALYSIS_DIR to the source tree's analysis/ directory");
}

// Runs argv[0] with argv and this process's environment, PYTHONPATH prefixed by python_path;
// returns its exit status (128 + signal when killed). The child only calls execve: everything is
// built first.
int Run(const std::vector<std::string>& argv, const std::string& python_path) {
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  const char* old = std::getenv("PYTHONPATH");
  const std::string python_path_entry =
      "PYTHONPATH=" + python_path +
      ((old != nullptr && *old != '\0') ? ":" + std::string(old) : "");
  std::vector<char*> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "PYTHONPATH=", 11) != 0) env.push_back(*e);
  }
  env.push_back(const_cast<char*>(python_path_entry.c_str()));
  env.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    execve(args[0], args.data(), env.data());
    const char message[] =
        "vfe: failed: cannot execute the report generator's Python interpreter\n";
    (void)!write(STDERR_FILENO, message, sizeof(message) - 1);
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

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
    const char* python_env = std::getenv("VFE_PYTHON");
    const std::string python =
        (python_env != nullptr && *python_env != '\0') ? python_env : kDefaultPython;
    std::vector<std::string> argv = {python,        "-m", "vfe_report",
                                     args->results, "-o", args->output_dir};
    if (args->max_histograms >= 0) {
      argv.insert(argv.end(), {"--max-histograms", std::to_string(args->max_histograms)});
    }
    const int status = Run(argv, analysis_dir.string());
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
