#include "experiments/results/quantiles.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vfe::experiments {
namespace {

constexpr double kEps = 1e-16;
constexpr double kTiny = 1e-300;
constexpr int kMaxTerms = 100000;

// P(a, x) by its power series, for x < a + 1: P = x^a e^-x / Gamma(a+1) * sum_n x^n /
// ((a+1)...(a+n)).
double GammaPSeries(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < kMaxTerms; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEps) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Q(a, x) = 1 - P(a, x) by its continued fraction (modified Lentz), for x >= a + 1.
double GammaQContinuedFraction(double a, double x) {
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxTerms; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// Continued fraction of the incomplete beta function (modified Lentz), converging for x <
// (a+1)/(a+b+2).
double BetaContinuedFraction(double x, double a, double b) {
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < kMaxTerms; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return h;
}

void RequireProbability(double p, const char* what) {
  if (!(p > 0.0 && p < 1.0))
    throw std::invalid_argument(std::string(what) + ": p must be in (0, 1)");
}

// Smallest x in [0, hi] with cdf(x) >= p, by bisection to machine precision: the CDFs are monotone,
// so this is robust for every dof; the cost (about 100 CDF evaluations) does not matter for
// per-point statistics.
template <typename Cdf>
double InvertMonotone(Cdf cdf, double p, double hi) {
  while (cdf(hi) < p) hi *= 2.0;
  double lo = 0.0;
  for (int i = 0; i < 2000 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double RegularizedGammaP(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0))
    throw std::invalid_argument("RegularizedGammaP: need a > 0, x >= 0");
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return x < a + 1.0 ? GammaPSeries(a, x) : 1.0 - GammaQContinuedFraction(a, x);
}

double RegularizedBeta(double x, double a, double b) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0)) {
    throw std::invalid_argument("RegularizedBeta: need a, b > 0 and 0 <= x <= 1");
  }
  if (x == 0.0 || x == 1.0) return x;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(x, a, b) / a;
  return 1.0 - front * BetaContinuedFraction(1.0 - x, b, a) / b;
}

double ChiSquareCdf(double x, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("ChiSquareCdf: dof must be > 0");
  return x <= 0.0 ? 0.0 : RegularizedGammaP(0.5 * dof, 0.5 * x);
}

double ChiSquareQuantile(double p, double dof) {
  RequireProbability(p, "ChiSquareQuantile");
  if (!(dof > 0.0) || std::isinf(dof))
    throw std::invalid_argument("ChiSquareQuantile: dof must be finite, > 0");
  return InvertMonotone([dof](double x) { return ChiSquareCdf(x, dof); }, p,
                        dof + 10.0 * std::sqrt(dof) + 10.0);
}

double StudentTCdf(double t, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("StudentTCdf: dof must be > 0");
  // P(|T| > |t|) = I_{dof/(dof+t^2)}(dof/2, 1/2).
  const double tail = 0.5 * RegularizedBeta(dof / (dof + t * t), 0.5 * dof, 0.5);
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double dof) {
  RequireProbability(p, "StudentTQuantile");
  if (!(dof > 0.0)) throw std::invalid_argument("StudentTQuantile: dof must be > 0");
  if (p == 0.5) return 0.0;
  // Symmetric: solve for the upper tail q = max(p, 1-p) on t >= 0 using the tail directly, which
  // keeps precision.
  const double tail = p > 0.5 ? 1.0 - p : p;
  const double t = InvertMonotone(
      [dof](double x) { return 1.0 - 0.5 * RegularizedBeta(dof / (dof + x * x), 0.5 * dof, 0.5); },
      1.0 - tail, 4.0);
  return p > 0.5 ? t : -t;
}

}  // namespace vfe::experiments
