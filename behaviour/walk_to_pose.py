"""Walking to a field pose (READY: the kick-off position). Robot code; the pose estimate is passed in.

Far from the target (beyond `near_mm`) the robot faces it: it turns on the spot while the bearing exceeds
`turn_first_deg`, else walks forward at vx_max·cos(bearing) while turning toward it. Near the target it walks
omnidirectionally (speeds proportional to the remaining offset, `k_xy_per_s`) and turns to the target heading.
It has arrived within `arrive_mm` and `arrive_deg` and stands; it walks again beyond `leave_mm` (hysteresis).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from behaviour.geometry import field_to_robot, wrap_angle
from behaviour.match_settings import WalkToPoseSettings


def _clip(v: float, lim: float) -> float:
    return max(-lim, min(lim, v))


@dataclass(frozen=True, slots=True)
class WalkToPoseCommand:
    vx: float
    vy: float
    vtheta: float
    arrived: bool
    distance_mm: float


class WalkToPose:
    def __init__(self, settings: WalkToPoseSettings) -> None:
        self.s = settings
        self.arrived = False

    def reset(self) -> None:
        self.arrived = False

    def step(self, pose: tuple[float, float, float], target: tuple[float, float, float]) -> WalkToPoseCommand:
        """`pose` and `target`: field frame (mm, mm, rad)."""
        s = self.s
        x, y, th = pose
        dx, dy = field_to_robot(target[0], target[1], x, y, th)
        dist = math.hypot(dx, dy)
        dth = wrap_angle(target[2] - th)
        if self.arrived:
            self.arrived = dist <= s.leave_mm and abs(dth) <= 2.0 * math.radians(s.arrive_deg)
        else:
            self.arrived = dist <= s.arrive_mm and abs(dth) <= math.radians(s.arrive_deg)
        if self.arrived:
            return WalkToPoseCommand(0.0, 0.0, 0.0, True, dist)
        vt_max = math.radians(s.vtheta_max_deg_s)
        if dist > s.near_mm:
            bearing = math.atan2(dy, dx)
            vtheta = _clip(s.k_theta_per_s * bearing, vt_max)
            if abs(bearing) > math.radians(s.turn_first_deg):
                return WalkToPoseCommand(0.0, 0.0, vtheta, False, dist)
            return WalkToPoseCommand(s.vx_max_mm_s * math.cos(bearing), 0.0, vtheta, False, dist)
        vx = max(-s.vx_back_mm_s, min(s.vx_max_mm_s, s.k_xy_per_s * dx))
        vy = _clip(s.k_xy_per_s * dy, s.vy_max_mm_s)
        return WalkToPoseCommand(vx, vy, _clip(s.k_theta_per_s * dth, vt_max), False, dist)
