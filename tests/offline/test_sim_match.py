"""Acceptance of `dribble sim match` (issue 18), shortened for the suite: a 2.5-minute match under the scripted
GameController with one scripted penalty while the robot dribbles. The robot scores from its kick-off; the
referee's kick-off ball placement is honoured; the penalty packet makes the robot stop in the very cognition frame
it arrives in (within one cognition frame of the GameController sending it) and it walks again when unpenalised;
the one MCAP log replays bit-exactly and `dribble log info` / `plot` read it per game state. The 5-minute run of
the issue is `dribble sim match --minutes 5` (README "Playing in a real game")."""

from __future__ import annotations

import json
import subprocess
import sys

import yaml

from dribble.offline.sim.match_settings import DEFAULT_MATCH_SCRIPT, DEFAULT_MATCH_SETUP


def _dribble(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "dribble.cli", *args], capture_output=True, timeout=timeout)


def test_short_match_goal_penalty_and_replay(tmp_path):
    script = yaml.safe_load(DEFAULT_MATCH_SCRIPT.read_text())
    script["penalties"] = [{"at_s": 40.0, "team": 0, "player": 2, "penalty": "player_pushing", "duration_s": 8.0}]
    (tmp_path / "script.yaml").write_text(yaml.safe_dump(script, sort_keys=False))
    setup = yaml.safe_load(DEFAULT_MATCH_SETUP.read_text())
    setup["referee"]["pickup_delay_s"] = 30.0        # an 8 s penalty: the robot is not carried away
    (tmp_path / "setup.yaml").write_text(yaml.safe_dump(setup, sort_keys=False))
    out = tmp_path / "run"
    r = _dribble("sim", "match", "--minutes", "2.5", "--script", str(tmp_path / "script.yaml"), "--setup",
                 str(tmp_path / "setup.yaml"), "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr.decode()[-3000:]
    s = json.loads(r.stdout.decode())
    assert b"RTF" in r.stderr                                       # the progress bar
    assert s["field"] == "spl_9x6" and s["final_posture"] == "rest (stiffness released)"
    ours = s["kick_offs"][0]
    assert ours["team"] == "ours" and ours["goal_team"] == "ours" and ours["to_goal_s"] > 0
    goals = s["score"]["ours"]
    assert goals >= 1 and s["score"]["theirs"] == 0 and s["goals"][0]["kick_off_team"] == "ours"
    assert [p["detail"] for p in s["ball_placements"]][:1] == ["kick-off: ball on the centre mark"]
    (p,) = s["penalties"]
    assert p["source"] == "script" and p["was_walking"]
    assert p["stop_request_frames_after_packet"] == 0               # the frame the packet arrives in
    assert p["read_by_the_next_cognition_frame"] and 0.0 <= p["packet_to_frame_ms"] <= 1000.0 / 30.0 + 10.0
    assert p["robot_stood_after_s"] is not None and p["robot_stood_after_s"] < 2.0
    assert p["unpenalised_packet_t_s"] is not None and p["walking_again_after_s"] < 1.0
    assert s["gamecontroller"]["status_reports_received"] >= 140    # 1 Hz for 150 s
    assert len(s["ball_placements"]) >= len(s["kick_offs"])         # the ball on the centre mark for each kick-off
    log = out / "match.mcap"
    assert (out / "match.md").read_text().startswith(f"# Simulated match: {goals}:0")
    r = _dribble("replay", "--check", str(log), "--json")
    assert r.returncode == 0, r.stderr.decode()
    rep = json.loads(r.stdout.decode())
    assert rep["identical"] and rep["frames"] == s["cognition_frames"]
    r = _dribble("log", "info", str(log), "--json")
    g = json.loads(r.stdout.decode())["game"]
    assert g["final_score"] == f"{goals}:0" and g["goals"][0]["team"] == "ours"
    assert g["penalties"][0]["penalty"] == "player_pushing" and g["state_s"]["playing"] > 40.0
    assert g["referee"]["goal"] == goals
    assert (out / "match.png").stat().st_size > 10_000
    from dribble.offline.logs.reader import LogScanner
    boards = set()
    for m in LogScanner(log, topics=("/scene",)):
        for e in json.loads(m.data)["entities"]:
            if e["id"] == "scoreboard":
                boards.add(e["texts"][0]["text"].split("  ")[0])
    assert {"0:0", "1:0"} <= boards                                  # Foxglove shows the score and the state
