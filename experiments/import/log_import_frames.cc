#include "experiments/import/log_import_frames.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <stdexcept>

namespace vfe {

std::vector<Eigen::Vector3d> BodyRatesFromAttitudes(const std::vector<double>& t,
                                                    const std::vector<Eigen::Matrix3d>& R_WB) {
  const std::size_t n = t.size();
  if (n < 2 || R_WB.size() != n) {
    throw std::invalid_argument("BodyRatesFromAttitudes: need >= 2 attitudes, one per time");
  }
  // phi[k] = log(R_WB(k)^T R_WB(k+1)), the rotation from sample k to k+1, in B.
  std::vector<Eigen::Vector3d> phi(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (!(t[k + 1] > t[k]))
      throw std::invalid_argument("BodyRatesFromAttitudes: time not increasing");
    phi[k] = RotationVector(R_WB[k].transpose() * R_WB[k + 1]);
  }
  std::vector<Eigen::Vector3d> w_B(n);
  w_B[0] = phi[0] / (t[1] - t[0]);
  w_B[n - 1] = phi[n - 2] / (t[n - 1] - t[n - 2]);
  for (std::size_t k = 1; k + 1 < n; ++k) w_B[k] = (phi[k - 1] + phi[k]) / (t[k + 1] - t[k - 1]);
  return w_B;
}

// H. Hinnant's days_from_civil ("chrono-compatible low-level date algorithms").
std::int64_t DaysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);             // [0, 399]
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;  // [0, 365]
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;            // [0, 146096]
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

bool InterpolateLinear(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& y,
                       double tq, double max_gap_s, Eigen::Vector3d* value) {
  if (t.empty() || tq < t.front() || tq > t.back()) return false;
  std::size_t hi = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), tq) - t.begin());
  if (t[hi] == tq) {
    *value = y[hi];
    return true;
  }
  const std::size_t lo = hi - 1;  // hi > 0 because tq > t.front()
  if (t[hi] - t[lo] > max_gap_s) return false;
  const double f = (tq - t[lo]) / (t[hi] - t[lo]);
  *value = (1.0 - f) * y[lo] + f * y[hi];
  return true;
}

Eigen::Vector3d WhiteNoiseFromLag1Differences(const std::vector<Eigen::Vector3d>& x) {
  if (x.size() < 2) return Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = 1; k < x.size(); ++k) sum += (x[k] - x[k - 1]).cwiseAbs2();
  return (sum / (2.0 * static_cast<double>(x.size() - 1))).cwiseSqrt();
}

}  // namespace vfe
