"""The report on a real file: `vfe sweep` on a tiny experiment, then `vfe report` (the C++ front), then the same
checks as on the layout fixtures, a cross-check of the writer's `/points` against `/trials`, and the browser."""

import subprocess

import h5py
import numpy as np
import pytest

import browser
from vfe_report import statistics
from conftest import REPO_DIR, vfe_binary
from report_checks import (assert_figures_present, assert_html_equal, assert_marks_follow_checks,
                           assert_summaries_equal, assert_units_in_heads, file_points)
from report_reader import read_html, read_json

EXPERIMENT = REPO_DIR / "experiments" / "configs" / "kinematic_control.toml"
TRIALS = 20
VFE = vfe_binary()

pytestmark = pytest.mark.skipif(VFE is None, reason="no vfe binary: build it (bash scripts/build.sh) or set "
                                                    "VFE_BINARY to build/bin/vfe")


@pytest.fixture(scope="module")
def real_report(tmp_path_factory):
    assert EXPERIMENT.is_file(), f"{EXPERIMENT} is missing"
    d = tmp_path_factory.mktemp("real")
    h5 = d / "results.h5"
    sweep = subprocess.run([str(VFE), "sweep", str(EXPERIMENT), "--trials", str(TRIALS), "-o", str(h5)],
                           capture_output=True, text=True, timeout=600)
    assert sweep.returncode == 0, f"vfe sweep failed ({sweep.returncode}):\n{sweep.stdout}\n{sweep.stderr}"
    report = subprocess.run([str(VFE), "report", str(h5), "-o", str(d / "report")], capture_output=True, text=True,
                            timeout=300)
    assert report.returncode == 0, f"vfe report failed ({report.returncode}):\n{report.stdout}\n{report.stderr}"
    assert str(d / "report" / "index.html") in report.stdout  # the report's path is the command's last word
    return h5, d / "report"


def test_real_report_numbers_equal_the_file(real_report):
    h5, out = real_report
    pts = file_points(h5)
    with h5py.File(h5, "r") as f:
        assert int(f.attrs["complete"]) == 1
        n_points = f["points/label"].shape[0]
        string_keys = [k.decode() if isinstance(k, bytes) else k for k in f["points/swept_keys"][()]
                       if f["points/values"][k.decode() if isinstance(k, bytes) else k].dtype.kind in "OS"]
    assert pts["n_trials"].tolist() == [TRIALS] * n_points
    summary = assert_summaries_equal(out, pts)
    assert summary["statistics_source"] == "file"
    page = assert_html_equal(out, pts)
    assert_marks_follow_checks(page, pts)
    assert_units_in_heads(page, exempt=("label", *string_keys))
    assert_figures_present(out, page, at_least=n_points + 4)


def test_writer_points_agree_with_its_trials(real_report):
    """Cross-check of the C++ writer: /points recomputed from /trials with numpy (docs/results.md definitions)."""
    h5, _ = real_report
    pts = file_points(h5)
    with h5py.File(h5, "r") as f:
        t = {name: f["trials"][name][()] for name in ("point_index", "status", "determined", "error", "sigma",
                                                      "converged")}
        # unobservable: not determined by the data alone (`from_data`; older files: not `determined`)
        from_data = f["trials/from_data"][()] if "from_data" in f["trials"] else t["determined"]
        lever_arm_error_V = f["trials/lever_arm_error_V"][()] if "lever_arm_error_V" in f["trials"] else None
    for p in range(pts["n_trials"].shape[0]):
        rows = t["point_index"] == p
        assert pts["n_converged"][p] == np.count_nonzero(t["converged"][rows])
        used = rows[:, None] & (t["determined"] != 0) & np.isin(t["status"], (0, 1))[:, None]
        for k in range(6):
            e = t["error"][used[:, k], k]
            assert pts["n_used"][p, k] == e.size, (p, k)
            assert pts["unobservable_fraction"][p, k] == pytest.approx(
                np.count_nonzero(from_data[rows, k] == 0) / rows.sum())
            if e.size > 1:
                assert pts["bias"][p, k] == pytest.approx(e.mean(), rel=1e-9, abs=1e-15)
                assert pts["std_empirical"][p, k] == pytest.approx(e.std(ddof=1), rel=1e-9)
                assert pts["rmse"][p, k] == pytest.approx(np.sqrt((e ** 2).mean()), rel=1e-9)
                s = t["sigma"][used[:, k], k]
                assert pts["sigma_reported_mean"][p, k] == pytest.approx(np.sqrt((s ** 2).mean()), rel=1e-9)
        if lever_arm_error_V is not None and "lever_arm_bias_V" in pts:
            e = lever_arm_error_V[used[:, 3:6].all(axis=1)]
            assert pts["lever_arm_n_used_V"][p] == e.shape[0]
            if e.shape[0] > 1:
                np.testing.assert_allclose(pts["lever_arm_bias_V"][p], e.mean(axis=0), rtol=1e-9, atol=1e-15)
                np.testing.assert_allclose(pts["lever_arm_std_V"][p], e.std(axis=0, ddof=1), rtol=1e-9)


def test_writer_bias_intervals_are_over_the_drives(tmp_path):
    """The writer's bias CIs (parameters and lever arm along V) equal the drive-clustered ones recomputed from
    /trials (vfe_report.statistics, whose formula test_statistics.py checks by hand): 20 trials on 4 drives."""
    h5 = tmp_path / "results.h5"
    sweep = subprocess.run([str(VFE), "sweep", str(EXPERIMENT), "--trials", "20", "--set", "trials_per_drive=5",
                            "-o", str(h5)], capture_output=True, text=True, timeout=600)
    assert sweep.returncode == 0, sweep.stderr
    pts = file_points(h5)
    with h5py.File(h5, "r") as f:
        trials = {name: f["trials"][name][()] for name in f["trials"]}
    recomputed = statistics.point_statistics(trials, pts["n_trials"].shape[0])
    assert len(np.unique(trials["drive_index"])) > 1
    for name in ("bias_ci95_low", "bias_ci95_high", "lever_arm_bias_ci95_low_V", "lever_arm_bias_ci95_high_V"):
        np.testing.assert_allclose(pts[name], recomputed[name], rtol=1e-9, atol=1e-15, err_msg=name)


def test_real_report_header(real_report):
    h5, out = real_report
    text = (out / "index.html").read_text(encoding="utf-8")
    with h5py.File(h5, "r") as f:
        for name in ("experiment_name", "vfe_version", "git_revision", "created_utc"):
            value = f.attrs[name]
            assert (value.decode() if isinstance(value, bytes) else str(value)) in text, name
        assert str(int(f.attrs["master_seed"])) in text
    assert "<details><summary>Experiment file (TOML)</summary>" in text
    assert read_json(out)["complete"] is True


@pytest.mark.skipif(not browser.available(), reason=f"{browser.CHROMIUM} is missing: apt-get install chromium")
def test_real_report_renders_in_chromium(real_report):
    _, out = real_report
    browser.assert_renders_cleanly(out / "index.html", len(read_html(out / "index.html").images))


def test_real_sweep_over_a_text_and_a_numeric_key(tmp_path):
    """A 2 x 2 sweep (manoeuvre name x velocity noise) written by the real writer: text values, two keys."""
    experiment = tmp_path / "text_and_number.toml"
    experiment.write_text(EXPERIMENT.read_text(encoding="utf-8") + '\n[sweep]\n"drive.manoeuvre.name" = '
                          '["circle", "straight"]\n"imu.velocity_white_sigma_mps" = [0.01, 0.2]\n', encoding="utf-8")
    h5 = tmp_path / "results.h5"
    sweep = subprocess.run([str(VFE), "sweep", str(experiment), "--trials", "6", "-o", str(h5)],
                           capture_output=True, text=True, timeout=600)
    assert sweep.returncode == 0, sweep.stderr
    report = subprocess.run([str(VFE), "report", str(h5), "-o", str(tmp_path / "out"), "--max-histograms", "1"],
                            capture_output=True, text=True, timeout=300)
    assert report.returncode == 0, report.stderr
    pts = file_points(h5)
    summary = assert_summaries_equal(tmp_path / "out", pts)
    assert [p["values"]["drive.manoeuvre.name"] for p in summary["points"]] == ["circle", "circle", "straight",
                                                                               "straight"]
    assert [p["values"]["imu.velocity_white_sigma_mps"] for p in summary["points"]] == [0.01, 0.2, 0.01, 0.2]
    page = assert_html_equal(tmp_path / "out", pts)
    assert_marks_follow_checks(page, pts)
    assert_units_in_heads(page, exempt=("label", "drive.manoeuvre.name"))
    # one histogram figure, bias and sigma against each of the two keys, NEES, information, basin, drive
    assert_figures_present(tmp_path / "out", page, at_least=1 + 4 + 4)
    assert (tmp_path / "out" / "bias_vs_drive_manoeuvre_name.png").is_file()
    assert (tmp_path / "out" / "sigma_vs_imu_velocity_white_sigma_mps.png").is_file()


def test_report_tells_what_sets_the_sigma(tmp_path):
    """The sigma budget (/trials/sigma_budget) in the point paragraph: on the MuJoCo car's constant-speed slalom the
    squat K_z is held at its prior and carries most of pitch's variance; the paragraph gives its share, the bias
    in units of the held part's sigma and the trials' scatter in units of the sampled part's, all as recomputed from
    the file."""
    from vfe_report import display, narrative, results as results_module
    h5 = tmp_path / "slalom.h5"
    sweep = subprocess.run([str(VFE), "sweep", str(REPO_DIR / "experiments" / "configs" / "default.toml"), "-o",
                            str(h5), "--set", "drive.manoeuvre.name=slalom", "--set", "trials=40"],
                           capture_output=True, text=True, timeout=600)
    assert sweep.returncode == 0, sweep.stdout + sweep.stderr
    with h5py.File(h5, "r") as f:
        t = f["trials"]
        names = t["sigma_budget"].attrs["names"]
        names = (names.decode() if isinstance(names, bytes) else names).split(",")
        budget, cov = t["sigma_budget"][:], t["covariance"][:]
        usable = t["status"][:] == 0
        error = t["error"][:, 1][usable]
    assert names[0] == "data" and "K_z" in names
    # each trial's shares add up to its reported pitch variance
    np.testing.assert_allclose(budget[usable, :, 1].sum(axis=1), cov[usable, 1, 1], rtol=1e-9)
    variance = budget[usable, :, 1].mean(axis=0)
    share = variance / variance.sum()
    kz = names.index("K_z")
    assert share[kz] > 0.5, share
    held = [i for i, n in enumerate(names) if n not in narrative.SAMPLED_SOURCES]
    z = error.mean() / np.sqrt(variance[held].sum())
    text = " ".join(narrative.point_paragraph(results_module.load(h5), 0))
    assert f"{100 * share[kz]:.0f} % from K_z held at its prior" in text, text
    assert f"the bias is {display.fmt(z, 2)} times its sigma" in text, text
    sampled = [i for i, n in enumerate(names) if n in narrative.SAMPLED_SOURCES]
    scatter = error.std(ddof=1) / np.sqrt(variance[sampled].sum())
    assert f"the trials' scatter is {display.fmt(scatter, 2)} times the sigma of the sampled part" in text, text
