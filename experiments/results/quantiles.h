// Quantiles of the chi-square and Student t distributions, for the confidence intervals of the
// Monte Carlo statistics (experiments/results/point_statistics.h). Computed by inverting the exact
// CDFs (regularised incomplete gamma and beta functions), so they are accurate for any degrees of
// freedom, small ones included, where the Wilson-Hilferty approximation is not.
#pragma once

namespace vfe::experiments {

// Regularised lower incomplete gamma P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0.
double RegularizedGammaP(double a, double x);

// Regularised incomplete beta I_x(a, b), a, b > 0, 0 <= x <= 1.
double RegularizedBeta(double x, double a, double b);

// CDF and quantile (inverse CDF) of the chi-square distribution with dof > 0 degrees of freedom
// (dof may be fractional). Quantile: 0 < p < 1; accurate to about 1e-12 relative.
double ChiSquareCdf(double x, double dof);
double ChiSquareQuantile(double p, double dof);

// CDF and quantile of Student's t distribution with dof > 0 degrees of freedom; 0 < p < 1.
double StudentTCdf(double t, double dof);
double StudentTQuantile(double p, double dof);

}  // namespace vfe::experiments
