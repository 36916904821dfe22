"""`vfe report` (experiments/cli/report_command.cc): finds analysis/, runs the package, passes its exit status on."""

import os
import pathlib
import subprocess

import pytest

from conftest import vfe_binary
from layout_fixture import write_results
from report_reader import read_json

VFE = vfe_binary()

pytestmark = pytest.mark.skipif(VFE is None, reason="no vfe binary: build it (bash scripts/build.sh) or set "
                                                    "VFE_BINARY to build/bin/vfe")


def _env_without_pythonpath():
    return {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VFE_ANALYSIS_DIR", "VFE_PYTHON")}


def test_vfe_report_writes_the_report_and_prints_its_path(tmp_path):
    write_results(tmp_path / "r.h5", spec={}, trials_per_point=10)
    run = subprocess.run([str(VFE), "report", str(tmp_path / "r.h5"), "-o", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=300, env=_env_without_pythonpath())
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().splitlines()[-1] == str(tmp_path / "out" / "index.html")
    assert [p["n_trials"] for p in read_json(tmp_path / "out")["points"]] == [10]


def test_vfe_report_rejects_a_file_that_is_not_hdf5(tmp_path):
    (tmp_path / "junk.h5").write_text("not hdf5")
    run = subprocess.run([str(VFE), "report", str(tmp_path / "junk.h5"), "-o", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=120, env=_env_without_pythonpath())
    assert run.returncode == 2
    assert "junk.h5" in run.stderr and "cannot open as HDF5" in run.stderr


def test_vfe_report_needs_an_existing_results_file(tmp_path):
    run = subprocess.run([str(VFE), "report", str(tmp_path / "missing.h5"), "-o", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and "missing.h5" in run.stderr


def test_vfe_report_names_a_wrong_analysis_dir(tmp_path):
    write_results(tmp_path / "r.h5", spec={}, trials_per_point=3)
    env = dict(_env_without_pythonpath(), VFE_ANALYSIS_DIR=str(tmp_path))
    run = subprocess.run([str(VFE), "report", str(tmp_path / "r.h5"), "-o", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=60, env=env)
    assert run.returncode == 2 and f"VFE_ANALYSIS_DIR={tmp_path}" in run.stderr


def _python_report(results, out):
    return subprocess.run(["/usr/bin/python3", "-m", "vfe_report", str(results), "-o", str(out)], capture_output=True,
                          text=True, timeout=300, env=dict(_env_without_pythonpath(),
                                                           PYTHONPATH=str(pathlib.Path(__file__).parents[1])))


def test_report_onto_an_existing_file_or_an_unwritable_place_is_a_clear_error(tmp_path):
    write_results(tmp_path / "r.h5", spec={}, trials_per_point=3)
    (tmp_path / "taken").write_text("x")
    run = _python_report(tmp_path / "r.h5", tmp_path / "taken")
    assert run.returncode == 2 and "Traceback" not in run.stderr, run.stderr
    assert f"-o {tmp_path / 'taken'}: exists and is not a directory" in run.stderr
    assert (tmp_path / "taken").read_text() == "x"
    # /proc takes no new directory, not even from root: the OS reason, no traceback
    run = _python_report(tmp_path / "r.h5", "/proc/vfe_report_test")
    assert run.returncode == 2 and "Traceback" not in run.stderr, run.stderr
    assert "cannot write /proc/vfe_report_test: No such file or directory" in run.stderr
