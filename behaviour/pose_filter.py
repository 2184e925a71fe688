"""Robot pose on the field: pose percepts (self-localisation, or a simulator's) fused with odometry.

Between percepts the pose is moved with the odometry delta and its uncertainty grows with the distance walked and
the angle turned; a pose percept (captured at t_c) is moved forward to now with the odometry since t_c and fused
per axis with a scalar Kalman gain. Field frame, mm and rad; time passed in.
"""

from __future__ import annotations

import math
from typing import Sequence

from behaviour.behaviour_settings import PoseFilterSettings
from behaviour.geometry import wrap_angle
from behaviour.odometry_history import OdometryHistory, compose, odometry_delta
from dribble.core.representations import Odometry, RobotPose


class PoseFilter:
    def __init__(self, settings: PoseFilterSettings):
        self.s = settings
        self.history = OdometryHistory()
        self.reset()

    def reset(self) -> None:
        self.pose: tuple[float, float, float] | None = None
        self.var_xy = self.var_th = 0.0
        self.odo: tuple[float, float, float] | None = None
        self.t_ns = 0
        self.history.clear()

    def seed(self, odometry: Odometry, pose: RobotPose) -> None:
        """Forget everything and start from `pose` (its std as the uncertainty), e.g. the re-entry position the
        rules give a robot coming back from a penalty; the next update moves it on with the odometry since."""
        self.reset()
        self.history.add(odometry)
        self.pose = (pose.x, pose.y, wrap_angle(pose.theta))
        self.var_xy, self.var_th = max(pose.std_xy, 1e-3) ** 2, max(pose.std_theta, 1e-6) ** 2
        self.odo, self.t_ns = (odometry.x, odometry.y, odometry.theta), odometry.t_ns

    def update(self, t_ns: int, odometry: Odometry, percepts: Sequence[RobotPose]) -> RobotPose | None:
        """The pose at t_ns, or None before the first pose percept."""
        self.history.add(odometry)
        now = (odometry.x, odometry.y, odometry.theta)
        if self.pose is not None and self.odo is not None:
            d = odometry_delta(self.odo, now)
            self.pose = compose(self.pose, d)
            self.var_xy += (self.s.odometry_std_fraction * math.hypot(d[0], d[1])) ** 2
            self.var_th += (self.s.odometry_theta_std_per_rad * abs(d[2])) ** 2
        self.odo, self.t_ns = now, t_ns
        for p in sorted(percepts, key=lambda q: q.t_ns):
            then = self.history.at(p.t_ns) or now
            z = compose((p.x, p.y, p.theta), odometry_delta(then, now))
            rxy, rth = max(p.std_xy, 1e-3) ** 2, max(p.std_theta, 1e-6) ** 2
            if self.pose is None:
                self.pose, self.var_xy, self.var_th = z, rxy, rth
                continue
            kxy = self.var_xy / (self.var_xy + rxy)
            kth = self.var_th / (self.var_th + rth)
            x = self.pose[0] + kxy * (z[0] - self.pose[0])
            y = self.pose[1] + kxy * (z[1] - self.pose[1])
            th = wrap_angle(self.pose[2] + kth * wrap_angle(z[2] - self.pose[2]))
            self.pose = (x, y, th)
            self.var_xy *= 1.0 - kxy
            self.var_th *= 1.0 - kth
        if self.pose is None:
            return None
        return RobotPose(t_ns=t_ns, x=self.pose[0], y=self.pose[1], theta=self.pose[2],
                         std_xy=max(math.sqrt(self.var_xy), self.s.min_std_xy_mm),
                         std_theta=max(math.sqrt(self.var_th), math.radians(self.s.min_std_theta_deg)))
