"""The episode's failing endings carry a penalty such that no failing episode can return more than a successful
one — checked for the worst cases under R1 and R2, through the training controller's own accounting
(AgentPushController + IndexAccumulator), and as a property over random episodes; and in real kinematic episodes."""

import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from behaviour.rl.models import DiscreteModel, Observation, load_mdp
from dribble.offline.scenes.definitions import load_scenes
from dribble.offline.training.agent_push import constant_agent
from dribble.offline.training.indices import IndexAccumulator
from dribble.offline.training.push_episodes import make_controller, pushing_task
from dribble.offline.training.rewards import failure_reward, reward, reward_bounds
from dribble.offline.training.sarsa import load_training_setup
from dribble.robot.configuration import load_settings

_S = load_settings().settings
SETTINGS = dataclasses.replace(_S, behaviour=dataclasses.replace(_S.behaviour, flc_parameters="none"))  # untuned FLC
SETUP = load_training_setup()
MDP = load_mdp()
M1 = DiscreteModel.named("M1", MDP)
TASK = pushing_task(SETTINGS, load_scenes().scene("scene1").timeout_s, SETUP)
PERIOD_NS = int(SETUP.agent_period_ms * 1e6)
N_MAX = TASK.horizon_steps(SETUP.agent_period_ms * 1e-3)


def episode_return(reward_name: str, steps: list[tuple[float, float]], failed: bool) -> float:
    """The total reward the training controller accounts for an episode of decisions (ρ mm, vx mm/s)."""
    ctl = make_controller(constant_agent(M1, 20.0), M1, MDP.rewards[reward_name], TASK, SETUP)
    acc = IndexAccumulator(TASK.target, TASK.rho_fault_mm)
    ctl.start_episode(0.0, acc, learning=False)
    for i, (rho, vx) in enumerate(steps):
        ctl.agent.action = list(M1.spec.actions).index(vx)
        ctl.decide(i * PERIOD_NS, Observation(rho=rho, vb=0.0, vx=vx))
    ctl.finish(failed=failed)
    return acc.total_reward


@pytest.mark.parametrize("reward_name", ["R1", "R2"])
def test_no_failing_episode_returns_more_than_a_successful_one_in_the_worst_case(reward_name):
    spec = MDP.rewards[reward_name]
    rho_max = TASK.rho_max_mm
    lo, hi = reward_bounds(spec, rho_max, M1.spec.vx_min_mm_s)
    best_step = min(((rho, vx) for rho in (0.0, 100.0, 499.0, 501.0) for vx in M1.spec.actions),
                    key=lambda x: -reward(spec, x[0], x[1], rho_max))
    assert reward(spec, *best_step, rho_max) == hi
    worst_step = (rho_max * 2.0, M1.spec.vx_min_mm_s)   # an estimate beyond the carpet: clipped
    assert reward(spec, *worst_step, rho_max) == lo
    # k decisions give k rewards (the first decision has none, the terminal update adds one); an episode has at
    # most N_MAX decisions (one at the start, one per agent period until the timeout)
    worst_success = episode_return(reward_name, [worst_step] * N_MAX, failed=False)
    failures = {
        "fails at once, no decision": episode_return(reward_name, [], failed=True),
        "fails after one best step": episode_return(reward_name, [best_step], failed=True),
        "fails at the horizon after only best steps": episode_return(reward_name, [best_step] * N_MAX,
                                                                   failed=True),
    }
    shortest_success = episode_return(reward_name, [worst_step], failed=False)
    for name, ret in failures.items():
        assert ret <= worst_success, f"{reward_name}: {name} returns {ret} > worst success {worst_success}"
        assert ret <= shortest_success
    # and the penalty is the largest one that guarantees it (tight): the two worst cases meet
    assert failures["fails at the horizon after only best steps"] == pytest.approx(worst_success, rel=1e-6)
    assert failure_reward(spec, N_MAX, rho_max, M1.spec.vx_min_mm_s) == pytest.approx(N_MAX * (lo - max(hi, 0.0)),
                                                                                       rel=1e-6)


@settings(max_examples=200, deadline=None)
@given(reward_name=st.sampled_from(["R1", "R2"]),
       fail=st.lists(st.tuples(st.floats(0.0, 20000.0), st.sampled_from(M1.spec.actions)), max_size=N_MAX),
       ok=st.lists(st.tuples(st.floats(0.0, 20000.0), st.sampled_from(M1.spec.actions)), min_size=0,
                   max_size=N_MAX))
def test_property_any_failure_below_any_success(reward_name, fail, ok):
    assert episode_return(reward_name, fail, failed=True) <= episode_return(reward_name, ok, failed=False)


def test_horizon_and_bounds():
    assert N_MAX == math.ceil(TASK.timeout_s / 0.2) + 1
    assert TASK.rho_max_mm == pytest.approx(math.hypot(7000.0, 5000.0))   # 6 x 4 m field + 0.5 m border
    assert reward_bounds(MDP.rewards["R2"], 1.0, 20.0) == (-2.0, 1.0)
    with pytest.raises(ValueError):
        failure_reward(MDP.rewards["R1"], 0, 1.0, 20.0)


def test_real_kinematic_episodes_failures_return_less():
    """Kinematic episodes with constant speeds: every ball-out or timeout returns less than every success."""
    from dribble.offline.scenes.definitions import jittered
    from dribble.offline.training.push_episodes import make_runner
    scenes = load_scenes()
    returns = {True: [], False: []}
    for vx in (20.0, 60.0, 100.0):
        for reward_name in ("R1", "R2"):
            ctl = make_controller(constant_agent(M1, vx), M1, MDP.rewards[reward_name], TASK, SETUP)
            runner = make_runner("kinematic", SETTINGS, ctl, TASK)
            for seed in range(3):
                r = runner.run(ctl, jittered(scenes.scene("scene1"), seed, scenes.jitter), seed, 0.0, learning=False)
                returns[r.success].append((reward_name, r.total_reward, r.end_reason))
    for name in ("R1", "R2"):
        ok = [t for n, t, _ in returns[True] if n == name]
        bad = [t for n, t, _ in returns[False] if n == name]
        assert ok and bad, "need both outcomes to compare"
        assert max(bad) < min(ok)
