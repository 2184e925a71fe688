"""The dribbling behaviour's decisions: pushing-zone hysteresis, ball search, and the switch to the RL policy."""

import dataclasses
import math

import numpy as np
import pytest

from behaviour.dribbling_cognition import DribblingCognition
from behaviour.dribbling_settings import PushingZoneSettings
from behaviour.geometry import DribbleGeometry
from behaviour.push_control import PolicyPushController
from behaviour.pushing_zone import PushingZone
from behaviour.rl.models import DiscreteModel
from behaviour.rl.policy import InterpolatedPolicy
from dribble.core.errors import ConfigError
from dribble.core.representations import BallPercept, BehaviourMode, MotionMode, Odometry, RobotPose
from dribble.robot.configuration import load_settings
from dribble.robot.stack import build_cognition

GOAL = (3000.0, 0.0)  # the opponent goal centre of the default field


def geometry(phi_deg, gamma_deg, rho):
    return DribbleGeometry(rho=rho, gamma=math.radians(gamma_deg), phi=math.radians(phi_deg), alpha=0.0,
                           psi=1000.0, beta=0.0)


def test_pushing_zone_has_hysteresis():
    z = PushingZone(PushingZoneSettings(enter_phi_deg=15, enter_gamma_deg=15, enter_rho_mm=500, exit_phi_deg=30,
                                        exit_gamma_deg=30, exit_rho_mm=700))
    assert not z.update(geometry(20, 0, 300))      # outside the enter threshold
    assert z.update(geometry(10, 5, 300))          # enter
    assert z.update(geometry(25, 20, 650))         # between enter and exit: stays inside
    assert not z.update(geometry(31, 0, 300))      # beyond exit
    assert not z.update(geometry(20, 0, 300))      # needs the enter threshold again
    inverted = PushingZoneSettings(enter_phi_deg=15, enter_gamma_deg=15, enter_rho_mm=500, exit_phi_deg=10,
                                   exit_gamma_deg=30, exit_rho_mm=700)
    assert "hysteresis" in inverted.validate()


def policy_slow_near_fast_far():
    Q = np.zeros((11, 5))
    Q[:, 4] = 1.0
    Q[0:3, :] = 0.0
    Q[0:3, 1] = 1.0   # 40 mm/s up to rho = 100 mm
    return PolicyPushController(InterpolatedPolicy(DiscreteModel.named("M1"), Q))


@pytest.fixture
def settings():
    s = load_settings().settings
    return dataclasses.replace(s, behaviour=dataclasses.replace(s.behaviour, flc_parameters="none"))


def run(cog, t_s, ball_xy=None, pose=(-300.0, 0.0, 0.0)):
    t = int(t_s * 1e9)
    percepts = [RobotPose(t_ns=t, x=pose[0], y=pose[1], theta=pose[2], std_xy=10.0, std_theta=0.01)]
    if ball_xy is not None:
        percepts.append(BallPercept(t_ns=t, x=ball_xy[0], y=ball_xy[1], distance_std=10.0))
    return cog.update(t, None, Odometry(t_ns=t, x=0.0, y=0.0, theta=0.0), percepts)


def test_aligned_robot_pushes_with_the_policy(settings):
    cog = DribblingCognition(settings.behaviour, settings.dribbling, GOAL, settings.ball.selected,
                             push=policy_slow_near_fast_far())
    out = None
    for i in range(10):   # ball 300 mm ahead of the left foot, robot aligned with the target
        out = run(cog, i / 30, ball_xy=(300.0, 50.0))   # in front of the left (initial) foot
    assert out.behaviour_state.mode is BehaviourMode.PUSH
    assert out.behaviour_state.rl_state >= 0
    assert out.motion_request.vx == pytest.approx(100.0)   # the policy's speed at rho ~ 300 mm, not the FLC's


def test_far_ball_is_approached_with_the_flc(settings):
    cog = DribblingCognition(settings.behaviour, settings.dribbling, GOAL, settings.ball.selected,
                             push=policy_slow_near_fast_far())
    for i in range(10):   # ball 1.5 m away, 40 deg to the left: outside the pushing zone
        out = run(cog, i / 30, ball_xy=(1150.0, 960.0))
    assert out.behaviour_state.mode is BehaviourMode.ALIGN
    assert out.behaviour_state.rl_state == -1
    assert out.motion_request.vtheta > 0.0          # turns toward the ball


def test_lost_ball_stops_then_turns_toward_where_it_was(settings):
    cog = DribblingCognition(settings.behaviour, settings.dribbling, GOAL, settings.ball.selected,
                             push=policy_slow_near_fast_far())
    for i in range(5):
        run(cog, i / 30, ball_xy=(800.0, 400.0))    # last seen on the left
    lost_at = 5 / 30
    modes = []
    for i in range(5, 200):
        out = run(cog, i / 30)                      # no ball percepts any more
        modes.append((i / 30 - lost_at, out.behaviour_state.mode, out.motion_request))
    search = [(t, r) for t, m, r in modes if m is BehaviourMode.SEARCH]
    assert search, "never started searching"
    first_search_t = search[0][0]
    turn_after = settings.dribbling.search.turn_after_s
    standing = [r for t, r in search if t < first_search_t + turn_after - 0.1]
    turning = [r for t, r in search if t > first_search_t + turn_after + 0.1]
    assert standing and all(r.mode is MotionMode.STAND and r.vx == 0.0 for r in standing)
    assert turning and all(r.vtheta > 0.0 and r.vx == 0.0 for r in turning)
    out = run(cog, 200 / 30, ball_xy=(500.0, 0.0))   # found again: resumes
    assert out.behaviour_state.mode is not BehaviourMode.SEARCH


def test_missing_policy_file_is_a_clear_error(settings):
    bad = dataclasses.replace(settings, dribbling=dataclasses.replace(settings.dribbling, policy="nope.npz"))
    with pytest.raises(ConfigError, match="nope.npz: pushing policy not found"):
        build_cognition(bad, provider="dribbling")
