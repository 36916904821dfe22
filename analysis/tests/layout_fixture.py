"""Writes synthetic results files that follow docs/results.md, for tests independent of `vfe sweep`.

The trials are drawn from Gaussians with known per-point sigmas (plus a chosen bias), so the tests know what the
report must find. `/points` is filled from the trials the way the layout defines it.
"""

import json

import h5py
import numpy as np

from vfe_report import statistics
from vfe_report.results import PARAMETERS

STR = h5py.string_dtype()
# The status names vfe writes to /trials/status (attribute `names`), as the synthetic files carry them.
STATUS_NAMES = ("converged", "max_iterations", "not_enough_motion", "diverged", "bad_input")


def _points_from_spec(spec):
    """spec: {key: list of values} (a grid, first key slowest) -> (keys, values per key, labels)."""
    keys = list(spec)
    if not keys:
        return [], {}, ["default"]
    grids = np.meshgrid(*[np.arange(len(spec[k])) for k in keys], indexing="ij")
    idx = [g.reshape(-1) for g in grids]
    values = {k: [spec[k][i] for i in idx[j]] for j, k in enumerate(keys)}
    n = len(idx[0])
    labels = [", ".join(f"{k}={values[k][p]}" for k in keys) for p in range(n)]
    return keys, values, labels


def write_results(path, spec=None, trials_per_point=40, complete=True, stale_points=False, seed=1,
                  sigma_fn=None, bias=(0.0, 0.0, 0.002, 0.0, 0.0, 0.0), undetermined_fn=None, n_written=None,
                  with_drive=True, repeat_rows=0, nan_point=None,
                  reported_scale=(1.0,) * 6, prior_sigma=(np.inf,) * 6, random_yaw=False, bias_V=None):
    """Writes a results file and returns the dict of `/trials` arrays written.

    sigma_fn(p, values) -> 6 true 1-sigma errors (rad, m) of point p; undetermined_fn(p, values) -> 6 bools.
    prior_sigma: 1-sigma of a prior (rad, m); a parameter the data leave undetermined is then determined by it
    (`determined` 1, `from_data` 0, error drawn from the prior).
    reported_scale: factor on the reported sigmas (1: honest; 0.5: over-confident by 2).
    random_yaw: each trial's IMU gets a random yaw about V's z axis (R_VB_true); the lever-arm error is then drawn
    along V (bias_V: its bias in m, fixed in the vehicle as an NHC violation's would be; the sigmas of sigma_fn[3:6]
    along V, reported_scale[3:6] on their reported values) and rotated into B.
    n_written: trials written per point (default trials_per_point); stale_points writes `/points` for fewer trials
    than `/trials` holds (as a partial file between two flushes would).
    """
    spec = spec or {}
    keys, values, labels = _points_from_spec(spec)
    n_points = len(labels)
    rng = np.random.default_rng(seed)
    sigma_fn = sigma_fn or (lambda p, v: np.array([0.01, 0.002, 0.003, 0.02, 0.05, 0.05]) * (1 + p))
    undetermined_fn = undetermined_fn or (lambda p, v: np.array([True, False, False, False, False, False]))
    n_written = trials_per_point if n_written is None else n_written
    rows = []
    for p in range(n_points):
        sig = np.asarray(sigma_fn(p, values), dtype=float)
        undet = np.asarray(undetermined_fn(p, values), dtype=bool)
        for t in range(n_written):
            error = np.asarray(bias) + sig * rng.standard_normal(6)
            # the reported sigma scatters 5% about the truth, so the spread ratio is near 1
            reported = sig * np.asarray(reported_scale) * (1 + 0.05 * rng.standard_normal(6))
            initial = rng.uniform(-1, 1, 6) * np.array([0.05, 0.05, 0.1, 0.3, 0.3, 0.3])
            status = 0 if rng.uniform() > 0.05 else 1
            prior = np.asarray(prior_sigma, dtype=float)
            by_prior = undet & np.isfinite(prior)
            error = np.where(by_prior, prior * rng.standard_normal(6), error)
            reported = np.where(by_prior, prior, reported)
            sigma = np.where(undet & ~by_prior, np.inf, reported)
            cov = np.diag(sigma ** 2)
            R_VB = np.eye(3)
            error_V = error[3:]
            if random_yaw:
                yaw = rng.uniform(-np.pi, np.pi)
                c, s_ = np.cos(yaw), np.sin(yaw)
                R_VB = np.array([[c, -s_, 0.0], [s_, c, 0.0], [0.0, 0.0, 1.0]])
                error_V = np.asarray(bias_V if bias_V is not None else (0.0,) * 3) + sig[3:] * rng.standard_normal(3)
                error[3:] = R_VB.T @ error_V
                P_V = np.diag(reported[3:] ** 2)
                cov[3:, 3:] = R_VB.T @ P_V @ R_VB
                sigma[3:] = np.sqrt(np.diag(cov[3:, 3:]))
                reported[3:] = sigma[3:]
            det = ~undet | by_prior
            nees = float(np.sum((error[det] / reported[det]) ** 2))
            eig = np.sort(1.0 / np.where(det, reported, 10.0) ** 2)
            rows.append(dict(point_index=p, trial_index=t, drive_index=p * n_written + t, status=status,
                             converged=int(status == 0), iterations=5, samples_used=1000,
                             error=error, sigma=sigma, covariance=cov, determined=det.astype(np.int8),
                             from_data=(~undet).astype(np.int8), lever_arm_error_V=error_V,
                             nees=nees, nees_dof=float(det.sum()), condition_number=eig[-1] / eig[0],
                             info_eigenvalues=eig, residual_rms_mps=0.05, initial_error=initial,
                             speed_mean_mps=10.0 + p, yaw_rate_rms_radps=0.2, pitch_rate_rms_radps=0.01,
                             roll_rate_rms_radps=0.03 * (p + 1), nhc_violation_rms_mps=0.02,
                             rpy_true=np.zeros(3), rpy_nominal=initial[:3], rpy_est=error[:3],
                             l_B_true=np.array([1.0, 0.2, -0.5]), l_B_nominal=np.array([1.0, 0.2, -0.5]) + initial[3:],
                             l_B_est=np.array([1.0, 0.2, -0.5]) + error[3:],
                             R_VB_true=R_VB, R_VB_nominal=np.eye(3), R_VB_est=np.eye(3)))
    rows += [dict(rows[i]) for i in range(repeat_rows)]
    if nan_point is not None:  # every trial of that point failed: no usable solve
        for r in rows:
            if r["point_index"] == nan_point:
                r.update(status=3, converged=0)
    trials = {name: np.array([r[name] for r in rows]) for name in rows[0]}
    with h5py.File(path, "w") as f:
        f.attrs["vfe_version"] = "0.1.0"
        f.attrs["git_revision"] = "abc1234"
        f.attrs["created_utc"] = "2026-12-14T12:00:00Z"
        f.attrs["experiment_name"] = "fixture"
        f.attrs["experiment_toml"] = "# fixture experiment\n[sweep]\n" + "".join(
            f"\"{k}\" = {json.dumps(v)}\n" for k, v in spec.items()) + "a = \"<b>escaped</b>\"\n"
        f.attrs["resolved_config"] = json.dumps([{"label": label} for label in labels])
        f.attrs["master_seed"] = np.uint64(seed)
        f.attrs["trials_per_point"] = np.int64(trials_per_point)
        f.attrs["complete"] = np.int8(1 if complete else 0)
        f.attrs["run_time_s"] = 12.5
        g = f.create_group("trials")
        g.attrs["parameters"] = np.array(PARAMETERS, dtype=object).astype(STR)
        for name, array in trials.items():
            dtype = np.int8 if name in ("status", "converged", "determined", "from_data") else (
                np.int64 if array.dtype.kind == "i" else np.float64)
            ds = g.create_dataset(name, data=array.astype(dtype), maxshape=(None,) + array.shape[1:],
                                  chunks=True, compression="gzip", compression_opts=4)
            ds.attrs["units"] = "1"
        g["status"].attrs["names"] = np.array(STATUS_NAMES, dtype=object).astype(STR)
        pg = f.create_group("points")
        pg.attrs["parameters"] = g.attrs["parameters"]
        pg.create_dataset("swept_keys", data=np.array(keys, dtype=object), dtype=STR)
        pg.create_dataset("label", data=np.array(labels, dtype=object), dtype=STR)
        for k in keys:
            if isinstance(values[k][0], str):
                pg.create_dataset(f"values/{k}", data=np.array(values[k], dtype=object), dtype=STR)
            else:
                pg.create_dataset(f"values/{k}", data=np.array(values[k], dtype=np.float64))
        if stale_points:
            keep = trials["trial_index"] < max(1, n_written // 2)
            stats = statistics.point_statistics({n: a[keep] for n, a in trials.items()}, n_points)
        else:
            stats = statistics.point_statistics(trials, n_points)
        for name, array in stats.items():
            pg.create_dataset(name, data=array).attrs["units"] = "1"
        if with_drive:
            dg = f.create_group("drives/example")
            t = np.arange(0, 60, 0.01)
            dg["t"] = t
            dg["speed_mps"] = 10 + 2 * np.sin(2 * np.pi * t / 30)
            dg["w_V"] = np.stack([0.05 * np.sin(2 * np.pi * t / 2), 0.02 * np.sin(2 * np.pi * t / 3),
                                  0.3 * np.sin(2 * np.pi * t / 20)], axis=1)
            dg["nhc_violation_mps"] = np.zeros((t.size, 2))
            dg.attrs["description"] = "kinematic figure-eight, 60 s"
    return trials
