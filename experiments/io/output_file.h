// Output files that are either complete or absent, and checked before any work.
//
// CheckOutputWritable(path, option) runs before a command reads or computes anything: it throws
// OutputFileError naming the option, the path and the OS reason ("-o /ro/x.csv: cannot write:
// Permission denied") when the file could not be created. WriteFileAtomically writes through a
// temporary file beside the target (same directory, so the rename is atomic), flushes and fsyncs
// it, and renames it onto the target: a failure (a full disk: "No space left on device") removes
// the temporary file and leaves an earlier target untouched, never a truncated one.
#pragma once

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

namespace vfe {

struct OutputFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws OutputFileError unless a file can be created (or replaced) at path: its directory exists
// and accepts a new file, and path is not a directory. `option` names the flag in the message.
void CheckOutputWritable(const std::string& path, const std::string& option);

// Calls write(file) on a temporary file beside path, then renames it onto path. write reports its
// own errors by throwing; every stdio error (ENOSPC included) throws OutputFileError with the OS
// reason after removing the temporary file.
void WriteFileAtomically(const std::string& path, const std::function<void(std::FILE*)>& write);

// WriteFileAtomically for a text already in memory.
void WriteTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace vfe
