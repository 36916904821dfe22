"""The report's conclusion: per parameter the achieved accuracy, whether the reported sigma is honest, and what the
drive could not determine, in the units engineers use (deg; the lever arm in mm along the vehicle axes V).

The lever arm is judged along V, not along the IMU axes B: with a random IMU yaw the B components of a bias that is
fixed in the vehicle (an NHC violation, CONVENTIONS fact 6) change from trial to trial, so a B-axis table mixes it
into the spread. Along V the error is `/trials/lever_arm_error_V = R_VB_true (l_B_est - l_B_true)` and its reported
covariance `R_VB_true P_ll R_VB_true^T` (P_ll: the lever-arm block of `/trials/covariance`).
"""

import math
from dataclasses import dataclass

import numpy as np

from vfe_report import display, statistics
from vfe_report.display import M_TO_MM, PARAMETER_DISPLAY, SCALE, fmt

# The reported sigma is called honest when RMSE / (RMS reported sigma) lies in this band (the report's spread-ratio
# band, display.SPREAD_RATIO_LOW/HIGH).
HONEST_LOW, HONEST_HIGH = display.SPREAD_RATIO_LOW, display.SPREAD_RATIO_HIGH

V_AXIS_NAMES = ("lever arm x_V (forward)", "lever arm y_V (left)", "lever arm z_V (up)")
V_AXIS_REASONS = ("needs yaw rate that is not confounded with yaw (balanced turns, speed changes; fact 3)",
                  "needs roll rate: body roll in turns, road undulation (fact 3)",
                  "needs roll rate: body roll in turns, road undulation (fact 3)")
ANGLE_REASONS = ("the NHC carry no roll information, fact 1; roll comes from the prior",
                 "pitch needs forward motion (fact 2)", "yaw needs forward motion (fact 2)")


@dataclass
class Row:
    """One parameter at one point, in display units (deg or mm)."""
    name: str
    unit: str
    n_used: int
    rmse: float
    bias: float
    ci_low: float
    ci_high: float
    spread: float  # empirical standard deviation of the error
    reported: float  # RMS of the reported sigma
    undetermined_fraction: float  # trials in which the data alone did not determine it
    reason: str  # why it can go undetermined

    @property
    def ratio(self):
        """RMSE / RMS reported sigma: 1 for an honest sigma of an unbiased estimate."""
        return self.rmse / self.reported if self.reported > 0 and math.isfinite(self.reported) else math.nan

    def honesty(self):
        """The verdict on the reported sigma, in words."""
        q = self.ratio
        if self.n_used == 0 or not math.isfinite(q):
            return "no determined trial: nothing to judge"
        if HONEST_LOW <= q <= HONEST_HIGH:
            return f"honest (RMSE / reported sigma = {q:.2f})"
        if q < HONEST_LOW:
            return f"conservative: reported sigma {_times(1 / q)} too large"
        systematic = display.bias_fails(self.ci_low, self.ci_high) and self.bias ** 2 > self.spread ** 2
        why = ("systematic error: the bias dominates (e.g. a systematic NHC violation, fact 6)" if systematic
               else "the scatter exceeds the reported sigma")
        return f"reported sigma {_times(q)} too small on {self.name}: {why}"

    def is_honest(self):
        q = self.ratio
        return math.isfinite(q) and HONEST_LOW <= q <= HONEST_HIGH


def _times(q):
    return f"{q:.0f}x" if q >= 10 else f"{q:.1f}x"


def has_vehicle_axes(trials):
    return all(name in trials for name in ("lever_arm_error_V", "covariance", "R_VB_true"))


def vehicle_axis_sigma(trials):
    """(T, 3) reported lever-arm sigma along the true V axes, sqrt(diag(R_VB_true P_ll R_VB_true^T)) in m; inf (or
    NaN) where the trial leaves a direction with a V component undetermined."""
    R = np.asarray(trials["R_VB_true"], dtype=float)
    P = np.asarray(trials["covariance"], dtype=float)[:, 3:6, 3:6]
    with np.errstate(invalid="ignore", over="ignore"):
        var = np.einsum("tij,tjk,tik->ti", R, P, R)
    bad = ~np.isfinite(P).all(axis=(1, 2))
    var[bad] = np.inf
    return np.sqrt(np.where(var >= 0, var, np.nan))


def _angle_rows(results, p):
    pts = results.points
    rows = []
    for k in range(3):
        s = SCALE[k]
        rows.append(Row(PARAMETER_DISPLAY[k][1], "deg", int(pts["n_used"][p, k]), pts["rmse"][p, k] * s,
                        pts["bias"][p, k] * s, pts["bias_ci95_low"][p, k] * s, pts["bias_ci95_high"][p, k] * s,
                        pts["std_empirical"][p, k] * s, pts["sigma_reported_mean"][p, k] * s,
                        float(pts["unobservable_fraction"][p, k]), ANGLE_REASONS[k]))
    return rows


def _vehicle_rows(results, p):
    trials = results.trials
    rows_p = trials["point_index"] == p
    usable = np.isin(trials["status"], statistics.USABLE_STATUSES) & rows_p
    errors = np.asarray(trials["lever_arm_error_V"], dtype=float)
    sigmas = vehicle_axis_sigma(trials)
    out = []
    for i in range(3):
        determined = usable & np.isfinite(errors[:, i]) & np.isfinite(sigmas[:, i])
        one = statistics.one_parameter(errors[determined, i], sigmas[determined, i])
        n_usable = int(np.count_nonzero(usable))
        undetermined = (n_usable - int(np.count_nonzero(determined))) / n_usable if n_usable else math.nan
        out.append(Row(V_AXIS_NAMES[i], "mm", int(one["n_used"]), one["rmse"] * M_TO_MM, one["bias"] * M_TO_MM,
                       one["bias_ci95_low"] * M_TO_MM, one["bias_ci95_high"] * M_TO_MM,
                       one["std_empirical"] * M_TO_MM, one["sigma_reported_mean"] * M_TO_MM, undetermined,
                       V_AXIS_REASONS[i]))
    return out


def _body_rows(results, p):
    """Fallback for files without the V-axis data: the lever arm along the IMU axes, named as such."""
    pts = results.points
    rows = []
    for k in range(3, 6):
        s = SCALE[k]
        rows.append(Row(PARAMETER_DISPLAY[k][1] + " (IMU axis)", "mm", int(pts["n_used"][p, k]),
                        pts["rmse"][p, k] * s, pts["bias"][p, k] * s, pts["bias_ci95_low"][p, k] * s,
                        pts["bias_ci95_high"][p, k] * s, pts["std_empirical"][p, k] * s,
                        pts["sigma_reported_mean"][p, k] * s, float(pts["unobservable_fraction"][p, k]),
                        "see the vehicle-axis excitation (fact 3)"))
    return rows


def point_rows(results, p):
    """The six conclusion rows of point p: roll, pitch, yaw (deg), lever arm x, y, z along V (mm)."""
    lever = _vehicle_rows(results, p) if has_vehicle_axes(results.trials) else _body_rows(results, p)
    return _angle_rows(results, p) + lever


def nees_verdict(results, p):
    pts = results.points
    nees, low, high, dof = (pts[name][p] for name in ("nees_mean", "nees_ci95_low", "nees_ci95_high", "nees_dof"))
    if not np.isfinite(nees):
        return "NEES: no usable trial"
    where = ("inside its 95% bounds: the reported covariance is consistent" if low <= nees <= high else
             "above its 95% bounds: the reported covariance is over-confident" if nees > high else
             "below its 95% bounds: the reported covariance is conservative")
    return f"mean NEES {fmt(nees, 3)} for {fmt(dof, 2)} dof [{fmt(low, 3)}, {fmt(high, 3)}], {where}"


def undetermined_sentences(rows):
    out = []
    for r in rows:
        if r.undetermined_fraction > 0:
            out.append(f"{r.name}: not determined by the data in {100 * r.undetermined_fraction:.0f}% of the "
                       f"trials ({r.reason})")
    return out


def sweep_rows(results):
    """Per parameter, the rows of every point (for the sweep's conclusion: best and worst point)."""
    per_point = [point_rows(results, p) for p in range(results.n_points)]
    return [[per_point[p][k] for p in range(results.n_points)] for k in range(6)]
