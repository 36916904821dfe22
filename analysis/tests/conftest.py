"""Shared fixtures: the analysis/ package on sys.path, synthetic layout files and the reports built from them."""

import os
import pathlib
import sys

import numpy as np
import pytest

ANALYSIS_DIR = pathlib.Path(__file__).resolve().parents[1]
REPO_DIR = ANALYSIS_DIR.parent
sys.path.insert(0, str(ANALYSIS_DIR))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from layout_fixture import write_results  # noqa: E402
from vfe_report.report import build_report  # noqa: E402

NUMERIC_SPEC = {"imu.velocity_white_sigma_mps": [0.01, 0.03, 0.1, 0.3]}
STRING_SPEC = {"drive.manoeuvre.name": ["straight", "circle", "figure-eight"]}


def _string_undetermined(p, values):
    # straight driving leaves the lever arm unobservable (CONVENTIONS fact 3); roll never observable (fact 1)
    straight = values["drive.manoeuvre.name"][p] == "straight"
    return [True, False, False, straight, straight, straight]


@pytest.fixture(scope="session")
def numeric_report(tmp_path_factory):
    d = tmp_path_factory.mktemp("numeric")
    # roll: undetermined by the data, determined by a 1 deg prior (as the estimator's default Prior)
    write_results(d / "r.h5", spec=NUMERIC_SPEC, prior_sigma=(0.0174532925199432957,) + (np.inf,) * 5)
    build_report(d / "r.h5", d / "out")
    return d / "r.h5", d / "out"


@pytest.fixture(scope="session")
def string_report(tmp_path_factory):
    d = tmp_path_factory.mktemp("string")
    # point 1 has a large lever-arm bias (5 sigma) so its bias CI excludes 0
    write_results(d / "r.h5", spec=STRING_SPEC, undetermined_fn=_string_undetermined,
                  bias=(0.0, 0.0, 0.0, 0.1, 0.0, 0.0), trials_per_point=30,
                  reported_scale=(1, 1, 1, 1, 1, 0.5))
    build_report(d / "r.h5", d / "out")
    return d / "r.h5", d / "out"


def vfe_binary():
    """The vfe executable: $VFE_BINARY, else build/bin/vfe in the repository; None when absent."""
    env = os.environ.get("VFE_BINARY")
    if env:
        return pathlib.Path(env) if pathlib.Path(env).is_file() else None
    candidate = REPO_DIR / "build" / "bin" / "vfe"
    return candidate if candidate.is_file() else None
