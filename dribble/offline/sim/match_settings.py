"""The set-up of `dribble sim match` (dribble/offline/sim/match.yaml): where the robot and the ball start, the
opponent goalkeeper, and the simulated referee's rules (dribble/offline/sim/referee.py). Field frame, mm."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from dribble.core.configloader import load_file, param

SIM_DIR = Path(__file__).resolve().parent
DEFAULT_MATCH_SETUP = SIM_DIR / "match.yaml"
DEFAULT_MATCH_SCRIPT = SIM_DIR / "match_script.yaml"


@dataclass(frozen=True)
class PoseSpec:
    x_mm: float = param(lo=-20000.0, hi=20000.0, unit="mm")
    y_mm: float = param(lo=-20000.0, hi=20000.0, unit="mm")
    theta_deg: float = param(lo=-180.0, hi=180.0, unit="deg")


@dataclass(frozen=True)
class RefereeSettings:
    goal_area_depth_mm: float = param(gt=0.0, hi=5000.0, unit="mm", doc="goal line to the goal area's front line")
    goal_area_half_width_mm: float = param(gt=0.0, hi=5000.0, unit="mm")
    ready_settled_s: float = param(gt=0.0, hi=60.0, unit="s",
                                   doc="READY -> SET once the robot has not moved for this long")
    settled_motion_mm: float = param(gt=0.0, hi=1000.0, unit="mm", doc="a pose change beyond this is moving ...")
    settled_motion_deg: float = param(gt=0.0, hi=90.0, unit="deg", doc="... or beyond this")
    set_to_playing_s: float = param(gt=0.0, hi=60.0, unit="s", doc="SET -> PLAYING (the whistle) after this long")
    fallen_tilt_deg: float = param(gt=0.0, hi=90.0, unit="deg", doc="torso tilt beyond this: fallen")
    fallen_penalty_after_s: float = param(gt=0.0, hi=600.0, unit="s",
                                          doc="fallen this long: penalised (fallen/inactive)")
    penalty_s: float = param(gt=0.0, hi=600.0, unit="s", doc="penalty time of the referee's penalties")
    penalty_increment_s: float = param(lo=0.0, hi=600.0, unit="s",
                                       doc="added per earlier incremental penalty of the team (leaving the field)")
    pickup_delay_s: float = param(lo=0.0, hi=60.0, unit="s",
                                  doc="a penalised robot is carried to the re-entry position this long after")
    after_finished_s: float = param(gt=0.0, hi=60.0, unit="s",
                                    doc="the run goes on this long after FINISHED (the robot sits down)")


@dataclass(frozen=True)
class SimMatchSettings:
    start: PoseSpec
    ball_start_x_mm: float = param(lo=-20000.0, hi=20000.0, unit="mm")
    ball_start_y_mm: float = param(lo=-20000.0, hi=20000.0, unit="mm")
    goalkeeper: PoseSpec
    gamecontroller_phase_ms: float = param(lo=0.0, hi=500.0, unit="ms",
                                           doc="the GameController's first packet this long after the start")
    referee: RefereeSettings


def load_match_setup(path: str | Path = DEFAULT_MATCH_SETUP) -> SimMatchSettings:
    return load_file(SimMatchSettings, path, role="simulated match set-up")
