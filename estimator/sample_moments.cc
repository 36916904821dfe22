#include "estimator/sample_moments.h"

#include <algorithm>
#include <cmath>

namespace vfe {
namespace {

constexpr int kLanes = 4;   // samples per SIMD register (AVX2: 4 doubles)
constexpr int kPairs = 21;  // upper triangle of a 6x6 moment
constexpr int kTile =
    256;  // samples per tile: its weighted rows (6 x 256 x 8 B = 12 KB) stay in L1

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

// sum over [0, len) of rows[a] * cols[b] for the 7 pairs of group kGroup. The 21 pairs are split in
// 3 groups so that 7 accumulators and the group's inputs fit in the 16 AVX registers: nothing
// spills in the inner loop.
template <int kGroup>
inline void AccumulateGroup(const double* const (&rows)[6], const double* const (&cols)[6],
                            std::size_t len, Lanes (&acc)[kPairs]) {
  Lanes a[7];
  for (int q = 0; q < 7; ++q) a[q] = acc[kGroup * 7 + q];
  for (std::size_t i = 0; i < len; i += kLanes) {
    for (int q = 0; q < 7; ++q) {
      const int p = kGroup * 7 + q;
      a[q] += Lanes::Map(rows[kPairRow[p]] + i) * Lanes::Map(cols[kPairCol[p]] + i);
    }
  }
  for (int q = 0; q < 7; ++q) acc[kGroup * 7 + q] = a[q];
}

inline void AccumulatePairs(const double* const (&rows)[6], const double* const (&cols)[6],
                            std::size_t len, Lanes (&acc)[kPairs]) {
  AccumulateGroup<0>(rows, cols, len, acc);
  AccumulateGroup<1>(rows, cols, len, acc);
  AccumulateGroup<2>(rows, cols, len, acc);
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
      if (error)
        *error =
            "sample " + std::to_string(i) + " (t = " + std::to_string(s.t) + " s) is not finite";
      return false;
    }
    columns_[0][n] = v0;
    columns_[1][n] = v1;
    columns_[2][n] = v2;
    columns_[3][n] = s.w_B[0];
    columns_[4][n] = s.w_B[1];
    columns_[5][n] = s.w_B[2];
    n += (v0 * v0 + v1 * v1 + v2 * v2 >= min_speed2) ? 1
                                                     : 0;  // keep the moving samples, branch-free
  }
  size_ = n;
  // Zero padding to a whole number of lanes: padded samples contribute nothing to any moment.
  const std::size_t padded = (n + kLanes - 1) / kLanes * kLanes;
  for (auto& c : columns_) {
    std::fill(c.begin() + static_cast<std::ptrdiff_t>(n),
              c.begin() + static_cast<std::ptrdiff_t>(padded), 0.0);
    c.resize(padded);
  }
  return true;
}

Matrix6d SampleSet::SecondMoment(Eigen::Matrix<double, 6, 1>* sum_z) const {
  Lanes acc[kPairs], sum[6];
  for (auto& a : acc) a.setZero();
  for (auto& a : sum) a.setZero();
  const std::size_t padded = columns_[0].size();
  for (std::size_t start = 0; start < padded; start += kTile) {
    const std::size_t len = std::min<std::size_t>(kTile, padded - start);
    const double* const z[6] = {columns_[0].data() + start, columns_[1].data() + start,
                                columns_[2].data() + start, columns_[3].data() + start,
                                columns_[4].data() + start, columns_[5].data() + start};
    AccumulatePairs(z, z, len, acc);
    if (sum_z) {
      for (int q = 0; q < 6; ++q)
        for (std::size_t i = 0; i < len; i += kLanes) sum[q] += Lanes::Map(z[q] + i);
    }
  }
  if (sum_z) {
    for (int q = 0; q < 6; ++q) (*sum_z)[q] = sum[q].sum();
  }
  return FromPairs(acc);
}

WeightedMoments SampleSet::HuberMoments(const Eigen::Matrix<double, 2, 6>& Tyz,
                                        const Eigen::Matrix2d& W, double k,
                                        bool with_squared) const {
  Lanes acc[kPairs], acc2[kPairs];
  for (int p = 0; p < kPairs; ++p) acc[p].setZero(), acc2[p].setZero();
  Lanes n = Lanes::Zero(), n2 = Lanes::Zero(), m2sum = Lanes::Zero();
  const double w00 = W(0, 0), w01 = 2.0 * W(0, 1), w11 = W(1, 1), tiny = k * k * 1e-300;
  alignas(32) double rho[kTile];
  alignas(32) double weighted[6][kTile];
  const double* const y[6] = {weighted[0], weighted[1], weighted[2],
                              weighted[3], weighted[4], weighted[5]};
  const std::size_t padded = columns_[0].size();
  for (std::size_t start = 0; start < padded; start += kTile) {
    const std::size_t len = std::min<std::size_t>(kTile, padded - start);
    const double* const z[6] = {columns_[0].data() + start, columns_[1].data() + start,
                                columns_[2].data() + start, columns_[3].data() + start,
                                columns_[4].data() + start, columns_[5].data() + start};
    for (std::size_t i = 0; i < len; i += kLanes) {
      Lanes r0 = Tyz(0, 0) * Lanes::Map(z[0] + i), r1 = Tyz(1, 0) * Lanes::Map(z[0] + i);
      for (int q = 1; q < 6; ++q) {
        r0 += Tyz(0, q) * Lanes::Map(z[q] + i);
        r1 += Tyz(1, q) * Lanes::Map(z[q] + i);
      }
      const Lanes m2 = w00 * r0 * r0 + w01 * r0 * r1 + w11 * r1 * r1;
      // rho = min(1, k / m), branch-free; padded samples have z = 0, m2 = 0, rho = 1.
      const Lanes r = (k * m2.max(tiny).rsqrt()).min(1.0);
      Lanes::Map(rho + i) = r;
      n += r;
      m2sum += r * m2;
      for (int q = 0; q < 6; ++q) Lanes::Map(weighted[q] + i) = r * Lanes::Map(z[q] + i);
    }
    AccumulatePairs(y, z, len, acc);
    if (with_squared) {
      for (std::size_t i = 0; i < len; i += kLanes) {
        const Lanes r = Lanes::Map(rho + i);
        n2 += r * r;
        for (int q = 0; q < 6; ++q) Lanes::Map(weighted[q] + i) *= r;
      }
      AccumulatePairs(y, z, len, acc2);
    }
  }
  WeightedMoments m;
  m.S = FromPairs(acc);
  const double padding = static_cast<double>(padded - size_);  // each padded sample added rho = 1
  m.n = n.sum() - padding;
  m.sum_rho_mahalanobis2 = m2sum.sum();
  if (with_squared) {
    m.S_squared = FromPairs(acc2);
    m.n_squared = n2.sum() - padding;
  }
  return m;
}

}  // namespace vfe
