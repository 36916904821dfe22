#include "experiments/io/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

namespace vfe {
namespace {

std::string DirectoryOf(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

[[noreturn]] void Fail(const std::string& what, int error) {
  throw OutputFileError(what + ": " + std::strerror(error));
}

}  // namespace

void CheckOutputWritable(const std::string& path, const std::string& option) {
  const std::string where = option.empty() ? path : option + " " + path;
  if (path.empty()) throw OutputFileError(option + ": empty path");
  struct stat st {};
  if (stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw OutputFileError(where + ": cannot write: is a directory");
    if (access(path.c_str(), W_OK) != 0) Fail(where + ": cannot write", errno);
  }
  // Creating a file in the directory is the only test that also sees read-only mounts, missing
  // directories and exhausted inodes.
  std::string probe = DirectoryOf(path) + "/.vfe-write-check-XXXXXX";
  std::vector<char> name(probe.begin(), probe.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) Fail(where + ": cannot write", errno);
  close(fd);
  unlink(name.data());
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::FILE*)>& write) {
  std::string temp_template = path + ".tmp-XXXXXX";
  std::vector<char> temp(temp_template.begin(), temp_template.end());
  temp.push_back('\0');
  const int fd = mkstemp(temp.data());
  if (fd < 0) Fail(path + ": cannot create a temporary file beside it", errno);
  fchmod(fd, 0644);  // mkstemp creates 0600; an output file is as readable as fopen's
  std::FILE* file = fdopen(fd, "wb");
  if (file == nullptr) {
    const int error = errno;
    close(fd);
    unlink(temp.data());
    Fail(path + ": cannot write", error);
  }
  auto abandon = [&](int error) {
    std::fclose(file);
    unlink(temp.data());
    Fail(path + ": cannot write (the file was not created or changed)", error);
  };
  errno = 0;  // a failed write inside write(file) leaves its reason here (ENOSPC)
  try {
    write(file);
  } catch (...) {
    std::fclose(file);
    unlink(temp.data());
    throw;
  }
  if (std::ferror(file)) abandon(errno != 0 ? errno : EIO);
  if (std::fflush(file) != 0) abandon(errno);
  if (fsync(fileno(file)) != 0) abandon(errno);
  if (std::fclose(file) != 0) {
    const int error = errno;
    unlink(temp.data());
    Fail(path + ": cannot write (the file was not created or changed)", error);
  }
  if (std::rename(temp.data(), path.c_str()) != 0) {
    const int error = errno;
    unlink(temp.data());
    Fail(path + ": cannot replace it", error);
  }
}

void WriteTextFileAtomically(const std::string& path, const std::string& text) {
  WriteFileAtomically(path,
                      [&](std::FILE* file) { std::fwrite(text.data(), 1, text.size(), file); });
}

}  // namespace vfe
