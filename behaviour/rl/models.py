"""MDP models M1 and M2 of the ball-pushing problem, loaded from `mdp.yaml` (paper Tables 3 and 4), and their
fast variants M1-fast and M2-fast over the walk's speed range (issue 20).

A model discretises an observation (ρ, ball speed vb, current vx) into a state index — nearest value of each
feature, row-major over the features — and turns an action index into the next requested vx.

A model with `vx_range: walk` is written on the paper's scale and stretched onto [vx_min, walk maximum] when it is
built (`resolve_range`); the walk maximum is the caller's `motion.walking.max_speed_forward_mm_s` (one definition,
in the configuration), so building such a model without it is an error.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Mapping

import numpy as np

from dribble.core.configloader import load_file, param

MDP_FILE = Path(__file__).resolve().parent / "mdp.yaml"


@dataclass(frozen=True)
class FeatureSpec:
    name: Literal["rho", "dv_sign", "vx"]
    values: tuple[float, ...]

    def validate(self) -> str | None:
        if len(self.values) < 1 or list(self.values) != sorted(self.values):
            return f"feature '{self.name}': values must be a non-empty increasing list"
        return None


@dataclass(frozen=True)
class ModelSpec:
    features: tuple[FeatureSpec, ...]
    action_kind: Literal["vx", "dvx"]
    actions: tuple[float, ...]
    vx_min_mm_s: float = param(gt=0.0, unit="mm/s")
    vx_max_mm_s: float = param(gt=0.0, unit="mm/s")
    vx_range: Literal["paper", "walk"] = param(
        doc="paper: the speeds as written; walk: stretched onto [vx_min, the walk's forward maximum] (mdp.yaml)")

    def validate(self) -> str | None:
        if not self.vx_max_mm_s > self.vx_min_mm_s:
            return f"vx_max_mm_s {self.vx_max_mm_s:g} must exceed vx_min_mm_s {self.vx_min_mm_s:g}"
        return None


def resolve_range(spec: ModelSpec, walk_forward_max_mm_s: float | None, name: str = "") -> ModelSpec:
    """The model with its speeds on its range: a `paper` model as written; a `walk` model stretched affinely onto
    [vx_min, walk_forward_max] — absolute speeds v ↦ vx_min + (v − vx_min)·k, increments Δv ↦ Δv·k,
    k = (walk max − vx_min) / (vx_max − vx_min) (mdp.yaml). The result says `vx_range` as before, so a policy of
    it still tells what range it needs."""
    from dribble.core.errors import ConfigError
    if spec.vx_range == "paper":
        return spec
    if walk_forward_max_mm_s is None:
        raise ConfigError(f"MDP model {name or '?'} spans the walk's range: it needs the walk's forward maximum "
                          f"(motion.walking.max_speed_forward_mm_s)")
    if not walk_forward_max_mm_s > spec.vx_min_mm_s:
        raise ConfigError(f"MDP model {name or '?'}: the walk's forward maximum {walk_forward_max_mm_s:g} mm/s must "
                          f"exceed the model's vx_min {spec.vx_min_mm_s:g} mm/s")
    lo = spec.vx_min_mm_s
    k = (walk_forward_max_mm_s - lo) / (spec.vx_max_mm_s - lo)

    def speed(v: float) -> float:
        return round(lo + (v - lo) * k, 9)

    features = tuple(FeatureSpec(f.name, tuple(speed(v) for v in f.values)) if f.name == "vx" else f
                     for f in spec.features)
    actions = tuple(speed(a) for a in spec.actions) if spec.action_kind == "vx" else \
        tuple(round(a * k, 9) for a in spec.actions)
    return dataclasses.replace(spec, features=features, actions=actions, vx_max_mm_s=float(walk_forward_max_mm_s))


@dataclass(frozen=True)
class RewardSpec:
    kind: Literal["time_to_ball", "interval"]
    rho_th_mm: float = param(gt=0.0, unit="mm")
    v_th_mm_s: float = param(gt=0.0, unit="mm/s")
    r_lost: float = param()
    r_fast: float = param()
    r_slow: float = param()


@dataclass(frozen=True)
class MdpFile:
    models: Mapping[str, ModelSpec]
    rewards: Mapping[str, RewardSpec]


def load_mdp(path: Path = MDP_FILE) -> MdpFile:
    return load_file(MdpFile, path)


def model_names(path: Path = MDP_FILE) -> tuple[str, ...]:
    """The models of the MDP file, in file order (the choices of `dribble train --model`)."""
    return tuple(load_mdp(path).models)


@dataclass(frozen=True)
class Observation:
    rho: float   # robot-ball distance (mm)
    vb: float    # ball speed along the pushing direction (mm/s)
    vx: float    # currently requested forward speed (mm/s)


class DiscreteModel:
    def __init__(self, name: str, spec: ModelSpec):
        self.name = name
        self.spec = spec
        self._values = [np.asarray(f.values, dtype=float) for f in spec.features]
        self._strides = []
        stride = 1
        for v in reversed(self._values):
            self._strides.insert(0, stride)
            stride *= len(v)
        self.n_states = stride
        self.n_actions = len(spec.actions)

    @classmethod
    def named(cls, name: str, mdp: MdpFile | None = None,
              walk_forward_max_mm_s: float | None = None) -> "DiscreteModel":
        """Model `name` of the MDP file on its range (`walk_forward_max_mm_s`: the walk's forward maximum,
        `motion.walking.max_speed_forward_mm_s`; needed by the models with `vx_range: walk`)."""
        mdp = mdp or load_mdp()
        if name not in mdp.models:
            from dribble.core.errors import ConfigError
            raise ConfigError(f"unknown MDP model '{name}' (known: {', '.join(mdp.models)})")
        return cls(name, resolve_range(mdp.models[name], walk_forward_max_mm_s, name))

    @property
    def needs_walk_range(self) -> bool:
        """The model's speeds span the walk's range: it must run with `behaviour.speed_range: walk`, or the
        alignment's paper limits (vy, vθ and vx outside the pushing zone) would not match it."""
        return self.spec.vx_range == "walk"

    def _feature_value(self, name: str, obs: Observation) -> float:
        if name == "rho":
            return obs.rho
        if name == "vx":
            return obs.vx
        return 1.0 if obs.vb - obs.vx >= 0.0 else -1.0  # dv_sign: sign(vb − vx), 0 counted as +

    def state(self, obs: Observation) -> int:
        """Nearest-value discretisation of each feature, row-major index."""
        index = 0
        for f, values, stride in zip(self.spec.features, self._values, self._strides):
            x = self._feature_value(f.name, obs)
            index += int(np.abs(values - x).argmin()) * stride
        return index

    def rho_index(self, state: int) -> int:
        """Index of the ρ feature value in `state` (for plots of the policy against ρ)."""
        for f, values, stride in zip(self.spec.features, self._values, self._strides):
            if f.name == "rho":
                return (state // stride) % len(values)
        raise ValueError(f"model {self.name} has no rho feature")

    def next_vx(self, action: int, current_vx: float) -> float:
        """Requested vx after `action`: the action's vx (M1) or current vx + Δvx, clipped to [vx_min, vx_max] (M2)."""
        a = self.spec.actions[action]
        vx = a if self.spec.action_kind == "vx" else current_vx + a
        return float(min(self.spec.vx_max_mm_s, max(self.spec.vx_min_mm_s, vx)))
