"""`dribble run --backend lola --cognition match` against `dribble fake-lola` follows `dribble fake-gamecontroller`
over loopback: stands in INITIAL, walks in PLAYING, stops when penalised, sits in FINISHED (read from its log)."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time

import yaml

from dribble.core import topics
from dribble.core.game_state import GameState, MatchAction
from dribble.core.representations import MotionMode
from dribble.offline.logs.reader import LogScanner
from tests.support.lola import FakeLolaProcess

SCRIPT = {
    "end_s": 40.0,
    "game": {"teams": [{"number": 0, "field_player_colour": "blue", "goalkeeper_colour": "yellow", "goalkeeper": 1},
                       {"number": 70, "field_player_colour": "red", "goalkeeper_colour": "black", "goalkeeper": 1}],
             "first_kick_off_team": 0, "players_per_team": 7, "long_game": False, "half_duration_s": 600.0,
             "ready_duration_s": 45.0, "kick_off_duration_s": 10.0, "set_play_duration_s": 30.0,
             "goal_delay_s": 0.0, "playing_delay_s": 0.0, "hide_kicking_side": True, "message_budget": 1200},
    "states": [{"at_s": 4.0, "state": "ready"}, {"at_s": 6.0, "state": "set"}, {"at_s": 8.0, "state": "playing"},
               {"at_s": 22.0, "state": "finished"}],
    "kick_offs": [], "goals": [], "set_plays": [],
    "penalties": [{"at_s": 14.0, "team": 0, "player": 2, "penalty": "illegal_ball_contact", "duration_s": 4.0}],
}


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_run_lola_follows_the_fake_gamecontroller(tmp_path):
    data_port, return_port = _free_udp_port(), _free_udp_port()
    script = tmp_path / "script.yaml"
    script.write_text(yaml.safe_dump(SCRIPT, sort_keys=False))
    cfg = tmp_path / "gc.yaml"
    cfg.write_text(f"gamecontroller:\n  bind_address: 127.0.0.1\n  data_port: {data_port}\n"
                   f"  return_port: {return_port}\n")
    sock = tmp_path / "robocup"
    lola = FakeLolaProcess(sock, frames=6000)
    log = tmp_path / "match.mcap"
    robot = subprocess.Popen([sys.executable, "-m", "dribble.cli", "run", "--backend", "lola", "--lola-socket",
                              str(sock), "--cognition", "match", "--config", str(cfg), "--duration", "28",
                              "--record", str(log), "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    time.sleep(2.0)                  # the robot process is up (imports, LoLA connected) before the game starts
    gc = subprocess.run([sys.executable, "-m", "dribble.cli", "fake-gamecontroller", "--script", str(script),
                         "--port", str(data_port), "--return-port", str(return_port), "--duration", "24", "--quiet",
                         "--json"], capture_output=True, timeout=60)
    out, err = robot.communicate(timeout=60)
    lola.stop()
    assert gc.returncode == 0, gc.stderr.decode()
    assert robot.returncode == 0, err.decode()
    run = json.loads(out.decode())
    gc_stats = json.loads(gc.stdout.decode())
    assert run["clock"] == "realtime" and run["final_safe"] is True
    assert run["gamecontroller_stats"]["packets"] >= 40 and gc_stats["returns"] >= 15   # 2 Hz in, 1 Hz back

    frames = []                      # (MatchState, MotionRequest) of each cognition frame
    request = None
    for m in LogScanner(log, topics=(topics.MOTION_REQUEST, topics.MATCH_STATE)):
        r = m.decode()
        if m.topic == topics.MOTION_REQUEST:
            request = r
        else:
            frames.append((r, request))
    by_state: dict = {}
    for ms, req in frames:
        by_state.setdefault((ms.state, ms.penalty.value != "none"), []).append((ms, req))
    initial = by_state[(GameState.INITIAL, False)]
    assert initial and all(req.mode is MotionMode.STAND and req.vx == 0.0 for _, req in initial)
    playing = by_state[(GameState.PLAYING, False)]
    assert any(req.mode is MotionMode.WALK and req.vtheta != 0.0 for _, req in playing)   # searching, turning
    penalised = by_state[(GameState.PLAYING, True)]
    assert penalised[0][0].action is MatchAction.PENALISED
    assert all(req.mode is MotionMode.STAND and req.vx == req.vy == req.vtheta == 0.0 for _, req in penalised)
    finished = by_state[(GameState.FINISHED, False)]
    assert finished and all(req.mode is MotionMode.SIT for _, req in finished)
    assert run["final_posture"] == "rest (stiffness released)"
