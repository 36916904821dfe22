// CheckOutput (commands.h): an unwritable output path is the user's error, found before any work.
#include "experiments/cli/commands.h"
#include "experiments/io/output_file.h"

namespace vfe::cli {

void CheckOutput(const std::string& path, const std::string& option) {
  try {
    CheckOutputWritable(path, option);
  } catch (const OutputFileError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace vfe::cli
