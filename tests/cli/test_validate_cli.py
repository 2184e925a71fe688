"""`dribble validate`: a small Table-5 run (2 jittered runs of scene 1, the policy against constant:100) writes
Markdown, CSV, summary.json, a PNG and logs; resumes; bad input is one clear error."""

import json
import subprocess
import sys


def validate(*args):
    return subprocess.run([sys.executable, "-m", "dribble.cli", "validate", *args], capture_output=True, text=True,
                          timeout=900)


def test_validate_small_run_with_a_baseline_and_resume(tmp_path):
    out = tmp_path / "val"
    p = validate("--scenes", "1", "--runs", "2", "--pushing", "policy,constant:100", "--record", "--out", str(out),
                 "--workers", "2", "--json")
    assert p.returncode == 0, p.stderr[-2000:]
    res = json.loads(p.stdout)
    assert res["seed_block"] == 1 and res["jitter"] is True and res["subject"] == "policy"
    scene = res["scenes"]["scene1"]
    sub = scene["controllers"]["policy"]
    assert sub["runs"] == 2 and sub["success"]["mean"] == 1.0
    assert 20.0 < sub["t_walk_s"]["mean"] < 60.0 and sub["t_walk_matched_s"]["n"] == 2
    assert scene["best_baseline"] == "constant-100" and "p" in scene["subject_vs_best"]["t_f"]
    starts = {json.loads(f.read_text())["start"]["robot_x_mm"] for f in (out / "policy" / "runs").iterdir()}
    assert len(starts) == 2                                          # the two runs start differently
    md = (out / "validation.md").read_text()
    assert "| scene1 | policy | 2 |" in md and "| scene1 | constant-100 | 2 |" in md and "p (Welch)" in md
    assert (out / "validation.csv").read_text().startswith("profile,scene,pushing,runs")
    assert json.loads((out / "summary.json").read_text())["scenes"]["scene1"]["best_baseline"] == "constant-100"
    assert (out / "scene1.png").stat().st_size > 10_000
    assert sorted(x.name for x in (out / "policy" / "logs").iterdir()) == ["scene1-001000.mcap", "scene1-001001.mcap"]
    files = list((out / "policy" / "runs").iterdir()) + list((out / "walk").iterdir())
    before = {f: f.stat().st_mtime_ns for f in files}
    again = validate("--scenes", "1", "--runs", "2", "--pushing", "policy,constant:100", "--out", str(out),
                     "--workers", "1", "--json")
    assert again.returncode == 0
    assert {f: f.stat().st_mtime_ns for f in files} == before   # finished runs were kept


def test_unknown_scene_profile_and_pushing_are_clear_errors(tmp_path):
    p = validate("--scenes", "7", "--runs", "1", "--out", str(tmp_path / "v"))
    assert p.returncode == 2 and "unknown scene '7'" in p.stderr and "Traceback" not in p.stderr
    p = validate("--profile", "moon.yaml", "--out", str(tmp_path / "v"))
    assert p.returncode == 2 and "--profile moon.yaml" in p.stderr
    p = validate("--pushing", "constant:fast", "--out", str(tmp_path / "v"))
    assert p.returncode == 2 and "constant:VX needs a speed" in p.stderr and "Traceback" not in p.stderr
    p = validate("--pushing", "policy:nope.npz", "--runs", "1", "--out", str(tmp_path / "v"))
    assert p.returncode == 2 and "nope.npz: pushing policy not found" in p.stderr
