#include "estimator/sample_moments.h"

#include <cmath>

namespace vfe {
namespace {

constexpr int kLanes = 4;  // independent accumulators per moment: lets the compiler vectorise the reductions
constexpr int kPairs = 21;  // upper triangle of a 6x6 moment

constexpr int kPairRow[kPairs] = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 4, 4, 5};
constexpr int kPairCol[kPairs] = {0, 1, 2, 3, 4, 5, 1, 2, 3, 4, 5, 2, 3, 4, 5, 3, 4, 5, 4, 5, 5};

Matrix6d FromPairs(const double (&acc)[kPairs][kLanes]) {
  Matrix6d S;
  for (int p = 0; p < kPairs; ++p) {
    double sum = 0.0;
    for (int j = 0; j < kLanes; ++j) sum += acc[p][j];
    S(kPairRow[p], kPairCol[p]) = sum;
    S(kPairCol[p], kPairRow[p]) = sum;
  }
  return S;
}

}  // namespace

bool SampleSet::Assign(const ImuLog& log, double min_speed_mps, std::string* error) {
  for (auto& c : columns_) {
    c.clear();
    c.reserve(log.size() + kLanes);
  }
  for (std::size_t i = 0; i < log.size(); ++i) {
    const ImuSample& s = log[i];
    if (!s.v_B.allFinite() || !s.w_B.allFinite() || !std::isfinite(s.t)) {
      if (error) *error = "sample " + std::to_string(i) + " (t = " + std::to_string(s.t) + " s) is not finite";
      return false;
    }
    if (s.v_B.norm() < min_speed_mps) continue;
    for (int k = 0; k < 3; ++k) {
      columns_[k].push_back(s.v_B[k]);
      columns_[3 + k].push_back(s.w_B[k]);
    }
  }
  size_ = columns_[0].size();
  // Zero padding to a whole number of lanes: padded samples contribute nothing to any moment.
  while (columns_[0].size() % kLanes != 0) {
    for (auto& c : columns_) c.push_back(0.0);
  }
  return true;
}

Matrix6d SampleSet::SecondMoment() const {
  alignas(32) double acc[kPairs][kLanes] = {};
  const double* c[6];
  for (int k = 0; k < 6; ++k) c[k] = columns_[k].data();
  const std::size_t padded = columns_[0].size();
  for (std::size_t i = 0; i < padded; i += kLanes) {
    for (int j = 0; j < kLanes; ++j) {
      double z[6];
      for (int k = 0; k < 6; ++k) z[k] = c[k][i + j];
      for (int p = 0; p < kPairs; ++p) acc[p][j] += z[kPairRow[p]] * z[kPairCol[p]];
    }
  }
  return FromPairs(acc);
}

WeightedMoments SampleSet::HuberMoments(const Eigen::Matrix<double, 2, 6>& Tyz, const Eigen::Matrix2d& W, double k,
                                        bool with_squared) const {
  alignas(32) double acc[kPairs][kLanes] = {};
  alignas(32) double acc2[kPairs][kLanes] = {};
  alignas(32) double n[kLanes] = {}, n2[kLanes] = {}, m2sum[kLanes] = {};
  double t[2][6];
  for (int r = 0; r < 2; ++r)
    for (int k6 = 0; k6 < 6; ++k6) t[r][k6] = Tyz(r, k6);
  const double w00 = W(0, 0), w01 = W(0, 1), w11 = W(1, 1), k2 = k * k;
  const double* c[6];
  for (int q = 0; q < 6; ++q) c[q] = columns_[q].data();
  const std::size_t padded = columns_[0].size();
  const std::size_t real = size_;
  for (std::size_t i = 0; i < padded; i += kLanes) {
    for (int j = 0; j < kLanes; ++j) {
      double z[6];
      for (int q = 0; q < 6; ++q) z[q] = c[q][i + j];
      double r0 = 0.0, r1 = 0.0;
      for (int q = 0; q < 6; ++q) {
        r0 += t[0][q] * z[q];
        r1 += t[1][q] * z[q];
      }
      const double m2 = w00 * r0 * r0 + 2.0 * w01 * r0 * r1 + w11 * r1 * r1;
      double rho = m2 <= k2 ? 1.0 : k / std::sqrt(m2);
      if (i + j >= real) rho = 0.0;  // padding
      n[j] += rho;
      m2sum[j] += rho * m2;
      for (int p = 0; p < kPairs; ++p) acc[p][j] += rho * z[kPairRow[p]] * z[kPairCol[p]];
      if (with_squared) {
        const double rho2 = rho * rho;
        n2[j] += rho2;
        for (int p = 0; p < kPairs; ++p) acc2[p][j] += rho2 * z[kPairRow[p]] * z[kPairCol[p]];
      }
    }
  }
  WeightedMoments m;
  m.S = FromPairs(acc);
  if (with_squared) m.S_squared = FromPairs(acc2);
  for (int j = 0; j < kLanes; ++j) {
    m.n += n[j];
    m.n_squared += n2[j];
    m.sum_rho_mahalanobis2 += m2sum[j];
  }
  return m;
}

}  // namespace vfe
