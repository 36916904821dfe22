// Test support: runs the built `vfe` executable (beside the test binary, build/bin/vfe) through the
// shell and captures its exit status, stdout and stderr; and a small tmpfs to fill a disk with.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace vfe::testing {

inline std::string VfeBinary() {
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return "vfe";
  std::string dir(self, static_cast<std::size_t>(n));
  return dir.substr(0, dir.rfind('/')) + "/vfe";
}

struct VfeResult {
  int status = -1;  // exit status; 128 + N when killed by signal N (a crash: 139)
  std::string out, err;
};

// Runs `vfe ARGS` (ARGS is shell text: quote paths) in directory scratch, capturing its output.
inline VfeResult RunVfe(const std::string& args, const std::string& scratch) {
  const std::string out = scratch + "/.stdout", err = scratch + "/.stderr";
  const std::string command = "'" + VfeBinary() + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int raw = std::system(command.c_str());
  VfeResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::stringstream so, se;
  so << std::ifstream(out).rdbuf();
  se << std::ifstream(err).rdbuf();
  r.out = so.str();
  r.err = se.str();
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

// A tmpfs of `size` (mount -t tmpfs -o size=...) at a fresh directory; ok() is false when this
// process may not mount (not root): the test then skips.
class SmallTmpfs {
 public:
  SmallTmpfs(const std::string& base, const std::string& size) : dir_(base + "/tmpfs") {
    const std::string command = "mkdir -p '" + dir_ + "' && mount -t tmpfs -o size=" + size +
                                " tmpfs '" + dir_ + "' 2>/dev/null";
    ok_ = std::system(command.c_str()) == 0;
  }
  ~SmallTmpfs() {
    if (ok_) (void)std::system(("umount '" + dir_ + "'").c_str());
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;
  bool ok() const { return ok_; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  bool ok_ = false;
};

}  // namespace vfe::testing
