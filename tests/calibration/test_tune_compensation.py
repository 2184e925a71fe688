"""`dribble tune-compensation`: the FLC gain adjustment of a calibration chosen by running candidates in the
simulator playing it (calibration/fit/tune.py) — the best candidate written with provenance, runs resumed,
bad input refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from calibration.files import read_calibration
from calibration.fit.tune import TuneSpec, calibration_with_gain, objective
from dribble.cli import main
from dribble.core.errors import DribbleError

CAL = ("calibration:\n  calibration_of: slow-robot\n  reference: calibration/sim/sim_default.yaml\n"
       "  walk:\n    speed_scale: [0.9, 1.0, 1.0]\n    request_latency_ms: 50.0\n"
       "  provenance:\n    source: test\n    logs: []\n    segments: []\n    fits: ['walk: hand-set for the test']\n")


def test_objective_counts_failures_with_the_penalty():
    runs = [{"time_s": 30.0, "success": True}, {"time_s": 50.0, "success": False}]
    assert objective(runs, 60.0) == pytest.approx((30.0 + 110.0) / 2)
    with pytest.raises(DribbleError, match="no runs"):
        objective([], 60.0)


def test_candidate_calibration_sets_both_gains_and_keeps_the_rest():
    data = {"calibration_of": "x", "walk": {"speed_scale": [0.9, 1.0, 1.0]}, "flc": {"vy_gain_scale": 2.0}}
    out = calibration_with_gain(data, 1.3)
    assert out["flc"] == {"vy_gain_scale": 1.3, "vtheta_gain_scale": 1.3}
    assert out["walk"] == data["walk"] and data["flc"] == {"vy_gain_scale": 2.0}   # the input is not changed


def test_bad_input_is_refused_with_a_clear_message(tmp_path):
    cal = tmp_path / "cal.yaml"
    cal.write_text(CAL)
    good = dict(calibration=str(cal), gains=(1.0,), scenes=("1",), runs=1, seed=0, out=str(tmp_path / "o"))
    TuneSpec(**good).check()
    for change, message in ((dict(gains=()), "at least one"), (dict(gains=(0.0, 1.0)), r"\(0, 5\]"),
                            (dict(gains=(float("nan"),)), r"\(0, 5\]"), (dict(gains=(1.0, 1.0)), "repeated"),
                            (dict(runs=0), "at least 1"), (dict(calibration=str(tmp_path / "no.yaml")), "not found")):
        with pytest.raises(DribbleError, match=message):
            TuneSpec(**{**good, **change}).check()
    overlay = tmp_path / "overlay.yaml"
    overlay.write_text("sim_gap:\n  enabled: true\n")
    with pytest.raises(DribbleError, match="not a robot calibration"):
        TuneSpec(**{**good, "calibration": str(overlay)}).check()


def test_tune_writes_the_best_gain_with_provenance_and_resumes(tmp_path, capsys):
    cal = tmp_path / "slow.yaml"
    cal.write_text(CAL)
    out_file, run_dir = tmp_path / "slow_tuned.yaml", tmp_path / "runs"
    argv = ["tune-compensation", "--calibration", str(cal), "-o", str(out_file), "--gains", "0.5,1.0",
            "--scenes", "1", "--runs", "1", "--seed", "3", "--out", str(run_dir), "--workers", "1", "--json"]
    capsys.readouterr()
    assert main(argv) == 0
    result = json.loads(capsys.readouterr().out)
    cands = {c["gain"]: c for c in result["candidates"]}
    assert set(cands) == {0.5, 1.0} and all(c["runs"] == 1 for c in cands.values())
    best = min(cands.values(), key=lambda c: c["objective_s"])
    assert result["best_gain"] == best["gain"]
    tuned = read_calibration(out_file)
    assert tuned.flc.vy_gain_scale == tuned.flc.vtheta_gain_scale == best["gain"]
    assert tuned.walk.speed_scale == (0.9, 1.0, 1.0) and tuned.walk.request_latency_ms == 50.0
    assert tuned.calibration_of == "slow_tuned"
    assert tuned.provenance.fits[0] == "walk: hand-set for the test"
    assert "dribble tune-compensation" in tuned.provenance.fits[-1] and "3000..3000" in tuned.provenance.fits[-1]
    assert "0.5: " in tuned.provenance.fits[-1] and "1: " in tuned.provenance.fits[-1]
    # a second call finds every run finished and reruns nothing
    run_files = sorted(Path(run_dir).glob("gain-*/*/runs/*.json"))
    assert len(run_files) == 2
    stamps = [p.stat().st_mtime_ns for p in run_files]
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["candidates"] == result["candidates"]
    assert [p.stat().st_mtime_ns for p in run_files] == stamps
