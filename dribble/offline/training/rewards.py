"""Rewards R1 and R2 of the ball-pushing problem, and the terminal reward of a failing episode.

Failing endings (the ball leaves the field when `episode.end_on_ball_out`, the robot or the ball leaves the
carpet, the timeout, a fall) get the terminal reward `failure_reward`, chosen so that **no failing episode can
return more than a successful one** (undiscounted total reward, the `total_reward` of every episode), whatever
happened before:

    every per-step reward r lies in [r_lo, r_hi] (`reward_bounds`); an episode has at most N steps (the timeout
    over the agent period, + 1). A successful episode returns at least min(r_lo, N·r_lo); a failing one at most
    N·max(r_hi, 0) + P. So P = min(r_lo, N·r_lo) − N·max(r_hi, 0) is the largest terminal reward that keeps
    every failure at or below every success (less a margin of 1e-9·N·(|r_lo| + |r_hi|) for the rounding of a
    sum of N floats).

R1's bounds need a bounded ρ: while an episode runs both robot and ball are on the carpet (field + border;
leaving it ends the episode), so ρ is at most the carpet's diagonal, and R1 uses ρ clipped to that (a no-op for
any true distance; only a wrong estimate could exceed it). vx ≥ the model's vx_min (the agent's requests are
clipped to it). R2's magnitudes are its bounds.
"""

from __future__ import annotations

import math

from behaviour.rl.models import RewardSpec


def reward_r1_time_to_ball(rho: float, vx: float) -> float:
    """Eq. (6), R1 = −ρ / vx: minus the predicted time (s) for the robot to reach the ball (ρ mm, vx mm/s)."""
    return -rho / max(vx, 1e-6)


def reward_r2_interval(rho: float, vx: float, spec: RewardSpec) -> float:
    """Eq. (7), R2: r_lost if ρ > ρ_th (ball lost); r_fast if ρ ≤ ρ_th and vx ≥ v_th; r_slow otherwise."""
    if rho > spec.rho_th_mm:
        return spec.r_lost
    if vx >= spec.v_th_mm_s:
        return spec.r_fast
    return spec.r_slow


def reward(spec: RewardSpec, rho: float, vx: float, rho_max_mm: float = math.inf) -> float:
    """The per-step reward; ρ is clipped to `rho_max_mm` (the carpet's diagonal: see the module docstring)."""
    rho = min(rho, rho_max_mm)
    if spec.kind == "time_to_ball":
        return reward_r1_time_to_ball(rho, vx)
    return reward_r2_interval(rho, vx, spec)


def reward_bounds(spec: RewardSpec, rho_max_mm: float, vx_min_mm_s: float) -> tuple[float, float]:
    """(r_lo, r_hi): every per-step reward with 0 ≤ ρ ≤ rho_max and vx ≥ vx_min lies in between."""
    if spec.kind == "time_to_ball":
        return reward_r1_time_to_ball(rho_max_mm, vx_min_mm_s), 0.0
    levels = (spec.r_lost, spec.r_fast, spec.r_slow)
    return min(levels), max(levels)


def failure_reward(spec: RewardSpec, horizon_steps: int, rho_max_mm: float, vx_min_mm_s: float) -> float:
    """P: the terminal reward of a failing episode, P = min(r_lo, N·r_lo) − N·max(r_hi, 0) (module docstring)."""
    if horizon_steps < 1:
        raise ValueError(f"horizon must be at least one step, got {horizon_steps}")
    lo, hi = reward_bounds(spec, rho_max_mm, vx_min_mm_s)
    n = horizon_steps
    rounding = 1e-9 * n * (abs(lo) + abs(hi))   # a sum of n floats may round past the exact bound
    return min(lo, n * lo) - n * max(hi, 0.0) - rounding
