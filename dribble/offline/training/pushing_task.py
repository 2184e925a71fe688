"""The 1-D ball-pushing training task (paper Fig. 1b, scene 1 of Fig. 3), independent of the simulator.

The robot starts behind the ball, aligned with the target; the alignment controllers hold vy and vθ; the agent
sets vx. Success: the robot crosses the opponent goal line (the paper's terminal state). Failures: the ball
leaves the field (only with `episode.end_on_ball_out`, training.yaml, off by default: the paper has no such
ending), the robot or
the ball leaves the carpet (field + border: nothing is reachable beyond), the timeout passes, or the robot falls
(pybullet). A failing episode ends with the terminal reward `failure_reward` (dribble/offline/training/rewards.py),
so that no failing episode returns more than a successful one.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Optional

from dribble.core.field import FieldGeometry

SUCCESS = "robot_crossed_goal_line"


@dataclass(frozen=True)
class PushingTask:
    field: FieldGeometry
    target: tuple[float, float]
    timeout_s: float
    rho_fault_mm: float           # % faults threshold (scenes.yaml `indices.fault_rho_mm`)
    end_on_ball_out: bool         # training.yaml episode.end_on_ball_out

    @classmethod
    def on(cls, settings, scenes, timeout_s: float, end_on_ball_out: bool) -> "PushingTask":
        """The task on the configured field, towards its opponent goal, with the scenes file's fault threshold."""
        return cls(settings.field, settings.field.opponent_goal_mm, timeout_s, scenes.indices.fault_rho_mm,
                   end_on_ball_out)

    @property
    def carpet_half_mm(self) -> tuple[float, float]:
        f = self.field
        return f.half_length_mm + f.border_mm, f.half_width_mm + f.border_mm

    @property
    def rho_max_mm(self) -> float:
        """The largest robot–ball distance while an episode runs (both on the carpet): its diagonal."""
        hx, hy = self.carpet_half_mm
        return math.hypot(2.0 * hx, 2.0 * hy)

    def horizon_steps(self, period_s: float) -> int:
        """The most agent decisions an episode can have (one at the start and one every period to the timeout)."""
        return int(math.ceil(self.timeout_s / period_s)) + 1

    def end_reason(self, t_s: float, robot_x: float, robot_y: float, ball_x: float, ball_y: float) -> Optional[str]:
        f = self.field
        if robot_x >= f.half_length_mm:
            return SUCCESS
        hx, hy = self.carpet_half_mm
        if abs(robot_x) > hx or abs(robot_y) > hy:
            return "robot_off_carpet"
        if abs(ball_x) > hx or abs(ball_y) > hy:
            return "ball_off_carpet"
        if self.end_on_ball_out and (abs(ball_y) >= f.half_width_mm or ball_x <= -f.half_length_mm or (
                ball_x >= f.half_length_mm and abs(ball_y) > f.goal_half_width_mm)):
            return "ball_out"
        if t_s >= self.timeout_s:
            return "timeout"
        return None

    @staticmethod
    def success(reason: str) -> bool:
        return reason == SUCCESS


def training_settings(settings):
    """The dribbling cognition set up for the 1-D task: always pushing (FLC holds vy, vθ; the agent sets vx)."""
    return dataclasses.replace(settings, dribbling=dataclasses.replace(settings.dribbling, mode="push_only"))
