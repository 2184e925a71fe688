"""Runs that vary and held-out seed blocks: jittered starts (reproducible, within the documented ranges), the
validation summary with both t_walk readings, CIs and the comparison against the best baseline, and the warning
when a report uses a seed block that was used for development or tuning."""

import json
import math

import pytest

from dribble.offline.pushing_choice import PushingChoice
from dribble.offline.scenes.definitions import NO_JITTER, jittered, load_scenes
from dribble.offline.validation import ValidateSpec, markdown, run_path, summarise, walk_path

SCENES = load_scenes()


def test_jitter_is_seeded_and_within_the_ranges():
    base = SCENES.scene("scene1")
    j = SCENES.jitter
    assert (j.robot_xy_mm, j.robot_theta_deg, j.ball_xy_mm) == (100.0, 10.0, 100.0)
    starts = [jittered(base, s, j) for s in range(200)]
    assert jittered(base, 7, j) == starts[7]                       # reproducible from the seed alone
    assert len({(s.robot_x_mm, s.ball_y_mm) for s in starts}) == 200
    for s in starts:
        assert abs(s.robot_x_mm - base.robot_x_mm) <= 100.0 and abs(s.robot_y_mm - base.robot_y_mm) <= 100.0
        assert abs(s.ball_x_mm - base.ball_x_mm) <= 100.0 and abs(s.ball_y_mm - base.ball_y_mm) <= 100.0
        assert abs(s.robot_theta_deg - base.robot_theta_deg) <= 10.0 and s.timeout_s == base.timeout_s
    spread = max(s.robot_x_mm for s in starts) - min(s.robot_x_mm for s in starts)
    assert spread > 150.0                                          # the range is used, not just a nudge
    assert jittered(base, 3, NO_JITTER) == base


def test_seed_blocks_are_disjoint():
    a = ValidateSpec(scenes=("1",), runs=50, seed=1, out="x", profile_overlays=())
    b = ValidateSpec(scenes=("1",), runs=50, seed=0, out="x", profile_overlays=())
    assert a.seeds[0] == 1000 and not set(a.seeds) & set(b.seeds)
    assert a.start("1", 1003) == jittered(SCENES.scene("scene1"), 1003, SCENES.jitter)
    assert ValidateSpec(scenes=("1",), runs=1, seed=1, out="x", profile_overlays=(), jitter=False).start(
        "1", 1003) == SCENES.scene("scene1")


def _write(path, data):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data))


def fake_campaign(tmp_path, seed_block):
    """Runs of a subject (slow) and two baselines on 4 seeds, with reference walks, as the workers write them."""
    spec = ValidateSpec(scenes=("1",), runs=4, seed=seed_block, out=str(tmp_path), profile_overlays=(),
                        pushing=(PushingChoice("policy"), PushingChoice("constant", vx_mm_s=100.0),
                                 PushingChoice("constant", vx_mm_s=20.0)))
    for i, seed in enumerate(spec.seeds):
        trace = [(0.1 * k, -300.0 + 10.0 * k, 0.0) for k in range(331)]      # 100 mm/s from x = -300 to 3000
        _write(walk_path(tmp_path, "scene1", seed), {"scene": "scene1", "seed": seed, "t_walk_s": 33.0,
                                                     "reason": "reached", "trace": trace})
        for label, t, ok in (("policy", 34.0 + 0.1 * i, True), ("constant-100", 32.0 + 0.1 * i, True),
                             ("constant-20", 150.0, False)):
            _write(run_path(tmp_path, label, "scene1", seed),
                   {"scene": "scene1", "seed": seed, "success": ok, "reason": "goal" if ok else "timeout",
                    "time_s": t, "faults_pct": 0.0, "robot_final_x_mm": 2800.0})
    return spec


def test_summary_has_both_readings_cis_and_the_best_baseline(tmp_path):
    spec = fake_campaign(tmp_path, seed_block=1)
    s = summarise(spec, ["scene1"])
    e = s["scenes"]["scene1"]
    sub = e["controllers"]["policy"]
    assert sub["t_walk_s"]["mean"] == 33.0
    assert sub["t_walk_matched_s"]["mean"] == pytest.approx(31.0)           # x = 2800 reached at 31 s
    assert sub["time_increased_pct"]["mean"] == pytest.approx(100 * (34.15 - 33.0) / 33.0)
    assert sub["time_increased_matched_pct"]["mean"] == pytest.approx(100 * (34.15 - 31.0) / 31.0)
    lo, hi = sub["t_f_s"]["ci95"]
    assert lo < 34.15 < hi
    assert e["best_baseline"] == "constant-100"                               # 20 mm/s failed every run
    cmp = e["subject_vs_best"]
    assert cmp["t_f"]["diff"] == pytest.approx(2.0) and cmp["t_f"]["p"] < 0.001 and cmp["t_f"]["significant"]
    assert cmp["success"]["p"] == 1.0
    assert e["controllers"]["constant-20"]["success"]["mean"] == 0.0
    md = markdown(spec, s, "sim", "dribble validate ...")
    assert "| scene1 | policy | 4 |" in md and "constant-100" in md and "p (Welch)" in md
    assert "Warning" not in md and "1000–1003" in md


def test_report_warns_on_a_seed_block_used_for_development(tmp_path):
    spec = fake_campaign(tmp_path, seed_block=0)
    md = markdown(spec, summarise(spec, ["scene1"]), "sim", "dribble validate ...")
    assert "Warning: seed block 0 was used while behaviour.aim_depth_mm was chosen" in md


def test_a_failed_walk_leaves_t_walk_undefined(tmp_path):
    spec = fake_campaign(tmp_path, seed_block=2)
    p = walk_path(tmp_path, "scene1", spec.seeds[0])
    data = json.loads(p.read_text())
    p.write_text(json.dumps({**data, "reason": "timeout", "t_walk_s": math.nan}))
    sub = summarise(spec, ["scene1"])["scenes"]["scene1"]["controllers"]["policy"]
    assert sub["t_walk_s"]["n"] == 3 and sub["time_increased_pct"]["n"] == 3
