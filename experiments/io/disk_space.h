// The free space a results file can still grow into, so that a sweep stops cleanly (file closed,
// valid and resumable) before a write fails for lack of space: HDF5 cannot be trusted to leave a
// consistent file after a failed write (ENOSPC in the middle of a flush damages its metadata).
#pragma once

#include <cstdint>
#include <string>

namespace vfe::experiments {

// Bytes available to the writer on the file system that holds `path` (statvfs of its directory:
// f_bavail * f_frsize); -1 when unknown.
std::int64_t FreeBytesBeside(const std::string& path);

// Bytes the file at path occupies on disk (st_blocks * 512); 0 when it does not exist.
std::int64_t FileBytesOnDisk(const std::string& path);

// Free space kept back for the metadata HDF5 writes when the file is flushed and closed.
constexpr std::int64_t kCloseReserveBytes = 64 * 1024;

}  // namespace vfe::experiments
