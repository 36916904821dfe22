"""The report leads with its conclusion (issue 13): per parameter RMSE, bias with CI and spread in deg and in mm along
the vehicle axes V, whether the reported sigma is honest in words, and what the drive could not determine; in a
1400 x 900 browser window it sits in the first screen, nothing overflows horizontally and every figure loads."""

import re

import numpy as np
import pytest

import browser
from conftest import NUMERIC_SPEC
from layout_fixture import write_results
from report_reader import read_html
from vfe_report.report import build_report

TWELVE_POINTS = {"imu.velocity_white_sigma_mps": [0.01, 0.03, 0.1, 0.3],
                 "drive.manoeuvre.name": ["straight", "circle", "figure-eight"]}


@pytest.fixture(scope="module")
def biased_V_report(tmp_path_factory):
    # random IMU yaw per trial and a lever-arm bias of 100 mm fixed along V's x axis (as rear-tyre slip puts the
    # zero-sideslip point ahead of the axle, CONVENTIONS fact 6), 10x its 10 mm spread; reported sigmas honest on the
    # spread. Along B the bias is spread over x and y by the random yaw, so only the V table shows it.
    d = tmp_path_factory.mktemp("biasedV")
    write_results(d / "r.h5", spec={}, trials_per_point=200, random_yaw=True, bias_V=(0.1, 0.0, 0.0),
                  sigma_fn=lambda p, v: np.array([0.01, 0.002, 0.003, 0.01, 0.01, 0.01]),
                  prior_sigma=(0.0174532925199432957,) + (np.inf,) * 5)
    build_report(d / "r.h5", d / "out")
    return d / "out"


@pytest.fixture(scope="module")
def twelve_point_report(tmp_path_factory):
    d = tmp_path_factory.mktemp("twelve")
    write_results(d / "r.h5", spec=TWELVE_POINTS, trials_per_point=20)
    build_report(d / "r.h5", d / "out")
    return d / "out"


def _conclusion_rows(out):
    page = (out / "index.html").read_text(encoding="utf-8")
    section = re.search(r'<section id="conclusion".*?</section>', page, re.S)
    assert section, "no conclusion block"
    rows = {}
    for param, cells in re.findall(r'<tr data-param="(\w+)"><th>[^<]*</th>(.*?)</tr>', section.group(0), re.S):
        rows[param] = [re.sub(r"<[^>]+>", "", c) for c in re.findall(r"<td[^>]*>(.*?)</td>", cells, re.S)]
    return page, section.group(0), rows


def test_conclusion_comes_before_provenance_and_the_tables(biased_V_report):
    page, _, rows = _conclusion_rows(biased_V_report)
    assert list(rows) == ["roll", "pitch", "yaw", "lever_arm_x", "lever_arm_y", "lever_arm_z"]
    assert page.index('id="conclusion"') < page.index("Summary over the sweep points") < page.index(
        'id="provenance"') < page.index("Experiment file (TOML)")


def test_lever_arm_is_judged_along_the_vehicle_axes(biased_V_report):
    _, section, rows = _conclusion_rows(biased_V_report)
    assert "lever arm x_V (forward) [mm]" in section and "along the vehicle axes V" in section
    # the 100 mm V-fixed bias shows in full along x_V, with a CI that excludes 0 and a spread of about 10 mm
    bias = [float(v) for v in re.findall(r"-?\d+\.?\d*", rows["lever_arm_x"][1])]
    assert 97 < bias[0] < 103 and bias[1] > 90 and bias[2] < 110, rows["lever_arm_x"]
    spread = float(rows["lever_arm_x"][2].split()[0])
    assert 8.5 < spread < 11.5, rows["lever_arm_x"]
    # y_V carries no bias: its CI contains 0
    low, high = (float(v) for v in re.search(r"\[(\S+), (\S+)\]", rows["lever_arm_y"][1]).groups())
    assert low < 0 < high


def test_honesty_of_the_reported_sigma_in_words(biased_V_report):
    _, _, rows = _conclusion_rows(biased_V_report)
    # RMSE ~ sqrt(100^2 + 10^2) mm against a reported 10 mm: about 10x too small, and the bias is the cause
    words = rows["lever_arm_x"][4]
    assert re.match(r"reported sigma (9|10|11)x too small on lever arm x_V \(forward\): systematic error", words), \
        words
    assert rows["lever_arm_y"][4].startswith("honest"), rows["lever_arm_y"]
    assert rows["pitch"][4].startswith("honest"), rows["pitch"]


def test_conclusion_says_what_the_drive_could_not_determine(biased_V_report):
    _, section, rows = _conclusion_rows(biased_V_report)
    assert rows["roll"][5] == "100% of trials"
    assert "The drive could not determine:" in section and "roll: not determined by the data in 100% of the trials" \
        in section


def test_sweep_report_opens_with_accuracy_against_the_swept_key(tmp_path):
    write_results(tmp_path / "r.h5", spec=NUMERIC_SPEC, trials_per_point=15)
    build_report(tmp_path / "r.h5", tmp_path / "out")
    images = read_html(tmp_path / "out" / "index.html").images
    assert images[0] == "accuracy_vs_imu_velocity_white_sigma_mps.png"
    assert (tmp_path / "out" / images[0]).stat().st_size > 0


needs_browser = pytest.mark.skipif(not browser.available(), reason=f"{browser.CHROMIUM} is missing: install "
                                   "Debian's chromium (apt-get install chromium)")


@needs_browser
def test_first_screen_at_1400x900(twelve_point_report):
    result, console = browser.render(twelve_point_report / "index.html")
    layout = result["layout"]
    # headless chromium's viewport is the window's width and somewhat less than its height (757 of 900 px here):
    # the conclusion must fit the smaller of the two
    assert layout["inner_width"] == browser.WINDOW[0], layout
    first_screen = min(layout["inner_height"], browser.WINDOW[1])
    assert layout["scroll_width"] <= layout["client_width"], f"the page overflows horizontally: {layout}"
    assert layout["tables_wider_than_their_box"] == [], layout
    assert layout["conclusion_bottom"] is not None and layout["conclusion_bottom"] <= first_screen, \
        f"the conclusion block is not within the first screen: {layout}"
    assert result["failed"] == [] and result["control_failed"], result
    assert result["images"] == len(read_html(twelve_point_report / "index.html").images)


@needs_browser
def test_single_point_first_screen_at_1400x900(biased_V_report):
    result, _ = browser.render(biased_V_report / "index.html")
    layout = result["layout"]
    assert layout["scroll_width"] <= layout["client_width"], layout
    assert layout["conclusion_bottom"] <= min(layout["inner_height"], browser.WINDOW[1]), layout
    assert result["failed"] == [], result
