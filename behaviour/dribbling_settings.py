"""Configuration schema of the dribbling behaviour (section `dribbling` of dribble/conf/defaults.yaml)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from dribble.core.configloader import param


@dataclass(frozen=True)
class PushingZoneSettings:
    """When the 1-D ball-pushing assumption holds (paper §3.2): enter when all `enter_*` hold, leave when any
    `exit_*` is exceeded (hysteresis, so the engine does not chatter between the FLC and the RL policy)."""

    enter_phi_deg: float = param(gt=0.0, hi=90.0, unit="deg")
    enter_gamma_deg: float = param(gt=0.0, hi=90.0, unit="deg")
    enter_rho_mm: float = param(gt=0.0, hi=2000.0, unit="mm")
    exit_phi_deg: float = param(gt=0.0, hi=180.0, unit="deg")
    exit_gamma_deg: float = param(gt=0.0, hi=180.0, unit="deg")
    exit_rho_mm: float = param(gt=0.0, hi=5000.0, unit="mm")

    def validate(self) -> str | None:
        if (self.exit_phi_deg < self.enter_phi_deg or self.exit_gamma_deg < self.enter_gamma_deg
                or self.exit_rho_mm < self.enter_rho_mm):
            return "each exit_* threshold must be at least its enter_* threshold (hysteresis)"
        return None


@dataclass(frozen=True)
class SearchSettings:
    """Ball search: stop, sweep the head, then turn the body toward where the ball was last seen."""

    turn_after_s: float = param(lo=0.0, hi=60.0, unit="s", doc="sweep the head this long before turning")
    turn_speed_deg_s: float = param(gt=0.0, hi=120.0, unit="deg/s")


@dataclass(frozen=True)
class DribblingSettings:
    mode: Literal["full", "push_only"] = param(
        doc="full: FLC alignment + RL pushing; push_only: always push (the 1-D training task, Fig. 1b)")
    pushing: Literal["policy", "constant", "linear", "flc"] = param(
        doc="who sets vx inside the pushing zone (behaviour/push_control.py, chosen in dribble/robot/stack.py): "
            "policy = the learned Q-policy `policy`; constant = `constant_vx_mm_s`; linear = Eq. 1's "
            "vx = K_rho * rho with the fixed gain behaviour.linear.k_rho_per_s; flc = the alignment controller's "
            "own vx (no separate pushing controller)")
    policy: str = param(doc="pushing policy .npz (relative to behaviour/rl/policies/, or a path)")
    policy_interpolation: Literal["visited", "argmax"] = param(
        doc="how the Q-table becomes vx(rho) (behaviour/rl/policy.py): visited = interpolate over the visited "
            "states only, greedy among the actions tried there (this project's deviation); argmax = the paper's "
            "plain reading, argmax_a Q(s, a) of every state")
    constant_vx_mm_s: float = param(gt=0.0, hi=500.0, unit="mm/s", doc="vx of the constant pushing controller")
    zone: PushingZoneSettings
    search: SearchSettings
