"""`dribble calibrate` recovers known reality-gap perturbations from short simulator logs (all three walk axes);
the nominal walk's response is a measured, current file; calibration files are played by the simulator and
compensated by the behaviour; bad logs and bad fit settings give clear messages."""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from calibration.files import read_calibration
from calibration.fit.excitation import record_excitation_log
from calibration.fit.fit_settings import ExcitationStep, load_fit_settings
from calibration.play.profile import profile_overlay
from dribble.cli import main
from dribble.core.representations import MotionMode, MotionRequest

ROOT = Path(__file__).resolve().parents[2]
GAP = ROOT / "calibration" / "robots" / "acceptance_gap.yaml"
NOMINAL_WALK = ROOT / "calibration" / "fit" / "nominal_walk.yaml"


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    d = tmp_path_factory.mktemp("callogs")
    overlay = profile_overlay(GAP, out_dir=d / "profiles")
    base = record_excitation_log(d / "base.mcap", seed=1)
    pert = record_excitation_log(d / "pert.mcap", (str(overlay),), seed=2)
    return d, base, pert


def _run_cli(argv, capsys):
    capsys.readouterr()
    rc = main(argv)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def test_calibrate_recovers_known_perturbations(logs, capsys):
    d, base, pert = logs
    out = d / "fitted.yaml"
    rc, stdout, err = _run_cli(["calibrate", "--log", str(pert), "--baseline", str(base), "-o", str(out),
                                "--json"], capsys)
    assert rc == 0, err
    result = json.loads(stdout)  # exactly one JSON object
    v = {k: e["value"] for k, e in result["values"].items()}
    tol, true = load_fit_settings().acceptance, read_calibration(GAP)
    assert true.walk.speed_scale == (0.85, 1.0, 1.0)   # forward perturbed; sideways and turning not
    for k in range(3):
        assert v[f"walk.speed_scale[{k}]"] == pytest.approx(true.walk.speed_scale[k], rel=tol.speed_scale_rel), k
    assert abs(v["walk.request_latency_ms"] - true.walk.request_latency_ms) <= tol.latency_ms
    assert v["percept.ball_noise_scale"] == pytest.approx(true.percept.ball_noise_scale, rel=tol.ball_noise_scale_rel)
    assert v["ball.deceleration_m_s2"] == pytest.approx(true.ball.deceleration_m_s2, rel=tol.deceleration_rel)
    for e in result["values"].values():
        assert e["ci95"][0] <= e["ci95"][1] and e["n"] > 0
    assert not [k for k in result["not_identified"] if k.startswith("walk")]  # the excitation moves every axis
    cal = read_calibration(out)  # the written file is a valid calibration with provenance
    assert cal.walk.speed_scale[0] == pytest.approx(v["walk.speed_scale[0]"], abs=1e-3)
    assert cal.walk.request_latency_ms == pytest.approx(v["walk.request_latency_ms"], abs=0.06)
    assert str(pert) in cal.provenance.logs and any("free roll" in s for s in cal.provenance.segments)
    assert "baseline" in cal.provenance.source


def test_nominal_log_fits_the_nominal_robot(logs, capsys):
    """Without --baseline the fit is relative to the measured nominal walk (calibration/fit/nominal_walk.yaml)."""
    d, base, _ = logs
    rc, stdout, err = _run_cli(["calibrate", "--log", str(base), "-o", str(d / "nominal.yaml"), "--json"], capsys)
    assert rc == 0, err
    result = json.loads(stdout)
    v = {k: e["value"] for k, e in result["values"].items()}
    tol = load_fit_settings().acceptance
    for k in range(3):
        assert v[f"walk.speed_scale[{k}]"] == pytest.approx(1.0, rel=tol.nominal_speed_scale_rel), k
    for axis in ("vx", "vy", "vtheta"):
        assert abs(v[f"walk.latency_ms[{axis}]"]) <= tol.latency_ms, axis
    assert abs(v["walk.request_latency_ms"]) <= tol.latency_ms
    assert v["percept.ball_noise_scale"] == pytest.approx(1.0, rel=tol.ball_noise_scale_rel)
    assert v["ball.deceleration_m_s2"] == pytest.approx(0.3, rel=tol.deceleration_rel)
    assert "nominal_walk.yaml" in result["relative_to"]


def test_an_axis_the_logs_do_not_move_is_named_not_defaulted(logs, capsys):
    d, base, _ = logs
    forward = record_excitation_log(d / "forward.mcap", seed=3, duration_s=8.0)  # the forward steps only
    out = d / "forward.yaml"
    rc, stdout, err = _run_cli(["calibrate", "--log", str(forward), "-o", str(out), "--json"], capsys)
    assert rc == 0, err
    result = json.loads(stdout)
    assert "walk.speed_scale[0]" in result["values"] and "walk.speed_scale[1]" not in result["values"]
    assert "not excited" in result["not_identified"]["walk vy"]
    assert "not excited" in result["not_identified"]["walk vtheta"]
    cal = read_calibration(out)
    assert cal.walk.speed_scale[1:] == (1.0, 1.0)
    assert any(f.startswith("walk vy:") for f in cal.provenance.fits)


def test_nominal_walk_file_is_measured_current_and_checked(logs, tmp_path, capsys):
    """The committed nominal walk was measured with the current settings (re-measure it with `dribble calibrate
    nominal-walk` after a walk change), re-measuring it from a log reproduces it, and a stale file is refused."""
    from calibration.fit.nominal_walk import current_digest, load_nominal_walk
    nominal = load_nominal_walk(NOMINAL_WALK)  # raises when stale
    prov = nominal.provenance
    assert prov.settings_digest == current_digest()
    assert prov.command.startswith("dribble calibrate nominal-walk") and prov.revision and prov.date
    assert len(prov.seeds) == len(prov.logs) >= 1
    d, base, _ = logs
    log_dir = tmp_path / "logs"
    log_dir.mkdir()
    shutil.copy(base, log_dir / "nominal-1.mcap")  # seed 1, recorded with the default settings
    out = tmp_path / "nominal_walk.yaml"
    rc, stdout, err = _run_cli(["calibrate", "nominal-walk", "--seeds", "1", "--logs", str(log_dir), "--out",
                                str(out), "--json"], capsys)
    assert rc == 0, err
    again = load_nominal_walk(out)
    for axis in ("vx", "vy", "vtheta"):
        a, b = getattr(again, axis), getattr(nominal, axis)
        assert a.gain == pytest.approx(b.gain, rel=0.03), axis
        assert abs(a.lag_ms - b.lag_ms) <= 25.0, axis
    assert again.provenance.seeds == (1,)
    assert json.loads(stdout)["provenance"]["command"] == (f"dribble calibrate nominal-walk --out {out} --seeds 1 "
                                                           f"--logs {log_dir}")
    stale = yaml.safe_load(out.read_text())
    stale["provenance"]["settings_digest"] = "0" * 64
    (tmp_path / "stale.yaml").write_text(yaml.safe_dump(stale))
    rc, _, err = _run_cli(["calibrate", "--log", str(base), "-o", str(tmp_path / "x.yaml"), "--nominal-walk",
                           str(tmp_path / "stale.yaml")], capsys)
    assert rc == 2 and "re-measure it with `dribble calibrate nominal-walk" in err
    rc, _, err = _run_cli(["calibrate", "--log", str(base), "-o", str(tmp_path / "x.yaml"), "--nominal-walk",
                           str(tmp_path / "none.yaml")], capsys)
    assert rc == 2 and "not measured" in err
    assert not (tmp_path / "x.yaml").exists()


def test_walk_fit_recovers_a_synthetic_response():
    """The walk model itself: a request stepped, delayed 230 ms, scaled 0.8, ramped, smoothed, plus a bias and
    noise, is fitted back; the bootstrap interval contains the truth."""
    from calibration.fit import fitting
    cfg = load_fit_settings()
    dt = 0.01
    t = np.arange(0.0, 14.0, dt)
    req = np.select([t < 1, t < 4, t < 6, t < 9, t < 12], [0.0, 120.0, 40.0, 180.0, 70.0], 0.0)
    ramp = fitting.WalkRamp(50.0, 100.0, 0.25)
    k = 23
    delayed = np.concatenate([np.zeros(k), req[:-k]])
    n_s = fitting._window_frames(cfg.walk.window_s, dt)
    model = np.convolve(fitting.ramp_response(0.8 * delayed, ramp, dt), np.ones(n_s) / n_s, mode="same")
    ach = model + 3.0 + np.random.default_rng(4).normal(0.0, 2.0, len(t))
    ach[: n_s // 2], ach[-(n_s // 2):] = np.nan, np.nan
    f = fitting.fit_axis([(req, ach)], dt, "vx", ramp, cfg, seed=1)
    assert f.scale.value == pytest.approx(0.8, abs=0.01)
    assert f.lag_ms.value == pytest.approx(230.0, abs=10.0)
    assert f.bias.value == pytest.approx(3.0, abs=1.0)
    assert f.scale.ci95[0] <= 0.8 <= f.scale.ci95[1] and f.lag_ms.ci95[0] <= 230.0 <= f.lag_ms.ci95[1]
    assert fitting.fit_axis([(req, ach)], dt, "vx", ramp, cfg, seed=1) == f  # seeded: the same bootstrap
    pooled = fitting.pooled_latency([fitting.Estimate(100.0, (80.0, 120.0), 1.0, 10),
                                     fitting.Estimate(130.0, (70.0, 190.0), 1.0, 10)])
    assert pooled.value == pytest.approx((100.0 * 9 + 130.0) / 10)   # weights 1/var: interval widths 40 and 120
    assert pooled.ci95[0] < pooled.value < pooled.ci95[1]


def test_bad_logs_say_what_is_missing(tmp_path, capsys):
    short = record_excitation_log(tmp_path / "short.mcap", duration_s=2.0)
    rc, _, err = _run_cli(["calibrate", "--log", str(short), "-o", str(tmp_path / "x.yaml")], capsys)
    assert rc == 2 and "too short" in err
    ex = load_fit_settings().excitation
    standing = dataclasses.replace(ex, schedule=(ExcitationStep(0.0, "stand", 0.0, 0.0, 0.0),))
    stand = record_excitation_log(tmp_path / "stand.mcap", duration_s=4.0, excitation=standing)
    rc, _, err = _run_cli(["calibrate", "--log", str(stand), "-o", str(tmp_path / "x.yaml")], capsys)
    assert rc == 2 and "no walking segment" in err
    still = record_excitation_log(tmp_path / "still.mcap", duration_s=5.0, launch_ball=False)
    rc, _, err = _run_cli(["calibrate", "--log", str(still), "-o", str(tmp_path / "x.yaml")], capsys)
    assert rc == 2 and "no ball" in err and "free-rolling" in err
    text = tmp_path / "t.mcap"
    text.write_text("not a log")
    rc, _, err = _run_cli(["calibrate", "--log", str(text), "-o", str(tmp_path / "x.yaml")], capsys)
    assert rc == 2 and "not an MCAP file" in err
    rc, _, err = _run_cli(["calibrate", "-o", str(tmp_path / "x.yaml")], capsys)
    assert rc == 2 and "--log" in err
    assert not (tmp_path / "x.yaml").exists()
    with pytest.raises(Exception, match="exists"):
        record_excitation_log(short)  # never overwritten


def test_fit_settings_are_checked(tmp_path):
    from dribble.core.errors import ConfigError
    text = (ROOT / "calibration" / "fit" / "fit.yaml").read_text()
    load_fit_settings(ROOT / "calibration" / "fit" / "fit.yaml")
    for old, new, message in (("window_s: 0.5", "window_s: -0.5", "walk.window_s"),
                              ("- {at_s: 3.0,", "- {at_s: 0.5,", "at_s must increase"),
                              ("samples: 100", "samples: 100\n  blocks: 3", "unknown key"),
                              ("speed_mm_s: [200.0, 900.0]", "speed_mm_s: [900.0, 200.0]", "from < to")):
        assert old in text, old
        bad = tmp_path / f"bad{len(message)}.yaml"
        bad.write_text(text.replace(old, new, 1))
        with pytest.raises(ConfigError, match=message):
            load_fit_settings(bad)


def test_validate_profile_plays_a_calibration_file(tmp_path):
    from dribble.offline.validation import resolve_profile
    from dribble.robot.configuration import load_settings
    from sim_backend.world_calibration import load_calibration
    name, overlays = resolve_profile(str(GAP))
    s = load_settings(extra=list(overlays)).settings
    assert name == "acceptance_gap"
    assert s.sim_gap.enabled and s.sim_gap.walk_speed_scale == (0.85, 1.0, 1.0)
    assert s.sim_gap.request_latency_ms == 100.0
    sim = load_calibration(s.backend.pybullet.calibration_file)
    ref = load_calibration("calibration/sim/sim_default.yaml")
    assert sim.perception.distance_std_base_mm == pytest.approx(2 * ref.perception.distance_std_base_mm)
    # the carpet plays the calibrated deceleration (0.5 m/s^2) for the configured ball (0.30 m/s^2)
    assert s.ball.selected.rolling_deceleration_m_s2 * sim.world.rolling_resistance_scale == pytest.approx(0.5)
    assert ref.world.rolling_resistance_scale == 1.0
    overlay_file = tmp_path / "overlay.yaml"
    overlay_file.write_text("sim_gap:\n  enabled: true\n")
    assert resolve_profile(str(overlay_file)) == ("overlay", (str(overlay_file),))  # plain overlays unchanged


def test_behaviour_compensates_a_calibration(tmp_path):
    from behaviour.dribbling_cognition import DribblingCognition
    from calibration.compensation import CompensatingCognition, compensate_request
    from dribble.robot.configuration import load_settings
    from dribble.robot.stack import build_cognition
    cal_file = tmp_path / "robot.yaml"
    cal_file.write_text("calibration:\n  calibration_of: robot\n"
                        "  walk:\n    speed_scale: [0.8, 0.5, 2.0]\n    speed_bias_x_mm_s: 10.0\n"
                        "    request_latency_ms: 80.0\n"
                        "  foot_selector:\n    shift_offset_mm: 5.0\n    hysteresis_offset_deg: -2.0\n"
                        "  flc:\n    vy_gain_scale: 1.5\n  ball:\n    deceleration_m_s2: 0.45\n"
                        "  provenance:\n    source: test\n    logs: []\n    segments: []\n    fits: []\n")
    cal = read_calibration(cal_file)
    base = load_settings().settings
    req = MotionRequest(t_ns=0, mode=MotionMode.WALK, vx=90.0, vy=20.0, vtheta=0.2)
    out = compensate_request(req, cal, base.behaviour.limits)
    assert out.vx == pytest.approx((90.0 - 10.0) / 0.8)
    assert out.vy == pytest.approx(20.0 * 1.5 / 0.5)
    assert out.vtheta == pytest.approx(0.1)
    assert compensate_request(MotionRequest.stand(0), cal, base.behaviour.limits) == MotionRequest.stand(0)
    walker = compensate_request(req, cal, base.behaviour.limits, flc_gains=False)  # a scripted walk: no FLC gains
    assert (walker.vx, walker.vy) == pytest.approx(((90.0 - 10.0) / 0.8, 20.0 / 0.5))
    over = cal_file  # the robot's calibration is an overlay: the composition root compensates it
    s = load_settings(extra=[str(over)]).settings
    cog = build_cognition(s)
    assert isinstance(cog, CompensatingCognition) and isinstance(cog.inner, DribblingCognition)
    fs = cog.inner.behaviour.foot_selector
    assert fs.shift_mm == pytest.approx(base.behaviour.foot_selector.shift_mm + 5.0)
    assert fs.hysteresis_deg == pytest.approx(base.behaviour.foot_selector.hysteresis_deg - 2.0)
    # the request latency is looked ahead by the behaviour (behaviour/latency_prediction.py)
    assert cog.inner.behaviour.latency_lookahead_ms == pytest.approx(base.behaviour.latency_lookahead_ms + 80.0)
    assert cog.inner.lookahead.lookahead_ns == 80 * 1_000_000
    off = tmp_path / "no_lookahead.yaml"
    off.write_text("compensation:\n  latency_lookahead: false\n")
    no_look = build_cognition(load_settings(extra=[str(over), str(off)]).settings)
    assert no_look.inner.lookahead.lookahead_ns == 0 and not no_look.inner.lookahead.enabled
    assert isinstance(build_cognition(base), DribblingCognition)  # the nominal robot: nothing to compensate
    disabled = tmp_path / "disabled.yaml"
    disabled.write_text("compensation:\n  enabled: false\n")
    assert isinstance(build_cognition(load_settings(extra=[str(over), str(disabled)]).settings), DribblingCognition)
    # the behaviour assumes the calibrated ball deceleration (the simulator keeps the configured ball)
    assert cog.inner.ball_filter.deceleration == pytest.approx(450.0)
    walk_only = tmp_path / "walk_only.yaml"   # no ball deceleration of its own: the configured ball's
    walk_only.write_text("calibration:\n  calibration_of: w\n  walk:\n    request_latency_ms: 40.0\n")
    assert build_cognition(load_settings(extra=[str(walk_only)]).settings).inner.ball_filter.deceleration == \
        base.ball.selected.rolling_deceleration_mm_s2
    assert build_cognition(base).ball_filter.deceleration == base.ball.selected.rolling_deceleration_mm_s2
    assert math.isfinite(cog.update(0, None, None, ()).motion_request.vx)


def test_calibration_files_are_schema_checked(tmp_path):
    from dribble.core.errors import ConfigError
    from dribble.robot.configuration import load_settings
    for f in sorted((ROOT / "calibration" / "robots").glob("*.yaml")):
        if "calibration" in f.read_text():
            read_calibration(f)
        load_settings(robot=f.stem)  # every robot overlay loads as --robot NAME
    bad = tmp_path / "bad.yaml"
    bad.write_text("calibration:\n  calibration_of: x\n  walk:\n    speed_scale: [0.0, 1.0, 1.0]\n")
    with pytest.raises(ConfigError, match="speed_scale"):
        read_calibration(bad)
    partial = tmp_path / "partial.yaml"
    partial.write_text("calibration:\n  calibration_of: body7\n  walk:\n    request_latency_ms: 40.0\n")
    cal = read_calibration(partial)  # the nominal values of defaults.yaml fill in the rest
    assert cal.walk.request_latency_ms == 40.0 and cal.percept.latency_ms == 0.0
    assert cal.calibration_of == "body7" and cal.ball.deceleration_m_s2 is None  # the configured ball's
    with pytest.raises(ConfigError, match="not a robot calibration"):
        read_calibration(ROOT / "calibration" / "sim" / "robot_like.yaml")


def test_every_shipped_robot_calibration_and_study_overlay_loads():
    """calibration/robots/*.yaml as --robot and calibration/experiments/*.yaml on top of the fitted robot load
    with today's keys (an overlay naming a removed key is a ConfigError)."""
    from calibration.files import is_calibration_file, read_calibration
    from dribble.core.paths import CALIBRATION_DIR
    from dribble.robot.configuration import load_settings
    robots = sorted((CALIBRATION_DIR / "robots").glob("*.yaml"))
    assert {"acceptance_gap", "fitted_acceptance_gap", "fitted_acceptance_gap_tuned"} <= {p.stem for p in robots}
    for p in robots:
        s = load_settings(robot=p.stem).settings           # every robot overlay loads; a calibration is the robot's
        if is_calibration_file(p):
            assert s.calibration == read_calibration(p)
    experiments = sorted((CALIBRATION_DIR / "experiments").glob("*.yaml"))
    assert experiments
    for p in experiments:
        s = load_settings(robot="fitted_acceptance_gap", extra=[str(p)]).settings
        assert s.calibration == read_calibration(CALIBRATION_DIR / "robots" / "fitted_acceptance_gap.yaml")
    off = load_settings(robot="fitted_acceptance_gap",
                        extra=[str(CALIBRATION_DIR / "experiments" / "no_latency_lookahead.yaml")]).settings
    assert off.compensation.enabled and not off.compensation.latency_lookahead
