// Test support: the source tree the tests read shipped files from (data/, experiments/configs/).
// ctest sets VFE_SOURCE_DIR (the vfe_test CMake function); a test binary run by hand falls back to
// this header's location.
#pragma once

#include <cstdlib>
#include <string>

namespace vfe::testing {

inline std::string SourceDir() {
  if (const char* dir = std::getenv("VFE_SOURCE_DIR")) return dir;
  const std::string file = __FILE__;
  return file.substr(0, file.rfind("/experiments/testing/"));
}

}  // namespace vfe::testing
