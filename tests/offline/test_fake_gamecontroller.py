"""The scripted fake GameController: the game rules it plays, script checks, and a match over loopback."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from dribble.cli import main
from dribble.core.errors import ConfigError
from dribble.core.game_state import GameState, KickingTeam, Penalty, RobotStatusReport, SetPlay
from dribble.offline.fakes.fake_gamecontroller import (
    FakeGameController,
    GameModel,
    IllegalAction,
    ScriptRunner,
    load_script,
)
from dribble.offline.fakes.gamecontroller_script import DEFAULT_SCRIPT
from hal.gamecontroller import GameControllerClient
from tests.support.gamecontroller import OUR_TEAM, PLAYER, THEIR_TEAM, loopback_settings

S = 1_000_000_000
MS = 1_000_000
REPO = Path(__file__).resolve().parents[2]

GAME = {
    "teams": [{"number": OUR_TEAM, "field_player_colour": "blue", "goalkeeper_colour": "yellow", "goalkeeper": 1},
              {"number": THEIR_TEAM, "field_player_colour": "red", "goalkeeper_colour": "black", "goalkeeper": 1}],
    "first_kick_off_team": OUR_TEAM, "players_per_team": 7, "long_game": False, "half_duration_s": 600.0,
    "ready_duration_s": 45.0, "kick_off_duration_s": 10.0, "set_play_duration_s": 30.0, "goal_delay_s": 0.0,
    "playing_delay_s": 0.0, "hide_kicking_side": True, "message_budget": 1200,
}


def _script(tmp_path: Path, **parts) -> Path:
    doc = {"end_s": 30.0, "game": dict(GAME), "states": [], "kick_offs": [], "goals": [], "set_plays": [],
           "penalties": []}
    game = parts.pop("game", {})
    doc["game"].update(game)
    doc.update(parts)
    p = tmp_path / "script.yaml"
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


def _model(tmp_path: Path, **game) -> GameModel:
    return GameModel(load_script(_script(tmp_path, game=game)).game)


def _packet(m: GameModel, team: int = OUR_TEAM, player: int = PLAYER):
    from hal.gamecontroller_protocol import game_state_for
    return game_state_for(m.control_data(0), team, player, m.t_ns)


# -- the rules -------------------------------------------------------------------------------------------------


def test_ready_times_out_into_set_and_the_clock_waits_for_the_first_kick_off(tmp_path):
    m = _model(tmp_path)
    m.set_state(GameState.STANDBY)
    m.set_state(GameState.READY)
    m.advance(44 * S + 1)
    p = _packet(m)
    assert p.state is GameState.READY and p.secondary_time_s == 1 and p.half_remaining_s == 600
    assert p.our_kick_off and p.kicking_team is KickingTeam.OURS
    m.advance(S)
    assert _packet(m).state is GameState.SET and _packet(m).secondary_time_s == 0
    m.set_state(GameState.PLAYING)
    m.advance(2500 * MS)
    p = _packet(m)
    assert p.half_remaining_s == 598 and p.secondary_time_s == 8 and p.ball_free    # rounded up, as the GC does
    m.advance(7500 * MS)
    p = _packet(m)
    assert p.kicking_team is KickingTeam.NONE and p.secondary_time_s == 0 and p.ball_free


def test_their_kick_off_and_hidden_set_plays(tmp_path):
    m = _model(tmp_path, first_kick_off_team=THEIR_TEAM)
    for s in (GameState.READY, GameState.SET, GameState.PLAYING):
        m.set_state(s)
    p = _packet(m)
    assert p.kicking_team is KickingTeam.THEIRS and not p.ball_free
    with pytest.raises(IllegalAction, match="for the same team"):
        m.start_set_play(SetPlay.KICK_IN, THEIR_TEAM)      # GC3: not during their own kick-off ...
    m3 = _model(tmp_path, first_kick_off_team=THEIR_TEAM)
    for s in (GameState.READY, GameState.SET, GameState.PLAYING):
        m3.set_state(s)
    m3.start_set_play(SetPlay.KICK_IN, OUR_TEAM)             # ... but one for the other team replaces it
    assert _packet(m3).set_play is SetPlay.KICK_IN and _packet(m3).secondary_time_s == 30
    m.advance(10 * S)
    m.start_set_play(SetPlay.CORNER_KICK, OUR_TEAM)
    p = _packet(m)
    assert p.set_play is SetPlay.CORNER_KICK and p.kicking_team is KickingTeam.NONE and not p.ball_free
    m2 = _model(tmp_path, hide_kicking_side=False)
    for s in (GameState.READY, GameState.SET, GameState.PLAYING):
        m2.set_state(s)
    m2.advance(10 * S)
    m2.start_set_play(SetPlay.GOAL_KICK, OUR_TEAM)
    assert _packet(m2).kicking_team is KickingTeam.OURS and _packet(m2).ball_free
    m2.advance(30 * S)
    assert _packet(m2).set_play is SetPlay.NONE and _packet(m2).kicking_team is KickingTeam.NONE


def test_goal_is_shown_after_the_delay_or_at_the_next_event(tmp_path):
    m = _model(tmp_path, goal_delay_s=15.0, playing_delay_s=15.0)
    for s in (GameState.READY, GameState.SET, GameState.PLAYING):
        m.set_state(s)
    assert _packet(m).state is GameState.SET                        # the whistle is not in the packet yet
    m.advance(15 * S)
    assert _packet(m).state is GameState.PLAYING
    m.goal(OUR_TEAM)
    m.advance(14 * S)
    p = _packet(m)
    assert (p.state, p.our_score) == (GameState.PLAYING, 0)
    m.advance(S)
    p = _packet(m)
    assert (p.state, p.our_score, p.kicking_team) == (GameState.READY, 1, KickingTeam.THEIRS)
    assert p.secondary_time_s == 30                                 # the ready timer started with the goal
    m.set_state(GameState.SET)
    m.set_state(GameState.PLAYING)
    m.advance(S)
    m.goal(THEIR_TEAM)
    m.penalise(OUR_TEAM, 2, Penalty.PLAYER_PUSHING, 45.0)           # another event: the goal shows at once
    assert _packet(m).their_score == 1 and _packet(m).state is GameState.READY


def test_penalty_time_runs_in_ready_and_playing_then_the_robot_returns(tmp_path):
    m = _model(tmp_path)
    m.penalise(OUR_TEAM, PLAYER, Penalty.ILLEGAL_POSITION, 20.0)
    m.advance(5 * S)                                                # INITIAL: the timer stands
    assert _packet(m).penalty_remaining_s == 20 and _packet(m).penalised
    m.set_state(GameState.READY)
    m.advance(5 * S)
    m.set_state(GameState.SET)
    m.advance(30 * S)                                               # SET: stands again
    assert _packet(m).penalty_remaining_s == 15
    m.set_state(GameState.PLAYING)
    m.advance(14 * S + 500 * MS)
    assert _packet(m).penalty_remaining_s == 1 and not _packet(m).ball_free
    m.advance(500 * MS)
    p = _packet(m)
    assert p.penalty is Penalty.NONE and p.penalty_remaining_s == 0 and p.ball_free
    with pytest.raises(IllegalAction, match="is not penalised"):
        m.unpenalise(OUR_TEAM, PLAYER)
    m.penalise(OUR_TEAM, PLAYER, Penalty.REQUEST_FOR_PICKUP, 45.0)
    with pytest.raises(IllegalAction, match="already penalised"):
        m.penalise(OUR_TEAM, PLAYER, Penalty.PLAYER_PUSHING, 45.0)
    m.unpenalise(OUR_TEAM, PLAYER)
    assert not _packet(m).penalised


def test_second_half_and_illegal_transitions(tmp_path):
    m = _model(tmp_path)
    with pytest.raises(IllegalAction, match="from initial to set"):
        m.set_state(GameState.SET)
    with pytest.raises(IllegalAction, match="goal needs state playing"):
        m.goal(OUR_TEAM)
    for s in (GameState.READY, GameState.SET, GameState.PLAYING, GameState.FINISHED, GameState.INITIAL):
        m.set_state(s)
    p = _packet(m)
    assert not p.first_half and p.half_remaining_s == 600 and p.kicking_team is KickingTeam.THEIRS
    for s in (GameState.READY, GameState.SET, GameState.PLAYING, GameState.FINISHED):
        m.set_state(s)
    with pytest.raises(IllegalAction, match="game is over"):
        m.set_state(GameState.INITIAL)


# -- script checks ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("parts, words", [
    ({"states": [{"at_s": 1.0, "state": "set"}]}, "states[0]: at 1 s: the GameController does not go from "
                                                  "initial to set"),
    ({"goals": [{"at_s": 1.0, "team": OUR_TEAM}]}, "goals[0]: at 1 s: a goal needs state playing"),
    ({"goals": [{"at_s": 1.0, "team": 9}]}, "goals[0]: at 1 s: team 9 is not playing"),
    ({"penalties": [{"at_s": 1.0, "team": OUR_TEAM, "player": 2, "penalty": "pushing", "duration_s": 5.0}]},
     "penalties.[0].penalty: expected one of"),
    ({"penalties": [{"at_s": 1.0, "team": OUR_TEAM, "player": 2, "penalty": "player_pushing"}]},
     "penalties.[0].duration_s: missing key"),
    ({"states": [{"at_s": 40.0, "state": "standby"}]}, "states[0].at_s: 40 s is after end_s (30 s)"),
    ({"game": {"first_kick_off_team": 3}}, "game.first_kick_off_team: team 3 is not playing"),
    ({"states": [{"at_s": 1.0, "state": "ready"}, {"at_s": 50.0, "state": "set"}], "end_s": 60.0},
     "states[1]: at 50 s: the GameController does not go from set to set"),   # READY ended by itself at 46 s
    ({"set_plays": [{"at_s": 1.0, "set_play": "penalty_kick", "team": OUR_TEAM}]}, "set_plays.[0].set_play"),
    ({"end_s": 0.0}, "end_s: value 0.0 out of range"),
    ({"halftime": 3}, "halftime: unknown key"),
])
def test_script_errors_name_file_and_event(tmp_path, parts, words):
    p = _script(tmp_path, **parts)
    with pytest.raises(ConfigError) as e:
        load_script(p)
    assert str(p) in str(e.value) and words in str(e.value), str(e.value)


def test_same_team_twice_is_refused(tmp_path):
    teams = [dict(GAME["teams"][0]), dict(GAME["teams"][0])]
    with pytest.raises(ConfigError, match="game.teams: both teams have number 5"):
        load_script(_script(tmp_path, game={"teams": teams}))


def test_shipped_demo_script_loads_and_plays_to_the_end():
    r = ScriptRunner(load_script(DEFAULT_SCRIPT))
    r.advance_to(int(r.script.end_s * S))
    assert r.done and r.model.true.state is GameState.FINISHED and r.model.true.teams[0].score == 1


# -- over loopback ---------------------------------------------------------------------------------------------

MATCH = dict(
    end_s=40.0,
    states=[{"at_s": 1.0, "state": "standby"}, {"at_s": 2.0, "state": "ready"}, {"at_s": 5.0, "state": "set"},
            {"at_s": 6.0, "state": "playing"}, {"at_s": 25.0, "state": "set"}, {"at_s": 27.0, "state": "playing"},
            {"at_s": 38.0, "state": "finished"}],
    goals=[{"at_s": 20.0, "team": OUR_TEAM}],
    penalties=[{"at_s": 10.0, "team": OUR_TEAM, "player": PLAYER, "penalty": "illegal_ball_contact",
                "duration_s": 6.0}])


def test_fake_gamecontroller_and_client_play_a_short_match_over_loopback(tmp_path):
    """Lockstep in one process: the fake GC and the client step the same virtual clock (10 ms ticks)."""
    script = load_script(_script(tmp_path, **MATCH))
    seen = []
    with FakeGameController(script, loopback_settings(), data_port=0, return_port=0) as gc:
        with GameControllerClient(loopback_settings(return_port=gc.return_port)) as client:
            gc.data_port = client.port                          # both on free ports: tell the fake where to send
            t0 = 10 * S
            for tick in range(0, 4000):                        # 40 s of game in 10 ms steps
                now = t0 + tick * 10 * MS
                gc.step(now)
                s = client.poll(now)
                if s is not None:
                    seen.append(s)
                client.report(now, RobotStatusReport(t_ns=now, fallen=False, x=-1000.0, y=0.0, theta=0.0,
                                                     ball_age_s=None, ball_x=0.0, ball_y=0.0))
            gc.step(now + 10 * MS)                              # 40.0 s: the last packet, the last returns read
            seen.append(client.poll(now + 10 * MS))
            stats = gc.stats
    assert len(seen) == stats.packets_sent == 81                # 2 Hz from 0 to 40 s, none lost or refused
    assert client.stats().get("sequence_gaps", 0) == 0 and "value" not in client.stats()
    states = []
    for s in seen:
        if not states or states[-1] != s.state:
            states.append(s.state)
    assert states == [GameState.INITIAL, GameState.STANDBY, GameState.READY, GameState.SET, GameState.PLAYING,
                      GameState.READY, GameState.SET, GameState.PLAYING, GameState.FINISHED]

    def at(t_s: float):
        return next(s for s in seen if s.t_ns >= t0 + int(t_s * S))

    assert at(10.0).penalty is Penalty.ILLEGAL_BALL_CONTACT and at(10.0).t_ns - t0 < 10 * S + 500 * MS
    assert at(10.0).penalty_remaining_s == 6 and not at(10.0).ball_free
    assert at(16.0).penalty is Penalty.NONE and at(16.0).ball_free   # 6 s of PLAYING, then back
    assert at(20.0).our_score == 1 and at(20.0).kicking_team is KickingTeam.THEIRS
    assert at(27.0).state is GameState.PLAYING and not at(27.0).ball_free   # their kick-off
    assert at(37.5).ball_free                                          # kick-off time over
    # return packets: 1 Hz from the first packet on, all counted by the fake GameController
    assert stats.returns == client.counts["reports_sent"] and 39 <= stats.returns <= 41
    assert stats.returns_by_player == {f"{OUR_TEAM}/{PLAYER}": stats.returns} and not stats.bad_returns
    assert stats.last_return.pose == (-1000.0, 0.0, 0.0) and stats.last_return.ball_age == -1.0


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_cli_fake_gamecontroller_in_another_process(tmp_path):
    script = _script(tmp_path, end_s=2.6, states=[{"at_s": 0.5, "state": "standby"},
                                                  {"at_s": 1.0, "state": "ready"}])
    return_port = _free_udp_port()
    with GameControllerClient(loopback_settings(return_port=return_port)) as client:
        proc = subprocess.Popen([sys.executable, "-m", "dribble.cli", "fake-gamecontroller", "--script", str(script),
                                 "--port", str(client.port), "--return-port", str(return_port), "--json"],
                                cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        states = []
        deadline = time.monotonic() + 20.0
        while proc.poll() is None and time.monotonic() < deadline:
            now = time.monotonic_ns()
            s = client.poll(now)
            if s is not None:
                states.append(s.state)
            client.report(now, RobotStatusReport(t_ns=now, fallen=False, x=0.0, y=0.0, theta=0.0, ball_age_s=1.0,
                                                 ball_x=100.0, ball_y=0.0))
            time.sleep(0.01)
        out, err = proc.communicate(timeout=20)
    assert proc.returncode == 0, err.decode()
    stats = json.loads(out.decode())
    assert 5 <= stats["packets_sent"] <= 6 and stats["stopped_by"] == "end"
    assert stats["returns"] >= 2 and stats["returns_by_player"] == {f"{OUR_TEAM}/{PLAYER}": stats["returns"]}
    assert states[0] is GameState.INITIAL and GameState.STANDBY in states and states[-1] is GameState.READY
    assert "1.0 s: ready (kick-off team 5)" in err.decode()


def test_cli_bad_script_is_one_error_line(tmp_path, capsys):
    p = _script(tmp_path, goals=[{"at_s": 1.0, "team": OUR_TEAM}])
    assert main(["fake-gamecontroller", "--script", str(p), "--port", "40000"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("dribble: error: ") and "goals[0]" in err and "Traceback" not in err
    assert main(["fake-gamecontroller", "--script", str(tmp_path / "none.yaml")]) == 2
    assert "none.yaml: file not found" in capsys.readouterr().err
