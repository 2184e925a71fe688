"""The learning pushing controller: SARSA(λ) choosing vx every agent period while the FLC holds vy and vθ.

Implements `behaviour.push_control.PushController`, so the same dribbling cognition runs in the kinematic model and
in the pybullet simulator during training. Every `period_ns` it observes the state, computes the reward of the
previous action (R1 or R2, on the observed ρ and the vx it had requested) and makes one SARSA(λ) update. At the
end of an episode `finish(failed)` makes the terminal update; a failing episode's terminal reward includes the
failure reward P (dribble/offline/training/rewards.py), which also counts when the agent never decided at all.

The same controller with a `ConstantAgent` (always one action, no learning) runs the constant-speed baselines.
"""

from __future__ import annotations

import math
from typing import Optional

from behaviour.push_control import PushDecision
from behaviour.rl.models import DiscreteModel, Observation, RewardSpec
from dribble.offline.training.indices import IndexAccumulator
from dribble.offline.training.rewards import reward


class ConstantAgent:
    """Stands in for SarsaLambda in baseline episodes: always the action `action` (greedy, learning off)."""

    def __init__(self, action: int):
        self.action = int(action)
        self.epsilon = 0.0

    def greedy(self, s: int) -> int:
        return self.action

    def start_episode(self, s: int, epsilon: float | None = None) -> int:
        return self.action

    def step(self, s, a, r, s_next, terminal) -> int | None:
        return None if terminal else self.action


def constant_agent(model: DiscreteModel, vx_mm_s: float) -> ConstantAgent:
    """The agent that always requests `vx_mm_s` (an action of an absolute-vx model such as M1)."""
    if model.spec.action_kind != "vx" or vx_mm_s not in model.spec.actions:
        raise ValueError(f"constant {vx_mm_s:g} mm/s is not an action of model {model.name} "
                         f"(actions {list(model.spec.actions)})")
    return ConstantAgent(list(model.spec.actions).index(vx_mm_s))


class AgentPushController:
    def __init__(self, agent, model: DiscreteModel, reward_spec: RewardSpec, period_ns: int,
                 vx_start: float = 20.0, rho_max_mm: float = math.inf, failure_reward: float = 0.0):
        self.agent = agent
        self.model = model
        self.reward_spec = reward_spec
        self.period_ns = period_ns
        self.vx_start = vx_start
        self.rho_max_mm = rho_max_mm
        self.failure_reward = failure_reward
        self.indices: Optional[IndexAccumulator] = None
        self.learning = True
        self.reset()

    def reset(self) -> None:
        self.s: Optional[int] = None
        self.a: Optional[int] = None
        self.vx = self.vx_start
        self.next_ns: Optional[int] = None
        self.last_obs: Optional[Observation] = None

    def start_episode(self, epsilon: float, indices: IndexAccumulator, learning: bool = True) -> None:
        self.reset()
        self.agent.epsilon = epsilon
        self.indices = indices
        self.learning = learning

    def _reward(self, obs: Observation) -> float:
        return reward(self.reward_spec, obs.rho, self.vx, self.rho_max_mm)

    def decide(self, t_ns: int, obs: Observation) -> PushDecision:
        self.last_obs = obs
        if self.next_ns is not None and t_ns < self.next_ns:
            return PushDecision(self.vx, self.s if self.s is not None else -1, self.a if self.a is not None else -1)
        self.next_ns = t_ns + self.period_ns
        s_next = self.model.state(obs)
        if self.s is None or self.a is None:
            a_next = self.agent.start_episode(s_next) if self.learning else self.agent.greedy(s_next)
        else:
            r = self._reward(obs)
            if self.indices is not None:
                self.indices.decision(obs.rho, self.vx, r)
            if self.learning:
                a_next = self.agent.step(self.s, self.a, r, s_next, terminal=False)
            else:
                a_next = self.agent.greedy(s_next)
        self.s, self.a = s_next, int(a_next)
        self.vx = self.model.next_vx(self.a, self.vx)
        return PushDecision(self.vx, self.s, self.a)

    def finish(self, failed: bool = False, obs: Optional[Observation] = None) -> None:
        """Terminal update at the end of an episode (S' terminal: δ = R − Q(S, A)); a failing episode's terminal
        reward includes the failure reward."""
        obs = obs or self.last_obs
        penalty = self.failure_reward if failed else 0.0
        if self.s is None or self.a is None or obs is None:
            if self.indices is not None and penalty:
                self.indices.total_reward += penalty   # no transition to learn from, but the return counts it
            return
        r = self._reward(obs) + penalty
        if self.indices is not None:
            self.indices.decision(obs.rho, self.vx, r)
        if self.learning:
            self.agent.step(self.s, self.a, r, self.s, terminal=True)
        self.s = self.a = None
