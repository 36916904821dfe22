"""Quantiles of the Student t and chi-square distributions (Debian's numpy has no scipy beside it).

Both come from the regularized incomplete gamma and beta functions (series and Lentz continued fractions, as in
Press et al., Numerical Recipes, 3rd ed., sections 6.2 and 6.4), inverted by bisection to machine precision.
"""

import math

_EPS = 1e-15
_TINY = 1e-300
_MAX_TERMS = 10000


def regularized_gamma_p(a, x):
    """P(a, x) = gamma(a, x) / Gamma(a), the lower regularized incomplete gamma function."""
    if a <= 0.0:
        raise ValueError(f"regularized_gamma_p needs a > 0, got {a}")
    if x <= 0.0:
        return 0.0
    log_prefix = a * math.log(x) - x - math.lgamma(a)
    if x < a + 1.0:  # series converges fast here
        term = 1.0 / a
        total = term
        ap = a
        for _ in range(_MAX_TERMS):
            ap += 1.0
            term *= x / ap
            total += term
            if abs(term) < abs(total) * _EPS:
                break
        return total * math.exp(log_prefix)
    # continued fraction for Q(a, x) = 1 - P(a, x) (modified Lentz)
    b = x + 1.0 - a
    c = 1.0 / _TINY
    d = 1.0 / b
    h = d
    for i in range(1, _MAX_TERMS):
        an = -i * (i - a)
        b += 2.0
        d = an * d + b
        d = _TINY if abs(d) < _TINY else d
        c = b + an / c
        c = _TINY if abs(c) < _TINY else c
        d = 1.0 / d
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < _EPS:
            break
    return 1.0 - math.exp(log_prefix) * h


def _beta_continued_fraction(a, b, x):
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c = 1.0
    d = 1.0 - qab * x / qap
    d = _TINY if abs(d) < _TINY else d
    d = 1.0 / d
    h = d
    for m in range(1, _MAX_TERMS):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = _TINY if abs(d) < _TINY else d
        c = 1.0 + aa / c
        c = _TINY if abs(c) < _TINY else c
        d = 1.0 / d
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = _TINY if abs(d) < _TINY else d
        c = 1.0 + aa / c
        c = _TINY if abs(c) < _TINY else c
        d = 1.0 / d
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < _EPS:
            break
    return h


def regularized_beta(a, b, x):
    """I_x(a, b), the regularized incomplete beta function."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    log_front = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _beta_continued_fraction(a, b, x) / a
    return 1.0 - math.exp(log_front) * _beta_continued_fraction(b, a, 1.0 - x) / b


def chi2_cdf(x, dof):
    return regularized_gamma_p(0.5 * dof, 0.5 * x)


def student_t_cdf(t, dof):
    tail = 0.5 * regularized_beta(0.5 * dof, 0.5, dof / (dof + t * t))
    return 1.0 - tail if t > 0 else tail


def _bisect(cdf, probability, low, high):
    while cdf(high) < probability:
        low, high = high, 2.0 * high if high > 0 else 1.0
    for _ in range(200):
        mid = 0.5 * (low + high)
        if cdf(mid) < probability:
            low = mid
        else:
            high = mid
        if high - low <= 1e-14 * max(1.0, abs(mid)):
            break
    return 0.5 * (low + high)


def chi2_ppf(probability, dof):
    """x with chi2_cdf(x, dof) = probability; dof may be non-integer (> 0)."""
    if not 0.0 < probability < 1.0 or dof <= 0:
        return math.nan
    return _bisect(lambda x: chi2_cdf(x, dof), probability, 0.0, max(1.0, 2.0 * dof))


def student_t_ppf(probability, dof):
    """t with student_t_cdf(t, dof) = probability (dof > 0)."""
    if not 0.0 < probability < 1.0 or dof <= 0:
        return math.nan
    if probability < 0.5:
        return -student_t_ppf(1.0 - probability, dof)
    return _bisect(lambda t: student_t_cdf(t, dof), probability, 0.0, 10.0)
