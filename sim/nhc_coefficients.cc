#include "sim/nhc_coefficients.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace vfe::sim {
namespace {

// Least squares y = X b; returns b and the standard errors (residual variance times the diagonal of
// (X^T X)^-1).
void Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const char* what, Eigen::VectorXd* b,
         Eigen::VectorXd* sigma) {
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < X.cols()) {
    throw std::invalid_argument(std::string("nhc coefficients: the ") + what +
                                " regressors are degenerate (no turns, no speed changes, or "
                                "constant speed with mounting terms)");
  }
  *b = qr.solve(y);
  const double dof = static_cast<double>(X.rows() - X.cols());
  const double s2 = (y - X * *b).squaredNorm() / dof;
  const Eigen::MatrixXd cov = (X.transpose() * X).inverse() * s2;
  *sigma = cov.diagonal().cwiseSqrt();
}

}  // namespace

NhcCoefficients FitNhcCoefficients(const ImuLog& log, const NhcCoefficientOptions& o) {
  // a_x by a local straight-line fit of v_x over +-window (works at any sample rate).
  const std::size_t n = log.size();
  std::vector<double> ax(n, 0.0);
  std::vector<bool> use(n, false);
  std::size_t lo = 0, hi = 0, count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (log[lo].t < log[i].t - o.accel_window_s) ++lo;
    while (hi + 1 < n && log[hi + 1].t <= log[i].t + o.accel_window_s) ++hi;
    if (hi - lo < 2 || log[i].v_B.x() < o.min_speed_mps) continue;
    double st = 0, sv = 0, stt = 0, stv = 0;
    const double m = static_cast<double>(hi - lo + 1);
    for (std::size_t j = lo; j <= hi; ++j) {
      const double t = log[j].t - log[i].t;
      st += t;
      sv += log[j].v_B.x();
      stt += t * t;
      stv += t * log[j].v_B.x();
    }
    const double denominator = stt - st * st / m;
    if (!(denominator > 0.0)) continue;
    ax[i] = (stv - st * sv / m) / denominator;
    use[i] = true;
    ++count;
  }
  if (count < 20) {
    throw std::invalid_argument(
        "nhc coefficients: " + std::to_string(count) +
        " moving samples (need 20 at >= " + std::to_string(o.min_speed_mps) + " m/s)");
  }
  const int extra = o.mounting_terms ? 3 : 0;
  Eigen::MatrixXd X_lat(count, 2 + extra), X_ver(count, 1 + extra);
  Eigen::VectorXd y_lat(count), y_ver(count);
  std::size_t row = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const Eigen::Vector3d& v = log[i].v_B;
    const Eigen::Vector3d& w = log[i].w_B;
    X_lat(row, 0) = -v.x() * v.x() * w.z();  // -v a_y
    X_lat(row, 1) = w.x();
    X_ver(row, 0) = v.x() * ax[i];
    if (o.mounting_terms) {
      X_lat.row(row).tail(3) << 1.0, v.x(), w.z();
      X_ver.row(row).tail(3) << 1.0, v.x(), w.y();
    }
    y_lat(row) = v.y();
    y_ver(row) = v.z();
    ++row;
  }
  Eigen::VectorXd b, sigma;
  NhcCoefficients c;
  c.samples = count;
  Fit(X_lat, y_lat, "lateral", &b, &sigma);
  c.k_lateral_s2pm = b(0);
  c.k_lateral_sigma = sigma(0);
  c.roll_lever_m = b(1);
  c.roll_lever_sigma = sigma(1);
  Fit(X_ver, y_ver, "vertical", &b, &sigma);
  c.k_vertical_s2pm = b(0);
  c.k_vertical_sigma = sigma(0);
  return c;
}

}  // namespace vfe::sim
