"""Same seeds, same files: a small sweep of `dribble validate`, `dribble train` and `dribble tune-flc` on the local
executor and on a local Ray of 2 CPUs (`--executor ray --workers 2`, started by each command, loopback only) gives
byte-identical result files; a sweep begun on Ray resumes on the local executor to the same files.

Wall-clock figures are not in the result files (validate: OUT/<controller>/timing/, train: run*/timing.json), so
every other file is compared byte for byte. The tuned FLC file and its report also carry the date they were made
(provenance): they must be equal except for that line. Skipped, with the reason, only when Ray is not installed
(it is in the test extra, so CI runs it). The commands run from their own working directory with relative paths,
so the commands recorded in the files are the same too."""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from dribble.offline.scenes.definitions import SCENES_FILE

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif(importlib.util.find_spec("ray") is None,
                                reason="Ray is not installed (pip install 'nao-dribble[cluster]')")

#: a short scene (0.7 m to the goal line) so a run takes seconds; the jitter and everything else as shipped
SHORT_SCENE = """scenes:
  short:
    robot_x_mm: 2000.0
    robot_y_mm: 0.0
    robot_theta_deg: 0.0
    ball_x_mm: 2300.0
    ball_y_mm: 0.0
    timeout_s: 20.0
"""

VALIDATE = ("validate", "--scenes", "short", "--scenes-file", "scenes.yaml", "--runs", "3", "--pushing", "policy",
            "--out", "validate", "--json")
TRAIN = ("train", "--model", "M1", "--reward", "R1", "--episodes", "6", "--runs", "2", "--sim", "kinematic",
         "--seed", "1", "--eval-episodes", "2", "--out", "train", "--json")
TUNE_FLC = ("tune-flc", "--scenes", "2", "--generations", "2", "--seed", "3", "--popsize", "2", "--heldout", "1",
            "--no-pybullet", "--out", "tune/tuned.yaml", "--json")
DATED = ("tune/tuned.yaml", "tune/tuned.md")   # their provenance says when they were made


def _env() -> dict:
    return {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}


def dribble(cwd: Path, *args: str, executor: str) -> str:
    p = subprocess.run([sys.executable, "-m", "dribble.cli", *args, "--executor", executor, "--workers", "2"],
                       cwd=cwd, env=_env(), capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, f"{args[0]} on {executor}: {p.stderr[-3000:]}"
    # the units did run where asked: a local Ray of 2 CPUs says so when it is up
    assert ("ray executor, local Ray (loopback only), 2 CPUs on 1 node(s); ready in" in p.stderr) == \
        (executor == "ray"), p.stderr[-3000:]
    return p.stdout


def result_files(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and p.name != "timing.json" and "timing" not in p.relative_to(root).parts[:-1]}


def without_date(text: bytes) -> list[bytes]:
    return [line for line in text.splitlines() if b"date:" not in line and b"(tuned " not in line]


def sweep(where: Path, executor: str) -> dict[str, str]:
    where.mkdir()
    (where / "scenes.yaml").write_text(SCENES_FILE.read_text().split("\nscenes:\n")[0] + "\n" + SHORT_SCENE)
    return {cmd[0]: dribble(where, *cmd, executor=executor) for cmd in (VALIDATE, TRAIN, TUNE_FLC)}


def test_a_sweep_gives_byte_identical_files_on_local_and_ray_and_resumes_across_them(tmp_path):
    out_local = sweep(tmp_path / "local", "local")
    out_ray = sweep(tmp_path / "ray", "ray")
    local, ray = result_files(tmp_path / "local"), result_files(tmp_path / "ray")
    assert sorted(local) == sorted(ray)
    runs = [f for f in local if f.startswith("validate/policy/runs/")]
    assert len(runs) == 3 and len([f for f in local if f.startswith("validate/walk/")]) == 3
    assert "train/M1-R1/run01/q_table.npz" in local and "train/baselines/constant-20/run01/final.csv" in local
    assert "tune/tuned.ckpt.npz" in local
    different = [f for f in local if local[f] != ray[f] and f not in DATED]
    assert different == [], f"files that differ between the local executor and Ray: {different}"
    for f in DATED:
        assert without_date(local[f]) == without_date(ray[f]), f
    assert out_local == out_ray                  # the printed JSON (every figure) too
    assert json.loads(out_ray["validate"])["scenes"]["short"]["controllers"]["policy"]["runs"] == 3
    # timing lives beside the results, and differs
    assert (tmp_path / "ray" / "validate" / "policy" / "timing" / Path(runs[0]).name).is_file()
    assert (tmp_path / "ray" / "train" / "M1-R1" / "run00" / "timing.json").is_file()

    # a sweep interrupted on Ray (a run and a training run missing) resumes on the local executor
    (tmp_path / "ray" / runs[-1]).unlink()
    shutil.rmtree(tmp_path / "ray" / "train" / "M1-R1" / "run01")
    dribble(tmp_path / "ray", *VALIDATE, executor="local")
    dribble(tmp_path / "ray", *TRAIN, executor="local")
    again = result_files(tmp_path / "ray")
    assert [f for f in local if local[f] != again.get(f) and f not in DATED] == []


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _group(pgid: int) -> set[int]:
    out = set()
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if int(d.joinpath("stat").read_text().rsplit(")", 1)[1].split()[3]) == pgid:
                    out.add(int(d.name))
            except (OSError, IndexError, ValueError):
                continue
    return out


@pytest.mark.parametrize("executor", ["local", "ray"])
def test_ctrl_c_stops_a_validate_sweep_keeps_its_finished_runs_and_exits_130(tmp_path, executor):
    import signal
    import time
    (tmp_path / "scenes.yaml").write_text(SCENES_FILE.read_text().split("\nscenes:\n")[0] + "\n" + SHORT_SCENE)
    cmd = [sys.executable, "-m", "dribble.cli", "validate", "--scenes", "short", "--scenes-file", "scenes.yaml",
           "--runs", "12", "--pushing", "policy", "--out", "v", "--workers", "2", "--executor", executor]
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    try:
        deadline = time.time() + 300
        while time.time() < deadline and not list((tmp_path / "v" / "walk").glob("*.json")):
            assert proc.poll() is None, proc.stderr.read()[-3000:]
            time.sleep(0.2)
        assert list((tmp_path / "v" / "walk").glob("*.json")), "no run finished in time"
        members = _group(proc.pid)
        os.killpg(proc.pid, signal.SIGINT)               # a terminal's Ctrl-C: the whole foreground group
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err[-3000:]
    assert "dribble validate: interrupted; finished runs are kept in v (call again, with either executor, to " \
           "resume)" in err
    assert "Traceback" not in err
    kept = list((tmp_path / "v" / "walk").glob("*.json"))
    assert 1 <= len(kept) < 12 and not list((tmp_path / "v").rglob("*.partial"))
    for f in kept:
        json.loads(f.read_text())                        # every kept file is whole
    time.sleep(1.0)
    left = [p for p in members | _group(proc.pid) if _alive(p)]
    assert not left, f"processes left running after Ctrl-C: {left}"
