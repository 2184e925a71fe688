"""Who sets vx inside the pushing zone (`dribbling.pushing`, chosen by the composition root dribble/robot/stack.py):

- `policy`   the learned Q-table's greedy speed interpolated over ρ (paper §3.2, Fig. 5; behaviour/rl/policy.py);
- `constant` a constant speed `dribbling.constant_vx_mm_s` (the obvious baseline; `dribble train` sweeps it);
- `linear`   Eq. (1)'s vx = Kρ·ρ with the fixed gain `behaviour.linear.k_rho_per_s`, saturated by
             `behaviour.limits` — the FLC's linear counterpart. With the authors' gain 3.6 /s it saturates at
             vx_max for ρ > vx_max / Kρ (28 mm at 100 mm/s), so inside the zone it is nearly constant vx_max;
- `flc`      no pushing controller: the alignment controller's own vx stays (the dribbling engine without RL);
- while training, the learning agent (dribble.offline.training.agent_push), given to the cognition directly.

A controller returns a `PushDecision`; `vx=None` means "keep the alignment controller's vx".

Speed range pairing (issue 20): a policy of a model over the walk's range (M1-fast) is built with the walk's
forward maximum (`motion.walking.max_speed_forward_mm_s`) and runs only with `behaviour.speed_range: walk` — with
the paper's range the alignment would hold vy, vθ (and vx outside the zone) to the 2014 walk's limits under a
300 mm/s push, a pairing the policy was not trained with; that is one ConfigError, never a silent switch of the
range (the scenario `fast-walk` sets both). A paper-range policy runs with either range.
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple, Optional, Protocol

from behaviour.behaviour_settings import BehaviourSettings
from behaviour.controllers import linear_structure
from behaviour.dribbling_settings import DribblingSettings
from behaviour.rl.models import Observation
from behaviour.rl.policy import InterpolatedPolicy
from dribble.core.errors import ConfigError

POLICY_DIR = Path(__file__).resolve().parent / "rl" / "policies"


class PushDecision(NamedTuple):
    vx: Optional[float]   # mm/s; None: the alignment controller's vx
    rl_state: int
    rl_action: int


class PushController(Protocol):
    def reset(self) -> None: ...

    def decide(self, t_ns: int, obs: Observation) -> PushDecision: ...


class PolicyPushController:
    """The robot's pushing controller: the Q-table's greedy speed interpolated over ρ (paper §3.2, Fig. 5)."""

    def __init__(self, policy: InterpolatedPolicy):
        self.policy = policy

    def reset(self) -> None:
        pass

    def decide(self, t_ns: int, obs: Observation) -> PushDecision:
        s = self.policy.model.state(obs)
        return PushDecision(self.policy.vx(obs.rho), s, int(self.policy.Q[s].argmax()))


class ConstantPushController:
    """vx = a constant (mm/s)."""

    def __init__(self, vx_mm_s: float):
        if not vx_mm_s > 0.0:
            raise ConfigError(f"constant pushing speed must be > 0 mm/s, got {vx_mm_s}")
        self.vx = float(vx_mm_s)

    def reset(self) -> None:
        pass

    def decide(self, t_ns: int, obs: Observation) -> PushDecision:
        return PushDecision(self.vx, -1, -1)


class LinearPushController:
    """Eq. (1)'s forward part with a fixed gain: vx = Kρ·ρ, saturated to [vx_min, vx_max]."""

    def __init__(self, behaviour: BehaviourSettings):
        self.k_rho = behaviour.linear.k_rho_per_s
        self.limits = behaviour.limits

    def reset(self) -> None:
        pass

    def decide(self, t_ns: int, obs: Observation) -> PushDecision:
        return PushDecision(linear_structure(obs.rho, 0.0, 0.0, self.k_rho, 0.0, 0.0, 0.0, self.limits).vx, -1, -1)


class AlignmentPushController:
    """No pushing controller: the alignment controller's vx is kept inside the zone too."""

    def reset(self) -> None:
        pass

    def decide(self, t_ns: int, obs: Observation) -> PushDecision:
        return PushDecision(None, -1, -1)


def resolve_policy_path(name: str) -> Path:
    p = Path(name)
    if p.is_absolute() or p.parent != Path(".") or p.exists():
        candidate = p
    else:
        candidate = POLICY_DIR / name
    if not candidate.is_file():
        known = sorted(x.name for x in POLICY_DIR.glob("*.npz")) if POLICY_DIR.is_dir() else []
        raise ConfigError(f"{candidate}: pushing policy not found (dribbling.policy; shipped: "
                          f"{', '.join(known) or 'none'})")
    return candidate


def load_policy_controller(name: str, interpolation: str = "visited",
                           walk_forward_max_mm_s: float | None = None) -> PolicyPushController:
    return PolicyPushController(InterpolatedPolicy.load(resolve_policy_path(name), interpolation,
                                                        walk_forward_max_mm_s))


def check_speed_range(model, speed_range: str, what: str) -> None:
    """A model over the walk's range needs `behaviour.speed_range: walk` (module docstring)."""
    if model.needs_walk_range and speed_range != "walk":
        raise ConfigError(f"{what}: model {model.name} spans the walk's range (vx up to {model.spec.vx_max_mm_s:g} "
                          f"mm/s) and needs behaviour.speed_range: walk, but the configuration has "
                          f"'{speed_range}' (use --scenario fast-walk or set behaviour.speed_range: walk)")


# -- factories of the composition root (dribble/robot/stack.py: PUSHING), each from the whole Settings ------------

def create_policy_push(settings) -> PolicyPushController:
    d: DribblingSettings = settings.dribbling
    controller = load_policy_controller(d.policy, d.policy_interpolation,
                                        settings.motion.walking.max_speed_forward_mm_s)
    check_speed_range(controller.policy.model, settings.behaviour.speed_range, f"dribbling.policy {d.policy}")
    return controller


def create_constant_push(settings) -> ConstantPushController:
    return ConstantPushController(settings.dribbling.constant_vx_mm_s)


def create_linear_push(settings) -> LinearPushController:
    return LinearPushController(settings.behaviour)


def create_alignment_push(settings) -> AlignmentPushController:
    return AlignmentPushController()
