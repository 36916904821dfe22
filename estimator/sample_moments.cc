#include "estimator/sample_moments.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <utility>

namespace vfe {
namespace {

constexpr int kLanes = 4;  // samples per SIMD register (AVX2: 4 doubles)
constexpr int kGroupSize = 7;
constexpr int kPairs = kDataDim * (kDataDim + 1) / 2;  // upper triangle of the 13x13 moment: 91
constexpr int kGroups = (kPairs + kGroupSize - 1) / kGroupSize;  // 13 groups of 7
constexpr int kSlots = kGroups * kGroupSize;
// samples per tile: its weighted rows (13 x 256 x 8 B = 26 KB) stay in L1
constexpr int kTile = 256;

using Lanes = Eigen::Array<double, kLanes, 1>;  // one SIMD register of samples (AVX2: 4 doubles)

struct PairTable {
  int row[kSlots];
  int col[kSlots];
};
// The pairs of v_B, w_B (columns 0-5) first: their 21 pairs fill the first kRateGroups groups,
// which feature rebuilds at the same samples do not change (SampleSet::rate_moment_).
constexpr int kRateDim = 6;
constexpr int kRatePairs = kRateDim * (kRateDim + 1) / 2;
constexpr int kRateGroups = kRatePairs / kGroupSize;
static_assert(kRateGroups * kGroupSize == kRatePairs, "the v_B, w_B pairs fill whole groups");
// Then the pairs with the slip regressor u_B (columns 6-8): their 36 pairs and the next 6 fill the
// kSlipGroups groups after them, the only ones a rebuild of the slip regressor alone changes
// (SampleSet::SlipMoment).
constexpr int kSlipFirst = 6, kSlipLast = 9;
constexpr int kSlipGroups = 6;
constexpr bool IsSlipPair(int a, int b) {
  return (a >= kSlipFirst && a < kSlipLast) || (b >= kSlipFirst && b < kSlipLast);
}
constexpr PairTable MakePairTable() {
  PairTable t{};
  int p = 0;
  for (int a = 0; a < kDataDim; ++a)
    for (int b = a; b < kRateDim; ++b, ++p) t.row[p] = a, t.col[p] = b;
  for (const bool slip : {true, false})
    for (int a = 0; a < kDataDim; ++a)
      for (int b = std::max(a, kRateDim); b < kDataDim; ++b)
        if (IsSlipPair(a, b) == slip) t.row[p] = a, t.col[p] = b, ++p;
  for (; p < kSlots; ++p) t.row[p] = 0, t.col[p] = 0;  // padding slot, never read back
  return t;
}
constexpr PairTable kPair = MakePairTable();
constexpr int SlipPairCount() {
  int n = 0;
  for (int a = 0; a < kDataDim; ++a)
    for (int b = std::max(a, kRateDim); b < kDataDim; ++b) n += IsSlipPair(a, b);
  return n;
}
static_assert(SlipPairCount() <= kSlipGroups * kGroupSize &&
                  SlipPairCount() > (kSlipGroups - 1) * kGroupSize,
              "the slip regressor's pairs fill kSlipGroups groups");

// S(a, b) = S(b, a) = the lane sum of acc[p] for the pairs p in [first, last).
void FromPairs(const Lanes (&acc)[kSlots], int first, int last, DataMatrix* S) {
  for (int p = first; p < last; ++p) {
    const double sum = acc[p].sum();
    (*S)(kPair.row[p], kPair.col[p]) = sum;
    (*S)(kPair.col[p], kPair.row[p]) = sum;
  }
}
DataMatrix FromPairs(const Lanes (&acc)[kSlots]) {
  DataMatrix S;
  FromPairs(acc, 0, kPairs, &S);
  return S;
}

using Columns = const double* const (&)[kDataDim];

// sum over [0, len) of rows[a] * cols[b] for the 7 pairs of group kGroup. The 91 pairs are split in
// groups of 7 so that 7 accumulators and the group's inputs fit in the 16 AVX registers: nothing
// spills in the inner loop.
template <int kGroup>
inline void AccumulateGroup(Columns rows, Columns cols, std::size_t len, Lanes (&acc)[kSlots]) {
  Lanes a[kGroupSize];
  for (int q = 0; q < kGroupSize; ++q) a[q] = acc[kGroup * kGroupSize + q];
  for (std::size_t i = 0; i < len; i += kLanes) {
    for (int q = 0; q < kGroupSize; ++q) {
      constexpr int base = kGroup * kGroupSize;
      a[q] += Lanes::Map(rows[kPair.row[base + q]] + i) * Lanes::Map(cols[kPair.col[base + q]] + i);
    }
  }
  for (int q = 0; q < kGroupSize; ++q) acc[kGroup * kGroupSize + q] = a[q];
}

template <int kFirst, int... kGroup>
inline void AccumulateAll(Columns rows, Columns cols, std::size_t len, Lanes (&acc)[kSlots],
                          std::integer_sequence<int, kGroup...>) {
  (AccumulateGroup<kFirst + kGroup>(rows, cols, len, acc), ...);
}

// Groups [kFirst, kLast) of the pairs.
template <int kFirst = 0, int kLast = kGroups>
inline void AccumulatePairs(Columns rows, Columns cols, std::size_t len, Lanes (&acc)[kSlots]) {
  AccumulateAll<kFirst>(rows, cols, len, acc, std::make_integer_sequence<int, kLast - kFirst>{});
}

// The lane accumulators of the pair groups [kFirst, kLast) over the (padded) columns, tile by
// tile; *sum, if given, the columns' lane sums.
template <int kFirst, int kLast>
void AccumulateColumns(const UninitializedVector<double> (&columns)[kDataDim], Lanes (&acc)[kSlots],
                       Lanes (*sum)[kDataDim]) {
  for (auto& a : acc) a.setZero();
  if (sum)
    for (auto& a : *sum) a.setZero();
  const std::size_t padded = columns[0].size();
  for (std::size_t start = 0; start < padded; start += kTile) {
    const std::size_t len = std::min<std::size_t>(kTile, padded - start);
    const double* z[kDataDim];
    for (int q = 0; q < kDataDim; ++q) z[q] = columns[q].data() + start;
    AccumulatePairs<kFirst, kLast>(z, z, len, acc);
    if (sum) {
      for (int q = 0; q < kDataDim; ++q)
        for (std::size_t i = 0; i < len; i += kLanes) (*sum)[q] += Lanes::Map(z[q] + i);
    }
  }
}

}  // namespace

void SampleSet::ComputeNoiseSums() {
  // White gyro noise n_i of variance sigma_w^2 enters u_i = s_i y_i through y_i = (1 - g_i) y_{i-1}
  // + g_i s_i f_i (w_i + n_i) (f_i the saturation factor, taken as given): E[n_i u_i] = g_i f_i
  // s_i^2 sigma_w^2 and, for a slowly varying gain, E[(s_i y_i)^2] from the noise = s_i^4 f_i^2
  // sigma_w^2 g_i / (2 - g_i) (g = 1: f s^2 and f^2 s^4, no lag); a_x over a window dt_i has noise
  // variance 2 sigma_v^2 / dt_i^2 (NoiseSums).
  noise_sums_ = {};
  const bool lag = log_.relaxation_length_m > 0.0;
  if (size_ == log_.size) {  // every sample kept: one vectorised pass over the log's arrays
    const auto n = static_cast<Eigen::Index>(size_);
    const Eigen::Map<const Eigen::ArrayXd> s(speed_.data(), n),
        inv_dt(log_.inv_window_dt.data(), n);
    const Eigen::Map<const Eigen::ArrayXd> f(saturation_.data(), n);
    if (lag) {
      const Eigen::Map<const Eigen::ArrayXd> g(gain_.data(), n);
      noise_sums_.sum_s2 = (g * f * s.square()).sum();
      noise_sums_.sum_s4 = ((s * f).square() * s.square() * g / (2.0 - g)).sum();
    } else {
      noise_sums_.sum_s2 = (f * s.square()).sum();
      noise_sums_.sum_s4 = ((s * f).square() * s.square()).sum();
    }
    noise_sums_.sum_s2_accel = (2.0 * s.square() * inv_dt.square()).sum();
    return;
  }
  for (std::size_t q = 0; q < size_; ++q) {
    const std::size_t i = log_index_[q];
    const double v2 = speed_[i] * speed_[i], g = lag ? gain_[i] : 1.0, f = saturation_[i],
                 inv_dt = log_.inv_window_dt[i];
    noise_sums_.sum_s2 += g * f * v2;
    noise_sums_.sum_s4 += v2 * v2 * f * f * g / (2.0 - g);
    noise_sums_.sum_s2_accel += 2.0 * v2 * inv_dt * inv_dt;
  }
}

namespace {

// Names the first sample of the log that is not finite or whose time does not increase in *error
// (the cold path of Assign, which checks all samples at once while copying them).
void NameInvalidSample(const ImuLog& log, std::string* error) {
  for (std::size_t i = 0; i < log.size(); ++i) {
    const ImuSample& s = log[i];
    if (!s.v_B.allFinite() || !s.w_B.allFinite() || !std::isfinite(s.t)) {
      if (error)
        *error =
            "sample " + std::to_string(i) + " (t = " + std::to_string(s.t) + " s) is not finite";
      return;
    }
    if (i > 0 && !(s.t > log[i - 1].t)) {
      if (error)
        *error = "sample " + std::to_string(i) + " (t = " + std::to_string(s.t) +
                 " s): time does not increase";
      return;
    }
  }
}

// The ends of each sample's window of half-width h: the first sample at or after t_i - h and the
// last at or before t_i + h (t increasing).
void WindowEnds(const double* t, std::size_t n, double h, std::uint32_t* lo_of,
                std::uint32_t* hi_of) {
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (t[lo] < t[i] - h) ++lo;
    if (hi < i) hi = i;
    while (hi + 1 < n && t[hi + 1] <= t[i] + h) ++hi;
    lo_of[i] = static_cast<std::uint32_t>(lo);
    hi_of[i] = static_cast<std::uint32_t>(hi);
  }
}

// The weights of the local quadratic least-squares fit over the window [lo_i, hi_i] in the sample
// index, evaluated at the sample: with W_k = sum_j d^k x_j, d = j - i, the fit's value at d = 0 is
// c0 W0 + c1 W1 + c2 W2 (Cramer's rule on the 3 x 3 normal equations, whose entries D_k = sum d^k
// are Faulhaber's power sums of the window's integer ends). A window of fewer than 3 samples keeps
// the sample's own value (own_i).
void QuadraticFitWeights(const std::uint32_t* lo, const std::uint32_t* hi, std::size_t n,
                         double* c0, double* c1, double* c2, char* own) {
  // sum_{d=1}^{m} d^k, k = 1..4
  const auto S1 = [](double m) { return m * (m + 1.0) / 2.0; };
  const auto S2 = [](double m) { return m * (m + 1.0) * (2.0 * m + 1.0) / 6.0; };
  const auto S4 = [](double m) {
    return m * (m + 1.0) * (2.0 * m + 1.0) * (3.0 * m * m + 3.0 * m - 1.0) / 30.0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && lo[i] - lo[i - 1] == 1 && hi[i] - hi[i - 1] == 1) {  // the same window, moved on
      c0[i] = c0[i - 1], c1[i] = c1[i - 1], c2[i] = c2[i - 1], own[i] = own[i - 1];
      continue;
    }
    const double back = static_cast<double>(i - lo[i]), ahead = static_cast<double>(hi[i] - i);
    const double D0 = back + ahead + 1.0, D1 = S1(ahead) - S1(back), D2 = S2(ahead) + S2(back),
                 D3 = S1(ahead) * S1(ahead) - S1(back) * S1(back), D4 = S4(ahead) + S4(back);
    const double m0 = D2 * D4 - D3 * D3, m1 = D1 * D4 - D3 * D2, m2 = D1 * D3 - D2 * D2;
    const double det = D0 * m0 - D1 * m1 + D2 * m2;
    own[i] = hi[i] - lo[i] < 2 || !(det > 0.0);
    const double inv_det = own[i] ? 0.0 : 1.0 / det;
    c0[i] = m0 * inv_det, c1[i] = -m1 * inv_det, c2[i] = m2 * inv_det;
  }
}

// x's local quadratic least-squares fit over each sample's window [lo_i, hi_i] in the sample index,
// evaluated at the sample (weights c0..c2, own: QuadraticFitWeights): a Savitzky-Golay filter, flat
// to the second derivative, so that a manoeuvre's yaw rate passes within 1.4 % up to 0.375 Hz at
// +-0.6 s (a moving average over +-0.4 s shrank a 4 s slalom's s w_z^2 by 12 %, and K_d, rescaled
// by as much, crossed its implausibility bound on the SUV) while the body's ride modes above 1 Hz
// are cut. The window's sums T_k = sum (j - r)^k x_j about a reference sample r slide from sample
// to sample (the windows' ends only move forwards; each T_k's chain is one addition per end that
// moves) and are summed afresh at a new reference every kResum samples against rounding; W_k
// follows from T_k by the binomial shift from r to i.
Eigen::ArrayXd LocalQuadraticFit(const Eigen::ArrayXd& x, const std::uint32_t* lo,
                                 const std::uint32_t* hi, const double* c0, const double* c1,
                                 const double* c2, const char* own) {
  constexpr Eigen::Index kResum = 1024;
  const Eigen::Index n = x.size();
  Eigen::ArrayXd fit(n);
  double T0 = 0.0, T1 = 0.0, T2 = 0.0;
  Eigen::Index first = 0, last = -1, r = 0;  // the window the sums hold, and their reference
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i % kResum == 0) {
      T0 = T1 = T2 = 0.0;
      r = i, first = lo[i], last = hi[i];
      for (Eigen::Index j = first; j <= last; ++j) {
        const double d = static_cast<double>(j - r);
        T0 += x[j], T1 += d * x[j], T2 += d * d * x[j];
      }
    } else {
      while (last < static_cast<Eigen::Index>(hi[i])) {
        ++last;
        const double d = static_cast<double>(last - r), xd = d * x[last];
        T0 += x[last], T1 += xd, T2 += d * xd;
      }
      while (first < static_cast<Eigen::Index>(lo[i])) {
        const double d = static_cast<double>(first - r), xd = d * x[first];
        T0 -= x[first], T1 -= xd, T2 -= d * xd;
        ++first;
      }
    }
    const double b = static_cast<double>(i - r);
    const double W1 = T1 - b * T0, W2 = T2 - b * (2.0 * T1 - b * T0);
    fit[i] = own[i] ? x[i] : c0[i] * T0 + c1[i] * W1 + c2[i] * W2;
  }
  return fit;
}

}  // namespace

bool SampleSet::Assign(const ImuLog& log, double min_speed_mps, double accel_half_window_s,
                       std::string* error, const Eigen::Vector3d& lbar_B,
                       const std::vector<char>& drop, double relaxation_length_m,
                       const Eigen::Vector3d& zbar_B, const Eigen::Vector3d& xbar_B,
                       double tyre_saturation, double cornering_half_window_s,
                       bool build_features) {
  const std::size_t n = log.size();
  LogColumns& L = log_;
  L.size = n;
  L.relaxation_length_m = relaxation_length_m;
  L.tyre_saturation = tyre_saturation;
  L.t.resize(n);
  for (int j = 0; j < 3; ++j) L.v[j].resize(n), L.w[j].resize(n);
  L.step_dt.resize(n);
  L.lo.resize(n);
  L.hi.resize(n);
  L.inv_window_dt.resize(n);
  L.moving.resize(n);
  // Raw pointers: the char stores of `moving` may alias anything, and would otherwise make every
  // iteration reload the columns' data pointers.
  double* const t = L.t.data();
  double* const v[3] = {L.v[0].data(), L.v[1].data(), L.v[2].data()};
  double* const w[3] = {L.w[0].data(), L.w[1].data(), L.w[2].data()};
  double* const step_dt = L.step_dt.data();
  char* const moving = L.moving.data();
  // One pass over the log copies it and checks that every sample is finite with increasing time.
  const double min_speed2 = min_speed_mps * min_speed_mps;
  bool valid = true;
  for (std::size_t i = 0; i < n; ++i) {
    const ImuSample& s = log[i];
    valid &= RatesAndVelocityFinite(s) & std::isfinite(s.t) & (i == 0 || s.t > log[i - 1].t);
    t[i] = s.t;
    for (int j = 0; j < 3; ++j) v[j][i] = s.v_B[j], w[j][i] = s.w_B[j];
    step_dt[i] = i > 0 ? s.t - log[i - 1].t : 0.0;
    moving[i] = s.v_B.squaredNorm() >= min_speed2;
  }
  if (!valid) {
    *this = SampleSet();
    NameInvalidSample(log, error);
    return false;
  }
  // The a_x window's ends: the first sample at or after t - h, the last at or before t + h.
  WindowEnds(t, n, accel_half_window_s, L.lo.data(), L.hi.data());
  double* const inv_window_dt = L.inv_window_dt.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double dt = t[L.hi[i]] - t[L.lo[i]];
    inv_window_dt[i] = dt > 0.0 ? 1.0 / dt : 0.0;
  }
  if (cornering_half_window_s > 0.0) {
    L.corner_lo.resize(n);
    L.corner_hi.resize(n);
    for (auto& c : L.corner_weight) c.resize(n);
    L.corner_own.resize(n);
    WindowEnds(t, n, cornering_half_window_s, L.corner_lo.data(), L.corner_hi.data());
    QuadraticFitWeights(L.corner_lo.data(), L.corner_hi.data(), n, L.corner_weight[0].data(),
                        L.corner_weight[1].data(), L.corner_weight[2].data(), L.corner_own.data());
  } else {
    L.corner_lo.clear();
    L.corner_hi.clear();
  }
  log_index_.clear();  // a new log: every column is rebuilt
  sum_w_B_.setZero();  // (Rebuild keeps them when no sample is kept: then they sum nothing)
  rate_moment_.setZero();
  features_built_ = false;
  SelectSamples(drop);
  if (build_features) BuildFeatures(lbar_B, zbar_B, xbar_B);
  return true;
}

void SampleSet::Rebuild(const Eigen::Vector3d& lbar_B, const std::vector<char>& drop,
                        const Eigen::Vector3d& zbar_B, const Eigen::Vector3d& xbar_B) {
  SelectSamples(drop);
  BuildFeatures(lbar_B, zbar_B, xbar_B);
}

void SampleSet::SelectSamples(const std::vector<char>& drop) {
  const LogColumns& L = log_;
  const std::size_t n_log = L.size;
  // The kept samples: moving and not dropped. Columns v_B, w_B are gathered only when they change.
  // Branch-free: k advances past sample i only when it is kept.
  scratch_index_.resize(n_log);
  std::size_t k = 0;
  if (drop.empty()) {
    for (std::size_t i = 0; i < n_log; ++i) scratch_index_[k] = i, k += L.moving[i] != 0;
  } else {
    for (std::size_t i = 0; i < n_log; ++i)
      scratch_index_[k] = i, k += (L.moving[i] != 0) & (drop[i] == 0);
  }
  scratch_index_.resize(k);
  const bool same_samples = scratch_index_ == log_index_ && columns_[0].size() >= k;
  size_ = k;
  if (same_samples) return;
  log_index_.swap(scratch_index_);
  const std::size_t padded = (k + kLanes - 1) / kLanes * kLanes;
  const bool all = k == n_log;  // kept index i is log index i
  const std::size_t* const idx = log_index_.data();
  for (auto& c : columns_) c.resize(padded);
  for (int j = 0; j < 3; ++j) {
    for (const auto& [from, to] : {std::pair{L.v[j].data(), columns_[j].data()},
                                   std::pair{L.w[j].data(), columns_[3 + j].data()}}) {
      for (std::size_t q = 0; q < k; ++q) to[q] = from[all ? q : idx[q]];
    }
  }
  // Zero padding to a whole number of lanes: padded samples contribute nothing to any moment.
  for (auto& c : columns_) std::fill(c.begin() + static_cast<std::ptrdiff_t>(k), c.end(), 0.0);
  sum_w_B_ = SumColumns(3);
  ComputeRateMoment();
  features_built_ = false;
}

void SampleSet::BuildFeatures(const Eigen::Vector3d& lbar_B, const Eigen::Vector3d& zbar_B,
                              const Eigen::Vector3d& xbar_B) {
  const LogColumns& L = log_;
  const std::size_t n_log = L.size;
  const auto n = static_cast<Eigen::Index>(n_log);
  const std::size_t k = size_;
  const bool all = k == n_log;  // kept index i is log index i
  const std::size_t* const idx = log_index_.data();
  using Column = Eigen::Map<const Eigen::ArrayXd>;
  const Column v0(L.v[0].data(), n), v1(L.v[1].data(), n), v2(L.v[2].data(), n);
  const Column w0(L.w[0].data(), n), w1(L.w[1].data(), n), w2(L.w[2].data(), n);
  // Built at the same samples, lever arm and axes as last time, only the slip regressor can differ
  // (the tyres' saturation kappa and relaxation length, SetTyreSaturation, SetRelaxationLength):
  // the speed, s a_x and the cornering features are kept (the consider rebuilds).
  const bool slip_only = features_built_ && lbar_B == built_lbar_B_ && zbar_B == built_zbar_B_ &&
                         xbar_B == built_xbar_B_;
  const double sigma = L.relaxation_length_m;
  const bool lag = sigma > 0.0;
  speed_.resize(n_log);
  Eigen::Map<Eigen::ArrayXd> speed(speed_.data(), n);
  if (!slip_only) {
    const double l0 = lbar_B[0], l1 = lbar_B[1], l2 = lbar_B[2];
    // s = |v_B + w_B x lbar_B| of every sample, in one vectorised pass.
    speed = ((v0 + (w1 * l2 - w2 * l1)).square() + (v1 + (w2 * l0 - w0 * l2)).square() +
             (v2 + (w0 * l1 - w1 * l0)).square())
                .sqrt();
  }
  if (!slip_only || sigma != built_relaxation_length_m_) {
    // The tyres' lateral slip follows the steady-state slip with a relaxation length sigma: in
    // distance, d(alpha)/dx = (alpha_ss - alpha) / sigma, so over a sample of length s dt the
    // lagged lateral acceleration y = L[s w_B] moves a fraction g = 1 - exp(-s dt / sigma)
    // towards s w_B (docs/vehicle_terms_derivation.txt, "Tyre relaxation"). sigma = 0: no lag,
    // u_B = s^2 w_B.
    if (lag && n_log > 0) {
      gain_.resize(n_log);
      Eigen::Map<Eigen::ArrayXd> gain(gain_.data(), n);
      gain = 1.0 - (-speed * Column(L.step_dt.data(), n) / sigma).exp();
      gain[0] = 1.0;
    }
  }
  // u_B = s L[s w_B] (the lag runs over every sample, moving or not), s a_x and the cornering
  // features, written straight into the columns when every sample is kept.
  double* u[3];
  double* s_a_x;
  double* corner[3];
  if (all) {
    for (int j = 0; j < 3; ++j) u[j] = columns_[6 + j].data();
    s_a_x = columns_[9].data();
    for (int j = 0; j < 3; ++j) corner[j] = columns_[10 + j].data();
  } else {
    for (auto& c : full_) c.resize(n_log);
    for (int j = 0; j < 3; ++j) u[j] = full_[j].data();
    s_a_x = full_[3].data();
    for (int j = 0; j < 3; ++j) corner[j] = full_[4 + j].data();
  }
  // The cornering features (docs/vehicle_terms_derivation.txt, "Cornering"): s w_z(V)^2, the body
  // roll's share of the pitch rate per unit gamma, and s a_y^2 = s^3 w_z(V)^2, the regressor of
  // K_c. Gyro noise adds sigma_w^2 s^3 to the mean of s a_y^2, below 1e-5 of a 0.5 m/s^2 turn's at
  // the noise of an industrial MEMS gyro: not corrected.
  const Eigen::ArrayXd w_z = zbar_B[0] * w0 + zbar_B[1] * w1 + zbar_B[2] * w2;
  if (!slip_only) {
    // w_z_mean: w_z's local quadratic fit over the cornering window (EstimatorOptions'
    // cornering_half_window_s), the manoeuvre's yaw rate without a rough road's fluctuations at the
    // body's ride modes, which correlate with the bumps' vertical velocity.
    const Eigen::ArrayXd w_z_mean =
        L.corner_lo.empty() || n_log == 0
            ? w_z
            : LocalQuadraticFit(w_z, L.corner_lo.data(), L.corner_hi.data(),
                                L.corner_weight[0].data(), L.corner_weight[1].data(),
                                L.corner_weight[2].data(), L.corner_own.data());
    Eigen::Map<Eigen::ArrayXd> roll_share(corner[0], n), cornering(corner[1], n),
        roll_axis(corner[2], n);
    roll_share = speed * w_z_mean.square();
    // the turns' quasi-static lateral acceleration, s w_z_mean (RollAxisSeparationByTurns)
    turn_accel_.resize(n_log);
    Eigen::Map<Eigen::ArrayXd>(turn_accel_.data(), n) = speed * w_z_mean;
    cornering = speed.square() * roll_share;
    // a_y w_x(V): the roll axis's lateral shift in turns, K_r (derivation item 11)
    // (a_y from the sample's own yaw rate, as in the slip's saturation factor below: both pair it
    // with the roll rate of the same instant, which peaks in the turn-in transients that a filter
    // rounds off; with a +-0.4 s moving average there the flat multi-line's y_V bias went from -23
    // to -39 mm, and the default experiment's z_V error from 35 to 43 mm)
    roll_axis = speed * w_z * (xbar_B[0] * w0 + xbar_B[1] * w1 + xbar_B[2] * w2);
  }
  const double* const sp = speed_.data();
  const std::uint32_t* const lo = L.lo.data();
  const std::uint32_t* const hi = L.hi.data();
  const double* const inv_window_dt = L.inv_window_dt.data();
  // a_x: the rate of change of s over the sample's window
  const auto accel = [&](std::size_t i) { return (sp[hi[i]] - sp[lo[i]]) * inv_window_dt[i]; };
  // The tyres' saturation: the slip angle grows as the lateral force nears the grip limit, alpha =
  // (F / C_alpha) (1 + kappa (a_y / g)^2) (the Magic Formula's inverse to third order;
  // VehicleDynamicsOptions::tyre_saturation), so the slip regressor's input is s w_B f, f = 1 +
  // kappa (s w_z(V) / g)^2. Under a_x (the smoothed rate of change of s) the rear axle carries the
  // fraction q = 1 + eps a_x of its static load (VehicleDynamicsOptions::rear_load_transfer_s2pm):
  // its cornering stiffness is q^p times the static one and its utilisation a_y / (g q), so f =
  // q^-p (1 + kappa (s w_z(V) / (g q))^2) (docs/vehicle_terms_derivation.txt, item 13).
  saturation_.resize(n_log);
  Eigen::Map<Eigen::ArrayXd> factor(saturation_.data(), n);
  const double eps = L.rear_load_transfer_s2pm;
  if (eps == 0.0) {
    factor = 1.0 + L.tyre_saturation * (speed * w_z / kGravityMps2).square();
  } else {
    for (std::size_t i = 0; i < n_log; ++i)  // q, then f from it
      factor[static_cast<Eigen::Index>(i)] = std::max(kMinRearLoadFraction, 1.0 + eps * accel(i));
    factor = (1.0 + L.tyre_saturation * (speed * w_z / kGravityMps2).square() / factor.square()) *
             (-kCorneringStiffnessLoadExponent * factor.log()).exp();
  }
  // s f_x = s (a_x + c_d s^2): the squat's force without the rolling resistance (the model's a_r).
  // The drag's share uses the sample's own speed; its noise, 2 c_d s sigma_v (8e-4 m/s^2 at 30 m/s
  // and 0.05 m/s), is below a 1 s window's a_x noise by 40 times: not corrected.
  const double c_d = L.aero_drag_per_m;
  const auto speed_times_accel = [&](std::size_t i) {
    return sp[i] * (accel(i) + c_d * sp[i] * sp[i]);
  };
  if (lag) {
    // One loop for the lag and s a_x: the lag's recursion waits on its own additions, and the
    // independent s a_x (a division per sample) runs in those waits instead of a pass of its own.
    const double* const g = gain_.data();
    const double* const f = saturation_.data();
    const double* const w[3] = {L.w[0].data(), L.w[1].data(), L.w[2].data()};
    const auto lag_loop = [&](auto with_accel) {
      double y0 = 0.0, y1 = 0.0, y2 = 0.0;  // L[s f w_B]; g_0 = 1 starts it at s_0 f_0 w_0
      for (std::size_t i = 0; i < n_log; ++i) {
        // y <- (1 - g) y + g s f w: one multiply-add on the recursion's chain, where y + g (s f w
        // - y) had three (the recursion's latency bounds this loop).
        const double v = sp[i], gi = g[i], keep = 1.0 - gi, gv = gi * v * f[i];
        y0 = keep * y0 + gv * w[0][i];
        y1 = keep * y1 + gv * w[1][i];
        y2 = keep * y2 + gv * w[2][i];
        u[0][i] = v * y0;
        u[1][i] = v * y1;
        u[2][i] = v * y2;
        if constexpr (decltype(with_accel)::value) s_a_x[i] = speed_times_accel(i);
      }
    };
    if (slip_only) {
      lag_loop(std::false_type{});
    } else {
      lag_loop(std::true_type{});
    }
  } else {
    const Column f(saturation_.data(), n);
    for (int j = 0; j < 3; ++j)
      Eigen::Map<Eigen::ArrayXd>(u[j], n) = speed * speed * f * Column(L.w[j].data(), n);
    if (!slip_only)
      for (std::size_t i = 0; i < n_log; ++i) s_a_x[i] = speed_times_accel(i);
  }
  if (!all) {
    for (int c = 0; c < (slip_only ? 3 : kDataDim - 6); ++c) {
      const double* from = c < 3 ? u[c] : c == 3 ? s_a_x : corner[c - 4];
      double* to = columns_[6 + c].data();
      for (std::size_t q = 0; q < k; ++q) to[q] = from[idx[q]];
    }
  }
  ComputeNoiseSums();
  features_built_ = true;
  built_lbar_B_ = lbar_B, built_zbar_B_ = zbar_B, built_xbar_B_ = xbar_B;
  built_relaxation_length_m_ = sigma;
  last_build_slip_only_ = slip_only;
}

double SampleSet::AccelMoment() const {
  const double* const s_f_x = columns_[9].data();
  const double c_d = log_.aero_drag_per_m;
  double sum = 0.0;
  for (std::size_t i = 0; i < size_; ++i) {
    const double s = speed_[log_index_[i]];
    const double s_a_x = s_f_x[i] - c_d * s * s * s;
    sum += s_a_x * s_a_x;
  }
  return sum;
}

void SampleSet::ComputeRateMoment() {
  Lanes acc[kSlots];
  AccumulateColumns<0, kRateGroups>(columns_, acc, nullptr);
  DataMatrix S = DataMatrix::Zero();
  FromPairs(acc, 0, kRatePairs, &S);
  rate_moment_ = S.topLeftCorner<kRateDim, kRateDim>();
}

Eigen::Vector3d SampleSet::SumVelocity() const {
  Eigen::Vector3d sum;
  for (int j = 0; j < 3; ++j) {
    Lanes lanes = Lanes::Zero();  // added in SecondMoment's order, so sum_z's v_B part bit for bit
    for (std::size_t i = 0; i < columns_[j].size(); i += kLanes)
      lanes += Lanes::Map(columns_[j].data() + i);
    sum[j] = lanes.sum();
  }
  return sum;
}

Eigen::Vector3d SampleSet::SumColumns(int first) const {
  Eigen::Vector3d sum;
  for (int j = 0; j < 3; ++j)
    sum[j] = Eigen::Map<const Eigen::ArrayXd>(columns_[first + j].data(),
                                              static_cast<Eigen::Index>(size_))
                 .sum();
  return sum;
}

double SampleSet::ShareBeside(const Eigen::Vector3d& axis_B, const double* per_log,
                              bool squared) const {
  // Lane by lane over the kept samples (padded ones have w_B = 0); per_log is indexed like the log,
  // gathered unless every sample is kept.
  const bool all = size_ == log_.size;
  const std::size_t padded = columns_[0].size();
  Lanes w2_sum = Lanes::Zero(), qw2_sum = Lanes::Zero(), q2w2_sum = Lanes::Zero();
  for (std::size_t i = 0; i < padded; i += kLanes) {
    const Lanes w = axis_B[0] * Lanes::Map(columns_[3].data() + i) +
                    axis_B[1] * Lanes::Map(columns_[4].data() + i) +
                    axis_B[2] * Lanes::Map(columns_[5].data() + i);
    Lanes x;
    if (all && i + kLanes <= size_) {
      x = Lanes::Map(per_log + i);
    } else {
      for (int j = 0; j < kLanes; ++j)
        x[j] = i + j < size_ ? per_log[all ? i + j : log_index_[i + j]] : 0.0;
    }
    const Lanes w2 = w * w, q = squared ? Lanes(x * x) : x;
    w2_sum += w2;
    qw2_sum += q * w2;
    q2w2_sum += q * q * w2;
  }
  const double w2 = w2_sum.sum(), qw2 = qw2_sum.sum(), q2w2 = q2w2_sum.sum();
  if (!(w2 > 0.0 && q2w2 > 0.0)) return 0.0;
  return std::max(0.0, 1.0 - qw2 * qw2 / (w2 * q2w2));
}

double SampleSet::SlipSeparationBySpeed(const Eigen::Vector3d& zbar_B) const {
  return ShareBeside(zbar_B, speed_.data(), true);  // q = s^2
}

double SampleSet::RollAxisSeparationByTurns() const {
  return ShareBeside(built_xbar_B_, turn_accel_.data(), false);  // q = s w_z_mean
}

void SampleSet::Keep(const std::vector<char>& keep) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    if (!keep[i]) continue;
    for (auto& c : columns_) c[n] = c[i];
    log_index_[n] = log_index_[i];
    ++n;
  }
  size_ = n;
  log_index_.resize(n);
  const std::size_t padded = (n + kLanes - 1) / kLanes * kLanes;
  for (auto& c : columns_) {
    c.resize(padded);
    std::fill(c.begin() + static_cast<std::ptrdiff_t>(n), c.end(), 0.0);
  }
  sum_w_B_ = SumColumns(3);
  ComputeRateMoment();
  ComputeNoiseSums();
}

DataMatrix SampleSet::SecondMoment(DataVector* sum_z) const {
  Lanes acc[kSlots], sum[kDataDim];
  AccumulateColumns<kRateGroups, kGroups>(columns_, acc, sum_z ? &sum : nullptr);
  if (sum_z) {
    for (int q = 0; q < kDataDim; ++q) (*sum_z)[q] = sum[q].sum();
  }
  DataMatrix S;
  S.topLeftCorner<kRateDim, kRateDim>() = rate_moment_;
  FromPairs(acc, kRatePairs, kPairs, &S);
  return S;
}

DataMatrix SampleSet::SlipMoment(const DataMatrix& S) const {
  constexpr int first = kRateGroups, last = kRateGroups + kSlipGroups;
  Lanes acc[kSlots];
  AccumulateColumns<first, last>(columns_, acc, nullptr);
  DataMatrix out = S;
  FromPairs(acc, first * kGroupSize, last * kGroupSize, &out);
  return out;
}

WeightedMoments SampleSet::HuberMoments(const ResidualMatrix& Tyz, const Eigen::Matrix2d& W,
                                        double k, bool with_squared) const {
  Lanes acc[kSlots], acc2[kSlots];
  for (int p = 0; p < kSlots; ++p) acc[p].setZero(), acc2[p].setZero();
  Lanes n = Lanes::Zero(), n2 = Lanes::Zero(), m2sum = Lanes::Zero();
  const double w00 = W(0, 0), w01 = 2.0 * W(0, 1), w11 = W(1, 1), tiny = k * k * 1e-300;
  alignas(32) double rho[kTile];
  alignas(32) double weighted[kDataDim][kTile];
  const double* y[kDataDim];
  for (int q = 0; q < kDataDim; ++q) y[q] = weighted[q];
  const std::size_t padded = columns_[0].size();
  for (std::size_t start = 0; start < padded; start += kTile) {
    const std::size_t len = std::min<std::size_t>(kTile, padded - start);
    const double* z[kDataDim];
    for (int q = 0; q < kDataDim; ++q) z[q] = columns_[q].data() + start;
    for (std::size_t i = 0; i < len; i += kLanes) {
      Lanes r0 = Tyz(0, 0) * Lanes::Map(z[0] + i), r1 = Tyz(1, 0) * Lanes::Map(z[0] + i);
      for (int q = 1; q < kDataDim; ++q) {
        r0 += Tyz(0, q) * Lanes::Map(z[q] + i);
        r1 += Tyz(1, q) * Lanes::Map(z[q] + i);
      }
      const Lanes m2 = w00 * r0 * r0 + w01 * r0 * r1 + w11 * r1 * r1;
      // rho = min(1, k / m), branch-free; padded samples have z = 0, m2 = 0, rho = 1.
      const Lanes r = (k * m2.max(tiny).rsqrt()).min(1.0);
      Lanes::Map(rho + i) = r;
      n += r;
      m2sum += r * m2;
      for (int q = 0; q < kDataDim; ++q) Lanes::Map(weighted[q] + i) = r * Lanes::Map(z[q] + i);
    }
    AccumulatePairs(y, z, len, acc);
    if (with_squared) {
      for (std::size_t i = 0; i < len; i += kLanes) {
        const Lanes r = Lanes::Map(rho + i);
        n2 += r * r;
        for (int q = 0; q < kDataDim; ++q) Lanes::Map(weighted[q] + i) *= r;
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

void SampleSet::Mahalanobis2(const ResidualMatrix& Tyz, const Eigen::Matrix2d& W,
                             UninitializedVector<double>* out) const {
  const std::size_t padded = columns_[0].size();
  out->resize(padded);
  const double w00 = W(0, 0), w01 = 2.0 * W(0, 1), w11 = W(1, 1);
  for (std::size_t i = 0; i < padded; i += kLanes) {
    Lanes r0 = Tyz(0, 0) * Lanes::Map(columns_[0].data() + i);
    Lanes r1 = Tyz(1, 0) * Lanes::Map(columns_[0].data() + i);
    for (int q = 1; q < kDataDim; ++q) {
      r0 += Tyz(0, q) * Lanes::Map(columns_[q].data() + i);
      r1 += Tyz(1, q) * Lanes::Map(columns_[q].data() + i);
    }
    Lanes::Map(out->data() + i) = w00 * r0 * r0 + w01 * r0 * r1 + w11 * r1 * r1;
  }
  out->resize(size_);
}

}  // namespace vfe
