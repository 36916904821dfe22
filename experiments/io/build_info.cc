#include "experiments/io/build_info.h"

#include <cstdio>

#ifndef VFE_VERSION
#define VFE_VERSION "unknown"
#endif
#ifndef VFE_SOURCE_DIR
#define VFE_SOURCE_DIR "."
#endif

namespace vfe::experiments {

std::string VfeVersion() { return VFE_VERSION; }

std::string GitRevision() {
  std::string out;
  if (FILE* pipe = popen("git -C '" VFE_SOURCE_DIR "' rev-parse HEAD 2>/dev/null", "r")) {
    char buffer[128];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.size() == 40 ? out : "unknown";
}

}  // namespace vfe::experiments
