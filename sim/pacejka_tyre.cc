#include "sim/pacejka_tyre.h"

#include <algorithm>
#include <cmath>

namespace vfe::sim {
namespace {

// The Magic Formula y = D sin(C atan(B x - E (B x - atan(B x)))) (Pacejka 2012, sec. 4.3.2).
double MagicCurve(double b, double c, double d, double e, double x) {
  const double bx = b * x;
  return d * std::sin(c * std::atan(bx - e * (bx - std::atan(bx))));
}

}  // namespace

double CorneringStiffness(const PacejkaTyreParams& p, double fz_n) {
  const double fz0 = p.nominal_load_n;
  return p.pky1 * fz0 * std::sin(2.0 * std::atan(std::max(fz_n, 0.0) / (p.pky2 * fz0)));
}

TyreForce MagicFormula(const PacejkaTyreParams& p, double kappa, double alpha_rad, double fz_n) {
  TyreForce f;
  if (!(fz_n > 0.0)) return f;
  const double dfz = (fz_n - p.nominal_load_n) / p.nominal_load_n;

  // Pure lateral slip: F_y0 = -MF(alpha); the tyre pushes against the sliding.
  const double dy = std::max(p.pdy1 * (1.0 + p.pdy2 * dfz), 0.0) * fz_n;
  const double ky = CorneringStiffness(p, fz_n);
  const double by = ky / (p.pcy1 * dy);
  const double fy0 = -MagicCurve(by, p.pcy1, dy, p.pey1, alpha_rad);

  // Pure longitudinal slip.
  const double dx = std::max(p.pdx1 * (1.0 + p.pdx2 * dfz), 0.0) * fz_n;
  const double kx = p.pkx1 * fz_n;
  const double bx = kx / (p.pcx1 * dx);
  const double fx0 = MagicCurve(bx, p.pcx1, dx, p.pex1, kappa);

  // Combined slip: cosine weighting (no shifts, C = 1).
  const double bxa = p.rbx1 * std::cos(std::atan(p.rbx2 * kappa));
  const double byk = p.rby1 * std::cos(std::atan(p.rby2 * alpha_rad));
  f.fx_n = fx0 * std::cos(std::atan(bxa * alpha_rad));
  f.fy_n = fy0 * std::cos(std::atan(byk * kappa));
  f.trail_m = p.trail0_m * std::cos(std::atan(p.trail_b * alpha_rad));
  return f;
}

}  // namespace vfe::sim
