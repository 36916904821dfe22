#include "estimator/noise_share.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace vfe {
namespace {

// Whether M is positive semidefinite to round-off: its smallest eigenvalue above -1e-12 times its
// largest magnitude.
bool Semidefinite(const DataMatrix& M) {
  const Eigen::SelfAdjointEigenSolver<DataMatrix> eig(M, Eigen::EigenvaluesOnly);
  const auto& lambda = eig.eigenvalues();  // ascending
  const double scale = std::max(std::abs(lambda[0]), std::abs(lambda[kDataDim - 1]));
  return lambda[0] >= -1e-12 * scale;
}

}  // namespace

double NoiseShareScale(const DataMatrix& S, const DataMatrix& N) {
  if (Semidefinite(S - N)) return 1.0;
  // Bisection: S - lo N semidefinite (S is a moment), S - hi N not, to 1e-3 relative; where a noisy
  // direction has no variance at all (lo stays 0) the correction is off.
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 60 && hi - lo > 1e-3 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (Semidefinite(S - mid * N) ? lo : hi) = mid;
  }
  return 0.5 * lo;
}

}  // namespace vfe
