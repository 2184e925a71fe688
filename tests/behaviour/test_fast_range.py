"""The fast models over the walk's speed range (issue 20): M1-fast/M2-fast built from the walk's forward maximum,
a fast policy pushing above 100 mm/s in the dribbling cognition with `behaviour.speed_range: walk`, the refused
pairing with the paper's range, the `@walk` pushing choice, and the kinematic model's limits following the range."""

import dataclasses
import math

import numpy as np
import pytest

from behaviour.push_control import PolicyPushController
from behaviour.rl.models import DiscreteModel, Observation, load_mdp, model_names
from behaviour.rl.policy import InterpolatedPolicy
from dribble.core.errors import ConfigError, DribbleError
from dribble.core.representations import BallPercept, BehaviourMode, Odometry, RobotPose
from dribble.offline.kinematic_model import KinematicScene, KinematicSim, for_speed_range, load_kinematic_params
from dribble.offline.pushing_choice import parse_pushing
from dribble.robot.configuration import load_settings, with_speed_range
from dribble.robot.stack import build_cognition, build_push_controller

_S = load_settings().settings
PAPER = dataclasses.replace(_S, behaviour=dataclasses.replace(_S.behaviour, flc_parameters="none"))
WALK = with_speed_range(dataclasses.replace(PAPER, behaviour=dataclasses.replace(PAPER.behaviour, speed_range="walk")))
VMAX = _S.motion.walking.max_speed_forward_mm_s


def test_fast_models_span_the_walk_forward_maximum():
    assert {"M1", "M2", "M1-fast", "M2-fast"} <= set(model_names())
    m1, fast = DiscreteModel.named("M1"), DiscreteModel.named("M1-fast", walk_forward_max_mm_s=VMAX)
    assert (fast.n_states, fast.n_actions) == (m1.n_states, m1.n_actions) == (11, 5)
    a = np.asarray(fast.spec.actions)
    assert a[0] == m1.spec.actions[0] == 20.0 and a[-1] == VMAX == fast.spec.vx_max_mm_s
    assert np.allclose(np.diff(a), (VMAX - 20.0) / 4)                  # evenly spaced, same count as M1
    assert fast.next_vx(4, 0.0) == VMAX and fast.needs_walk_range and not m1.needs_walk_range
    m2 = DiscreteModel.named("M2-fast", walk_forward_max_mm_s=VMAX)
    k = (VMAX - 20.0) / (100.0 - 20.0)
    assert m2.n_states == 110 and m2.n_actions == 3
    assert m2.spec.actions == pytest.approx((-20.0 * k, 0.0, 20.0 * k))   # M2's increments scaled alike
    assert m2.spec.features[2].values == pytest.approx(tuple(a))           # the vx feature on M1-fast's speeds
    assert m2.next_vx(2, VMAX - 10.0) == VMAX                             # clipped to the walk maximum
    # another walk maximum moves the range with it (nothing else holds the number)
    assert DiscreteModel.named("M1-fast", walk_forward_max_mm_s=260.0).spec.actions[-1] == 260.0


def test_a_fast_model_without_the_walk_maximum_is_an_error():
    with pytest.raises(ConfigError, match="M1-fast.*max_speed_forward_mm_s"):
        DiscreteModel.named("M1-fast", load_mdp())
    with pytest.raises(ConfigError, match="must exceed"):
        DiscreteModel.named("M1-fast", walk_forward_max_mm_s=20.0)


def fast_policy(tmp_path, walk_max=VMAX):
    """A fast policy: slowest action near the ball, fastest beyond rho = 150 mm."""
    Q = np.full((11, 5), -10.0)
    Q[:, 4] = -1.0
    Q[0:3, 0] = 0.5
    path = tmp_path / "fast.npz"
    model = DiscreteModel.named("M1-fast", walk_forward_max_mm_s=walk_max)
    InterpolatedPolicy(model, Q, {"q0": 0.0, "actions_mm_s": list(model.spec.actions)}).save(path)
    return path


def with_policy(settings, path):
    return dataclasses.replace(settings, dribbling=dataclasses.replace(settings.dribbling, pushing="policy",
                                                                       policy=str(path)))


def test_fast_policy_pushes_above_100_in_the_cognition_with_the_walk_range(tmp_path):
    cog = build_cognition(with_policy(WALK, fast_policy(tmp_path)), provider="dribbling")
    assert isinstance(cog.push, PolicyPushController)
    out = None
    for i in range(10):   # ball 300 mm ahead of the left foot, robot aligned with the target (as the M1 test)
        t = int(i / 30 * 1e9)
        percepts = [RobotPose(t_ns=t, x=-300.0, y=0.0, theta=0.0, std_xy=10.0, std_theta=0.01),
                    BallPercept(t_ns=t, x=300.0, y=50.0, distance_std=10.0)]
        out = cog.update(t, None, Odometry(t_ns=t, x=0.0, y=0.0, theta=0.0), percepts)
    assert out.behaviour_state.mode is BehaviourMode.PUSH
    assert out.motion_request.vx == pytest.approx(VMAX) and out.motion_request.vx > 100.0
    assert cog.push.decide(0, Observation(rho=50.0, vb=0.0, vx=0.0)).vx == 20.0


def test_fast_policy_with_the_paper_range_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="M1-fast.*needs behaviour.speed_range: walk.*'paper'"):
        build_push_controller(with_policy(PAPER, fast_policy(tmp_path)))
    # the paper's policy runs with either range
    assert build_push_controller(with_policy(WALK, "m1_r1.npz")).policy.model.name == "M1"


def test_fast_policy_of_another_walk_maximum_is_refused(tmp_path):
    path = fast_policy(tmp_path, walk_max=250.0)
    with pytest.raises(ConfigError, match="trained with the actions.*max_speed_forward_mm_s changed"):
        build_push_controller(with_policy(WALK, path))


def test_walk_suffix_switches_one_controller_to_the_walk_range():
    c = parse_pushing("constant:300@walk")
    assert (c.label, c.spec) == ("constant-300-walk", "constant:300@walk")
    s = c.apply(PAPER)
    assert s.behaviour.speed_range == "walk" and s.behaviour.limits.vx_max_mm_s == VMAX
    assert s.behaviour.limits.vy_max_mm_s == _S.motion.walking.max_speed_side_mm_s
    assert parse_pushing("constant:100").apply(PAPER).behaviour.limits.vx_max_mm_s == 100.0
    assert parse_pushing("policy:m1fast_r1.npz@walk").label == "policy-m1fast_r1-walk"
    with pytest.raises(DribbleError, match="@walk"):
        parse_pushing("policy@fast")


def test_kinematic_limits_follow_the_speed_range():
    p = load_kinematic_params()
    assert for_speed_range(p, PAPER) == p and p.vx_max_mm_s == 100.0
    fast = for_speed_range(p, WALK)
    assert fast.vx_max_mm_s == VMAX and fast.vy_max_mm_s == _S.motion.walking.max_speed_side_mm_s
    assert fast.vtheta_max_deg_s == _S.motion.walking.max_speed_turn_deg_s
    vx = {}
    for name, params in (("paper", p), ("walk", fast)):
        sim = KinematicSim(params)
        sim.reset(KinematicScene(0.0, 0.0, 0.0, 5000.0, 0.0), seed=1)
        for _ in range(40):   # rate-limited ramp, then held at the limit
            st = sim.step(VMAX, 0.0, 0.0)
        vx[name] = st.robot_vx
    assert vx["paper"] == pytest.approx(100.0, rel=0.05)   # the paper's walk clips at 100 mm/s
    assert vx["walk"] == pytest.approx(VMAX, rel=0.05) and not math.isclose(vx["walk"], vx["paper"])
