"""`vfe predict` against the Monte Carlo of the same experiment (issue 12): on the kinematic control (its NHC hold
exactly, so the only scatter is the sensor noise the prediction models), every determined parameter's predicted
sigma is within 10 % of the Monte Carlo spread and its predicted bias within 2 standard errors of the Monte Carlo
bias (3 here: six parameters at 2 standard errors fail by chance one time in four). Angles as rotations about V's
axes (/trials/error), lever arm along the true V axes (/trials/lever_arm_error_V). Speed is measured side by side
in the closing note, not asserted here."""

import json
import subprocess

import h5py
import numpy as np
import pytest

from conftest import REPO_DIR, vfe_binary

EXPERIMENT = REPO_DIR / "experiments" / "configs" / "kinematic_control.toml"
TRIALS = 400
VFE = vfe_binary()

pytestmark = pytest.mark.skipif(VFE is None, reason="no vfe binary: build it (bash scripts/build.sh) or set "
                                                    "VFE_BINARY to build/bin/vfe")


def _run(args):
    r = subprocess.run([str(VFE)] + args, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, f"vfe {args[0]} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}"


def _usable_errors(h5):
    """(n, 6) errors of the usable trials: angles about V's axes, lever arm along the true V axes."""
    with h5py.File(h5, "r") as f:
        t = f["trials"]
        usable = t["status"][:] == 0
        return np.concatenate([t["error"][:, :3], t["lever_arm_error_V"][:]], axis=1)[usable]


def test_predict_agrees_with_the_monte_carlo_of_the_kinematic_control(tmp_path):
    h5, js = tmp_path / "mc.h5", tmp_path / "predict.json"
    _run(["sweep", str(EXPERIMENT), "--trials", str(TRIALS), "-o", str(h5), "--threads", "1"])
    _run(["predict", str(EXPERIMENT), "--json", str(js), "--threads", "1"])
    point = json.loads(js.read_text())["points"][0]
    assert point["names"] == ["roll", "pitch", "yaw", "lever_arm_x_V", "lever_arm_y_V", "lever_arm_z_V"]
    errors = _usable_errors(h5)
    assert errors.shape[0] == TRIALS
    for k, name in enumerate(point["names"]):
        assert point["determined"][k], name
        spread = errors[:, k].std(ddof=1)
        bias = errors[:, k].mean()
        se = spread / np.sqrt(len(errors))
        sigma, predicted_bias = point["sigma"][k], point["bias"][k]
        assert abs(sigma / spread - 1.0) < 0.10, f"{name}: predicted sigma {sigma:.4g}, Monte Carlo spread {spread:.4g}"
        assert abs(predicted_bias - bias) < 3.0 * se, \
            f"{name}: predicted bias {predicted_bias:.4g}, Monte Carlo {bias:.4g} +- {se:.2g}"
        assert point["rmse"][k] == pytest.approx(np.hypot(sigma, predicted_bias))
    # the reported sigma's budget adds up to it (lever arm along the true V axes, as reported_sigma)
    budget = point["reported_sigma_budget"]
    assert budget["sources"][0] == "data" and len(budget["sigma"]) == len(budget["sources"])
    for k in range(1, 6):
        assert sum(s[k] ** 2 for s in budget["sigma"]) == pytest.approx(point["reported_sigma"][k] ** 2, rel=1e-9)
    curve = point["sigma_vs_time"]
    assert curve["drive_time_s"][-1] == pytest.approx(point["drive_duration_s"])
    assert curve["sigma"][-1][1] == pytest.approx(point["reported_sigma"][1])  # the whole drive's pitch sigma
    assert curve["sigma"][0][1] > 2.0 * curve["sigma"][-1][1]  # a short prefix knows less


def test_predict_holds_the_drive_to_drive_scatter_of_a_rough_road(tmp_path):
    """On a rough road the drive's seed picks the stretch of road, so the systematic error moves from drive to drive
    and the Monte Carlo's spread holds that scatter: the prediction solves the Monte Carlo's drives (the same 8 at
    160 trials, 20 per drive) and adds their scatter. Without it the lever arm's predicted sigma was 0.15-0.3 of the
    spread on the bumpy figure-eight. Pitch is left out: its noisy estimates scatter less over the drives than the
    noise-free ones (predicted 1.2x the spread here, 0.3-0.5x on manoeuvres.toml's bumpy slalom and figure-eight;
    docs/experiments.md)."""
    h5, js = tmp_path / "mc.h5", tmp_path / "predict.json"
    sets = ["--set", "drive.terrain=bumpy", "--set", "trials=160"]
    _run(["sweep", str(REPO_DIR / "experiments" / "configs" / "default.toml"), "-o", str(h5)] + sets)
    _run(["predict", str(REPO_DIR / "experiments" / "configs" / "default.toml"), "--json", str(js)] + sets)
    point = json.loads(js.read_text())["points"][0]
    assert point["drives"] == 8
    errors = _usable_errors(h5)
    assert errors.shape[0] >= 150
    for k in (2, 3, 4, 5):
        name = point["names"][k]
        assert point["determined"][k], name
        spread = errors[:, k].std(ddof=1)
        se = spread / np.sqrt(len(errors))
        sigma, drive_sigma = point["sigma"][k], point["drive_sigma"][k]
        assert abs(sigma / spread - 1.0) < 0.20, f"{name}: predicted sigma {sigma:.4g}, Monte Carlo spread {spread:.4g}"
        assert abs(point["bias"][k] - errors[:, k].mean()) < 3.0 * se, name
        if k >= 3:  # the road's scatter dominates the lever arm's
            assert drive_sigma > point["noise_sigma"][k], name


def test_predict_agrees_with_the_monte_carlo_of_the_default_experiment(tmp_path):
    """The shipped default experiment (MuJoCo car, flat figure-eight, 300 trials): every determined parameter's
    predicted sigma within 10 % of the Monte Carlo spread and its predicted bias within 3 standard errors (measured
    2026-12-21: sigma / spread 0.92-1.01, bias differences -1.1 to +2.1 SE)."""
    h5, js = tmp_path / "mc.h5", tmp_path / "predict.json"
    default = str(REPO_DIR / "experiments" / "configs" / "default.toml")
    _run(["sweep", default, "-o", str(h5)])
    _run(["predict", default, "--json", str(js)])
    point = json.loads(js.read_text())["points"][0]
    errors = _usable_errors(h5)
    assert errors.shape[0] >= 295
    for k in range(1, 6):
        name = point["names"][k]
        assert point["determined"][k], name
        spread = errors[:, k].std(ddof=1)
        se = spread / np.sqrt(len(errors))
        sigma = point["sigma"][k]
        assert abs(sigma / spread - 1.0) < 0.10, f"{name}: predicted sigma {sigma:.4g}, Monte Carlo spread {spread:.4g}"
        assert abs(point["bias"][k] - errors[:, k].mean()) < 3.0 * se, \
            f"{name}: predicted bias {point['bias'][k]:.4g}, Monte Carlo {errors[:, k].mean():.4g} +- {se:.2g}"


def test_predict_takes_the_nominal_roll_error_with_its_sign(tmp_path):
    """The roll the estimator holds is the nominal's: a nominal rolled by +2 deg (truth plus error) leaves the
    estimate +2 deg off, and on this car the held roll moves the lever arm's y by about 8 mm per degree. The
    prediction's roll nodes had the sign turned (the passive R1 against an active rotation), invisible with a
    zero-mean roll error: here it predicted roll -1.99 deg and y -17 mm where the Monte Carlo has +2.0 deg and +17 mm."""
    h5, js = tmp_path / "mc.h5", tmp_path / "predict.json"
    default = str(REPO_DIR / "experiments" / "configs" / "default.toml")
    sets = ["--set", "nominal.roll_error_deg.mean=2", "--set", "nominal.roll_error_deg.std=0", "--set", "trials=100"]
    _run(["sweep", default, "-o", str(h5)] + sets)
    _run(["predict", default, "--json", str(js)] + sets)
    point = json.loads(js.read_text())["points"][0]
    errors = _usable_errors(h5)
    assert errors.shape[0] >= 95
    assert errors[:, 0].mean() == pytest.approx(np.radians(2.0), abs=np.radians(0.1))
    for k in (0, 4):
        se = errors[:, k].std(ddof=1) / np.sqrt(len(errors))
        assert abs(point["bias"][k] - errors[:, k].mean()) < 3.0 * se, \
            f"{point['names'][k]}: predicted bias {point['bias'][k]:.4g}, Monte Carlo {errors[:, k].mean():.4g} +- {se:.2g}"


def test_predict_holds_the_nominal_lever_arms_share_on_a_one_way_circle(tmp_path):
    """On a one-way circle at one speed the lever arm's x is held at the nominal (not determined), and the nominal's
    error moves yaw by x_error / R (docs/estimator.md, "nominal lever arm"). The Monte Carlo draws that error in every
    trial (0.3 m here), so it is part of the yaw's spread, and the prediction adds its share (the sigma budget's
    "nominal lever arm" of the noise-free solve). Measured 2026-12-25 on the 5 m/s circle (100 trials): yaw predicted
    0.0120 rad against a spread of 0.0118, 85 % of the reported yaw variance the nominal's; the noise's share alone
    is 9.1e-5 rad."""
    h5, js = tmp_path / "mc.h5", tmp_path / "predict.json"
    default = str(REPO_DIR / "experiments" / "configs" / "default.toml")
    sets = ["--set", "drive.manoeuvre.name=circle", "--set", "drive.manoeuvre.speed_mps=5",
            "--set", "trials=100"]
    _run(["sweep", default, "-o", str(h5)] + sets)
    _run(["predict", default, "--json", str(js)] + sets)
    point = json.loads(js.read_text())["points"][0]
    errors = _usable_errors(h5)
    assert errors.shape[0] >= 95
    assert not point["determined"][3]  # the lever arm's x: held at the nominal
    k = 2
    assert point["determined"][k]
    spread = errors[:, k].std(ddof=1)
    se = spread / np.sqrt(len(errors))
    sigma = point["sigma"][k]
    assert abs(sigma / spread - 1.0) < 0.20, f"yaw: predicted sigma {sigma:.4g}, Monte Carlo spread {spread:.4g}"
    assert point["noise_sigma"][k] < 0.1 * spread  # without the share the prediction would miss it
    budget = point["reported_sigma_budget"]
    share = budget["sigma"][budget["sources"].index("nominal lever arm")][k] ** 2 / point["reported_sigma"][k] ** 2
    assert share > 0.7  # 0.85 measured
    assert abs(point["bias"][k] - errors[:, k].mean()) < 3.0 * se
