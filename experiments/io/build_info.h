// The version of this build and the git revision of the source tree it was built from, as `vfe
// --version` prints them and the results file records them (root attributes vfe_version,
// git_revision).
#pragma once

#include <string>

namespace vfe::experiments {

// The project version (CMake's PROJECT_VERSION), e.g. "0.1.0".
std::string VfeVersion();

// `git rev-parse HEAD` of the source tree (40 hex digits), or "unknown" outside a git checkout.
std::string GitRevision();

}  // namespace vfe::experiments
