"""Reads a `vfe sweep` HDF5 results file (docs/results.md) into plain numpy arrays.

Every check of the layout raises ResultsError naming the file and the dataset or attribute at fault.
"""

import json
import math
from dataclasses import dataclass, field

import h5py
import numpy as np

from vfe_report import statistics

PARAMETERS = ("roll", "pitch", "yaw", "lever_arm_x", "lever_arm_y", "lever_arm_z")

TRIAL_REQUIRED = ("point_index", "trial_index", "status", "converged", "error", "sigma", "determined", "nees",
                  "nees_dof")
TRIAL_OPTIONAL = ("from_data", "lever_arm_error_V", "drive_index", "iterations", "samples_used",
                  "condition_number", "info_eigenvalues", "residual_rms_mps", "initial_error", "speed_mean_mps",
                  "yaw_rate_rms_radps", "pitch_rate_rms_radps", "roll_rate_rms_radps", "nhc_violation_rms_mps",
                  "rpy_true", "l_B_true", "covariance", "R_VB_true", "sigma_budget")


class ResultsError(Exception):
    """The results file is missing, unreadable or does not follow docs/results.md."""


def as_str(value):
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray) and value.shape == ():
        return as_str(value[()])
    return str(value)


def _string_array(dataset):
    return [as_str(v) for v in dataset[()].reshape(-1)]


@dataclass
class Results:
    path: str
    attrs: dict  # root attributes, strings decoded, numbers as Python scalars
    complete: bool
    swept_keys: list
    values: dict  # swept key -> (P,) float array or list of str
    labels: list  # (P,) str
    points: dict  # `/points` statistics used by the report, (P,) or (P, 6)
    points_source: str  # "file" or "recomputed"
    file_points: dict  # the `/points` statistics as stored (may be empty or lag behind a partial run)
    trials: dict  # `/trials` arrays, T rows
    drive: dict = field(default_factory=dict)  # `/drives/example`, empty when absent
    resolved_config: list = field(default_factory=list)
    warnings: list = field(default_factory=list)  # inconsistencies of the file the report shows in its header
    status_names: list = field(default_factory=list)  # /trials/status code -> name, read from the file
    sigma_sources: list = field(default_factory=list)  # /trials/sigma_budget rows' names; empty without it

    @property
    def n_points(self):
        return len(self.labels)

    @property
    def n_rows(self):
        return int(self.trials["point_index"].shape[0])

    def is_numeric(self, key):
        return not isinstance(self.values[key], list)


def _root_attrs(f):
    attrs = {}
    for name, value in f.attrs.items():
        if isinstance(value, (bytes, str)) or (isinstance(value, np.ndarray) and value.dtype.kind in "OSU"):
            attrs[name] = as_str(value)
        elif isinstance(value, np.generic):
            attrs[name] = value.item()
        else:
            attrs[name] = value
    return attrs


def _check_parameters(path, group):
    if "parameters" not in group.attrs:
        return
    names = tuple(as_str(v) for v in np.asarray(group.attrs["parameters"]).reshape(-1))
    if len(names) == 1 and "," in names[0]:
        names = tuple(s.strip() for s in names[0].split(","))
    if names != PARAMETERS:
        raise ResultsError(f"{path}: {group.name} attribute 'parameters' is {names}, expected {PARAMETERS}")


def _read_trials(path, f):
    if "trials" not in f:
        raise ResultsError(f"{path}: no group /trials (is this a `vfe sweep` results file?)")
    group = f["trials"]
    _check_parameters(path, group)
    missing = [name for name in TRIAL_REQUIRED if name not in group]
    if missing:
        raise ResultsError(f"{path}: /trials lacks dataset(s) {', '.join(missing)}")
    trials = {name: group[name][()] for name in TRIAL_REQUIRED + TRIAL_OPTIONAL if name in group}
    n_rows = trials["point_index"].shape[0]
    for name, array in trials.items():
        if array.shape[0] != n_rows:
            raise ResultsError(f"{path}: /trials/{name} has {array.shape[0]} rows, /trials/point_index {n_rows}")
        if name in ("error", "sigma", "determined", "from_data", "initial_error", "info_eigenvalues") \
                and array.shape[1:] != (6,):
            raise ResultsError(f"{path}: /trials/{name} has shape {array.shape}, expected (T, 6)")
        if name == "lever_arm_error_V" and array.shape[1:] != (3,):
            raise ResultsError(f"{path}: /trials/{name} has shape {array.shape}, expected (T, 3)")
        if name in ("covariance", "R_VB_true") and array.shape[1:] != ((6, 6) if name == "covariance" else (3, 3)):
            raise ResultsError(f"{path}: /trials/{name} has shape {array.shape}, expected "
                               f"{'(T, 6, 6)' if name == 'covariance' else '(T, 3, 3)'}")
    # An interrupted run leaves the rows of the trials it did not run unwritten (point_index = -1, the fill value;
    # experiments/results/results_file.h): they are no trials.
    written = trials["point_index"] >= 0
    if not written.all():
        trials = {name: array[written] for name, array in trials.items()}
    return trials


def _status_names(path, f):
    """The names of the /trials/status codes, as the writer exports them in the attribute `names` (one
    comma-separated string, or an array of strings); code i is names[i]."""
    if "names" not in f["trials"]["status"].attrs:
        raise ResultsError(f"{path}: /trials/status lacks the attribute 'names'")
    value = f["trials"]["status"].attrs["names"]
    if isinstance(value, np.ndarray) and value.shape != ():
        return [as_str(v) for v in value.reshape(-1)]
    return as_str(value).split(",")


def _read_points(path, f):
    if "points" not in f or "label" not in f["points"]:
        raise ResultsError(f"{path}: no dataset /points/label")
    group = f["points"]
    _check_parameters(path, group)
    labels = _string_array(group["label"])
    n_points = len(labels)
    keys = _string_array(group["swept_keys"]) if "swept_keys" in group else []
    values = {}
    for key in keys:
        name = f"values/{key}"
        if name not in group:
            raise ResultsError(f"{path}: /points/swept_keys names '{key}' but /points/{name} is missing")
        dataset = group[name]
        if dataset.dtype.kind in "OSU":
            values[key] = _string_array(dataset)
        else:
            values[key] = np.asarray(dataset[()], dtype=float).reshape(-1)
        if len(values[key]) != n_points:
            raise ResultsError(f"{path}: /points/{name} has {len(values[key])} values for {n_points} points")
    stored = {}
    for name in statistics.POINT_FIELDS_1 + statistics.POINT_FIELDS_6 + statistics.LEVER_ARM_V_FIELDS:
        if name in group:
            stored[name] = group[name][()]
            expected = ((n_points,) if name in statistics.POINT_FIELDS_1 + ("lever_arm_n_used_V",) else
                        (n_points, 3) if name in statistics.LEVER_ARM_V_FIELDS else (n_points, 6))
            if stored[name].shape != expected:
                raise ResultsError(f"{path}: /points/{name} has shape {stored[name].shape}, expected {expected}")
    return labels, keys, values, stored


def _read_drive(f):
    if "drives/example" not in f:
        return {}
    group = f["drives/example"]
    drive = {name: group[name][()] for name in ("t", "speed_mps", "w_V", "nhc_violation_mps") if name in group}
    drive["description"] = as_str(group.attrs["description"]) if "description" in group.attrs else ""
    return drive


def _has_all_points(stored):
    return all(name in stored for name in statistics.POINT_FIELDS_1 + statistics.POINT_FIELDS_6)


def _sigma_sources(f):
    """The names of the /trials/sigma_budget rows (its attribute `names`, comma-separated); [] without it."""
    if "sigma_budget" not in f["trials"] or "names" not in f["trials"]["sigma_budget"].attrs:
        return []
    return as_str(f["trials"]["sigma_budget"].attrs["names"]).split(",")


def _counts_match(stored, recomputed):
    """The stored `/points` count every trial row now in `/trials` (so for every complete file)."""
    return np.array_equal(np.asarray(stored["n_trials"], dtype=np.int64), recomputed["n_trials"])


def load(path):
    """Reads the results file at path; raises ResultsError with the reason if it does not follow the layout."""
    try:
        f = h5py.File(path, "r")
    except (OSError, IOError) as error:
        raise ResultsError(f"{path}: cannot open as HDF5 ({error})") from error
    with f:
        attrs = _root_attrs(f)
        labels, keys, values, stored = _read_points(path, f)
        trials = _read_trials(path, f)
        status_names = _status_names(path, f)
        sigma_sources = _sigma_sources(f)
        drive = _read_drive(f)
    if trials["point_index"].size and (trials["point_index"].min() < 0
                                       or trials["point_index"].max() >= len(labels)):
        raise ResultsError(f"{path}: /trials/point_index outside 0..{len(labels) - 1} (the /points/label rows)")
    complete = bool(attrs.get("complete", 0))
    recomputed = statistics.point_statistics(trials, len(labels))
    warnings = []
    if complete and not _has_all_points(stored):
        missing = [n for n in statistics.POINT_FIELDS_1 + statistics.POINT_FIELDS_6 if n not in stored]
        raise ResultsError(f"{path}: attribute complete=1 but /points lacks statistics ({', '.join(missing)})")
    # a complete file's /points are final: shown as written; a partial file's only when they count every row
    use_file = _has_all_points(stored) and (complete or _counts_match(stored, recomputed))
    if use_file and not _counts_match(stored, recomputed):
        warnings.append(f"/points/n_trials ({', '.join(str(n) for n in stored['n_trials'])}) differs from the rows "
                        f"in /trials ({', '.join(str(n) for n in recomputed['n_trials'])}); the tables show /points.")
    resolved = []
    if "resolved_config" in attrs:
        try:
            resolved = json.loads(attrs["resolved_config"])
        except json.JSONDecodeError as error:
            raise ResultsError(f"{path}: root attribute resolved_config is not JSON ({error})") from error
    return Results(path=str(path), attrs=attrs, complete=complete, swept_keys=keys, values=values, labels=labels,
                   points={k: np.asarray(v) for k, v in (stored if use_file else recomputed).items()},
                   points_source="file" if use_file else "recomputed", file_points=stored, trials=trials,
                   drive=drive, resolved_config=resolved if isinstance(resolved, list) else [], warnings=warnings,
                   status_names=status_names, sigma_sources=sigma_sources)


def finite_or_none(value):
    value = float(value)
    return value if math.isfinite(value) else None
