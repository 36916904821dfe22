#include "experiments/results/quantiles.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vfe::experiments {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Closed forms (independent of the incomplete gamma/beta code): chi-square with 2 dof is
// exponential with mean 2, x = -2 ln(1 - p); Student t with 1 dof is Cauchy, t = tan(pi (p - 1/2));
// with 2 dof t = (2p-1)/sqrt(2p(1-p)).
TEST(QuantilesTest, MatchClosedForms) {
  for (double p : {1e-6, 0.001, 0.025, 0.3, 0.5, 0.8, 0.975, 0.999999}) {
    EXPECT_NEAR(ChiSquareQuantile(p, 2.0), -2.0 * std::log1p(-p),
                1e-11 * (1.0 - 2.0 * std::log1p(-p)))
        << p;
    const double cauchy = std::tan(kPi * (p - 0.5));
    EXPECT_NEAR(StudentTQuantile(p, 1.0), cauchy, 1e-10 * (1.0 + std::abs(cauchy))) << p;
    const double t2 = (2.0 * p - 1.0) / std::sqrt(2.0 * p * (1.0 - p));
    EXPECT_NEAR(StudentTQuantile(p, 2.0), t2, 1e-10 * (1.0 + std::abs(t2))) << p;
  }
  // Chi-square with 1 dof is the square of a standard normal: P(X <= x) = erf(sqrt(x/2)).
  for (double x : {1e-4, 0.1, 1.0, 3.84, 10.0}) {
    EXPECT_NEAR(ChiSquareCdf(x, 1.0), std::erf(std::sqrt(0.5 * x)), 1e-13) << x;
  }
}

// Published table values (Abramowitz & Stegun tables 26.8 and 26.10; NIST/SEMATECH
// e-Handbook 1.3.6.7), given to the digits printed there; the tolerance is half a unit of the last
// printed digit.
TEST(QuantilesTest, MatchPublishedTables) {
  EXPECT_NEAR(ChiSquareQuantile(0.975, 1), 5.023886, 5e-7);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 1), 0.000982069, 5e-10);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 3), 7.814728, 5e-7);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 5), 0.831212, 5e-7);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 5), 12.832502, 5e-7);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 10), 3.246973, 5e-7);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 10), 20.483177, 5e-7);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 100), 74.221927, 5e-6);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 100), 129.561197, 5e-6);
  EXPECT_NEAR(StudentTQuantile(0.975, 5), 2.570582, 5e-7);
  EXPECT_NEAR(StudentTQuantile(0.975, 10), 2.228139, 5e-7);
  EXPECT_NEAR(StudentTQuantile(0.975, 30), 2.042272, 5e-7);
  EXPECT_NEAR(StudentTQuantile(0.025, 30), -2.042272, 5e-7);
  EXPECT_NEAR(StudentTQuantile(0.95, 120), 1.657651, 5e-7);
}

// Large dof: the chi-square is close to normal, N(k, 2k), and t tends to the normal
// quantile 1.959964.
TEST(QuantilesTest, LargeDofLimits) {
  const double k = 1e5;
  EXPECT_NEAR((ChiSquareQuantile(0.975, k) - k) / std::sqrt(2.0 * k), 1.959964,
              0.01);  // skew term ~ 1/sqrt(k)
  EXPECT_NEAR(StudentTQuantile(0.975, 1e7), 1.959964, 1e-6);
  for (double dof : {0.5, 1.0, 3.0, 7.5, 2500.0}) {
    for (double p : {0.025, 0.5, 0.975}) {
      EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(p, dof), dof), p, 1e-12) << dof << " " << p;
      EXPECT_NEAR(StudentTCdf(StudentTQuantile(p, dof), dof), p, 1e-12) << dof << " " << p;
    }
  }
}

TEST(QuantilesTest, RejectsBadArguments) {
  EXPECT_THROW(ChiSquareQuantile(0.0, 3), std::invalid_argument);
  EXPECT_THROW(ChiSquareQuantile(0.5, -1), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(1.0, 3), std::invalid_argument);
}

}  // namespace
}  // namespace vfe::experiments
