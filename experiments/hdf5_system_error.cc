#include "experiments/hdf5_system_error.h"

#include <hdf5.h>

namespace vfe::experiments {
namespace {

herr_t FindSystemError(unsigned, const H5E_error2_t* error, void* out) {
  if (error == nullptr || error->desc == nullptr) return 0;
  const std::string desc = error->desc;
  const std::string key = "error message = '";
  const std::size_t at = desc.find(key);
  if (at == std::string::npos) return 0;
  const std::size_t begin = at + key.size();
  const std::size_t end = desc.find('\'', begin);
  if (end == std::string::npos) return 0;
  *static_cast<std::string*>(out) = desc.substr(begin, end - begin);
  return 1;  // the innermost (file driver) entry: stop
}

}  // namespace

std::string Hdf5SystemErrorSuffix() {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, FindSystemError, &reason);
  return reason.empty() ? "" : ": " + reason;
}

}  // namespace vfe::experiments
