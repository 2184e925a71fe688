"""Dribbling geometry of the paper's Fig. 1(a), in the robot frame (x forward, y left), mm and rad.

Definitions (paper-reconstruction.md §1 [HIGH]):
- ρ  robot–ball distance            ρ = ||b||
- γ  robot–ball angle               γ = atan2(y_b, x_b)
- α  robot–target angle             α = atan2(y_t, x_t)
- ψ  ball–target distance           ψ = ||t − b||
- β  robot–target–ball angle        interior angle at the target between T→R and T→B,
                                     β = acos(<t, t − b> / (|t| |t − b|)), negative when the ball lies clockwise
                                     of the target as seen from the robot (the authors' mov.c: "atan2(b) < atan2(t)";
                                     here decided by the sign of the cross product t × b so that it is also right
                                     when the two bearings straddle ±180°)
- φ  robot–ball–target complementary angle   φ = wrap(α − β − γ); φ = 0 when robot, ball and target are collinear
                                     with the ball in between, and |φ| = 180° − ∠RBT.

The ball may be replaced by the virtual ball V (Eq. 3–5, `behaviour.foot_selector`): the functions take any point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def wrap_angle(a: float) -> float:
    """Wrap an angle to [−π, π)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True, slots=True)
class DribbleGeometry:
    """The Fig. 1(a) variables for one ball (or virtual ball) and target, robot frame."""

    rho: float    # mm
    gamma: float  # rad
    phi: float    # rad
    alpha: float  # rad
    psi: float    # mm
    beta: float   # rad


def robot_target_ball_angle(bx: float, by: float, tx: float, ty: float) -> float:
    """β: signed interior angle at the target between T→R and T→B (robot frame, rad)."""
    dx, dy = tx - bx, ty - by
    nt = math.hypot(tx, ty)
    nd = math.hypot(dx, dy)
    if nt == 0.0 or nd == 0.0:
        return 0.0
    c = (tx * dx + ty * dy) / (nt * nd)
    beta = math.acos(max(-1.0, min(1.0, c)))
    # ball clockwise of the target as seen from the robot <=> t × b < 0 ... mov.c: atan2(b) < atan2(t) -> negative
    cross_tb = tx * by - ty * bx
    return -beta if cross_tb < 0.0 else beta


def dribble_geometry(bx: float, by: float, tx: float, ty: float) -> DribbleGeometry:
    """ρ, γ, φ, α, ψ, β of Fig. 1(a) from a ball point b and the target t, both in the robot frame (mm)."""
    rho = math.hypot(bx, by)
    gamma = math.atan2(by, bx)
    alpha = math.atan2(ty, tx)
    psi = math.hypot(tx - bx, ty - by)
    beta = robot_target_ball_angle(bx, by, tx, ty)
    phi = wrap_angle(wrap_angle(alpha - gamma) - beta)
    return DribbleGeometry(rho=rho, gamma=gamma, phi=phi, alpha=alpha, psi=psi, beta=beta)


def field_to_robot(px: float, py: float, rx: float, ry: float, rtheta: float) -> tuple[float, float]:
    """A field-frame point (mm) in the frame of a robot at field pose (rx, ry, rtheta)."""
    dx, dy = px - rx, py - ry
    c, s = math.cos(rtheta), math.sin(rtheta)
    return (c * dx + s * dy, -s * dx + c * dy)


def robot_to_field(px: float, py: float, rx: float, ry: float, rtheta: float) -> tuple[float, float]:
    """A robot-frame point (mm) in the field frame, for a robot at field pose (rx, ry, rtheta)."""
    c, s = math.cos(rtheta), math.sin(rtheta)
    return (rx + c * px - s * py, ry + s * px + c * py)
