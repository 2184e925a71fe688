"""The robot calibration and the reality-gap sections of the configuration (schemas only: robot floor).

A robot calibration says how one robot (or one simulator profile) differs from the nominal simulator. It is the
configuration section `calibration`: the nominal robot's values are in dribble/conf/defaults.yaml, and a robot's
file `calibration/robots/<name>.yaml` overrides what was measured on it, selected like any robot overlay with
`--robot NAME` (B-Human's Config/Robots/<name>/). Every value is *relative to the reference simulator calibration*
named in `reference` (the nominal pybullet world): a speed scale of 0.85 means the robot achieves 85 % of what the
nominal simulated robot achieves for the same request.

- `compensation` (section): whether the behaviour compensates the configured calibration (calibration/
  compensation.py: walk request correction, foot selector, ball filter, latency look-ahead, FLC gains);
- `sim_gap` (section): the simulator *playing* a physical robot (calibration/play/: request delay and speed
  scale of the walk); set by a profile overlay, never on a robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

from dribble.core.configloader import param
from dribble.core.nao_model import JOINT_NAMES


@dataclass(frozen=True)
class WalkCalibration:
    speed_scale: tuple[float, float, float] = param(gt=0.0, hi=2.0,
                                                    doc="achieved/requested factor for vx, vy, vtheta")
    speed_bias_x_mm_s: float = param(lo=-200.0, hi=200.0, unit="mm/s", doc="achieved - scale*requested, forward")
    speed_bias_y_mm_s: float = param(lo=-200.0, hi=200.0, unit="mm/s", doc="same, sideways")
    speed_bias_theta_deg_s: float = param(lo=-90.0, hi=90.0, unit="deg/s", doc="same, turning")
    request_latency_ms: float = param(lo=0.0, hi=2000.0, unit="ms", doc="extra delay from request to motion")


@dataclass(frozen=True)
class FootSelectorCalibration:
    shift_offset_mm: float = param(lo=-100.0, hi=100.0, unit="mm", doc="added to foot_selector.shift_mm")
    hysteresis_offset_deg: float = param(lo=-45.0, hi=45.0, unit="deg", doc="added to foot_selector.hysteresis_deg")


@dataclass(frozen=True)
class FlcCalibration:
    vy_gain_scale: float = param(gt=0.0, hi=5.0, doc="multiplies the alignment controller's vy output")
    vtheta_gain_scale: float = param(gt=0.0, hi=5.0, doc="multiplies the alignment controller's vtheta output")


@dataclass(frozen=True)
class PerceptCalibration:
    ball_noise_scale: float = param(gt=0.0, hi=20.0, doc="ball percept noise / reference noise (distance, bearing)")
    pose_noise_scale: float = param(gt=0.0, hi=20.0, doc="self-localisation noise / reference noise")
    latency_ms: float = param(lo=-500.0, hi=1000.0, unit="ms", doc="extra percept latency over the reference")


@dataclass(frozen=True)
class BallCalibration:
    deceleration_m_s2: float | None = param(gt=0.0, hi=5.0, unit="m/s^2",
                                            doc="free-rolling ball deceleration on the robot's carpet; null: the "
                                                "configured ball profile's (the reference carpet)")


@dataclass(frozen=True)
class Provenance:
    source: str = param(doc="how the values were obtained (hand-set, dribble calibrate ...)")
    logs: tuple[str, ...] = param(doc="logs the values were fitted from")
    segments: tuple[str, ...] = param(doc="log segments used by each fit")
    fits: tuple[str, ...] = param(doc="each fitted value with its 95 % interval and residual")


@dataclass(frozen=True)
class RobotCalibration:
    calibration_of: str = param(doc="robot or simulator profile this calibration describes")
    reference: str = param(doc="the simulator calibration the values are relative to (calibration/*.yaml)")
    walk: WalkCalibration
    joint_offsets_deg: Mapping[str, float] = param(unit="deg", doc="measured joint zero offsets by joint name")
    foot_selector: FootSelectorCalibration
    flc: FlcCalibration
    percept: PerceptCalibration
    ball: BallCalibration
    provenance: Provenance

    def validate(self) -> str | None:
        unknown = sorted(set(self.joint_offsets_deg) - set(JOINT_NAMES))
        if unknown:
            return f"joint_offsets_deg: unknown joint(s) {', '.join(unknown)}"
        bad = [k for k, v in self.joint_offsets_deg.items() if abs(v) > 10.0]
        if bad:
            return f"joint_offsets_deg: offsets beyond 10 deg for {', '.join(bad)}"
        return None

    def changes_behaviour(self, reference_deceleration_m_s2: float) -> bool:
        """Whether compensating this calibration changes anything (False for the nominal robot: every scale 1,
        every offset, bias and latency 0, the reference ball: no deceleration of its own or the configured one)."""
        w, fs, g = self.walk, self.foot_selector, self.flc
        return (any(s != 1.0 for s in w.speed_scale)
                or any(v != 0.0 for v in (w.speed_bias_x_mm_s, w.speed_bias_y_mm_s, w.speed_bias_theta_deg_s,
                                          w.request_latency_ms, fs.shift_offset_mm, fs.hysteresis_offset_deg))
                or g.vy_gain_scale != 1.0 or g.vtheta_gain_scale != 1.0
                or (self.ball.deceleration_m_s2 is not None
                    and not math.isclose(self.ball.deceleration_m_s2, reference_deceleration_m_s2, rel_tol=1e-12)))


@dataclass(frozen=True)
class CompensationSettings:
    """The behaviour compensating the configured robot calibration (calibration/compensation.py)."""

    enabled: bool = param(doc="compensate the `calibration` section (no effect for the nominal robot)")
    latency_lookahead: bool = param(doc="look ahead over the calibration's walk request latency")


@dataclass(frozen=True)
class RealityGapSettings:
    """The simulator playing a physical robot (calibration/play/gap_engine.py); off on every real robot."""

    enabled: bool = param(doc="apply the perturbations (false: the simulator is the nominal robot)")
    walk_speed_scale: tuple[float, float, float] = param(lo=0.0, hi=2.0,
                                                         doc="achieved/requested speed factor for vx, vy, vtheta")
    request_latency_ms: float = param(lo=0.0, hi=2000.0, unit="ms", doc="extra delay of every motion request")
