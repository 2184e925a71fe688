"""The centre-of-mass trajectory of one step: the 3D linear inverted pendulum (LIPM), one axis at a time.

With the CoM kept at constant height zc and the zero-moment point (ZMP) fixed at p during a step, each horizontal
CoM coordinate obeys

    x''(t) = (g / zc) (x(t) - p)                                  (LIPM dynamics)
    x(t)   = p + A cosh(t / Tc) + B sinh(t / Tc),  Tc = sqrt(zc / g)

The walking engine puts p at the support ankle's ground projection and fits A, B to two boundary conditions: the
CoM starts where it is, x(0) = x0, and ends between the feet, x(T) = x1:

    A = x0 - p
    B = (x1 - p - A cosh(T / Tc)) / sinh(T / Tc)

For a steady gait (x0 and x1 the foot midpoints) this boundary-value solution is symmetric in time, so the CoM
velocity is continuous across support switches. Sideways, the deviation from the straight path x0 -> x1 is the sway
(11.8 mm for T = 0.25 s, zc = 265 mm, 100 mm foot separation); the engine scales it by a sway gain.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

GRAVITY_MM_S2 = 9806.65


def lipm_time_constant(zc_mm: float) -> float:
    """Tc = sqrt(zc / g) in s."""
    return math.sqrt(zc_mm / GRAVITY_MM_S2)


@dataclass(frozen=True, slots=True)
class LipmSegment:
    """x(t) = p + A cosh(t/Tc) + B sinh(t/Tc) for one axis over one step."""

    p: float
    a: float
    b: float
    tc: float

    def position(self, t: float) -> float:
        u = t / self.tc
        return self.p + self.a * math.cosh(u) + self.b * math.sinh(u)

    def velocity(self, t: float) -> float:
        u = t / self.tc
        return (self.a * math.sinh(u) + self.b * math.cosh(u)) / self.tc


def fit_lipm_segment(x0: float, x1: float, p: float, duration_s: float, tc: float) -> LipmSegment:
    """The LIPM solution with x(0) = x0 and x(duration) = x1 around a fixed ZMP p (boundary-value fit)."""
    u = duration_s / tc
    a = x0 - p
    b = (x1 - p - a * math.cosh(u)) / math.sinh(u)
    return LipmSegment(p, a, b, tc)
