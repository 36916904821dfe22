"""The t and chi-square quantiles against published table values (Abramowitz & Stegun tables 26.7 and 26.8)."""

import math

import pytest

from vfe_report.distributions import chi2_cdf, chi2_ppf, student_t_cdf, student_t_ppf


@pytest.mark.parametrize("dof, expected", [(1, 12.7062), (2, 4.3027), (5, 2.5706), (10, 2.2281), (19, 2.0930),
                                           (30, 2.0423), (120, 1.9799)])
def test_student_t_975_matches_table(dof, expected):
    # tables give 4 decimals: agreement to 5e-5 absolute
    assert student_t_ppf(0.975, dof) == pytest.approx(expected, abs=5e-5)
    assert student_t_ppf(0.025, dof) == pytest.approx(-expected, abs=5e-5)


@pytest.mark.parametrize("p, dof, expected", [(0.025, 1, 0.000982), (0.975, 1, 5.0239), (0.025, 6, 1.2373),
                                              (0.975, 6, 14.4494), (0.025, 100, 74.2219),
                                              (0.975, 100, 129.561)])
def test_chi2_matches_table(p, dof, expected):
    assert chi2_ppf(p, dof) == pytest.approx(expected, rel=1e-4)


def test_quantiles_invert_cdfs_for_fractional_dof():
    for dof in (0.7, 3.5, 1234.5):
        for p in (0.025, 0.5, 0.975):
            assert chi2_cdf(chi2_ppf(p, dof), dof) == pytest.approx(p, abs=1e-12)
            assert student_t_cdf(student_t_ppf(p, dof), dof) == pytest.approx(p, abs=1e-12)


def test_large_dof_approaches_normal():
    assert student_t_ppf(0.975, 1e6) == pytest.approx(1.959964, abs=1e-5)
    # chi2 with k dof ~ N(k, 2k) for large k
    k = 1e6
    assert chi2_ppf(0.975, k) == pytest.approx(k + 1.959964 * math.sqrt(2 * k), rel=1e-5)
