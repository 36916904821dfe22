#include "experiments/cli/python_tool.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "experiments/cli/commands.h"

namespace vfe::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kDefaultPython = "/usr/bin/python3";

bool IsAnalysisDir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "vfe_report" / "__main__.py", ec);
}

}  // namespace

std::string PythonInterpreter() {
  const char* python_env = std::getenv("VFE_PYTHON");
  return (python_env != nullptr && *python_env != '\0') ? python_env : kDefaultPython;
}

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

int RunPython(const std::vector<std::string>& argv, const std::string& python_path) {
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

}  // namespace vfe::cli
