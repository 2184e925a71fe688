"""The parameters of `dribble calibrate` (schema of calibration/fit/fit.yaml; every number is defined there, once):
how the walk, ball and percept fits read a log, the bootstrap, the scripted excitation the calibration logs are
recorded with, and where the nominal walk's measured response is kept."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from dribble.core.configloader import load_file, param

DEFAULT_FILE = Path(__file__).with_name("fit.yaml")


@dataclass(frozen=True)
class WalkFitSettings:
    window_s: float = param(gt=0.0, hi=5.0, unit="s", doc="achieved velocity: ground truth differentiated over this")
    max_lag_s: float = param(gt=0.0, hi=5.0, unit="s", doc="lags searched: 0 .. this")
    lag_step_s: float = param(gt=0.0, hi=1.0, unit="s", doc="lag grid step")
    scale_grid: tuple[float, float, float] = param(gt=0.0, hi=5.0, doc="speed scales searched: from, to, step")
    min_excitation_x_mm_s: float = param(gt=0.0, hi=1000.0, unit="mm/s",
                                         doc="request std for vx to be identified")
    min_excitation_y_mm_s: float = param(gt=0.0, hi=1000.0, unit="mm/s", doc="same for vy")
    min_excitation_theta_deg_s: float = param(gt=0.0, hi=360.0, unit="deg/s", doc="same for vtheta")
    min_walk_s: float = param(gt=0.0, hi=600.0, unit="s", doc="walking requested at least this long in all logs")
    sideways_update_steps: int = param(lo=1, hi=4, doc="steps per effective vy update of the walk")

    @property
    def min_excitation(self) -> tuple[float, float, float]:
        """Per axis in internal units (mm/s, mm/s, rad/s)."""
        return (self.min_excitation_x_mm_s, self.min_excitation_y_mm_s, math.radians(self.min_excitation_theta_deg_s))

    def validate(self) -> str | None:
        lo, hi, step = self.scale_grid
        if not lo < hi or step > hi - lo:
            return "scale_grid must be [from, to, step] with from < to and step <= to - from"
        if self.lag_step_s > self.max_lag_s:
            return "lag_step_s must not exceed max_lag_s"
        return None


@dataclass(frozen=True)
class BootstrapSettings:
    block_s: float = param(gt=0.0, hi=60.0, unit="s", doc="moving-block bootstrap: block length")
    samples: int = param(lo=10, hi=100000, doc="bootstrap resamples (95 % percentile intervals)")


@dataclass(frozen=True)
class BallFitSettings:
    speed_mm_s: tuple[float, float] = param(gt=0.0, hi=10000.0, unit="mm/s",
                                            doc="free roll: ball speed within [from, to]")
    min_robot_distance_mm: float = param(lo=0.0, hi=10000.0, unit="mm", doc="free roll: ball this far from the robot")
    min_segment_s: float = param(gt=0.0, hi=60.0, unit="s", doc="free-rolling segments at least this long")

    def validate(self) -> str | None:
        return None if self.speed_mm_s[0] < self.speed_mm_s[1] else "speed_mm_s must be [from, to] with from < to"


@dataclass(frozen=True)
class PerceptFitSettings:
    min_percepts: int = param(lo=2, hi=1000000, doc="ball percepts needed for the noise fit")
    outlier_mads: float = param(gt=0.0, hi=100.0, doc="normalised errors beyond this many robust sigmas ignored")
    latency_percentiles: tuple[float, float] = param(lo=0.0, hi=100.0,
                                                     doc="receipt delay: first (the latency) and last percentile")

    def validate(self) -> str | None:
        a, b = self.latency_percentiles
        return None if a < b else "latency_percentiles must be [first, last] with first < last"


@dataclass(frozen=True)
class ExcitationStep:
    at_s: float = param(lo=0.0, hi=600.0, unit="s", doc="from this time of the log")
    mode: Literal["stand", "walk"] = param(doc="stand | walk")
    vx_mm_s: float = param(lo=-1000.0, hi=1000.0, unit="mm/s")
    vy_mm_s: float = param(lo=-1000.0, hi=1000.0, unit="mm/s")
    vtheta_deg_s: float = param(lo=-360.0, hi=360.0, unit="deg/s")


@dataclass(frozen=True)
class ExcitationSettings:
    """The scripted walk calibration logs are recorded with (calibration/fit/excitation.py)."""

    duration_s: float = param(gt=0.0, hi=600.0, unit="s", doc="log length")
    robot_start_mm: tuple[float, float] = param(lo=-10000.0, hi=10000.0, unit="mm", doc="field frame, facing +x")
    ball_start_mm: tuple[float, float] = param(lo=-10000.0, hi=10000.0, unit="mm", doc="field frame")
    ball_launch_speed_mm_s: float = param(lo=0.0, hi=10000.0, unit="mm/s",
                                          doc="the ball is launched rolling along +x at the first frame")
    schedule: tuple[ExcitationStep, ...] = param(doc="speed steps, in time order")

    def validate(self) -> str | None:
        times = [s.at_s for s in self.schedule]
        if not times or times[0] != 0.0:
            return "schedule must start at at_s 0"
        if any(b <= a for a, b in zip(times, times[1:])):
            return "schedule: at_s must increase from step to step"
        if times[-1] >= self.duration_s:
            return f"schedule: the last step (at {times[-1]:g} s) must start before duration_s {self.duration_s:g}"
        return None


@dataclass(frozen=True)
class AcceptanceSettings:
    """Tolerances of the recovery check: a fit of known perturbations is within these of the truth."""

    speed_scale_rel: float = param(gt=0.0, hi=1.0, doc="|fitted / true − 1| per walk axis")
    latency_ms: float = param(gt=0.0, hi=1000.0, unit="ms", doc="|fitted − true| request latency")
    ball_noise_scale_rel: float = param(gt=0.0, hi=1.0)
    deceleration_rel: float = param(gt=0.0, hi=1.0)
    nominal_speed_scale_rel: float = param(gt=0.0, hi=1.0, doc="a nominal log's scale against 1")


@dataclass(frozen=True)
class NominalWalkSettings:
    file: str = param(doc="the nominal walk's measured response (dribble calibrate nominal-walk)")
    seeds: tuple[int, ...] = param(lo=0, hi=2**31 - 1, doc="noise seeds of the nominal logs it is measured from")

    def validate(self) -> str | None:
        if not self.seeds or len(set(self.seeds)) != len(self.seeds):
            return "seeds: give at least one seed, none repeated"
        return None


@dataclass(frozen=True)
class FitSettings:
    min_log_s: float = param(gt=0.0, hi=3600.0, unit="s", doc="a log needs this much ground truth")
    walk: WalkFitSettings
    bootstrap: BootstrapSettings
    ball: BallFitSettings
    percept: PerceptFitSettings
    excitation: ExcitationSettings
    acceptance: AcceptanceSettings
    nominal_walk: NominalWalkSettings


@functools.lru_cache(maxsize=4)
def load_fit_settings(path: str | Path = DEFAULT_FILE) -> FitSettings:
    return load_file(FitSettings, path, role="calibration fit settings")
