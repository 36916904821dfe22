"""summary.json and summary.csv: the per-point statistics the report shows, in SI units (rad, m) as in the file.

JSON: {"points": [{"index", "label", "values": {key: value}, point fields..., "parameters": {name: {field: value}}}]}
with null for NaN. CSV: one row per point, columns `<parameter>_<field>_<unit>` (e.g. `yaw_bias_rad`).
"""

import csv
import json
import math

import numpy as np

from vfe_report import statistics
from vfe_report.results import PARAMETERS, finite_or_none

SI_UNITS = ("rad", "rad", "rad", "m", "m", "m")
# Unit of each per-parameter field relative to the parameter's SI unit ("u"), or dimensionless ("1").
FIELD_UNITS = {"n_used": "1", "bias": "u", "bias_ci95_low": "u", "bias_ci95_high": "u", "std_empirical": "u",
               "rmse": "u", "sigma_reported_mean": "u", "spread_ratio": "1", "unobservable_fraction": "1"}


def _json_value(value):
    if isinstance(value, (np.integer, int)):
        return int(value)
    return finite_or_none(value)


def summary_dict(results):
    pts = results.points
    points = []
    for p in range(results.n_points):
        entry = {"index": p, "label": results.labels[p],
                 "values": {key: (float(results.values[key][p]) if results.is_numeric(key) else results.values[key][p])
                            for key in results.swept_keys}}
        for name in statistics.POINT_FIELDS_1:
            entry[name] = _json_value(pts[name][p])
        if "lever_arm_bias_V" in pts:
            entry["lever_arm_V"] = {
                "axes": ["x_V", "y_V", "z_V"], "unit": "m", "n_used": int(pts["lever_arm_n_used_V"][p]),
                "bias": [finite_or_none(v) for v in pts["lever_arm_bias_V"][p]],
                "std_empirical": [finite_or_none(v) for v in pts["lever_arm_std_V"][p]]}
            if "lever_arm_bias_ci95_low_V" in pts:  # files written before 2026-12-23 lack it
                entry["lever_arm_V"]["bias_ci95_low"] = [finite_or_none(v) for v in pts["lever_arm_bias_ci95_low_V"][p]]
                entry["lever_arm_V"]["bias_ci95_high"] = [finite_or_none(v)
                                                          for v in pts["lever_arm_bias_ci95_high_V"][p]]
        entry["parameters"] = {
            PARAMETERS[k]: dict({"unit": SI_UNITS[k]},
                                **{name: _json_value(pts[name][p, k]) for name in statistics.POINT_FIELDS_6})
            for k in range(6)}
        points.append(entry)
    attrs = results.attrs
    return {
        "results_file": results.path,
        "experiment_name": attrs.get("experiment_name"),
        "vfe_version": attrs.get("vfe_version"),
        "git_revision": attrs.get("git_revision"),
        "created_utc": attrs.get("created_utc"),
        "master_seed": attrs.get("master_seed"),
        "trials_per_point": attrs.get("trials_per_point"),
        "run_time_s": attrs.get("run_time_s"),
        "complete": results.complete,
        "statistics_source": results.points_source,
        "swept_keys": results.swept_keys,
        "parameters": list(PARAMETERS),
        "units": "SI: roll, pitch, yaw in rad; lever_arm_x/y/z in m; ratios, fractions, NEES dimensionless",
        "points": points,
    }


def write_json(results, path):
    with open(path, "w", encoding="utf-8") as f:
        json.dump(summary_dict(results), f, indent=1, allow_nan=False)


def csv_columns(results):
    columns = ["point_index", "label"] + [f"{key}" for key in results.swept_keys] + list(statistics.POINT_FIELDS_1)
    for k, name in enumerate(PARAMETERS):
        for field, unit in FIELD_UNITS.items():
            columns.append(f"{name}_{field}_{SI_UNITS[k] if unit == 'u' else unit}")
    if "lever_arm_bias_V" in results.points:
        columns.append("lever_arm_V_n_used_1")
        columns += [f"lever_arm_{a}_V_{field}_m" for field in ("bias", "std_empirical") for a in "xyz"]
    return columns


def _csv_value(value):
    if isinstance(value, (np.integer, int)):
        return str(int(value))
    if isinstance(value, str):
        return value
    value = float(value)
    return repr(value) if math.isfinite(value) else ("inf" if value > 0 else "-inf") if math.isinf(value) else "nan"


def write_csv(results, path):
    pts = results.points
    with open(path, "w", encoding="utf-8", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(csv_columns(results))
        for p in range(results.n_points):
            row = [str(p), results.labels[p]] + [_csv_value(results.values[key][p]) for key in results.swept_keys]
            row += [_csv_value(pts[name][p]) for name in statistics.POINT_FIELDS_1]
            for k in range(6):
                row += [_csv_value(pts[field][p, k]) for field in FIELD_UNITS]
            if "lever_arm_bias_V" in pts:
                row.append(_csv_value(pts["lever_arm_n_used_V"][p]))
                row += [_csv_value(v) for v in pts["lever_arm_bias_V"][p]]
                row += [_csv_value(v) for v in pts["lever_arm_std_V"][p]]
            writer.writerow(row)
