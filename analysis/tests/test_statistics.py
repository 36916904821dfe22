"""Recomputed per-point statistics against direct numpy formulas (docs/results.md definitions)."""

import math

import numpy as np
import pytest

from vfe_report import statistics


def _trials(n, rng, status=None, determined=None):
    error = rng.standard_normal((n, 6)) * 0.01 + 0.003
    sigma = np.full((n, 6), 0.01)
    return {
        "point_index": np.zeros(n, dtype=np.int64),
        "status": np.zeros(n, dtype=np.int8) if status is None else status,
        "converged": np.ones(n, dtype=np.int8) if status is None else (status == 0).astype(np.int8),
        "error": error,
        "sigma": sigma,
        "determined": np.ones((n, 6), dtype=np.int8) if determined is None else determined,
        "nees": np.sum((error / sigma) ** 2, axis=1),
        "nees_dof": np.full(n, 6.0),
    }


def test_matches_direct_formulas():
    rng = np.random.default_rng(3)
    t = _trials(20, rng)
    s = statistics.point_statistics(t, 1)
    e = t["error"]
    t19 = 2.0930240544083  # Student t 0.975 quantile, 19 dof
    assert s["n_used"][0].tolist() == [20] * 6
    np.testing.assert_allclose(s["bias"][0], e.mean(axis=0), rtol=1e-14)
    np.testing.assert_allclose(s["std_empirical"][0], e.std(axis=0, ddof=1), rtol=1e-14)
    np.testing.assert_allclose(s["rmse"][0], np.sqrt((e ** 2).mean(axis=0)), rtol=1e-14)
    half = t19 * e.std(axis=0, ddof=1) / math.sqrt(20)
    np.testing.assert_allclose(s["bias_ci95_high"][0] - s["bias"][0], half, rtol=1e-10)
    np.testing.assert_allclose(s["spread_ratio"][0], e.std(axis=0, ddof=1) / 0.01, rtol=1e-14)
    assert s["nees_mean"][0] == pytest.approx(t["nees"].mean(), rel=1e-14)
    # chi-square 95% bounds of the mean of 20 NEES with 6 dof: chi2.ppf(0.025/0.975, 120) / 20
    assert s["nees_ci95_low"][0] == pytest.approx(91.5726 / 20, rel=1e-5)
    assert s["nees_ci95_high"][0] == pytest.approx(152.2114 / 20, rel=1e-5)


def test_unusable_and_undetermined_trials_leave_the_sample():
    rng = np.random.default_rng(4)
    # 1 max_iterations, 3 diverged, 2 not enough motion: not usable (IsUsableStatus: converged only)
    status = np.array([0, 0, 1, 3, 2, 0, 0, 0], dtype=np.int8)
    determined = np.ones((8, 6), dtype=np.int8)
    determined[:, 0] = 0  # roll never determined
    determined[0, 4] = 0
    t = _trials(8, rng, status=status, determined=determined)
    t["sigma"][:, 0] = np.inf
    s = statistics.point_statistics(t, 1)
    assert s["n_trials"][0] == 8 and s["n_converged"][0] == 5
    assert s["convergence_rate"][0] == pytest.approx(5 / 8)
    assert s["n_used"][0].tolist() == [0, 5, 5, 5, 4, 5]
    assert math.isnan(s["bias"][0, 0]) and s["unobservable_fraction"][0, 0] == 1.0
    assert s["unobservable_fraction"][0, 4] == pytest.approx(1 / 8)
    usable = status == 0
    np.testing.assert_allclose(s["bias"][0, 1], t["error"][usable, 1].mean(), rtol=1e-14)
    assert s["nees_mean"][0] == pytest.approx(t["nees"][usable].mean(), rel=1e-14)


def test_sigma_ci_brackets_the_estimate():
    low, high = statistics.sigma_ci95(1.0, 20)
    # chi-square 19 dof: 8.9065 and 32.8523
    assert low == pytest.approx(math.sqrt(19 / 32.8523), rel=1e-5)
    assert high == pytest.approx(math.sqrt(19 / 8.9065), rel=1e-5)


def test_bias_interval_is_over_the_drives():
    # Errors 1, 3 on drive 0 and 2, 6 on drive 1: mean 3, residual sums -2 and +2, SE^2 = 2 * 8 / 16 = 1; t 0.975
    # quantile with 1 dof 12.7062 (the writer's hand-computed case, experiments/results/point_statistics_test.cc).
    t = _trials(4, np.random.default_rng(5))
    t["error"][:, 0] = [1.0, 3.0, 2.0, 6.0]
    t["drive_index"] = np.array([0, 0, 1, 1], dtype=np.int64)
    s = statistics.point_statistics(t, 1)
    assert s["bias"][0, 0] == pytest.approx(3.0)
    assert s["bias_ci95_high"][0, 0] - 3.0 == pytest.approx(12.7062047, rel=1e-7)
    t["drive_index"][:] = 7  # one drive: no interval
    assert math.isnan(statistics.point_statistics(t, 1)["bias_ci95_low"][0, 0])
