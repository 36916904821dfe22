#include "experiments/cli/option_parsing.h"

#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "experiments/cli/commands.h"
#include "experiments/import/log_import_text.h"

namespace vfe::cli {

Eigen::Vector3d ParseTriple(const std::string& text, const std::string& option, const char* what) {
  const std::vector<std::string_view> fields = SplitOn(text, ',');
  Eigen::Vector3d v;
  bool ok = fields.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) ok = ParseFiniteDouble(fields[i], &v[i]);
  if (!ok) {
    throw UsageError(option + " '" + text + "': expected three comma-separated numbers " + what +
                     ", e.g. 0,1.5,-90");
  }
  return v;
}

namespace {

std::string Num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

}  // namespace

double NonNegative(double value, const std::string& option) {
  if (!(std::isfinite(value) && value >= 0.0))
    throw UsageError(option + " " + Num(value) + ": must be a finite value >= 0");
  return value;
}

double Positive(double value, const std::string& option) {
  if (!(std::isfinite(value) && value > 0.0))
    throw UsageError(option + " " + Num(value) + ": must be > 0");
  return value;
}

}  // namespace vfe::cli
