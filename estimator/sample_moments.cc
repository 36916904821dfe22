#include "estimator/sample_moments.h"

#include <algorithm>
#include <cmath>

namespace vfe {
namespace {

constexpr int kLanes = 4;  // independent accumulators per moment: lets the compiler vectorise the reductions
constexpr int kPairs = 21;  // upper triangle of a 6x6 moment

constexpr int kPairRow[kPairs] = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 4, 4, 5};
constexpr int kPairCol[kPairs] = {0, 1, 2, 3, 4, 5, 1, 2, 3, 4, 5, 2, 3, 4, 5, 3, 4, 5, 4, 5, 5};

using Lanes = Eigen::Array<double, kLanes, 1>;  // one SIMD register of samples (AVX2: 4 doubles)

Matrix6d FromPairs(const Lanes (&acc)[kPairs]) {
  Matrix6d S;
  for (int p = 0; p < kPairs; ++p) {
    const double sum = acc[p].sum();
    S(kPairRow[p], kPairCol[p]) = sum;
    S(kPairCol[p], kPairRow[p]) = sum;
  }
  return S;
}

}  // namespace

bool SampleSet::Assign(const ImuLog& log, double min_speed_mps, std::string* error) {
  const double min_speed2 = min_speed_mps * min_speed_mps;
  for (auto& c : columns_) c.resize(log.size() + kLanes);
  std::size_t n = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const ImuSample& s = log[i];
    const double v0 = s.v_B[0], v1 = s.v_B[1], v2 = s.v_B[2];
    if (!std::isfinite(v0 + v1 + v2 + s.w_B[0] + s.w_B[1] + s.w_B[2] + s.t)) {
      if (error) *error = "sample " + std::to_string(i) + " (t = " + std::to_string(s.t) + " s) is not finite";
      return false;
    }
    columns_[0][n] = v0;
    columns_[1][n] = v1;
    columns_[2][n] = v2;
    columns_[3][n] = s.w_B[0];
    columns_[4][n] = s.w_B[1];
    columns_[5][n] = s.w_B[2];
    n += (v0 * v0 + v1 * v1 + v2 * v2 >= min_speed2) ? 1 : 0;  // keep the moving samples, branch-free
  }
  size_ = n;
  // Zero padding to a whole number of lanes: padded samples contribute nothing to any moment.
  const std::size_t padded = (n + kLanes - 1) / kLanes * kLanes;
  for (auto& c : columns_) {
    std::fill(c.begin() + static_cast<std::ptrdiff_t>(n), c.begin() + static_cast<std::ptrdiff_t>(padded), 0.0);
    c.resize(padded);
  }
  return true;
}

Matrix6d SampleSet::SecondMoment(Eigen::Matrix<double, 6, 1>* sum_z) const {
  Lanes acc[kPairs], sum[6];
  for (auto& a : acc) a.setZero();
  for (auto& a : sum) a.setZero();
  const std::size_t padded = columns_[0].size();
  for (std::size_t i = 0; i < padded; i += kLanes) {
    Lanes z[6];
    for (int q = 0; q < 6; ++q) {
      z[q] = Lanes::Map(columns_[q].data() + i);
      sum[q] += z[q];
    }
    for (int p = 0; p < kPairs; ++p) acc[p] += z[kPairRow[p]] * z[kPairCol[p]];
  }
  if (sum_z) {
    for (int q = 0; q < 6; ++q) (*sum_z)[q] = sum[q].sum();
  }
  return FromPairs(acc);
}

namespace {

template <bool kWithSquared>
WeightedMoments Huber(const std::vector<double> (&columns)[6], std::size_t real, const Eigen::Matrix<double, 2, 6>& Tyz,
                      const Eigen::Matrix2d& W, double k) {
  Lanes acc[kPairs], acc2[kPairs];
  for (int p = 0; p < kPairs; ++p) acc[p].setZero(), acc2[p].setZero();
  Lanes n = Lanes::Zero(), n2 = Lanes::Zero(), m2sum = Lanes::Zero();
  const double w00 = W(0, 0), w01 = 2.0 * W(0, 1), w11 = W(1, 1), tiny = k * k * 1e-300;
  const std::size_t padded = columns[0].size();
  for (std::size_t i = 0; i < padded; i += kLanes) {
    Lanes z[6];
    for (int q = 0; q < 6; ++q) z[q] = Lanes::Map(columns[q].data() + i);
    Lanes r0 = Tyz(0, 0) * z[0], r1 = Tyz(1, 0) * z[0];
    for (int q = 1; q < 6; ++q) {
      r0 += Tyz(0, q) * z[q];
      r1 += Tyz(1, q) * z[q];
    }
    const Lanes m2 = w00 * r0 * r0 + w01 * r0 * r1 + w11 * r1 * r1;
    // rho = min(1, k / m), branch-free; padded samples have z = 0, m2 = 0, rho = 1.
    const Lanes rho = (k * m2.max(tiny).rsqrt()).min(1.0);
    n += rho;
    m2sum += rho * m2;
    for (int p = 0; p < kPairs; ++p) acc[p] += rho * z[kPairRow[p]] * z[kPairCol[p]];
    if constexpr (kWithSquared) {
      const Lanes rho2 = rho * rho;
      n2 += rho2;
      for (int p = 0; p < kPairs; ++p) acc2[p] += rho2 * z[kPairRow[p]] * z[kPairCol[p]];
    }
  }
  WeightedMoments m;
  m.S = FromPairs(acc);
  const double padding = static_cast<double>(padded - real);  // each padded sample added rho = 1
  m.n = n.sum() - padding;
  m.sum_rho_mahalanobis2 = m2sum.sum();
  if (kWithSquared) {
    m.S_squared = FromPairs(acc2);
    m.n_squared = n2.sum() - padding;
  }
  return m;
}

}  // namespace

WeightedMoments SampleSet::HuberMoments(const Eigen::Matrix<double, 2, 6>& Tyz, const Eigen::Matrix2d& W, double k,
                                        bool with_squared) const {
  return with_squared ? Huber<true>(columns_, size_, Tyz, W, k) : Huber<false>(columns_, size_, Tyz, W, k);
}

}  // namespace vfe
