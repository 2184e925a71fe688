"""The simulated referee (dribble/offline/sim/referee.py): where a ball that left the field goes, and the referee
acting on the scripted game and on a pybullet world (kick-in placement, goal -> READY for the other kick-off)."""

from __future__ import annotations

import math

import pytest

from dribble.core.game_state import GameState, RefereeEventKind, SetPlay
from dribble.offline.fakes.fake_gamecontroller import GameModel, S, load_script
from dribble.offline.sim.match_settings import DEFAULT_MATCH_SCRIPT, load_match_setup
from dribble.offline.sim.referee import OURS, THEIRS, Referee, ball_out
from dribble.robot.configuration import load_settings


@pytest.fixture(scope="module")
def spl():
    return load_settings(location="spl_9x6").settings


@pytest.fixture(scope="module")
def setup():
    return load_match_setup()


R = 32.5    # the orange ball's radius
EDGE = 25.0 + R


@pytest.mark.parametrize("x, y, last, expected", [
    (0.0, 0.0, None, None),
    (1000.0, 3000.0 + EDGE - 1.0, OURS, None),                       # part of it still on the line: in play
    (1200.0, 3000.0 + EDGE + 1.0, OURS, ("kick_in", THEIRS, (1200.0, 3000.0))),
    (-800.0, -3100.0, THEIRS, ("kick_in", OURS, (-800.0, -3000.0))),
    (4700.0, -3300.0, OURS, ("goal_kick", THEIRS, (3900.0, -1100.0))),  # beyond both lines: the goal line's
    (4520.0, 3100.0, OURS, ("goal_kick", THEIRS, (3900.0, 1100.0))),    # ... whenever beyond the goal line
    (4600.0, 200.0, OURS, ("goal", OURS, None)),
    (4600.0, 1500.0, OURS, ("goal_kick", THEIRS, (3900.0, 1100.0))),
    (4600.0, 1500.0, None, ("goal_kick", THEIRS, (3900.0, 1100.0))),  # nobody since the placement: ours
    (4600.0, -1500.0, THEIRS, ("corner_kick", OURS, (4500.0, -3000.0))),
    (-4600.0, 1500.0, OURS, ("corner_kick", THEIRS, (-4500.0, 3000.0))),
    (-4600.0, -1500.0, THEIRS, ("goal_kick", OURS, (-3900.0, -1100.0))),
    (-4600.0, 0.0, OURS, ("own_goal", THEIRS, None)),
])
def test_ball_out_decisions(spl, setup, x, y, last, expected):
    out = ball_out(spl.field, setup.referee, R, x, y, last)
    assert (None if out is None else (out.kind, out.team, out.place)) == expected


def test_referee_places_the_ball_and_restarts_the_game_in_the_simulator(spl, setup):
    from dribble.offline.sim.session import simulation_settings
    from sim_backend.backend import PybulletBackend
    from sim_backend.placement import Scene

    settings = simulation_settings(spl)
    backend = PybulletBackend(settings)
    backend.open("lockstep")
    try:
        backend.reset(Scene(-1000.0, 0.0, 0.0, 0.0, 0.0), 0)
        model = GameModel(load_script(DEFAULT_MATCH_SCRIPT).game)
        ref = Referee(model, settings.field, setup, settings.match, R, 0, 2, backend.move_ball, backend.move_robot)
        model.set_state(GameState.READY)
        t = 0
        period = int(1e9 / 100)

        def frames(n, kick=None):
            nonlocal t
            for i in range(n):
                if kick is not None and i == 0:
                    backend.p.resetBaseVelocity(backend.world.ball, kick, (0, 0, 0), physicsClientId=backend.client)
                backend.read(0.1)
                ref.decide(t, backend.ground_truth())
                model.advance(period)
                t += period

        frames(int(8.5 * 100))                      # the robot stands: READY -> SET after 2 s, PLAYING 5 s later
        assert model.true.state is GameState.PLAYING and ref.in_play
        assert [e.kind for e in ref.log.events].count(RefereeEventKind.BALL_PLACED) == 1
        frames(500, kick=(0.0, 3.5, 0.0))           # rolls over the left touch line
        out = ref.log.ball_outs[-1][1]
        assert out.kind == "kick_in" and out.team == THEIRS
        assert model.true.set_play is SetPlay.KICK_IN and model.true.kicking == 70
        gt = backend.ground_truth()
        assert gt.ball_y == pytest.approx(3000.0, abs=5.0) and abs(gt.ball_x - out.place[0]) < 1.0
        model.advance(31 * S)                        # their kick-in is over
        backend.move_ball(0.0, 0.0)
        frames(900, kick=(4.5, 0.0, 0.0))           # 4.5 m to the goal line: rolls in
        assert ref.log.ball_outs[-1][1].kind == "goal" and model.true.teams[0].score == 1
        details = [e.detail for e in ref.log.events if e.kind is RefereeEventKind.STATE]
        assert "playing -> ready (kick-off team 70)" in details            # the other team's kick-off ...
        assert [e.kind for e in ref.log.events].count(RefereeEventKind.BALL_PLACED) == 2   # ... from the centre
        assert ref.log.kick_offs[-1].team == THEIRS and ref.log.kick_offs[0].goal_team == OURS
        gt = backend.ground_truth()
        assert math.hypot(gt.ball_x, gt.ball_y) < 1.0
    finally:
        backend.close()
