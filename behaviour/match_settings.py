"""Configuration schema of the match behaviour (section `match` of dribble/conf/defaults.yaml): what the robot does in
each game state of the SPL GameController (behaviour/game_states.py). Field frame: x towards the opponent goal."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from dribble.core.configloader import param


@dataclass(frozen=True)
class FieldPose:
    x_mm: float = param(lo=-20000.0, hi=20000.0, unit="mm")
    y_mm: float = param(lo=-20000.0, hi=20000.0, unit="mm")
    theta_deg: float = param(lo=-180.0, hi=180.0, unit="deg")


@dataclass(frozen=True)
class ReadySettings:
    """READY: the kick-off position to walk to, per kick-off side (inside the own half; the kicking team may be in
    the centre circle, the other team must stay outside it)."""

    our_kick_off: FieldPose
    their_kick_off: FieldPose


@dataclass(frozen=True)
class WalkToPoseSettings:
    """Walking to a field pose (behaviour/walk_to_pose.py): turn toward the target and walk while far from it, walk
    omnidirectionally and turn to the target heading when near it."""

    vx_max_mm_s: float = param(gt=0.0, hi=500.0, unit="mm/s")
    vx_back_mm_s: float = param(lo=0.0, hi=500.0, unit="mm/s", doc="fastest backward walk")
    vy_max_mm_s: float = param(gt=0.0, hi=500.0, unit="mm/s")
    vtheta_max_deg_s: float = param(gt=0.0, hi=360.0, unit="deg/s")
    k_xy_per_s: float = param(gt=0.0, hi=20.0, unit="1/s", doc="speed per mm of remaining distance when near")
    k_theta_per_s: float = param(gt=0.0, hi=20.0, unit="1/s", doc="turn rate per rad of heading error")
    turn_first_deg: float = param(gt=0.0, hi=180.0, unit="deg",
                                  doc="far from the target with a larger bearing: turn on the spot first")
    near_mm: float = param(gt=0.0, hi=5000.0, unit="mm", doc="closer than this: omnidirectional, target heading")
    arrive_mm: float = param(gt=0.0, hi=2000.0, unit="mm", doc="arrived (stand) within this distance ...")
    arrive_deg: float = param(gt=0.0, hi=180.0, unit="deg", doc="... and this heading error")
    leave_mm: float = param(gt=0.0, hi=5000.0, unit="mm", doc="walk again once farther than this (hysteresis)")

    def validate(self) -> str | None:
        if self.leave_mm < self.arrive_mm:
            return "leave_mm must be at least arrive_mm (hysteresis)"
        if self.near_mm < self.leave_mm:
            return "near_mm must be at least leave_mm"
        return None


@dataclass(frozen=True)
class ReentrySettings:
    """Where a robot comes back from a penalty (the rules' re-entry position): on the line through the own penalty
    mark, `beyond_touchline_mm` outside the touch line on the side it was on, facing into the field."""

    own_penalty_mark_from_goal_line_mm: float = param(gt=0.0, hi=10000.0, unit="mm")
    beyond_touchline_mm: float = param(lo=0.0, hi=2000.0, unit="mm")
    std_xy_mm: float = param(gt=0.0, hi=5000.0, unit="mm", doc="the pose filter's uncertainty of that position")
    std_theta_deg: float = param(gt=0.0, hi=180.0, unit="deg")


@dataclass(frozen=True)
class RestrictionSettings:
    """Kick-off and set-play restrictions at the level a single dribbler needs."""

    ball_moved_mm: float = param(gt=0.0, hi=5000.0, unit="mm",
                                 doc="their kick-off or set play ends when the ball moved this far")
    keep_away_mm: float = param(lo=0.0, hi=5000.0, unit="mm",
                                doc="while the ball is not free, step away when closer to it than this")
    keep_away_release_mm: float = param(lo=0.0, hi=5000.0, unit="mm",
                                        doc="once stepping away, go on until farther than this (hysteresis)")
    keep_away_speed_mm_s: float = param(gt=0.0, hi=500.0, unit="mm/s")

    def validate(self) -> str | None:
        if self.keep_away_release_mm < self.keep_away_mm:
            return "keep_away_release_mm must be at least keep_away_mm (hysteresis)"
        return None


@dataclass(frozen=True)
class SearchSettings:
    """PLAYING with the ball lost (e.g. back from a penalty): walk to where it was last seen (field frame) before
    the dribbling behaviour's own search (stop, sweep the head, turn) takes over near that place."""

    walk_after_s: float = param(lo=0.0, hi=600.0, unit="s", doc="lost this long: walk to where it was last seen")
    near_mm: float = param(gt=0.0, hi=10000.0, unit="mm", doc="closer than this to that place: search there")


@dataclass(frozen=True)
class MatchSettings:
    without_gamecontroller: Literal["stand", "play"] = param(
        doc="no valid packet for gamecontroller.timeout_ms (or none yet): stand (as in INITIAL), or play (a test "
            "set-up without a GameController: PLAYING, ball free)")
    fallen_angle_deg: float = param(gt=0.0, hi=90.0, unit="deg",
                                    doc="torso roll or pitch beyond this: fallen (reported, no walk requests)")
    ready: ReadySettings
    walk: WalkToPoseSettings
    reentry: ReentrySettings
    restrictions: RestrictionSettings
    search: SearchSettings
