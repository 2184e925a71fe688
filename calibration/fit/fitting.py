"""What logs identify: walk speed scale, bias and latency per axis, ball deceleration, ball percept noise and latency.

Every parameter of these fits is in calibration/fit/fit.yaml (schema fit_settings.py), passed in as `cfg`.

Walk: the achieved robot-frame velocity (ground truth differentiated over a window W) against a model of the
walk — the request delayed by L, scaled by s, ramped as the walking engine ramps it (speed changes only at step
boundaries, by the per-step accel/decel limits; sideways once per two steps) and smoothed with the same window —
plus a bias b, on a grid of L and s (refined by a parabola); the least residual wins (a least-squares
cross-correlation through the walk's ramp). Confidence intervals: moving-block bootstrap
(seeded). Values relative to the nominal simulator: the same fit of a baseline log (or, without one, the nominal
walk's measured response, calibration/fit/nominal_walk.py) is divided out / subtracted. The walk's request
latency is one number for all axes (one delay from request to motion): the axes' relative latencies are pooled
(`pooled_latency`).
Ball: free-rolling segments (speed in a range, away from the robot) fitted with a straight line v(t).
Percepts: distance and bearing errors against ground truth at capture time, normalised by the reference
simulator's noise model; latency from capture to the cognition frame that received the percept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from calibration.fit.fit_settings import FitSettings
from calibration.fit.logdata import CalibrationLogError, LogSeries

AXES = ("vx", "vy", "vtheta")


@dataclass(frozen=True)
class Estimate:
    value: float
    ci95: tuple[float, float]
    residual_rms: float
    n: int

    def as_dict(self) -> dict:
        return {"value": self.value, "ci95": list(self.ci95), "residual_rms": self.residual_rms, "n": self.n}


@dataclass(frozen=True)
class AxisFit:
    axis: str
    scale: Estimate
    bias: Estimate
    lag_ms: Estimate


@dataclass(frozen=True)
class AxisResponse:
    """An axis' response to compare a fit with: gain, bias (axis units: mm/s or rad/s) and lag (ms)."""

    gain: float
    bias: float
    lag_ms: float


def walk_series(s: LogSeries, window_s: float) -> tuple[np.ndarray, np.ndarray, float]:
    """The request (0 when standing) and the achieved robot-frame velocity (ground truth differentiated over
    `window_s`, i.e. smoothed by a boxcar of that length) per motion frame, and the frame period."""
    t = s.req_t.astype(float) * 1e-9
    dt = float(np.median(np.diff(t)))
    gt_t = s.gt_t.astype(float) * 1e-9
    x = np.interp(t, gt_t, s.gt[:, 0])
    y = np.interp(t, gt_t, s.gt[:, 1])
    th = np.interp(t, gt_t, np.unwrap(s.gt[:, 2]))
    n = _window_frames(window_s, dt)
    h = n // 2
    vxf, vyf, vth = (np.full(len(t), np.nan) for _ in range(3))
    span = (t[2 * h:] - t[:-2 * h])
    vxf[h:-h] = (x[2 * h:] - x[:-2 * h]) / span
    vyf[h:-h] = (y[2 * h:] - y[:-2 * h]) / span
    vth[h:-h] = (th[2 * h:] - th[:-2 * h]) / span
    c, sn = np.cos(th), np.sin(th)
    ach = np.stack([c * vxf + sn * vyf, -sn * vxf + c * vyf, vth], axis=1)
    walking = s.req[:, 0] > 0.5
    req = np.stack([np.where(walking, s.req[:, k], 0.0) for k in (1, 2, 3)], axis=1)
    return req, ach, dt


def _window_frames(window_s: float, dt: float) -> int:
    return max(3, int(round(window_s / dt)) | 1)


@dataclass(frozen=True)
class WalkRamp:
    """The walking engine's speed ramp on one axis (motion/step_planner.py, `motion.walking` settings): the planned
    speed changes only at step boundaries, by at most `accel_per_step` away from zero and `decel_per_step`
    towards it, a reversal stopping at zero first."""

    accel_per_step: float
    decel_per_step: float
    step_s: float


def walk_ramps(walking, cfg: FitSettings) -> tuple[WalkRamp, WalkRamp, WalkRamp]:
    """Ramps (units per update: mm/s, mm/s, rad/s) from the `motion.walking` settings. Sideways the walk moves on
    every `walk.sideways_update_steps`-th step only, so vy is updated that much less often, by that many steps'
    ramp (the planned speed ramps every step; only the side step's value moves the robot)."""
    T = walking.step_period_ms * 1e-3
    k = cfg.walk.sideways_update_steps
    return (WalkRamp(walking.accel_x_mm_s_per_step, walking.decel_x_mm_s_per_step, T),
            WalkRamp(k * walking.accel_y_mm_s_per_step, k * walking.decel_y_mm_s_per_step, k * T),
            WalkRamp(math.radians(walking.accel_theta_deg_s_per_step),
                     math.radians(walking.decel_theta_deg_s_per_step), T))


def ramp_response(u: np.ndarray, ramp: WalkRamp, dt: float) -> np.ndarray:
    """The planned speed following targets u[..., t] as the walking engine ramps it: a step boundary when the
    target changes and every step period after that, at each boundary one step of the ramp (the engine's
    `ramp_component`). The engine's own boundaries are a fixed clock, so a change waits 0..1 step for the next
    one; that wait, the same on average for the robot and for the nominal walk, is left to the fitted lag (a
    boundary at the change itself keeps the model's response to a change of any size aligned with the engine's:
    whole steps of the ramp, one period apart)."""
    y = np.zeros(u.shape)
    cur = np.zeros(u.shape[:-1])
    prev = np.zeros(u.shape[:-1])
    since = np.zeros(u.shape[:-1], dtype=np.int64)
    period = max(1, int(round(ramp.step_s / dt)))
    up, down = ramp.accel_per_step, ramp.decel_per_step
    for i in range(u.shape[-1]):
        target = u[..., i]
        since += 1
        due = (target != prev) | (since >= period)
        prev = target
        if due.any():
            away = (cur == 0.0) | (((cur > 0.0) == (target > 0.0)) & (np.abs(target) >= np.abs(cur)))
            lim = np.where(away, up, down)
            new = cur + np.clip(target - cur, -lim, lim)
            new = np.where(~away & (new * cur < 0.0), 0.0, new)
            cur = np.where(due, new, cur)
            since = np.where(due, 0, since)
        y[..., i] = cur
    return y


@dataclass
class _Grid:
    """Prefix sums over time of the residual r[lag, scale, t] = model − achieved and of r², logs joined: the
    residual sum of squares of any set of time blocks in O(lags × scales) per block."""

    c1: np.ndarray   # (L, S, T + 1)
    c2: np.ndarray
    lags_s: np.ndarray
    scales: np.ndarray

    @property
    def n(self) -> int:
        return self.c1.shape[-1] - 1

    def sums(self, starts: np.ndarray | None = None, block: int = 0) -> tuple[np.ndarray, np.ndarray, int]:
        if starts is None:
            return self.c1[..., -1], self.c2[..., -1], self.n
        s1 = (self.c1[..., starts + block] - self.c1[..., starts]).sum(axis=-1)
        s2 = (self.c2[..., starts + block] - self.c2[..., starts]).sum(axis=-1)
        return s1, s2, block * len(starts)


def _grid(pairs, dt: float, ramp: WalkRamp, lags: np.ndarray, scales: np.ndarray, cfg: FitSettings) -> _Grid:
    """Residuals r[lag, scale, t] = smooth(ramp(scale·request))(t − lag) − achieved(t), logs joined. The model is
    time-invariant (the ramp's boundaries follow the request's changes, the smoothing is a boxcar, the robot
    stands before the log), so the delayed request's response is the undelayed one delayed: it is computed once
    per scale and shifted for each lag."""
    w = cfg.walk
    n_s = _window_frames(w.window_s, dt)
    rs = []
    h = n_s // 2
    kmax = int(lags.max())
    for raw, ach in pairs:
        n = len(ach)
        if n <= kmax + 2 * n_s:
            continue
        y = ramp_response(scales[:, None] * raw[None, :], ramp, dt)              # (S, t)
        c = np.concatenate([np.zeros((len(scales), 1)), np.cumsum(y, axis=-1)], axis=-1)
        j = np.arange(n - h)
        smooth = (c[:, j + h + 1] - c[:, np.maximum(j - h, 0)]) / n_s           # boxcar, standing before t = 0
        # the achieved velocity is finite from h to n - h (the differentiation window), the model from kmax on
        lo, hi = max(h, kmax), n - h
        ok = np.isfinite(ach[lo:hi])
        if not ok.any():
            continue
        r = np.stack([smooth[:, lo - k:hi - k] for k in lags]) - ach[lo:hi]    # (L, S, t)
        rs.append(r if ok.all() else r[..., ok])
    if not rs:
        raise CalibrationLogError(f"walk fit: logs too short (need more than {w.max_lag_s + 2 * w.window_s:.1f} s "
                                  "of motion requests)")
    r = np.concatenate(rs, axis=-1)
    del rs
    zero = np.zeros(r.shape[:-1] + (1,))
    c1 = np.concatenate([zero, np.cumsum(r, axis=-1)], axis=-1)
    np.square(r, out=r)
    c2 = np.concatenate([zero, np.cumsum(r, axis=-1)], axis=-1)
    return _Grid(c1, c2, lags * dt, scales)


def _best(s1: np.ndarray, s2: np.ndarray, n: int, lags_s: np.ndarray, scales: np.ndarray) \
        -> tuple[float, float, float, float]:
    """Scale, bias (achieved − model), lag (ms) and residual rms of the least residual sum of squares."""
    bias = s1 / n
    rss = np.maximum(s2 - s1 * bias, 0.0)
    i, j = np.unravel_index(int(np.argmin(rss)), rss.shape)

    def refine(vals, grid, k):
        if 0 < k < len(vals) - 1:
            den = vals[k - 1] - 2 * vals[k] + vals[k + 1]
            if den > 0:
                return grid[k] + 0.5 * (vals[k - 1] - vals[k + 1]) / den * (grid[1] - grid[0])
        return grid[k]

    lag = refine(rss[:, j], lags_s, i)
    sc = refine(rss[i, :], scales, j)
    return float(sc), float(-bias[i, j]), float(lag * 1e3), float(math.sqrt(rss[i, j] / n))


def fit_axis(pairs: Sequence[tuple[np.ndarray, np.ndarray]], dt: float, axis: str, ramp: WalkRamp,
             cfg: FitSettings, seed: int = 0) -> AxisFit:
    """Scale, bias (achieved − model) and total lag of one axis; 95 % intervals by moving-block bootstrap."""
    w, bs_cfg = cfg.walk, cfg.bootstrap
    lags = np.arange(0, int(round(w.max_lag_s / dt)) + 1, int(round(w.lag_step_s / dt)) or 1)
    lo_s, hi_s, step_s = w.scale_grid
    scales = np.arange(lo_s, hi_s + 1e-9, step_s)
    grid = _grid(pairs, dt, ramp, lags, scales, cfg)
    s, b, lag, rms = _best(*grid.sums(), grid.lags_s, scales)
    rng = np.random.default_rng(seed)
    n = grid.n
    block = min(n, max(1, int(round(bs_cfg.block_s / dt))))
    nb = max(1, n // block)
    boot = []
    for _ in range(bs_cfg.samples):
        starts = rng.integers(0, max(1, n - block), nb)
        boot.append(_best(*grid.sums(starts, block), grid.lags_s, scales)[:3])
    bs = np.array(boot)
    lo, hi = np.percentile(bs, 2.5, axis=0), np.percentile(bs, 97.5, axis=0)
    return AxisFit(axis, Estimate(s, (float(lo[0]), float(hi[0])), rms, n),
                   Estimate(b, (float(lo[1]), float(hi[1])), rms, n),
                   Estimate(lag, (float(lo[2]), float(hi[2])), rms, n))


def walk_fits(series: Sequence[LogSeries], ramps: Sequence[WalkRamp], cfg: FitSettings, seed: int = 0) \
        -> tuple[dict[str, AxisFit], dict[str, str], list[str]]:
    """Per identified axis its fit; per unidentified axis why not; the segments used."""
    w = cfg.walk
    data = [walk_series(s, w.window_s) for s in series]
    dt = data[0][2]
    fits, missing, segments = {}, {}, []
    walk_s = sum(float((s.req[:, 0] > 0.5).sum()) * d[2] for s, d in zip(series, data))
    if walk_s < w.min_walk_s:
        raise CalibrationLogError(f"no walking segment: the logs request walking for {walk_s:.1f} s, the walk fit "
                                  f"needs at least {w.min_walk_s:g} s (/motion_request_applied mode walk)")
    for k, axis in enumerate(AXES):
        pairs = [(raw[:, k], ach[:, k]) for raw, ach, _ in data]
        excitation = max(float(np.nanstd(r)) for r, _ in pairs)
        if excitation < w.min_excitation[k]:
            missing[axis] = f"request std {excitation:.3g} below {w.min_excitation[k]:.3g} (axis not excited)"
            continue
        fits[axis] = fit_axis(pairs, dt, axis, ramps[k], cfg, seed + k)
    for s in series:
        active = np.flatnonzero(s.req[:, 0] > 0.5)
        if len(active):
            segments.append(f"{s.path}: walk {s.req_t[active[0]] * 1e-9:.2f}-{s.req_t[active[-1]] * 1e-9:.2f} s")
    return fits, missing, segments


def response_of(fit: AxisFit) -> AxisResponse:
    """A baseline fit as the response the robot's fit is compared with."""
    return AxisResponse(fit.scale.value, fit.bias.value, fit.lag_ms.value)


def relative_walk(fit: AxisFit, base: AxisResponse) -> dict:
    """Scale/bias/latency of `fit` relative to the nominal walk's response `base` (a baseline log's fit or the
    measured nominal walk)."""
    g0, b0, l0 = base.gain, base.bias, base.lag_ms
    sc = fit.scale
    return {"scale": Estimate(sc.value / g0, (sc.ci95[0] / g0, sc.ci95[1] / g0), sc.residual_rms, sc.n),
            "bias": Estimate(fit.bias.value - b0, (fit.bias.ci95[0] - b0, fit.bias.ci95[1] - b0),
                             fit.bias.residual_rms, fit.bias.n),
            "latency_ms": Estimate(fit.lag_ms.value - l0, (fit.lag_ms.ci95[0] - l0, fit.lag_ms.ci95[1] - l0),
                                   fit.lag_ms.residual_rms, fit.lag_ms.n)}


def pooled_latency(estimates: Sequence[Estimate]) -> Estimate:
    """One request latency from the axes' relative latencies: their mean weighted by 1 / variance, each variance
    taken from its 95 % bootstrap interval ((hi − lo) / 3.92)²; the interval of the mean ±1.96 / sqrt(Σ w)."""
    if not estimates:
        raise CalibrationLogError("walk fit: no axis identified, so no request latency")
    half = [max((e.ci95[1] - e.ci95[0]) / 3.92, 1e-6) for e in estimates]
    w = np.array([1.0 / h ** 2 for h in half])
    v = float((w * np.array([e.value for e in estimates])).sum() / w.sum())
    se = 1.0 / math.sqrt(float(w.sum()))
    rms = math.sqrt(sum(e.residual_rms ** 2 * e.n for e in estimates) / sum(e.n for e in estimates))
    return Estimate(v, (v - 1.96 * se, v + 1.96 * se), rms, sum(e.n for e in estimates))


def ball_deceleration(series: Sequence[LogSeries], cfg: FitSettings) -> tuple[Estimate, list[str]]:
    """Free-roll deceleration (m/s^2) pooled over all free-rolling segments (weighted by 1/variance)."""
    b = cfg.ball
    vals, vars_, segments, rss, n_all = [], [], [], 0.0, 0
    for s in series:
        t = s.gt_t.astype(float) * 1e-9
        speed = np.hypot(s.gt[:, 5], s.gt[:, 6])
        dist = np.hypot(s.gt[:, 3] - s.gt[:, 0], s.gt[:, 4] - s.gt[:, 1])
        ok = (speed > b.speed_mm_s[0]) & (speed < b.speed_mm_s[1]) & (dist > b.min_robot_distance_mm)
        edges = np.flatnonzero(np.diff(np.concatenate([[0], ok.astype(int), [0]])))
        for lo, hi in zip(edges[::2], edges[1::2]):
            if t[hi - 1] - t[lo] < b.min_segment_s:
                continue
            tt, vv = t[lo:hi], speed[lo:hi] * 1e-3
            A = np.stack([tt - tt.mean(), np.ones_like(tt)], axis=1)
            coef, *_ = np.linalg.lstsq(A, vv, rcond=None)
            r = vv - A @ coef
            var = float(r @ r) / max(1, len(tt) - 2) / float(((tt - tt.mean()) ** 2).sum())
            if -coef[0] <= 0:
                continue  # not slowing down: pushed, not rolling freely
            vals.append(-float(coef[0]))
            vars_.append(max(var, 1e-10))
            rss += float(r @ r)
            n_all += len(tt)
            segments.append(f"{s.path}: free roll {tt[0]:.2f}-{tt[-1]:.2f} s")
    if not vals:
        raise CalibrationLogError("no ball: no free-rolling ball segment in the logs (ball speed "
                                  f"{b.speed_mm_s[0]:g}-{b.speed_mm_s[1]:g} mm/s for at least "
                                  f"{b.min_segment_s:g} s, more than {b.min_robot_distance_mm:g} mm from "
                                  "the robot, in /sim/ground_truth)")
    w = 1.0 / np.array(vars_)
    v = float((w * np.array(vals)).sum() / w.sum())
    # spread between segments counts too (the model is only approximately linear)
    se = math.sqrt(1.0 / w.sum() + (float(np.var(vals)) / len(vals) if len(vals) > 1 else 0.0))
    return Estimate(v, (v - 1.96 * se, v + 1.96 * se), math.sqrt(rss / max(1, n_all)), n_all), segments


def _to_robot(rx, ry, rth, px, py):
    dx, dy = px - rx, py - ry
    c, s = np.cos(rth), np.sin(rth)
    return c * dx + s * dy, -s * dx + c * dy


def percept_fits(series: Sequence[LogSeries], perception, cfg: FitSettings) -> tuple[Estimate, Estimate, list[str]]:
    """Ball percept noise scale (vs the reference noise model `perception`, a PerceptionCalibration) and the
    extra latency (ms) over the reference latency."""
    pc = cfg.percept
    z, lat, segments = [], [], []
    for s in series:
        if len(s.bp_t) == 0:
            continue
        gt_t = s.gt_t.astype(float)
        t = s.bp_t.astype(float)
        inside = (t >= gt_t[0]) & (t <= gt_t[-1])
        t = t[inside]
        g = [np.interp(t, gt_t, s.gt[:, j]) for j in range(5)]
        th = np.interp(t, gt_t, np.unwrap(s.gt[:, 2]))
        bx, by = _to_robot(g[0], g[1], th, g[3], g[4])
        d_true = np.hypot(bx, by)
        mx, my = s.bp[inside, 0], s.bp[inside, 1]
        d_meas = np.hypot(mx, my)
        sigma = perception.distance_std_base_mm + perception.distance_std_per_m_mm * d_true * 1e-3
        z.append((d_meas - d_true) / sigma)
        bearing = np.angle(np.exp(1j * (np.arctan2(my, mx) - np.arctan2(by, bx))))
        z.append(bearing / math.radians(perception.bearing_std_deg))
        lat.append((s.bp_recv_t[inside] - s.bp_t[inside]).astype(float) * 1e-6)
        segments.append(f"{s.path}: {int(inside.sum())} ball percepts {t[0] * 1e-9:.2f}-{t[-1] * 1e-9:.2f} s")
    zz = np.concatenate(z) if z else np.array([])
    if len(zz) < 2 * pc.min_percepts:
        raise CalibrationLogError(f"no ball: {len(zz) // 2} ball percepts in the logs, the noise fit needs at "
                                  f"least {pc.min_percepts} (/ball_percept with /sim/ground_truth)")
    mad = 1.4826 * float(np.median(np.abs(zz - np.median(zz))))  # robust sigma: outliers (ball in the feet) ignored
    inl = np.abs(zz) < pc.outlier_mads * mad
    scale = float(np.sqrt(np.mean(zz[inl] ** 2)))
    n = int(inl.sum())
    rel = 1.96 / math.sqrt(2 * n)
    noise = Estimate(scale, (scale * (1 - rel), scale * (1 + rel)), float(np.sqrt(np.mean(zz ** 2))), n)
    ll = np.concatenate(lat)
    p_first, p_last = pc.latency_percentiles
    first = float(np.percentile(ll, p_first))   # delivered at the first cognition frame after the latency
    extra = first - perception.latency_ms
    spread = float(np.percentile(ll, p_last) - first)
    latency = Estimate(extra, (extra, extra + spread), spread, len(ll))
    return noise, latency, segments
