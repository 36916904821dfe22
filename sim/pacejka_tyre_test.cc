// The Magic Formula tyre (sim/pacejka_tyre.h) on its own: the slope at zero slip is the cornering
// stiffness it is parameterised by, the force saturates at the friction limit, combined slip
// reduces each force, and the forces oppose the sliding.
#include "sim/pacejka_tyre.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vfe::sim {
namespace {

TEST(PacejkaTyreTest, SlopeAtZeroSlipIsTheCorneringStiffness) {
  const PacejkaTyreParams p;
  for (double fz : {2000.0, 4000.0, 6000.0}) {
    const double h = 1e-6;
    const double slope =
        -(MagicFormula(p, 0.0, h, fz).fy_n - MagicFormula(p, 0.0, -h, fz).fy_n) / (2.0 * h);
    EXPECT_NEAR(slope / CorneringStiffness(p, fz), 1.0, 1e-6) << fz;
    const double kx_slope =
        (MagicFormula(p, h, 0.0, fz).fx_n - MagicFormula(p, -h, 0.0, fz).fx_n) / (2.0 * h);
    EXPECT_NEAR(kx_slope / (p.pkx1 * fz), 1.0, 1e-6) << fz;
  }
  // Load sensitivity: the cornering stiffness grows less than in proportion to the load.
  EXPECT_LT(CorneringStiffness(p, 6000.0) / 6000.0, CorneringStiffness(p, 3000.0) / 3000.0);
}

TEST(PacejkaTyreTest, ForceSaturatesAtTheFrictionLimitAndOpposesSliding) {
  const PacejkaTyreParams p;
  const double fz = p.nominal_load_n;
  double peak = 0.0;
  for (double alpha = 0.0; alpha < 0.5; alpha += 0.001)
    peak = std::max(peak, -MagicFormula(p, 0.0, alpha, fz).fy_n);
  // D = mu_y F_z is the curve's maximum (sin reaches 1 for C > 1).
  EXPECT_NEAR(peak, p.pdy1 * fz, 1e-3 * fz);
  EXPECT_LT(MagicFormula(p, 0.0, 0.05, fz).fy_n, 0.0);
  EXPECT_GT(MagicFormula(p, 0.0, -0.05, fz).fy_n, 0.0);
  EXPECT_GT(MagicFormula(p, 0.05, 0.0, fz).fx_n, 0.0);   // driving slip pushes forward
  EXPECT_LT(MagicFormula(p, -0.05, 0.0, fz).fx_n, 0.0);  // braking slip pushes back
  EXPECT_EQ(MagicFormula(p, 0.1, 0.1, 0.0).fy_n, 0.0);
}

TEST(PacejkaTyreTest, CombinedSlipReducesBothForces) {
  const PacejkaTyreParams p;
  const double fz = p.nominal_load_n;
  const TyreForce pure_y = MagicFormula(p, 0.0, 0.05, fz), pure_x = MagicFormula(p, 0.05, 0.0, fz);
  const TyreForce both = MagicFormula(p, 0.05, 0.05, fz);
  EXPECT_LT(std::abs(both.fy_n), 0.9 * std::abs(pure_y.fy_n));
  EXPECT_LT(std::abs(both.fx_n), 0.9 * std::abs(pure_x.fx_n));
  // Inside the friction circle (the cosine weighting keeps the resultant below the peak).
  EXPECT_LT(std::hypot(both.fx_n, both.fy_n), std::max(p.pdx1, p.pdy1) * fz);
}

}  // namespace
}  // namespace vfe::sim
