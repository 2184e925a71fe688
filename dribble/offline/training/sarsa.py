"""Tabular SARSA(λ) with replacing traces and ε-greedy exploration (Sutton & Barto, 2nd ed., §12.7).

Pseudocode it follows, line by line (names as in the book and the paper):

    Q(s, a) ← q0;  for each episode:
        E(s, a) ← 0 for all s, a
        S ← initial state;  A ← ε-greedy(Q, S)
        for each step:
            take A, observe R, S'
            if S' is terminal:  δ ← R − Q(S, A)
            else:               A' ← ε-greedy(Q, S');  δ ← R + γ·Q(S', A') − Q(S, A)
            E(S, A) ← 1                                    (replacing trace)
            Q ← Q + α·δ·E;   E ← γ·λ·E
            S ← S';  A ← A'

The paper's parameters (reconstruction §5: α = 0.1, γ = 0.99, λ = 0.9, ε0 = 0.2, ε decayed exponentially over
episodes) are in training.yaml. Generic over any discrete-state, discrete-action problem.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dribble.core.configloader import load_file, param

TRAINING_FILE = Path(__file__).resolve().parent / "training.yaml"


@dataclass(frozen=True)
class SarsaParams:
    alpha: float = param(gt=0.0, hi=1.0, doc="step size")
    gamma: float = param(lo=0.0, hi=1.0, doc="discount")
    lam: float = param(lo=0.0, hi=1.0, doc="trace decay lambda")
    epsilon0: float = param(lo=0.0, hi=1.0, doc="initial exploration rate")
    decay: float = param(lo=0.0, hi=1000.0, doc="D: epsilon reaches 5 % of epsilon0 after N/D episodes")
    q0: float = param(lo=-1e6, hi=1e6, doc="initial action value")


@dataclass(frozen=True)
class EpisodeSettings:
    end_on_ball_out: bool = param(doc="the ball leaving the field ends the episode (a failure); false: the paper's "
                                      "episode, which ends only when the robot crosses the goal line")
    jitter: bool = param(doc="each episode starts from the scene jittered by its seed (scenes.yaml jitter)")


@dataclass(frozen=True)
class EvaluationSettings:
    episodes: int = param(lo=0, hi=10000, doc="greedy evaluation episodes per run on held-out seeds")


@dataclass(frozen=True)
class BaselineSettings:
    constant_vx_mm_s: tuple[float, ...] = param(gt=0.0, hi=500.0, unit="mm/s",
                                                doc="the constant pushing speeds run as baselines")


@dataclass(frozen=True)
class ConvergenceSettings:
    window: int = param(lo=1, hi=1000, doc="episodes of the moving averages")
    fitness_tolerance: float = param(gt=0.0, hi=1.0, doc="moving-average F within this fraction of the final level")
    min_success: float = param(lo=0.0, hi=1.0, doc="moving-average success rate at least this")


@dataclass(frozen=True)
class TrainingSetup:
    sarsa: SarsaParams
    agent_period_ms: float = param(gt=0.0, hi=10000.0, unit="ms", doc="the agent decides every this long")
    episode: EpisodeSettings
    evaluation: EvaluationSettings
    baselines: BaselineSettings
    convergence: ConvergenceSettings


def load_training_setup(path: Path = TRAINING_FILE) -> TrainingSetup:
    return load_file(TrainingSetup, path, role="training setup")


def epsilon_schedule(k: int, n_episodes: int, epsilon0: float, decay: float) -> float:
    """ε_k = ε0 · exp(−k · ln(20) · D / N)  (reconstruction §5: ε reaches ε0/20 after N/D episodes)."""
    if n_episodes <= 0:
        return epsilon0
    return epsilon0 * math.exp(-k * math.log(20.0) * decay / n_episodes)


class SarsaLambda:
    def __init__(self, n_states: int, n_actions: int, params: SarsaParams, seed: int):
        if n_states <= 0 or n_actions <= 0:
            raise ValueError("need at least one state and one action")
        self.params = params
        self.Q = np.full((n_states, n_actions), params.q0, dtype=float)
        self.E = np.zeros_like(self.Q)
        self.rng = np.random.default_rng(seed)
        self.epsilon = params.epsilon0

    @property
    def n_states(self) -> int:
        return self.Q.shape[0]

    @property
    def n_actions(self) -> int:
        return self.Q.shape[1]

    def greedy(self, s: int) -> int:
        """argmax_a Q(s, a); ties broken at random (seeded) so no action is favoured by its index."""
        row = self.Q[s]
        best = np.flatnonzero(row == row.max())
        return int(best[0]) if best.size == 1 else int(self.rng.choice(best))

    def epsilon_greedy(self, s: int) -> int:
        if self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.n_actions))
        return self.greedy(s)

    def start_episode(self, s: int, epsilon: float | None = None) -> int:
        """E ← 0; choose A for the initial state S."""
        if epsilon is not None:
            self.epsilon = epsilon
        self.E.fill(0.0)
        return self.epsilon_greedy(s)

    def step(self, s: int, a: int, r: float, s_next: int, terminal: bool) -> int | None:
        """One SARSA(λ) update for the transition (S, A, R, S'); returns A' (None when S' is terminal)."""
        p = self.params
        if terminal:
            a_next = None
            delta = r - self.Q[s, a]
        else:
            a_next = self.epsilon_greedy(s_next)
            delta = r + p.gamma * self.Q[s_next, a_next] - self.Q[s, a]
        self.E[s, a] = 1.0
        self.Q += p.alpha * delta * self.E
        self.E *= p.gamma * p.lam
        return a_next
