// Running the Python package analysis/vfe_report from a command (`vfe report`, `vfe design`).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace vfe::cli {

// $VFE_PYTHON if set, else /usr/bin/python3 (Debian's, with python3-numpy, -h5py, -matplotlib).
std::string PythonInterpreter();

// The analysis/ directory: $VFE_ANALYSIS_DIR if set; else the source tree the binary was built from
// (VFE_SOURCE_DIR, when the build passes it); else the first parent of the executable's directory
// holding analysis/vfe_report (build/bin/vfe inside the source tree). Throws UsageError or
// std::runtime_error saying what to set.
std::filesystem::path FindAnalysisDir();

// Runs argv[0] with argv and this process's environment, PYTHONPATH prefixed by python_path;
// returns its exit status (128 + signal when killed). The child only calls execve: everything is
// built first.
int RunPython(const std::vector<std::string>& argv, const std::string& python_path);

}  // namespace vfe::cli
