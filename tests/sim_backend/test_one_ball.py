"""Issue 15: one ball everywhere. The configured ball profile (section `ball`) is the ball of the simulator's
physics, of the simulated camera, of the world model (ball filter, latency look-ahead) and of head control, and no
other ball definition is left in the configuration."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from dribble.core.configloader import flatten
from dribble.robot.configuration import load_settings
from dribble.robot.stack import build_cognition
from sim_backend.backend import PybulletBackend
from sim_backend.placement import Scene

BALL_WORDS = ("ball_radius", "ball_diameter", "diameter_mm", "radius_mm", "rolling_friction", "deceleration",
              "mass_g", "restitution")


def _with_ball(settings, name: str):
    return dataclasses.replace(settings, ball=dataclasses.replace(settings.ball, profile=name))


def test_no_other_ball_definition_in_the_configuration():
    loaded = load_settings()
    # field.* sizes are the field's (centre circle, goal posts); calibration.ball is what a robot calibration
    # measured of its venue's ball (it replaces the profile's deceleration when compensated): the nominal robot's
    # is null (the profile's), not a second ball
    stray = [".".join(path) for path, value in flatten(loaded.merged.data)
             if path[0] not in ("ball", "field") and not (path[:2] == ("calibration", "ball") and value is None)
             and any(w in path[-1] for w in BALL_WORDS)]
    assert not stray, f"ball properties outside the `ball` section: {stray}"


@pytest.mark.parametrize("name", ["orange_65mm", "spl_100mm"])
def test_simulator_camera_world_model_and_head_control_use_the_same_ball(name):
    settings = _with_ball(load_settings().settings, name)
    profile = settings.ball.selected
    r_mm = profile.radius_mm
    # world model and head control
    cog = build_cognition(settings, provider="dribbling")
    assert cog.head.ball_radius_mm == r_mm
    assert cog.ball_filter.deceleration == pytest.approx(profile.rolling_deceleration_mm_s2)
    assert cog.lookahead.friction == pytest.approx(profile.rolling_deceleration_mm_s2)
    # simulator physics and simulated camera
    backend = PybulletBackend(settings)
    backend.open("lockstep")
    try:
        p, c, ball = backend.p, backend.client, backend.world.ball
        assert p.getCollisionShapeData(ball, -1, physicsClientId=c)[0][3][0] == pytest.approx(r_mm / 1000.0)
        assert p.getDynamicsInfo(ball, -1, physicsClientId=c)[0] == pytest.approx(profile.mass_g / 1000.0)
        backend.reset(Scene(-2000.0, 0.0, 0.0, -1000.0, 0.0), seed=0)
        for _ in range(30):
            backend.read(0.1)
        z_mm = p.getBasePositionAndOrientation(ball, physicsClientId=c)[0][2] * 1000.0
        assert z_mm == pytest.approx(r_mm, abs=1.0)  # the camera looks at this centre (perception uses it)
        percepts = backend.percept_source().poll(backend._t_ns + 10**9)
        balls = [q for q in percepts if hasattr(q, "distance_std")]
        assert balls and np.hypot(balls[-1].x, balls[-1].y) == pytest.approx(1000.0, abs=120.0)
        # the simulated ball decelerates at the profile's value (a free roll, through the backend's own step)
        rr = backend.world.ball_radius_m
        p.resetBasePositionAndOrientation(ball, (0.0, 1.0, rr), (0, 0, 0, 1), physicsClientId=c)
        p.resetBaseVelocity(ball, (0.6, 0.0, 0.0), (0.0, 0.6 / rr, 0.0), physicsClientId=c)
        v = []
        for _ in range(60):
            backend.step_physics()
            v.append(np.hypot(*p.getBaseVelocity(ball, physicsClientId=c)[0][:2]))
        decel = -np.polyfit(np.arange(10, 60) * backend.physics_dt_s, v[10:], 1)[0]
        assert decel == pytest.approx(profile.rolling_deceleration_m_s2, rel=0.05)
    finally:
        backend.close()
