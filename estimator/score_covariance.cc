#include "estimator/score_covariance.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "estimator/nhc_normal_equations.h"
#include "estimator/revisit_clusters.h"
#include "estimator/rotation.h"
#include "estimator/uninitialized_vector.h"

namespace vfe {
namespace {

constexpr int kLanes = 4;
using Lanes = Eigen::Array<double, kLanes, 1>;
constexpr double kMaxRho = 0.9999;  // keeps the plug-in finite for a (near) unit-root series
constexpr int kMinBatches = 20;
constexpr int kChains = 4;  // independent accumulators per sum
// Consecutive batch sums less correlated than this count as uncorrelated (the variance estimate
// off by at most this fraction).
constexpr double kMaxBatchCorrelation = 0.05;

}  // namespace

ScoreCovariance HacScoreCovariance(const SampleSet& samples, const Eigen::Matrix3d& Rbar_VB,
                                   const Eigen::Vector3d& lbar_B, const VehicleTerms& k,
                                   const ModelConstants& model, const Eigen::Matrix2d& W,
                                   double huber_k, const Eigen::MatrixXd& basis,
                                   double revisit_cell_m) {
  const std::size_t n = samples.size();
  const std::size_t padded = (n + kLanes - 1) / kLanes * kLanes;
  const Eigen::Index p = basis.cols();
  ScoreCovariance out;
  out.B = Eigen::MatrixXd::Zero(p, p);
  if (n == 0 || p == 0) return out;

  // Per-sample scores J_i^T W r_i in structure-of-arrays form (nhc_normal_equations.h): with g =
  // W r, a = Rbar_VB (v_B + w_B x lbar_B), b = Rbar_VB u_B, c = Rbar_VB w_B, Ka = K_z a_r, q =
  // Rbar_VB^T (-Ka g_z, g_y, g_z), beta the pitch rate's yaw share: pitch g_z (a1 + Ka a3 + x_pc
  // beta c1) + K_y g_y b1, yaw -g_y a1 + g_z (x_pc c1 - Ka a2), lever arm (H2 + H2k)^T g = q x w_B,
  // K_y g_y b3, K_z -g_z (s a_x + a_r a1), x_pc -g_z (c2 - beta c3 - gamma s w_z^2), K_c -g_z s
  // a_y^2, K_d -g_z s w_z^2 (gamma the pitch rate's body-roll share).
  const double a_r = model.drive_resistance_mps2, Ka = k[1] * a_r,
               beta = model.pitch_rate_yaw_share, gamma = model.pitch_rate_roll_share;
  const ResidualMatrix Tyz = ResidualMap(Rbar_VB, lbar_B, k, model);
  Eigen::Matrix<double, 3, 6> T;
  T << Rbar_VB, -Rbar_VB * Skew(lbar_B);
  // Entries 1.. are written for every (padded) sample below; roll's score is 0 (expected roll), so
  // score[0] is never stored or read.
  UninitializedVector<double> score[kParamDim];
  for (int a = 1; a < kParamDim; ++a) score[a].resize(padded);
  // the forward speed a1 and the yaw rate c3 of Vo, for the dead-reckoned path of the revisits
  const bool revisits = revisit_cell_m > 0.0;
  UninitializedVector<double> forward, yaw_rate;
  if (revisits) forward.resize(padded), yaw_rate.resize(padded);
  const double* z[kDataDim];
  for (int q = 0; q < kDataDim; ++q) z[q] = samples.column(q);
  const double tiny = huber_k * huber_k * 1e-300;
  for (std::size_t i = 0; i < padded; i += kLanes) {
    Lanes zl[kDataDim];
    for (int q = 0; q < kDataDim; ++q) zl[q] = Lanes::Map(z[q] + i);
    Lanes ry = Tyz(0, 0) * zl[0], rz = Tyz(1, 0) * zl[0];
    for (int q = 1; q < kDataDim; ++q) ry += Tyz(0, q) * zl[q], rz += Tyz(1, q) * zl[q];
    Lanes gy = W(0, 0) * ry + W(0, 1) * rz, gz = W(1, 0) * ry + W(1, 1) * rz;
    if (huber_k > 0.0) {
      const Lanes m2 = ry * gy + rz * gz;
      const Lanes rho = (huber_k * m2.max(tiny).rsqrt()).min(1.0);
      gy *= rho, gz *= rho;
    }
    Lanes a1 = T(0, 0) * zl[0], a2 = T(1, 0) * zl[0], a3 = T(2, 0) * zl[0];
    for (int q = 1; q < 6; ++q) a1 += T(0, q) * zl[q], a2 += T(1, q) * zl[q], a3 += T(2, q) * zl[q];
    const Lanes b1 = Rbar_VB(0, 0) * zl[6] + Rbar_VB(0, 1) * zl[7] + Rbar_VB(0, 2) * zl[8];
    const Lanes b3 = Rbar_VB(2, 0) * zl[6] + Rbar_VB(2, 1) * zl[7] + Rbar_VB(2, 2) * zl[8];
    const Lanes c1 = Rbar_VB(0, 0) * zl[3] + Rbar_VB(0, 1) * zl[4] + Rbar_VB(0, 2) * zl[5];
    const Lanes c2 = Rbar_VB(1, 0) * zl[3] + Rbar_VB(1, 1) * zl[4] + Rbar_VB(1, 2) * zl[5];
    const Lanes c3 = Rbar_VB(2, 0) * zl[3] + Rbar_VB(2, 1) * zl[4] + Rbar_VB(2, 2) * zl[5];
    Lanes qB[3];
    for (int j = 0; j < 3; ++j)
      qB[j] = Rbar_VB(1, j) * gy + (Rbar_VB(2, j) - Ka * Rbar_VB(0, j)) * gz;
    Lanes::Map(score[1].data() + i) = gz * (a1 + Ka * a3 + k[2] * beta * c1) + k[0] * gy * b1;
    Lanes::Map(score[2].data() + i) = -gy * a1 + gz * (k[2] * c1 - Ka * a2);
    Lanes::Map(score[3].data() + i) = qB[1] * zl[5] - qB[2] * zl[4];
    Lanes::Map(score[4].data() + i) = qB[2] * zl[3] - qB[0] * zl[5];
    Lanes::Map(score[5].data() + i) = qB[0] * zl[4] - qB[1] * zl[3];
    Lanes::Map(score[6].data() + i) = gy * b3;
    Lanes::Map(score[7].data() + i) = -gz * (zl[9] + a_r * a1);
    Lanes::Map(score[8].data() + i) = -gz * (c2 - beta * c3 - gamma * zl[10]);
    Lanes::Map(score[9].data() + i) = -gz * zl[11];
    Lanes::Map(score[10].data() + i) = -gz * zl[10];
    Lanes::Map(score[11].data() + i) = -gz * zl[12];
    if (revisits) {
      Lanes::Map(forward.data() + i) = a1;
      Lanes::Map(yaw_rate.data() + i) = c3;
    }
  }

  // Lag-1 autocorrelation of each component the basis touches, and Andrews' alpha(1). Padded
  // samples have z = 0 and so score 0.
  double num = 0.0, den = 0.0;
  for (int a = 1; a < kParamDim; ++a) {  // roll's score, 0, has no autocorrelation
    if (basis.row(a).norm() < 1e-12) continue;
    const double* c = score[a].data();
    // kChains independent accumulators each: one would make every addition wait on the last.
    Lanes l0[kChains], l1[kChains], l_sum[kChains];
    for (int j = 0; j < kChains; ++j) l0[j] = l1[j] = l_sum[j] = Lanes::Zero();
    double c1 = 0.0;
    for (std::size_t i = 1; i < std::min<std::size_t>(kLanes, n); ++i) c1 += c[i] * c[i - 1];
    l_sum[0] = Lanes::Map(c), l0[0] = l_sum[0] * l_sum[0];
    std::size_t i = kLanes;
    for (; i + kChains * kLanes <= padded; i += kChains * kLanes) {
      for (int j = 0; j < kChains; ++j) {
        const Lanes x = Lanes::Map(c + i + j * kLanes);
        l_sum[j] += x;
        l0[j] += x * x;
        l1[j] += x * Lanes::Map(c + i + j * kLanes - 1);
      }
    }
    for (; i < padded; i += kLanes) {
      const Lanes x = Lanes::Map(c + i);
      l_sum[0] += x;
      l0[0] += x * x;
      l1[0] += x * Lanes::Map(c + i - 1);
    }
    for (int j = 1; j < kChains; ++j) l_sum[0] += l_sum[j], l0[0] += l0[j], l1[0] += l1[j];
    c1 += l1[0].sum();
    // Centred (the mean is ~0 at the estimate anyway): autocovariances about the mean.
    const double mean = l_sum[0].sum() / static_cast<double>(n);
    const double c0 = l0[0].sum() - static_cast<double>(n) * mean * mean;
    c1 -= static_cast<double>(n - 1) * mean * mean;
    if (!(c0 > 0.0)) continue;
    const double rho = std::clamp(c1 / c0, -kMaxRho, kMaxRho);
    const double sigma2 = c0 / static_cast<double>(n) * (1.0 - rho * rho);
    const double s4 = sigma2 * sigma2;
    num += 4.0 * rho * rho * s4 / (std::pow(1.0 - rho, 6) * std::pow(1.0 + rho, 2));
    den += s4 / std::pow(1.0 - rho, 4);
    out.lag1_correlation = std::max(out.lag1_correlation, std::abs(rho));
  }
  const double alpha = den > 0.0 ? num / den : 0.0;
  const double bandwidth = 1.1447 * std::cbrt(alpha * static_cast<double>(n));
  const std::size_t max_batch = std::max<std::size_t>(1, n / kMinBatches);
  std::size_t b = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::lround(std::min(bandwidth, 1e15))), 1, max_batch);

  // Batch sums of each component (batch j in entry j, zero-padded to whole lanes; roll's score is
  // 0): at b = 1 the scores themselves, else sums of b consecutive scores in batch_sum.
  std::size_t batches = n;
  const double* sums[kParamDim] = {};
  for (int a = 1; a < kParamDim; ++a) sums[a] = score[a].data();
  UninitializedVector<double> batch_sum[kParamDim];
  // Replaces the sums by sums of k consecutive ones (in place once they are batch_sum's). The
  // components are summed side by side: each sum is a chain of dependent additions, and eleven
  // independent chains keep the adders busy where one column at a time waited on each add.
  const auto group = [&](std::size_t k) {
    const std::size_t groups = (batches + k - 1) / k;
    const std::size_t rows = (groups + kLanes - 1) / kLanes * kLanes;
    if (batch_sum[1].empty()) {
      for (int a = 1; a < kParamDim; ++a) batch_sum[a].resize(rows);
    }
    for (std::size_t j = 0; j < groups; ++j) {
      double acc[kParamDim] = {};
      const std::size_t end = std::min(batches, (j + 1) * k);
      for (std::size_t i = j * k; i < end; ++i)
        for (int a = 1; a < kParamDim; ++a) acc[a] += sums[a][i];
      for (int a = 1; a < kParamDim; ++a) batch_sum[a][j] = acc[a];
    }
    for (int a = 1; a < kParamDim; ++a) {
      std::fill(batch_sum[a].begin() + static_cast<std::ptrdiff_t>(groups),
                batch_sum[a].begin() + static_cast<std::ptrdiff_t>(rows), 0.0);
      sums[a] = batch_sum[a].data();
    }
    batches = groups;
  };
  if (b > 1) group(b);
  // Batch means hold once the batch sums are uncorrelated. The AR(1) plug-in assumes a score whose
  // correlation decays; one that oscillates (the body's roll and pitch over bumps, at 1-2 Hz) it
  // can match to half a period: on the bumpy road b = 0.34 s, consecutive batch sums of opposite
  // sign, and the oscillation, which cancels over the drive, counted as variance (yaw's sigma 2.1
  // times its Monte Carlo spread on the bumpy slalom). Var(S at 2b) = 2 Var(S at b) (1 + rho_b),
  // rho_b the lag-1 correlation of the batch sums at b: b doubles (the sums of pairs of batches)
  // while a component the basis touches has rho_b below -max(kMaxBatchCorrelation, 2 /
  // sqrt(n_b)) (2 / sqrt(n_b): the noise of rho_b over n_b uncorrelated batches) and at least
  // kMinBatches remain. Positive correlation does not double it: the plug-in is built for it, and
  // on the flat road it is the manoeuvre's own pattern repeating lap after lap (a bias of this car
  // on this drive, the revisits' business below), which longer batches would count as variance
  // (flat figure-eight yaw 0.96 -> 0.73 times sigma, measured).
  const auto correlated = [&] {
    if (batches < 3) return false;
    const double limit =
        std::max(kMaxBatchCorrelation, 2.0 / std::sqrt(static_cast<double>(batches)));
    const auto nb = static_cast<Eigen::Index>(batches);
    for (int a = 1; a < kParamDim; ++a) {
      if (basis.row(a).norm() < 1e-12) continue;
      const Eigen::Map<const Eigen::VectorXd> c(sums[a], nb);
      const double c0 = c.squaredNorm();
      const double c1 = c.head(nb - 1).dot(c.tail(nb - 1));
      if (c0 > 0.0 && c1 / c0 < -limit) return true;
    }
    return false;
  };
  while (2 * b <= max_batch && correlated()) {
    group(2);
    b *= 2;
  }
  out.batch_samples = static_cast<int>(b);
  // The correlation between visits of the same ground on different laps (revisit_clusters.h), from
  // the per-sample scores.
  ParamMatrix cross_visits = ParamMatrix::Zero();
  if (revisits) {
    UninitializedVector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = samples.time(i);
    const RevisitCells cells =
        DeadReckonedCells(forward.data(), yaw_rate.data(), t.data(), n, revisit_cell_m);
    out.revisit_cells = cells.cells;
    out.revisited_cells = cells.revisited;
    if (cells.revisited > 0) {
      std::vector<const double*> columns(kParamDim, nullptr);  // roll's score is 0
      for (int a = 1; a < kParamDim; ++a) columns[static_cast<std::size_t>(a)] = score[a].data();
      cross_visits = CrossVisitOuter(columns, n, b, cells.cell);
    }
  }
  const std::size_t rows = (batches + kLanes - 1) / kLanes * kLanes;
  Lanes acc[kParamDim][kParamDim];
  for (auto& row : acc)
    for (auto& a : row) a.setZero();
  for (std::size_t i = 0; i < rows; i += kLanes) {
    Lanes x[kParamDim];
    for (int a = 1; a < kParamDim; ++a) x[a] = Lanes::Map(sums[a] + i);
    for (int a = 1; a < kParamDim; ++a)
      for (int c = a; c < kParamDim; ++c) acc[a][c] += x[a] * x[c];
  }
  ParamMatrix sum_outer = ParamMatrix::Zero();  // roll's score is 0 (expected roll)
  for (int a = 1; a < kParamDim; ++a)
    for (int c = a; c < kParamDim; ++c) sum_outer(a, c) = sum_outer(c, a) = acc[a][c].sum();
  // The residual scores' batch sums sum to the prior's gradient: the fit takes from each batch its
  // share A_j A^-1 of the total score, 1 / n_b when the batches carry equal information, so the
  // sum of their squares is scaled by n_b / (n_b - 1). HC1's n_b / (n_b - p) over-corrects once the
  // batches are few: on the kinematic control with its batches doubled down to 20-50 (a check) and
  // p = 12 the scatter was 0.76-0.97 times the reported sigma, with n_b / (n_b - 1) 0.97-1.07.
  const double nb = static_cast<double>(batches);
  const double correction = nb > 1.0 ? nb / (nb - 1.0) : 1.0;
  out.B = correction * (basis.transpose() * sum_outer * basis);
  if (out.revisited_cells > 0) {
    // Only the positive part of the cross-visit terms (over the estimated directions) is added:
    // revisits whose scores are anti-correlated (a figure-eight's centre, crossed turning left and
    // right) would otherwise take variance from the batches' estimate, down to nothing along a
    // direction (the default experiment's mean NEES 6.5 where 4.8 without revisits).
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(basis.transpose() * cross_visits *
                                                               basis);
    out.B += correction * eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() *
             eigen.eigenvectors().transpose();
  }
  out.batches = static_cast<int>(batches);
  return out;
}

}  // namespace vfe
