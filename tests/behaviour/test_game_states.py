"""The match behaviour (behaviour/game_states.py): what the robot does in each GameController state, decided from
the inputs of each cognition frame only."""

from __future__ import annotations

import dataclasses
import math

import pytest

from behaviour.game_states import MatchCognition, reentry_pose
from dribble.core.game_state import (
    CompetitionPhase,
    CompetitionType,
    GameControllerState,
    GamePhase,
    GameState,
    KickingTeam,
    MatchAction,
    Penalty,
    SetPlay,
)
from dribble.core.representations import BallPercept, MotionMode, Odometry, RobotPose, SensorFrame
from dribble.robot.configuration import load_settings
from dribble.robot.stack import build_cognition

FRAME_NS = 33_333_333


@pytest.fixture
def settings():
    return load_settings(location="spl_9x6").settings


def packet(t_ns: int, state: GameState, *, kicking: KickingTeam = KickingTeam.OURS, set_play: SetPlay = SetPlay.NONE,
           penalty: Penalty = Penalty.NONE, score=(0, 0), number: int = 0) -> GameControllerState:
    return GameControllerState(
        t_ns=t_ns, packet_number=number % 256, state=state, phase=GamePhase.NORMAL, set_play=set_play,
        kicking_team=kicking, first_half=True, half_remaining_s=600, secondary_time_s=0, penalty=penalty,
        penalty_remaining_s=45 if penalty is not Penalty.NONE else 0, our_team_number=0, their_team_number=70,
        our_score=score[0], their_score=score[1], our_goalkeeper=1, players_per_team=7,
        competition_phase=CompetitionPhase.ROUND_ROBIN, competition_type=CompetitionType.NORMAL,
        our_message_budget=1200)


class Driver:
    """Feeds a match cognition one cognition frame at a time (standing robot: constant odometry)."""

    def __init__(self, cog: MatchCognition, pose=(-300.0, 0.0, 0.0)):
        self.cog = cog
        self.t = 0
        self.pose = pose
        self.frames = 0

    def step(self, *, gc: GameControllerState | None = None, ball=(300.0, 0.0), pose=True, frame=None):
        t = self.t
        percepts: list = []
        if pose and self.pose is not None:
            x, y, th = self.pose
            percepts.append(RobotPose(t_ns=t, x=x, y=y, theta=th, std_xy=20.0, std_theta=0.02))
        if ball is not None:
            percepts.append(BallPercept(t_ns=t, x=ball[0], y=ball[1], distance_std=10.0))
        if gc is not None:
            percepts.append(dataclasses.replace(gc, t_ns=t))
        out = self.cog.update(t, frame, Odometry(t_ns=t, x=0.0, y=0.0, theta=0.0), percepts)
        self.t += FRAME_NS
        self.frames += 1
        return out

    def run(self, seconds: float, state: GameState, every: int = 15, **kw):
        """Frames for `seconds`, a packet of `state` every `every` frames (2 Hz), the first at once."""
        out = None
        for i in range(int(round(seconds * 30))):
            gc = packet(self.t, state, **{k: v for k, v in kw.items() if k in ("kicking", "set_play", "penalty",
                                                                                "score")}) if i % every == 0 else None
            out = self.step(gc=gc, **{k: v for k, v in kw.items() if k in ("ball", "pose", "frame")})
        return out


def still(out) -> bool:
    r = out.motion_request
    return r.mode is MotionMode.STAND and r.vx == r.vy == r.vtheta == 0.0


def test_initial_and_standby_stand_set_stands_and_tracks_the_ball(settings):
    d = Driver(build_cognition(settings, provider="match"))
    for state in (GameState.INITIAL, GameState.STANDBY):
        out = d.run(1.0, state)
        assert still(out) and out.match_state.action is MatchAction.STAND and out.match_state.state is state
    out = d.run(1.0, GameState.SET, ball=(800.0, 400.0))
    assert still(out) and out.match_state.action is MatchAction.STAND
    assert out.motion_request.head_yaw == pytest.approx(math.atan2(400.0, 800.0), abs=0.05)   # looks at the ball


def test_ready_walks_to_the_kick_off_position_of_the_kicking_side(settings):
    d = Driver(build_cognition(settings, provider="match"), pose=(-750.0, 3000.0, -0.5 * math.pi))
    out = d.run(1.0, GameState.READY, kicking=KickingTeam.OURS)
    assert out.match_state.action is MatchAction.WALK_TO_POSITION and out.motion_request.mode is MotionMode.WALK
    d2 = Driver(build_cognition(settings, provider="match"), pose=(-300.0, 0.0, 0.0))  # on our kick-off spot
    assert still(d2.run(1.0, GameState.READY, kicking=KickingTeam.OURS))
    out = d2.run(1.0, GameState.READY, kicking=KickingTeam.THEIRS)             # theirs: back to (-1000, 0)
    assert out.match_state.action is MatchAction.WALK_TO_POSITION
    d3 = Driver(build_cognition(settings, provider="match"), pose=None)                    # no pose estimate: localise
    out = d3.run(1.0, GameState.READY)
    assert still(out) and out.match_state.action is MatchAction.LOCALISE


def test_playing_our_kick_off_dribbles_at_once(settings):
    d = Driver(build_cognition(settings, provider="match"))
    out = d.run(1.0, GameState.PLAYING, kicking=KickingTeam.OURS)
    assert out.match_state.ball_free and out.match_state.action is MatchAction.DRIBBLE
    assert out.motion_request.mode is MotionMode.WALK and out.behaviour_state is not None


def test_their_kick_off_waits_until_the_ball_has_moved(settings):
    d = Driver(build_cognition(settings, provider="match"))
    out = d.run(2.0, GameState.PLAYING, kicking=KickingTeam.THEIRS, ball=(1000.0, 0.0))
    assert not out.match_state.ball_free and still(out) and out.match_state.action is MatchAction.WAIT
    out = d.run(1.0, GameState.PLAYING, kicking=KickingTeam.THEIRS, ball=(1100.0, 0.0))   # 100 mm: not enough
    assert not out.match_state.ball_free
    out = d.run(1.0, GameState.PLAYING, kicking=KickingTeam.THEIRS, ball=(1300.0, 0.0))   # 300 mm: kicked
    assert out.match_state.ball_free and out.match_state.action is MatchAction.DRIBBLE
    out = d.run(1.0, GameState.PLAYING, kicking=KickingTeam.NONE, ball=(1300.0, 0.0))     # the packet agrees
    assert out.match_state.ball_free


def test_their_set_play_too_close_to_the_ball_steps_away(settings):
    d = Driver(build_cognition(settings, provider="match"))
    out = d.run(1.0, GameState.PLAYING, kicking=KickingTeam.NONE, set_play=SetPlay.KICK_IN, ball=(300.0, 100.0))
    assert out.match_state.action is MatchAction.KEEP_AWAY and not out.match_state.ball_free
    r = out.motion_request
    assert r.mode is MotionMode.WALK and r.vx < 0.0 and r.vy < 0.0                   # away from the ball


def test_penalised_stops_in_the_frame_the_packet_arrives_and_relocalises_when_unpenalised(settings):
    cog = build_cognition(settings, provider="match")
    d = Driver(cog)
    out = d.run(2.0, GameState.PLAYING, ball=(600.0, 0.0))
    assert out.motion_request.mode is MotionMode.WALK and out.match_state.action is MatchAction.DRIBBLE
    out = d.step(gc=packet(d.t, GameState.PLAYING, penalty=Penalty.PLAYER_PUSHING), ball=(600.0, 0.0))
    assert still(out) and out.match_state.action is MatchAction.PENALISED        # this very frame
    out = d.run(3.0, GameState.PLAYING, penalty=Penalty.PLAYER_PUSHING, ball=(600.0, 0.0))
    assert still(out)
    cog.d.pose_filter.seed(Odometry(t_ns=d.t, x=0.0, y=0.0, theta=0.0),   # carried to the left touch line
                           RobotPose(t_ns=d.t, x=-3000.0, y=3300.0, theta=-1.5, std_xy=50.0, std_theta=0.1))
    out = d.step(gc=packet(d.t, GameState.PLAYING), ball=None, pose=False)       # unpenalised, nothing seen yet
    expected = reentry_pose(settings.field, settings.match, left=True)
    assert (expected.x, expected.y) == (-4500.0 + 1300.0, 3000.0 + 500.0)
    assert cog.d.pose_filter.pose == pytest.approx((expected.x, expected.y, expected.theta))
    assert not out.ball_model.valid                                              # the ball model was cleared
    assert cog.relocalised_at == [d.t - FRAME_NS]


def test_finished_sits_down(settings):
    d = Driver(build_cognition(settings, provider="match"))
    out = d.run(1.0, GameState.FINISHED)
    assert out.motion_request.mode is MotionMode.SIT and out.match_state.action is MatchAction.SIT


def test_without_a_gamecontroller_stand_or_play_as_configured(settings):
    d = Driver(build_cognition(settings, provider="match"))
    out = d.step(ball=(600.0, 0.0))
    assert still(out) and not out.match_state.connected and out.match_state.state is GameState.INITIAL
    d.run(1.0, GameState.PLAYING, ball=(600.0, 0.0))
    timeout_frames = int(settings.gamecontroller.timeout_ms / 1000 * 30) + 2
    for _ in range(timeout_frames):                                              # packets stop: lost
        out = d.step(ball=(600.0, 0.0))
    assert not out.match_state.connected and still(out) and out.status_report is None
    play = dataclasses.replace(settings, match=dataclasses.replace(settings.match, without_gamecontroller="play"))
    d2 = Driver(build_cognition(play, provider="match"))
    for _ in range(30):
        out = d2.step(ball=(600.0, 0.0))
    assert out.match_state.action is MatchAction.DRIBBLE and out.motion_request.mode is MotionMode.WALK


def test_fallen_robot_requests_no_walk_and_reports_fallen(settings):
    d = Driver(build_cognition(settings, provider="match"))
    z = (0.0,) * 25
    lying = SensorFrame(t_ns=0, frame=0, joint_angles=z, joint_currents=z, joint_temperatures=z,
                        gyroscope=(0.0, 0.0, 0.0), accelerometer=(0.0, 0.0, 9806.65), torso_angles=(0.0, 1.4),
                        fsr=(0.0,) * 8, battery_charge=1.0)
    reports = []
    for i in range(60):
        out = d.step(gc=packet(d.t, GameState.PLAYING) if i % 15 == 0 else None, frame=lying)
        if out.status_report is not None:
            reports.append(out.status_report)
    assert still(out) and out.match_state.action is MatchAction.FALLEN
    assert len(reports) == 2 and all(r.fallen for r in reports)                  # 1 Hz over 2 s
    assert reports[0].ball_age_s == pytest.approx(0.0, abs=0.05) and reports[0].x == pytest.approx(-300.0, abs=30)
