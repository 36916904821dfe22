"""Checks that a written report shows exactly the numbers of its results file, read here with h5py directly."""

import math
import pathlib

import h5py
import numpy as np

from report_reader import read_csv, read_html, read_json

PARAMETERS = ("roll", "pitch", "yaw", "lever_arm_x", "lever_arm_y", "lever_arm_z")
SI_UNITS = ("rad", "rad", "rad", "m", "m", "m")
# display factor of each parameter: rad -> deg, m -> mm
DISPLAY_SCALE = (180 / math.pi,) * 3 + (1000.0,) * 3
PER_PARAMETER = ("n_used", "bias", "bias_ci95_low", "bias_ci95_high", "std_empirical", "rmse",
                 "sigma_reported_mean", "spread_ratio", "unobservable_fraction")
PER_POINT = ("n_trials", "n_converged", "convergence_rate", "nees_mean", "nees_dof", "nees_ci95_low",
             "nees_ci95_high")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


LEVER_ARM_V = ("lever_arm_n_used_V", "lever_arm_bias_V", "lever_arm_std_V", "lever_arm_bias_ci95_low_V",
               "lever_arm_bias_ci95_high_V")


def file_points(h5_path):
    with h5py.File(h5_path, "r") as f:
        return {name: f["points"][name][()] for name in PER_PARAMETER + PER_POINT + LEVER_ARM_V
                if name in f["points"]}


def same(shown, expected):
    """Equality of a reported number and the file's: exact for finite values, both NaN/None otherwise."""
    if shown is None:
        return not np.isfinite(expected)
    shown, expected = float(shown), float(expected)
    if math.isnan(expected):
        return math.isnan(shown)
    if math.isinf(expected):
        return shown == expected
    return math.isclose(shown, expected, rel_tol=1e-12, abs_tol=0.0)


def assert_summaries_equal(out_dir, pts):
    summary = read_json(out_dir)
    assert len(summary["points"]) == pts["n_trials"].shape[0]
    for p, entry in enumerate(summary["points"]):
        for name in PER_POINT:
            assert same(entry[name], pts[name][p]), (p, name, entry[name], pts[name][p])
        for k, param in enumerate(PARAMETERS):
            assert entry["parameters"][param]["unit"] == SI_UNITS[k]
            for name in PER_PARAMETER:
                assert same(entry["parameters"][param][name], pts[name][p, k]), (p, param, name)
        if "lever_arm_bias_V" in pts:
            v = entry["lever_arm_V"]
            assert v["n_used"] == pts["lever_arm_n_used_V"][p]
            for i in range(3):
                assert same(v["bias"][i], pts["lever_arm_bias_V"][p, i])
                assert same(v["std_empirical"][i], pts["lever_arm_std_V"][p, i])
    rows = read_csv(out_dir)
    assert len(rows) == len(summary["points"])
    for p, row in enumerate(rows):
        assert int(row["point_index"]) == p
        for name in PER_POINT:
            assert same(row[name], pts[name][p]), (p, name)
        for k, param in enumerate(PARAMETERS):
            for name in PER_PARAMETER:
                unit = "1" if name in ("n_used", "spread_ratio", "unobservable_fraction") else SI_UNITS[k]
                assert same(row[f"{param}_{name}_{unit}"], pts[name][p, k]), (p, param, name)
        if "lever_arm_bias_V" in pts:
            assert int(row["lever_arm_V_n_used_1"]) == pts["lever_arm_n_used_V"][p]
            for i, a in enumerate("xyz"):
                assert same(row[f"lever_arm_{a}_V_bias_m"], pts["lever_arm_bias_V"][p, i])
                assert same(row[f"lever_arm_{a}_V_std_empirical_m"], pts["lever_arm_std_V"][p, i])
    return summary


def assert_html_equal(out_dir, pts):
    """Every number cell of the HTML tables equals the file's value (converted to deg / mm) and shows it to 4
    significant digits; returns the parsed page."""
    page = read_html(out_dir / "index.html")
    checked = 0
    for cell in page.cells:
        stat, p = cell["data-stat"], int(cell["data-point"])
        if stat == "lever_arm_bias_ci95_V":
            i = int(cell["data-axis"])
            assert same(cell["data-low"], pts["lever_arm_bias_ci95_low_V"][p, i] * 1000.0)
            assert same(cell["data-high"], pts["lever_arm_bias_ci95_high_V"][p, i] * 1000.0)
            continue
        if "data-axis" in cell:
            expected = pts[stat][p, int(cell["data-axis"])] * 1000.0  # m -> mm
        elif stat == "lever_arm_n_used_V":
            expected = pts[stat][p]
        elif "data-param" in cell:
            k = PARAMETERS.index(cell["data-param"])
            if stat == "bias_ci95":
                assert same(cell["data-low"], pts["bias_ci95_low"][p, k] * DISPLAY_SCALE[k])
                assert same(cell["data-high"], pts["bias_ci95_high"][p, k] * DISPLAY_SCALE[k])
                continue
            unitless = stat in ("n_used", "spread_ratio", "unobservable_fraction")
            expected = pts[stat][p, k] * (1.0 if unitless else DISPLAY_SCALE[k])
        else:
            expected = pts[stat][p]
        assert same(cell["data-value"], expected), (stat, p, cell)
        text = cell["text"].rstrip("\u26a0").strip()
        if np.isfinite(expected):
            # 4 significant digits shown: half a unit in the 4th digit is 5e-4 relative at most
            assert math.isclose(float(text), expected, rel_tol=5.1e-4, abs_tol=1e-12), (stat, p, text, expected)
        else:
            assert text in ("-", "inf", "-inf"), text
        checked += 1
    assert checked >= pts["n_trials"].shape[0] * (6 * 8 + 7), checked
    return page


def assert_marks_follow_checks(page, pts):
    """A cell carries the fail class and the symbol exactly when the file's numbers fail that check."""
    for cell in page.cells:
        stat, p = cell["data-stat"], int(cell["data-point"])
        classes = cell.get("class", "").split()
        k = PARAMETERS.index(cell["data-param"]) if "data-param" in cell else None
        if stat in ("bias", "bias_ci95"):
            low, high = pts["bias_ci95_low"][p, k], pts["bias_ci95_high"][p, k]
            expect = bool(np.isfinite(low) and np.isfinite(high) and (low > 0 or high < 0))
            assert ("fail-bias" in classes) == expect, (p, k, low, high)
        if stat == "spread_ratio":
            r = pts["spread_ratio"][p, k]
            expect = bool(np.isfinite(r) and not 0.8 <= r <= 1.25)
            assert ("fail-ratio" in classes) == expect and cell["text"].endswith("\u26a0") == expect, (p, k, r)
        if stat == "nees_mean":
            n, lo, hi = pts["nees_mean"][p], pts["nees_ci95_low"][p], pts["nees_ci95_high"][p]
            expect = bool(np.isfinite(n) and not lo <= n <= hi)
            assert ("fail-nees" in classes) == expect and cell["text"].endswith("\u26a0") == expect, (p, n)


def assert_figures_present(out_dir, page, at_least):
    out_dir = pathlib.Path(out_dir)
    assert len(page.images) >= at_least, page.images
    for src in page.images:
        data = (out_dir / src).read_bytes()
        assert data[:8] == PNG_MAGIC, src
        width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
        assert width > 200 and height > 200, (src, width, height)


def assert_units_in_heads(page, exempt=("label",)):
    """Every column head of the number tables names its unit in brackets (exempt: text columns)."""
    for cls, heads in page.table_heads:
        if cls in ("accuracy", "accuracy-V", "point", "overview"):
            for head in heads:
                if head not in exempt:
                    assert head.endswith("]") and "[" in head, (cls, head)
