"""Planar poses (x, y in mm, theta in rad) for footsteps and odometry."""

from __future__ import annotations

import math
from dataclasses import dataclass


def normalize_angle(a: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True, slots=True)
class Pose2:
    x: float
    y: float
    theta: float

    def compose(self, other: Pose2) -> Pose2:
        """self (+) other: `other` is given in self's frame."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        return Pose2(self.x + c * other.x - s * other.y, self.y + s * other.x + c * other.y,
                     self.theta + other.theta)

    def relative(self, other: Pose2) -> Pose2:
        """`other` expressed in self's frame (self^-1 (+) other)."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        dx, dy = other.x - self.x, other.y - self.y
        return Pose2(c * dx + s * dy, -s * dx + c * dy, other.theta - self.theta)

    def to_frame(self, x: float, y: float) -> tuple[float, float]:
        """A point given in the parent frame, expressed in self's frame."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        dx, dy = x - self.x, y - self.y
        return (c * dx + s * dy, -s * dx + c * dy)

    def from_frame(self, x: float, y: float) -> tuple[float, float]:
        """A point given in self's frame, expressed in the parent frame."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        return (self.x + c * x - s * y, self.y + s * x + c * y)


def midpoint(a: Pose2, b: Pose2) -> Pose2:
    """The pose between two feet: mean position, mean (unwrapped) heading."""
    return Pose2((a.x + b.x) * 0.5, (a.y + b.y) * 0.5, (a.theta + b.theta) * 0.5)


def interpolate(a: Pose2, b: Pose2, s: float) -> Pose2:
    """Linear interpolation, s in [0, 1] (headings unwrapped)."""
    return Pose2(a.x + (b.x - a.x) * s, a.y + (b.y - a.y) * s, a.theta + (b.theta - a.theta) * s)
