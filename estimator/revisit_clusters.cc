#include "estimator/revisit_clusters.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace vfe {
namespace {

constexpr int kMaxColumns = 16;
using Sum = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxColumns, 1>;  // no heap: p <= 16

std::int64_t CellKey(double x, double y, double inv_cell) {
  const auto cx = static_cast<std::int64_t>(std::floor(x * inv_cell));
  const auto cy = static_cast<std::int64_t>(std::floor(y * inv_cell));
  return cx * (std::int64_t{1} << 32) + (cy & 0xffffffff);
}

// (c, s) = (cos, sin) of a heading, turned by d: a series to d^5 for the small turns of a segment
// (exact functions above 0.1 rad).
void Rotate(double d, double* c, double* s) {
  const double d2 = d * d;
  const bool small = std::abs(d) < 0.1;
  const double cd = small ? 1.0 - d2 / 2.0 + d2 * d2 / 24.0 : std::cos(d);
  const double sd = small ? d * (1.0 - d2 / 6.0 + d2 * d2 / 120.0) : std::sin(d);
  const double c_next = *c * cd - *s * sd;
  *s = *s * cd + *c * sd;
  *c = c_next;
}

}  // namespace

RevisitCells DeadReckonedCells(const double* v, const double* w_z, const double* t, std::size_t n,
                               double cell_m) {
  RevisitCells out;
  out.cell.resize(n);
  if (n == 0) return out;
  std::vector<double> steps;
  for (std::size_t i = 1; i < n; i += std::max<std::size_t>(1, (n - 1) / 1000))
    steps.push_back(t[i] - t[i - 1]);
  double median_step = 0.0;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2),
                     steps.end());
    median_step = steps[steps.size() / 2];
  }
  const double max_step = 2.0 * median_step;
  // Integrated over segments of about 0.1 s (1 m at 10 m/s, small beside a cell): each segment's
  // distance sum(v dt) and turn sum(w_z dt), the segment moved along the heading at its middle;
  // every sample of a segment takes the cell of the segment's start.
  const std::size_t stride =
      median_step > 0.0 ? std::max<std::size_t>(1, static_cast<std::size_t>(0.1 / median_step)) : 1;
  const double inv_cell = 1.0 / cell_m;
  double x = 0.0, y = 0.0, c = 1.0, s = 0.0;  // position and (cos, sin) of the heading
  std::unordered_map<std::int64_t, int> entries;
  std::int64_t last = 0;
  for (std::size_t start = 0; start < n; start += stride) {
    const std::size_t end = std::min(n, start + stride);
    const std::int64_t key = CellKey(x, y, inv_cell);
    std::fill(out.cell.begin() + static_cast<std::ptrdiff_t>(start),
              out.cell.begin() + static_cast<std::ptrdiff_t>(end), key);
    if (start == 0 || key != last) ++entries[key];
    last = key;
    double distance = 0.0, turn = 0.0;
    for (std::size_t i = start; i < end && i + 1 < n; ++i) {
      const double dt = std::min(t[i + 1] - t[i], max_step);
      distance += v[i] * dt;
      turn += w_z[i] * dt;
    }
    Rotate(0.5 * turn, &c, &s);
    x += distance * c;
    y += distance * s;
    Rotate(0.5 * turn, &c, &s);
    if ((start / stride) % 256 == 255) {  // (c, s) kept a unit vector against round-off
      const double r = 1.0 / std::hypot(c, s);
      c *= r, s *= r;
    }
  }
  out.cells = static_cast<int>(entries.size());
  for (const auto& [key, count] : entries) out.revisited += count > 1;
  return out;
}

Eigen::MatrixXd CrossVisitOuter(const std::vector<const double*>& columns, std::size_t n,
                                std::size_t batch, const std::vector<std::int64_t>& cell) {
  const auto p = static_cast<Eigen::Index>(columns.size());
  if (p > kMaxColumns) throw std::invalid_argument("CrossVisitOuter: more than 16 score columns");
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(p, p);
  if (n == 0 || p == 0) return out;
  batch = std::max<std::size_t>(1, batch);
  struct CellSums {
    Sum sum;
    Eigen::MatrixXd visits_outer;  // sum over its visits of S_v S_v^T
    int visits = 0;
  };
  std::unordered_map<std::int64_t, CellSums> cells;
  const auto add_visit = [&](std::int64_t key, const Sum& visit) {
    const auto [it, inserted] = cells.try_emplace(key);
    CellSums& c = it->second;
    if (inserted) c.sum = Sum::Zero(p), c.visits_outer = Eigen::MatrixXd::Zero(p, p);
    c.sum += visit;
    c.visits_outer.noalias() += visit * visit.transpose();
    ++c.visits;
  };
  // A piece is a visit's part in one batch. Two visits of a cell within one batch (the path
  // wandering over a cell's edge) are already correlated through the batch: their cross terms,
  // S_bc S_bc^T - sum over the pieces of P P^T per batch and cell, are taken out again.
  std::vector<std::pair<std::int64_t, Sum>> batch_pieces;  // the current batch's pieces
  const auto close_batch = [&] {
    for (std::size_t q = 0; q < batch_pieces.size(); ++q) {
      for (std::size_t r = q + 1; r < batch_pieces.size(); ++r) {
        if (batch_pieces[r].first != batch_pieces[q].first) continue;
        out.noalias() -= batch_pieces[q].second * batch_pieces[r].second.transpose() +
                         batch_pieces[r].second * batch_pieces[q].second.transpose();
      }
    }
    batch_pieces.clear();
  };
  Sum visit = Sum::Zero(p), piece = Sum::Zero(p);
  for (std::size_t i = 0; i < n; ++i) {
    const bool new_cell = i > 0 && cell[i] != cell[i - 1];
    const bool new_batch = i > 0 && i % batch == 0;
    if (new_cell || new_batch) {
      batch_pieces.emplace_back(cell[i - 1], piece);
      piece.setZero();
    }
    if (new_batch) close_batch();
    if (new_cell) {
      add_visit(cell[i - 1], visit);
      visit.setZero();
    }
    for (Eigen::Index a = 0; a < p; ++a) {
      if (!columns[a]) continue;
      visit[a] += columns[a][i];
      piece[a] += columns[a][i];
    }
  }
  batch_pieces.emplace_back(cell[n - 1], piece);
  close_batch();
  add_visit(cell[n - 1], visit);
  for (const auto& [key, c] : cells) {
    if (c.visits < 2) continue;
    out.noalias() += c.sum * c.sum.transpose();
    out -= c.visits_outer;
  }
  return out;
}

}  // namespace vfe
