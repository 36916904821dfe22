// Numbers in JSON output: JSON has no Inf or NaN, so a value that is not finite (an undetermined
// parameter's sigma) is written as null.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>

namespace vfe {

// JSON number, or null where not finite.
inline nlohmann::json NumberOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

// A vector as a JSON array of NumberOrNull.
template <typename Derived>
nlohmann::json VectorJson(const Eigen::MatrixBase<Derived>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(NumberOrNull(v(i)));
  return out;
}

}  // namespace vfe
