"""The fair t_walk: the same behaviour (composition root, FLC, omnidirectional walk) walks the scene behind an
ideally pushed ghost ball at the maximum speed; both endpoints (robot crosses the line / robot as deep as the
dribbling robot at t_f)."""

import dataclasses
import math

import pytest

from behaviour.push_control import ConstantPushController
from dribble.core.topics import MOTION_REQUEST
from dribble.offline.scenes.definitions import load_scenes
from dribble.offline.scenes.reference_walk import GhostBall, ReferenceWalker, reference_settings, time_to_x
from dribble.robot.configuration import load_settings

_S = load_settings().settings
SETTINGS = dataclasses.replace(_S, behaviour=dataclasses.replace(_S.behaviour, flc_parameters="none"))


def test_ghost_is_pushed_along_its_line_at_the_lead_distance():
    g = GhostBall((0.0, 0.0), (3000.0, 0.0), lead_mm=142.0)
    assert g.update(-300.0, 0.0) == (0.0, 0.0)                 # robot too far: the ghost stays
    x, y = g.update(-100.0, 50.0)                              # closer than the lead, 50 mm to the side
    assert y == 0.0 and math.hypot(x + 100.0, 50.0) == pytest.approx(142.0)
    assert g.update(-500.0, 0.0) == (x, 0.0)                   # never pulled back
    g2 = GhostBall((0.0, 0.0), (0.0, 1000.0), lead_mm=100.0)    # any direction
    assert g2.update(0.0, 50.0) == pytest.approx((0.0, 150.0))


def test_time_to_x_interpolates_the_trace():
    trace = [(0.0, -300.0, 0.0), (1.0, -200.0, 0.0), (2.0, 0.0, 0.0)]
    assert time_to_x(trace, -250.0) == pytest.approx(0.5)
    assert time_to_x(trace, -100.0) == pytest.approx(1.5)
    assert time_to_x(trace, -400.0) == 0.0
    assert time_to_x(trace, 10.0) is None


def test_reference_settings_push_at_the_maximum_speed():
    s = reference_settings(SETTINGS)
    assert s.dribbling.pushing == "constant" and s.dribbling.constant_vx_mm_s == s.behaviour.limits.vx_max_mm_s
    assert s.behaviour == SETTINGS.behaviour and s.dribbling.zone == SETTINGS.dribbling.zone


def test_reference_walk_is_the_behaviour_walking_omnidirectionally():
    scenes = load_scenes()
    spec = scenes.scene("scene2")
    walker = ReferenceWalker(SETTINGS, scenes.reference_walk.lead_mm)
    requests = []
    try:
        walker._open()
        assert isinstance(walker.session.cognition.push, ConstantPushController)
        walker.session.loop.observers = (lambda topic, rep: requests.append(rep) if topic == MOTION_REQUEST
                                         else None,)
        walk = walker.walk(spec, seed=5)
        ghost_x = walker.ghost.position[0]
    finally:
        walker.close()
    assert walk.reason == "reached"
    vmax = SETTINGS.behaviour.limits.vx_max_mm_s
    path = math.hypot(spec.ball_x_mm - spec.robot_x_mm, spec.ball_y_mm - spec.robot_y_mm) + (3000.0 - spec.ball_x_mm)
    assert path / vmax * 0.95 < walk.t_walk_s < 1.5 * path / vmax
    assert max(abs(r.vy) for r in requests) > 10.0             # it steps sideways (the old walker had vy = 0)
    assert max(r.vx for r in requests) <= vmax + 1e-9
    assert ghost_x > 2800.0                                    # the ghost was pushed all the way
    assert walk.trace[-1][1] >= 3000.0 and walk.trace[0][0] == 0.0
