"""Per-point statistics recomputed from `/trials`, with the definitions of docs/results.md `/points`.

The report shows the file's `/points` when they are final; it recomputes them here for a partial run whose `/points`
lag behind `/trials`, and the tests use this module to cross-check the writer.
"""

import math

import numpy as np

from vfe_report.distributions import chi2_ppf, student_t_ppf

# Status codes of `/trials/status` (docs/results.md); a solve is usable only when it converged
# (IsUsableStatus in estimator/nhc_estimator.h, which TrialRow::Usable and IsSolutionUsable share).
USABLE_STATUSES = (0,)

POINT_FIELDS_6 = ("n_used", "bias", "bias_ci95_low", "bias_ci95_high", "std_empirical", "rmse",
                  "sigma_reported_mean", "spread_ratio", "unobservable_fraction")
POINT_FIELDS_1 = ("n_trials", "n_converged", "convergence_rate", "nees_mean", "nees_dof", "nees_ci95_low",
                  "nees_ci95_high")
# The lever-arm error along the true V axes (`/trials/lever_arm_error_V`), over the usable trials with all three
# lever-arm components determined: (P,) count and (P, 3) mean and sample std. Optional in a file.
LEVER_ARM_V_FIELDS = ("lever_arm_n_used_V", "lever_arm_bias_V", "lever_arm_std_V", "lever_arm_bias_ci95_low_V",
                      "lever_arm_bias_ci95_high_V")


def used_mask(trials):
    """(T, 6) bool: the sample of the statistics. The trial's solve is usable and it reported a finite sigma for
    the parameter (`determined`: from the data or from a prior)."""
    usable = np.isin(trials["status"], USABLE_STATUSES)
    finite = np.isfinite(trials["error"]) & np.isfinite(trials["sigma"])
    return (trials["determined"] != 0) & usable[:, None] & finite


def drive_clustered_se(errors, drives):
    """(standard error, dof) of the mean of errors over trials that share drives: the drives are the independent
    units (experiments/results/drive_clustered_mean.h): SE^2 = G/(G-1) sum_g (sum_{i in g} (e_i - mean))^2 / n^2 on
    G - 1 degrees of freedom; NaN with fewer than two drives."""
    labels, inverse = np.unique(drives, return_inverse=True)
    g = labels.size
    if g < 2:
        return math.nan, math.nan
    sums = np.bincount(inverse, weights=errors - np.mean(errors), minlength=g)
    return math.sqrt(g / (g - 1) * float(np.sum(sums * sums))) / errors.size, g - 1


def drive_clustered_half95(errors, drives):
    """Half width of the 95% CI of the mean over the drives (None: a drive per trial); NaN with one drive."""
    se, dof = drive_clustered_se(errors, np.arange(errors.size) if drives is None else drives)
    return student_t_ppf(0.975, dof) * se if math.isfinite(se) else math.nan


def one_parameter(errors, sigmas, drives=None):
    """Statistics of one parameter's errors; drives: each trial's drive index (None: a drive per trial)."""
    n = errors.size
    out = {"n_used": n}
    if n == 0:
        for name in POINT_FIELDS_6[1:-1]:
            out[name] = math.nan
        return out
    mean = float(np.mean(errors))
    std = float(np.std(errors, ddof=1)) if n > 1 else math.nan
    half = drive_clustered_half95(errors, drives)
    sigma_rms = float(np.sqrt(np.mean(sigmas * sigmas)))
    out.update(bias=mean, bias_ci95_low=mean - half, bias_ci95_high=mean + half, std_empirical=std,
               rmse=float(np.sqrt(np.mean(errors * errors))), sigma_reported_mean=sigma_rms,
               spread_ratio=std / sigma_rms if sigma_rms > 0 else math.nan)
    return out


def nees_bounds(n, dof):
    """Chi-square 95% bounds of the mean of n NEES values with dof degrees of freedom each."""
    if n <= 0 or not dof > 0:
        return math.nan, math.nan
    return chi2_ppf(0.025, n * dof) / n, chi2_ppf(0.975, n * dof) / n


def point_statistics(trials, n_points):
    """Dict of `/points` arrays ((P,) or (P, 6)) computed from the `/trials` arrays."""
    out = {name: np.full((n_points, 6), math.nan) for name in POINT_FIELDS_6}
    out.update({name: np.full(n_points, math.nan) for name in POINT_FIELDS_1})
    used = used_mask(trials)
    usable = np.isin(trials["status"], USABLE_STATUSES)
    # unobservable: not determined by the data alone (`from_data`; files without it: not `determined`)
    from_data = trials.get("from_data", trials["determined"])
    drives = trials.get("drive_index")  # files without it: a drive per trial
    for p in range(n_points):
        rows = trials["point_index"] == p
        n_trials = int(np.count_nonzero(rows))
        out["n_trials"][p] = n_trials
        out["n_converged"][p] = int(np.count_nonzero(trials["converged"][rows] != 0))
        out["convergence_rate"][p] = out["n_converged"][p] / n_trials if n_trials else math.nan
        for k in range(6):
            pick = rows & used[:, k]
            one = one_parameter(trials["error"][pick, k], trials["sigma"][pick, k],
                                None if drives is None else drives[pick])
            for name, value in one.items():
                out[name][p, k] = value
            out["unobservable_fraction"][p, k] = (
                np.count_nonzero(from_data[rows, k] == 0) / n_trials if n_trials else math.nan)
        pick = rows & usable & np.isfinite(trials["nees"]) & (trials["nees_dof"] > 0)
        n = int(np.count_nonzero(pick))
        if n:
            out["nees_mean"][p] = float(np.mean(trials["nees"][pick]))
            out["nees_dof"][p] = float(np.mean(trials["nees_dof"][pick]))
            out["nees_ci95_low"][p], out["nees_ci95_high"][p] = nees_bounds(n, out["nees_dof"][p])
    if "lever_arm_error_V" in trials:
        out.update(_lever_arm_V(trials, used, n_points))
    for name in ("n_trials", "n_converged", "n_used"):
        out[name] = out[name].astype(np.int64)
    return out


def _lever_arm_V(trials, used, n_points):
    out = {name: np.full((n_points, 3), math.nan) for name in LEVER_ARM_V_FIELDS[1:]}
    out["lever_arm_n_used_V"] = np.zeros(n_points, dtype=np.int64)
    all_three = used[:, 3:6].all(axis=1) & np.isfinite(trials["lever_arm_error_V"]).all(axis=1)
    drives = trials.get("drive_index")
    for p in range(n_points):
        pick = all_three & (trials["point_index"] == p)
        e = trials["lever_arm_error_V"][pick]
        out["lever_arm_n_used_V"][p] = e.shape[0]
        if e.shape[0]:
            out["lever_arm_bias_V"][p] = e.mean(axis=0)
        if e.shape[0] > 1:
            out["lever_arm_std_V"][p] = e.std(axis=0, ddof=1)
            for i in range(3):
                half = drive_clustered_half95(e[:, i], None if drives is None else drives[pick])
                out["lever_arm_bias_ci95_low_V"][p, i] = e[:, i].mean() - half
                out["lever_arm_bias_ci95_high_V"][p, i] = e[:, i].mean() + half
    return out


def sigma_ci95(std, n):
    """95% CI of a Gaussian sample's standard deviation from n values (chi-square on n-1 degrees of freedom)."""
    if n < 2 or not np.isfinite(std):
        return math.nan, math.nan
    return (std * math.sqrt((n - 1) / chi2_ppf(0.975, n - 1)), std * math.sqrt((n - 1) / chi2_ppf(0.025, n - 1)))
