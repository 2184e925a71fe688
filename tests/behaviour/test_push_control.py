"""The pushing controllers chosen by `dribbling.pushing` through the composition root, `--pushing` parsing, and the
two readings of the interpolated Q-policy (`dribbling.policy_interpolation`) on a hand case."""

import dataclasses

import numpy as np
import pytest

from behaviour.push_control import (
    AlignmentPushController,
    ConstantPushController,
    LinearPushController,
    PolicyPushController,
)
from behaviour.rl.models import DiscreteModel, Observation
from behaviour.rl.policy import InterpolatedPolicy
from dribble.core.errors import ConfigError, DribbleError
from dribble.offline.pushing_choice import PushingChoice, parse_pushing, parse_pushing_list
from dribble.robot.configuration import load_settings
from dribble.robot.stack import build_cognition, build_push_controller

_S = load_settings().settings
SETTINGS = dataclasses.replace(_S, behaviour=dataclasses.replace(_S.behaviour, flc_parameters="none"))  # untuned FLC
OBS = Observation(rho=120.0, vb=0.0, vx=40.0)


def with_dribbling(**kw):
    return dataclasses.replace(SETTINGS, dribbling=dataclasses.replace(SETTINGS.dribbling, **kw))


def hand_q() -> np.ndarray:
    """States ρ = 100, 150, 200 mm visited (rewards ≤ 0, q0 = 0); every other state never visited."""
    Q = np.zeros((11, 5))
    Q[2] = [-5.0, -1.0, 0.0, -3.0, -4.0]   # 60 mm/s never tried: its q0 = 0 beats every learned value
    Q[3] = [0.0, 0.0, -1.0, 0.0, -2.0]     # only 60 and 100 tried
    Q[4] = [0.0, 0.0, 0.0, 0.0, -2.0]      # only 100 tried
    return Q


def test_interpolation_modes_on_a_hand_case():
    m1 = DiscreteModel.named("M1")
    visited = InterpolatedPolicy(m1, hand_q(), interpolation="visited")
    plain = InterpolatedPolicy(m1, hand_q(), interpolation="argmax")
    assert [visited.vx(r) for r in (100.0, 150.0, 200.0)] == [40.0, 60.0, 100.0]
    assert [plain.vx(r) for r in (100.0, 150.0, 200.0)] == [60.0, 20.0, 20.0]
    assert list(visited.rho_centres) == [100.0, 150.0, 200.0]        # never-visited states dropped
    assert len(plain.rho_centres) == 11 and plain.vx(400.0) == 20.0   # kept: their argmax is the first action
    assert visited.vx(400.0) == 100.0                                 # held beyond the outermost visited state
    with pytest.raises(ConfigError, match="interpolation"):
        InterpolatedPolicy(m1, hand_q(), interpolation="nearest")


def test_configured_interpolation_reaches_the_robot_controller(tmp_path):
    path = tmp_path / "hand.npz"
    InterpolatedPolicy(DiscreteModel.named("M1"), hand_q(), {"q0": 0.0}).save(path)
    for mode, expected in (("visited", 40.0), ("argmax", 60.0)):
        push = build_push_controller(with_dribbling(pushing="policy", policy=str(path), policy_interpolation=mode))
        assert isinstance(push, PolicyPushController)
        assert push.decide(0, Observation(rho=100.0, vb=0.0, vx=40.0)).vx == expected


def test_composition_root_builds_the_configured_pushing_controller():
    cases = {"policy": PolicyPushController, "constant": ConstantPushController, "linear": LinearPushController,
             "flc": AlignmentPushController}
    for name, kind in cases.items():
        s = with_dribbling(pushing=name, constant_vx_mm_s=60.0)
        assert isinstance(build_push_controller(s), kind)
        assert isinstance(build_cognition(s, provider="dribbling").push, kind)
    assert build_push_controller(with_dribbling(pushing="constant", constant_vx_mm_s=60.0)).decide(0, OBS).vx == 60.0
    # a what-if replay's policy= option selects the policy controller whatever dribbling.pushing says
    cog = build_cognition(with_dribbling(pushing="constant"), provider="dribbling", policy="m1_r1.npz")
    assert isinstance(cog.push, PolicyPushController)


def test_linear_pushing_is_eq1_saturated():
    lin = LinearPushController(SETTINGS.behaviour)
    k = SETTINGS.behaviour.linear.k_rho_per_s
    lim = SETTINGS.behaviour.limits
    assert lin.decide(0, Observation(rho=10.0, vb=0.0, vx=0.0)).vx == pytest.approx(k * 10.0)
    assert lin.decide(0, Observation(rho=400.0, vb=0.0, vx=0.0)).vx == lim.vx_max_mm_s
    assert AlignmentPushController().decide(0, OBS).vx is None     # the FLC's own vx stays


def test_flc_pushing_keeps_the_alignment_vx():
    """Inside the pushing zone the cognition's vx is the constant's, or the FLC's own with `flc`."""
    from dribble.core.representations import BallPercept, RobotPose
    outs = {}
    for name in ("constant", "flc"):
        cog = build_cognition(with_dribbling(pushing=name, constant_vx_mm_s=33.0, mode="push_only"),
                              provider="dribbling")
        for k in range(40):
            t = k * 33_000_000
            out = cog.update(t, None, None, (BallPercept(t_ns=t, x=200.0, y=-50.0, distance_std=5.0),
                                             RobotPose(t_ns=t, x=-1000.0, y=0.0, theta=0.0, std_xy=5.0,
                                                       std_theta=0.01)))
        outs[name] = out
    assert outs["constant"].behaviour_state.mode.value == "push"
    assert outs["constant"].motion_request.vx == 33.0
    assert outs["flc"].motion_request.vx not in (33.0, 0.0)


def test_pushing_option_parsing():
    assert parse_pushing("policy") == PushingChoice("policy")
    assert parse_pushing("policy:m2.npz").label == "policy-m2"
    assert parse_pushing("constant:100").vx_mm_s == 100.0 and parse_pushing("constant:100").label == "constant-100"
    assert parse_pushing("linear").spec == "linear" and parse_pushing("flc").is_baseline
    assert [c.label for c in parse_pushing_list(["policy,constant:20", "linear"])] == ["policy", "constant-20",
                                                                                       "linear"]
    s = parse_pushing("constant:40").apply(SETTINGS)
    assert s.dribbling.pushing == "constant" and s.dribbling.constant_vx_mm_s == 40.0
    for bad, msg in (("fast", "expected policy"), ("constant:x", "needs a speed"), ("constant:0", r"\(0, 500\]"),
                     ("linear:3", "takes no argument"), ("policy:", "needs a file")):
        with pytest.raises(DribbleError, match=msg):
            parse_pushing(bad)
    with pytest.raises(DribbleError, match="given twice"):
        parse_pushing_list(["constant:20", "constant:20"])
    with pytest.raises(ConfigError, match="pushing policy not found"):
        build_push_controller(parse_pushing("policy:nope.npz").apply(SETTINGS))
