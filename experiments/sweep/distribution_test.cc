#include "experiments/sweep/distribution.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vfe::experiments {
namespace {

// Sample moments of 200,000 draws; tolerances are 5 standard errors of the estimate.
TEST(DistributionTest, SamplesHaveTheStatedMoments) {
  constexpr int kN = 200000;
  sim::RandomEngine engine(7);
  const Distribution normal = Distribution::Normal(1.5, 0.3);
  const Distribution uniform = Distribution::Uniform(-2.0, 4.0);
  double sn = 0, snn = 0, su = 0, suu = 0, umin = 1e9, umax = -1e9;
  for (int i = 0; i < kN; ++i) {
    const double n = normal.Sample(engine);
    const double u = uniform.Sample(engine);
    sn += n;
    snn += n * n;
    su += u;
    suu += u * u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
  }
  const double mean_n = sn / kN, var_n = snn / kN - mean_n * mean_n;
  EXPECT_NEAR(mean_n, 1.5, 5 * 0.3 / std::sqrt(kN));
  EXPECT_NEAR(std::sqrt(var_n), 0.3, 5 * 0.3 / std::sqrt(2.0 * kN));
  const double mean_u = su / kN, var_u = suu / kN - mean_u * mean_u;
  EXPECT_NEAR(mean_u, 1.0, 5 * std::sqrt(3.0 / kN));       // variance (6^2)/12 = 3
  EXPECT_NEAR(var_u, 3.0, 5 * 3.0 * std::sqrt(0.8 / kN));  // var of (u-m)^2 = 4/5 var^2 for uniform
  EXPECT_GE(umin, -2.0);
  EXPECT_LT(umax, 4.0);
  EXPECT_DOUBLE_EQ(uniform.Mean(), 1.0);
}

TEST(DistributionTest, FixedConsumesNoDrawsAndSamplingIsReproducible) {
  sim::RandomEngine a(11), b(11);
  EXPECT_EQ(Distribution::Fixed(3.0).Sample(a), 3.0);
  EXPECT_EQ(a(), b());
  sim::RandomEngine c(5), d(5);
  const Distribution normal = Distribution::Normal(0.0, 1.0);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(normal.Sample(c), normal.Sample(d));
  EXPECT_EQ(Distribution::Normal(0.0, 0.5).Describe(2.0), "normal(mean 0, std 1)");
}

}  // namespace
}  // namespace vfe::experiments
