#include "experiments/io/disk_space.h"

#include <sys/stat.h>
#include <sys/statvfs.h>

#include <filesystem>

namespace vfe::experiments {

std::int64_t FreeBytesBeside(const std::string& path) {
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  struct statvfs fs {};
  if (statvfs(dir.c_str(), &fs) != 0) return -1;
  return static_cast<std::int64_t>(fs.f_bavail) * static_cast<std::int64_t>(fs.f_frsize);
}

std::int64_t FileBytesOnDisk(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return 0;
  return static_cast<std::int64_t>(st.st_blocks) * 512;
}

}  // namespace vfe::experiments
