"""Dribbling scenes as data (`scenes.yaml`): start poses and timeouts, on the configured field (`field`).

A scene succeeds when the ball crosses the opponent goal line between the posts; it fails when the ball leaves the
field (over a touch line, or over a goal line outside the posts) or at its timeout. The target ⊕ is the opponent
goal centre of the field (`FieldGeometry.opponent_goal_mm`). One scenes file serves the validation, the FLC
comparison, training and tuning.

Runs that vary: every validation run and training episode starts from its scene jittered within the ranges of
the file's `jitter` block (`jittered(spec, seed, jitter)`): robot and ball positions uniform within ±xy mm on
each axis, the robot heading within ±θ — drawn from a generator of its own seeded by the run's seed, so the noise
streams of the simulator stay as they were and a run is reproduced from its seed alone.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Optional

import numpy as np

from dribble.core.configloader import load_file, param
from dribble.core.errors import ConfigError
from dribble.core.field import FieldGeometry

SCENES_FILE = Path(__file__).resolve().parent / "scenes.yaml"


@dataclass(frozen=True)
class SceneSpec:
    """Start of a scene, field frame: robot sole midpoint and heading, ball centre; and its timeout."""

    robot_x_mm: float = param(unit="mm")
    robot_y_mm: float = param(unit="mm")
    robot_theta_deg: float = param(lo=-180.0, hi=180.0, unit="deg")
    ball_x_mm: float = param(unit="mm")
    ball_y_mm: float = param(unit="mm")
    timeout_s: float = param(gt=0.0, hi=3600.0, unit="s")

    @property
    def robot_theta(self) -> float:
        return math.radians(self.robot_theta_deg)


@dataclass(frozen=True)
class IndexSettings:
    """Parameters of the performance indices computed over a scene run or an episode."""

    fault_rho_mm: float = param(gt=0.0, hi=10000.0, unit="mm",
                                doc="% faults: share of the time with the robot-ball distance rho above this")


@dataclass(frozen=True)
class JitterSettings:
    """Start jitter of validation runs and training episodes (uniform, per run, seeded by the run's seed)."""

    robot_xy_mm: float = param(lo=0.0, hi=1000.0, unit="mm", doc="robot start x and y within +- this")
    robot_theta_deg: float = param(lo=0.0, hi=180.0, unit="deg", doc="robot start heading within +- this")
    ball_xy_mm: float = param(lo=0.0, hi=1000.0, unit="mm", doc="ball start x and y within +- this")


@dataclass(frozen=True)
class ReferenceWalkSettings:
    """t_walk's reference walk (dribble/offline/scenes/reference_walk.py): the dribbling behaviour behind a ghost
    ball that an ideal push keeps `lead_mm` ahead of the robot."""

    lead_mm: float = param(gt=0.0, hi=1000.0, unit="mm",
                           doc="robot centre to ghost-ball centre when the ghost is pushed")


@dataclass(frozen=True)
class ScenesFile:
    indices: IndexSettings
    jitter: JitterSettings
    reference_walk: ReferenceWalkSettings
    scenes: Mapping[str, SceneSpec] = param()

    def scene(self, name: str) -> SceneSpec:
        key = name if name in self.scenes else f"scene{name}"
        if key not in self.scenes:
            raise ConfigError(f"unknown scene '{name}' (known: {', '.join(self.scenes)})")
        return self.scenes[key]

    def scene_name(self, name: str) -> str:
        return name if name in self.scenes else f"scene{name}"


def load_scenes(path: Path = SCENES_FILE) -> ScenesFile:
    return load_file(ScenesFile, path, role="scenes file")


JITTER_STREAM = 0x4A17   # seeds the jitter generator together with the run's seed


def jittered(spec: SceneSpec, seed: int, jitter: JitterSettings) -> SceneSpec:
    """`spec` with its start jittered (uniform within the ranges of `jitter`), reproducible from `seed`."""
    if jitter.robot_xy_mm == 0.0 and jitter.robot_theta_deg == 0.0 and jitter.ball_xy_mm == 0.0:
        return spec
    u = np.random.default_rng(np.random.SeedSequence([int(seed), JITTER_STREAM])).uniform(-1.0, 1.0, size=5)
    theta = math.remainder(spec.robot_theta_deg + jitter.robot_theta_deg * u[2], 360.0)
    return dataclasses.replace(spec, robot_x_mm=spec.robot_x_mm + jitter.robot_xy_mm * u[0],
                               robot_y_mm=spec.robot_y_mm + jitter.robot_xy_mm * u[1], robot_theta_deg=theta,
                               ball_x_mm=spec.ball_x_mm + jitter.ball_xy_mm * u[3],
                               ball_y_mm=spec.ball_y_mm + jitter.ball_xy_mm * u[4])


NO_JITTER = JitterSettings(robot_xy_mm=0.0, robot_theta_deg=0.0, ball_xy_mm=0.0)


def scene_outcome(field: FieldGeometry, ball_x: float, ball_y: float, t_s: float, timeout_s: float) -> Optional[str]:
    """None while the scene runs; else 'goal', 'ball_out' or 'timeout'."""
    outcome = field.outcome(ball_x, ball_y)
    if outcome is not None:
        return outcome
    if t_s >= timeout_s:
        return "timeout"
    return None
