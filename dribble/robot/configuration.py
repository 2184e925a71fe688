"""The project's configuration: the root schema and its search path.

Search path, first hit wins per key (as B-Human's Settings: robot before location before scenario before defaults):

    1. --config FILE overlays, the last one given first
    2. calibration/robots/<robot>.yaml  (--robot NAME: the robot's calibration and overrides; "Default" has none)
    3. dribble/conf/locations/<location>.yaml  (--location NAME: the field, ...; "Default" has none)
    4. dribble/conf/scenarios/<scenario>.yaml  (--scenario NAME: task-specific settings; "Default" has none)
    5. dribble/conf/defaults.yaml               (every key, with its default value)

Each section's schema is a frozen dataclass owned by the package that uses it; this module only assembles them.
All of them are schema-only modules, so checking a configuration never loads a backend, the simulator or tools.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from behaviour.behaviour_settings import BehaviourSettings
from behaviour.cognition_settings import CognitionSettings
from behaviour.dribbling_settings import DribblingSettings
from behaviour.match_settings import MatchSettings
from calibration.schema import CompensationSettings, RealityGapSettings, RobotCalibration
from dribble.core.ball import BallSettings
from dribble.core.configloader import Layer, Merged, build, merge_layers, param, read_layer
from dribble.core.errors import ConfigError
from dribble.core.field import FieldGeometry
from dribble.core.paths import CALIBRATION_DIR, CONF_DIR
from dribble.robot.loop.loop_settings import LoopSettings
from hal.backend_settings import BackendSettings
from hal.gamecontroller_settings import GameControllerSettings
from hal.safety_settings import SafetySettings
from motion.motion_settings import MotionSettings

ROBOTS_DIR = CALIBRATION_DIR / "robots"
DEFAULT = "Default"


@dataclass(frozen=True)
class BundleSettings:
    """Deploy bundles (dribble/robot/bundle; deploy/README.md)."""

    trusted_keys_file: str = param(
        doc='OpenSSH ed25519 public keys (one per line) whose signature a bundle must carry (dribble bundle verify, '
            'run --bundle); "" = none configured: a signature is then not required in the simulator, and the robot '
            'backends (lola, can) refuse every bundle')


@dataclass(frozen=True)
class Settings:
    """The whole configuration."""

    loop: LoopSettings
    safety: SafetySettings
    backend: BackendSettings
    motion: MotionSettings
    cognition: CognitionSettings
    gamecontroller: GameControllerSettings
    match: MatchSettings
    behaviour: BehaviourSettings
    dribbling: DribblingSettings
    field: FieldGeometry
    ball: BallSettings
    calibration: RobotCalibration
    compensation: CompensationSettings
    sim_gap: RealityGapSettings
    bundle: BundleSettings


@dataclass(frozen=True)
class LoadedSettings:
    settings: Settings
    merged: Merged
    search_path: tuple[str, ...]


def _overlay_dirs(conf_dir: Path, robots_dir: Path) -> tuple[tuple[str, Path], ...]:
    return (("robot", robots_dir), ("location", conf_dir / "locations"), ("scenario", conf_dir / "scenarios"))


def search_path(robot: str = DEFAULT, location: str = DEFAULT, scenario: str = DEFAULT,
                extra: Sequence[str | Path] = (), conf_dir: Path = CONF_DIR,
                robots_dir: Path = ROBOTS_DIR) -> list[tuple[Path, str]]:
    """The files to read, highest priority first, with the reason each is read."""
    files: list[tuple[Path, str]] = [(Path(p), "given by --config") for p in reversed(list(extra))]
    names = {"robot": robot, "location": location, "scenario": scenario}
    for kind, folder in _overlay_dirs(conf_dir, robots_dir):
        name = names[kind]
        if name == DEFAULT:
            continue
        if not name or "/" in name or name.startswith("."):
            raise ConfigError(f"invalid {kind} name {name!r}: expected a plain name")
        path = folder / f"{name}.yaml"
        if not path.is_file():
            known = sorted(p.stem for p in folder.glob("*.yaml"))
            raise ConfigError(f"{path}: file not found (no {kind} named '{name}'; known: {', '.join(known) or 'none'})")
        files.append((path, f"{kind} '{name}'"))
    files.append((conf_dir / "defaults.yaml", "defaults"))
    return files


def load_settings(robot: str = DEFAULT, location: str = DEFAULT, scenario: str = DEFAULT,
                  extra: Sequence[str | Path] = (), conf_dir: Path = CONF_DIR,
                  robots_dir: Path = ROBOTS_DIR) -> LoadedSettings:
    """Read the search path and build the typed settings; every problem is one ConfigError naming file and key."""
    paths = search_path(robot, location, scenario, extra, conf_dir, robots_dir)
    layers: list[Layer] = [read_layer(p, why) for p, why in paths]
    merged = merge_layers(layers)
    settings = with_speed_range(build(Settings, merged))
    return LoadedSettings(settings, merged, tuple(str(p) for p, _ in paths))


def with_speed_range(settings: Settings) -> Settings:
    """The settings with the alignment's speed maxima of `behaviour.speed_range`: 'walk' takes them from the walk's
    configured maxima (one definition: `motion.walking.max_speed_*`), 'paper' keeps `behaviour.limits`."""
    b = settings.behaviour
    if b.speed_range != "walk":
        return settings
    w = settings.motion.walking
    limits = dataclasses.replace(b.limits, vx_max_mm_s=w.max_speed_forward_mm_s, vy_max_mm_s=w.max_speed_side_mm_s,
                                 vtheta_max_deg_s=w.max_speed_turn_deg_s)
    return dataclasses.replace(settings, behaviour=dataclasses.replace(b, limits=limits))
