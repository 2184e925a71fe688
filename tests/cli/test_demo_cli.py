"""`dribble demo --json`: one JSON object on stdout, the run folder with config, seed, versions, log and plot."""

import json
import subprocess
import sys

import pytest
from mcap.reader import make_reader


def test_demo_json_and_run_folder(tmp_path):
    out = tmp_path / "run"
    p = subprocess.run([sys.executable, "-m", "dribble.cli", "demo", "--json", "--seed", "3", "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    result = json.loads(p.stdout)              # stdout is exactly one JSON document (pybullet's banner is not)
    for key in ("success", "time_s", "t_walk_s", "time_increased_pct", "faults_pct", "run_dir"):
        assert key in result
    assert result["success"] is True
    assert result["time_s"] > 20.0 and result["t_walk_s"] > 20.0
    assert result["time_increased_pct"] == pytest.approx(
        100.0 * (result["time_s"] - result["t_walk_s"]) / result["t_walk_s"])
    assert result["run_dir"] == str(out)
    meta = json.loads((out / "meta.json").read_text())
    assert meta["seed"] == 3 and "numpy" in meta["versions"]
    assert "dribbling.policy" in json.loads((out / "config.json").read_text())
    assert (out / "trajectory.png").stat().st_size > 10_000
    with open(out / "log.mcap", "rb") as f:
        summary = make_reader(f).get_summary()
    topics = {c.topic for c in summary.channels.values()}
    assert {"/sensor_frame", "/behaviour_state", "/sim/ground_truth", "/episode/result"} <= topics


def test_demo_with_a_baseline_pushing_controller_and_jitter(tmp_path):
    out = tmp_path / "run"
    p = subprocess.run([sys.executable, "-m", "dribble.cli", "demo", "--json", "--seed", "4", "--pushing",
                        "constant:60", "--jitter", "--no-record", "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    result = json.loads(p.stdout)
    assert result["pushing"] == "constant" and result["success"] is True
    assert result["t_walk_matched_s"] is not None and 0.0 < result["t_walk_matched_s"] < result["t_walk_s"]
    meta = json.loads((out / "meta.json").read_text())
    start = meta["scene_spec"]
    assert (start["robot_x_mm"], start["ball_y_mm"]) != (-300.0, 0.0)       # jittered start
    bad = subprocess.run([sys.executable, "-m", "dribble.cli", "demo", "--pushing", "fast", "--out", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "--pushing 'fast'" in bad.stderr and "Traceback" not in bad.stderr
