"""`vfe design` (issue 12) on the kinematic control's car: the designed plan reaches its targets by prediction and
by a Monte Carlo of the written plan.toml (--verify-trials), the design is the same with 1 and 2 threads, and bad
design files get errors naming the file, line and key."""

import json
import re
import subprocess

import pytest

from conftest import REPO_DIR, vfe_binary

VFE = vfe_binary()
EXPERIMENT = REPO_DIR / "experiments" / "configs" / "kinematic_control.toml"

pytestmark = pytest.mark.skipif(VFE is None, reason="no vfe binary: build it (bash scripts/build.sh) or set "
                                                    "VFE_BINARY to build/bin/vfe")

DESIGN = f"""experiment = "{EXPERIMENT}"
max_duration_s = 120
[targets]
pitch_deg = 0.05
yaw_deg = 0.05
lever_arm_m = 0.06
[limits]
max_speed_mps = 15
min_speed_mps = 3
max_lateral_accel_mps2 = 4
max_longitudinal_accel_mps2 = 2
[area]
length_m = 120
width_m = 80
[search]
manoeuvres = ["figure-eight", "slalom"]
max_evaluations = 15
"""


def _design(tmp_path, text, *args):
    path = tmp_path / "design.toml"
    path.write_text(text)
    return subprocess.run([str(VFE), "design", str(path)] + list(args), capture_output=True, text=True,
                          timeout=900)


def test_designed_plan_reaches_its_targets_in_a_monte_carlo(tmp_path):
    out1, out2 = tmp_path / "t1", tmp_path / "t2"
    r = _design(tmp_path, DESIGN, "-o", str(out1), "--threads", "1", "--verify-trials", "200")
    assert r.returncode == 0, r.stdout + r.stderr
    d = json.loads((out1 / "design.json").read_text())
    assert d["reached"] and d["unreachable"] == []
    assert d["drive_duration_s"] <= 120.0
    ver = d["verification"]
    assert ver["usable"] == 200
    for k in range(1, 6):
        target, predicted, achieved = d["target"][k], d["predicted"]["rmse"][k], ver["rmse"][k]
        assert predicted <= target, d["names"][k]
        # the Monte Carlo's RMSE from 200 trials scatters by about 5 %: allow 20 %
        assert achieved <= 1.2 * target, f"{d['names'][k]}: achieved {achieved:.4g} > target {target:.4g}"
    extra = ("begin_s", "end_s", "information_share")
    chosen = [{k: v for k, v in seg.items() if k not in extra} for seg in d["segments"]]
    assert [t["segments"] for t in d["templates"] if t["feasible"]].count(chosen) >= 1
    assert (out1 / "index.html").read_text().count("Instruction card") == 1
    assert "[[drive.segments]]" in (out1 / "plan.toml").read_text()
    r2 = _design(tmp_path, DESIGN, "-o", str(out2), "--threads", "2")
    assert r2.returncode == 0, r2.stdout + r2.stderr
    d2 = json.loads((out2 / "design.json").read_text())
    assert d2["segments"] == d["segments"] and d2["predicted"] == d["predicted"]


@pytest.mark.parametrize("replace, expected", [
    ("pitch_deg = 0.05", "pitch_deg = -1"),
    ("[targets]", "[targets]\nroll_deg = 1"),
    ("max_speed_mps = 15", "max_speed_mps = 2"),
    ("[search]", "[search]\nspeed = 3"),
])
def test_bad_design_files_name_the_key(tmp_path, replace, expected):
    r = _design(tmp_path, DESIGN.replace(replace, expected), "-o", str(tmp_path / "out"))
    assert r.returncode == 2, r.stdout + r.stderr
    key = {"pitch_deg = -1": "targets.pitch_deg", "[targets]\nroll_deg = 1": "targets.roll_deg",
           "max_speed_mps = 2": "limits.max_speed_mps", "[search]\nspeed = 3": "search.speed"}[expected]
    assert f"design.toml:" in r.stderr and key in r.stderr, r.stderr


def test_unreachable_target_says_which_and_why(tmp_path):
    r = _design(tmp_path, DESIGN.replace("pitch_deg = 0.05", "pitch_deg = 0.0001"), "-o", str(tmp_path / "out"))
    assert r.returncode == 3, r.stdout + r.stderr
    d = json.loads((tmp_path / "out" / "design.json").read_text())
    assert not d["reached"] and any(u.startswith("pitch") for u in d["unreachable"]), d["unreachable"]
    # and what sets that plan's pitch sigma, with what would change it (on the kinematic control the cornering dive
    # K_d, not excited, held at its prior: 54 % of the variance)
    pitch = next(u for u in d["unreachable"] if u.startswith("pitch"))
    assert re.search(r"; its reported sigma is \d+ % [A-Za-z_ ]+: \w", pitch), pitch


def test_a_lot_too_small_for_any_turn_is_an_error(tmp_path):
    small = DESIGN.replace("length_m = 120", "length_m = 8").replace("width_m = 80", "width_m = 6") \
                  .replace('["figure-eight", "slalom"]', '["figure-eight", "circle"]')
    r = _design(tmp_path, small, "-o", str(tmp_path / "out"))
    assert r.returncode == 2 and "no plan template fits" in r.stderr, r.stdout + r.stderr
