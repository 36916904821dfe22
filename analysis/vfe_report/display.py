"""Display units and consistency checks: the only place where radians become degrees and metres millimetres."""

import math

import numpy as np

RAD_TO_DEG = 180.0 / math.pi
M_TO_MM = 1000.0

# (parameter key in the files, name shown, display unit, factor from SI)
PARAMETER_DISPLAY = (
    ("roll", "roll", "deg", RAD_TO_DEG),
    ("pitch", "pitch", "deg", RAD_TO_DEG),
    ("yaw", "yaw", "deg", RAD_TO_DEG),
    ("lever_arm_x", "lever arm x", "mm", M_TO_MM),
    ("lever_arm_y", "lever arm y", "mm", M_TO_MM),
    ("lever_arm_z", "lever arm z", "mm", M_TO_MM),
)
SCALE = np.array([d[3] for d in PARAMETER_DISPLAY])

# Consistency checks of issue 6: the empirical spread should match the reported sigma within this ratio band.
SPREAD_RATIO_LOW = 0.8
SPREAD_RATIO_HIGH = 1.25


def fmt(value, digits=4):
    """Shows a number with `digits` significant digits; '-' for NaN, 'inf' for infinity."""
    if value is None:
        return "-"
    value = float(value)
    if math.isnan(value):
        return "-"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if value == 0:
        return "0"
    if 1e-3 <= abs(value) < 1e6:
        decimals = max(0, digits - 1 - int(math.floor(math.log10(abs(value)))))
        return f"{value:.{decimals}f}"
    return f"{value:.{digits - 1}e}"


def ratio_fails(ratio):
    return bool(np.isfinite(ratio) and not SPREAD_RATIO_LOW <= ratio <= SPREAD_RATIO_HIGH)


def nees_fails(nees, low, high):
    return bool(np.isfinite(nees) and np.isfinite(low) and np.isfinite(high) and not low <= nees <= high)


def bias_fails(ci_low, ci_high):
    """The 95% CI of the mean error excludes zero: a bias the sample resolves."""
    return bool(np.isfinite(ci_low) and np.isfinite(ci_high) and (ci_low > 0 or ci_high < 0))
