// The operating system's reason behind a failed HDF5 call, read from HDF5's error stack: its file
// drivers record errno's text there ("..., errno = 28, error message = 'No space left on device',
// ..."), while the API call itself only returns -1.
#pragma once

#include <string>

namespace vfe::experiments {

// ": <reason>" for the calling thread's current HDF5 error stack (right after the failed call),
// or "" when the stack names no OS error.
std::string Hdf5SystemErrorSuffix();

}  // namespace vfe::experiments
