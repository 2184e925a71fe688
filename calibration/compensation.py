"""The behaviour compensating the configured robot calibration (sections `calibration` and `compensation`).

Robot code. The composition root (dribble/robot/stack.py) applies it when `compensation.enabled` is set and the
calibration changes anything (`RobotCalibration.changes_behaviour`); the HAL boundary applies the calibration's
joint zero offsets (hal/joint_offsets.py). Behaviour adjustments:
- a settings transformation (`compensated_settings`): foot selector shift and hysteresis offsets, the calibrated
  ball deceleration in the behaviour's ball profile (ball filter, look-ahead), and the request latency looked
  ahead by the behaviour (`behaviour.latency_lookahead_ms`, behaviour/latency_prediction.py);
- a cognition wrapper (`CompensatingCognition`): the walk request leaving the cognition is corrected so the robot
  achieves what the behaviour asked for — v_request = (g·v − bias) / scale per axis, with g the FLC gain
  adjustment for vy and vθ — then clipped to the behaviour's walk limits.
Percept noise is not compensated: the ball filter weighs each percept by the uncertainty it reports
(`BallPercept.distance_std`), and the simulator playing a calibration reports its scaled noise. A vision module
that under-reports its noise would need `percept.ball_noise_scale` applied there; that is not built.
"""

from __future__ import annotations

import dataclasses
import math

from calibration.schema import RobotCalibration
from dribble.core.representations import CognitionOutput, MotionMode, MotionRequest


def compensates(settings) -> bool:
    """Whether the configured calibration is compensated (enabled, and it changes anything against the
    configured ball's deceleration)."""
    cal = settings.calibration
    return settings.compensation.enabled and cal.changes_behaviour(settings.ball.selected.rolling_deceleration_m_s2)


def compensated_settings(settings):
    """`settings` with the behaviour's foot selector and ball profile adjusted to the configured calibration (and
    `compensation.enabled` off). Only the cognition is built from these settings: the simulator keeps the
    configured ball."""
    cal = settings.calibration
    b = settings.behaviour
    fs = b.foot_selector
    fs = dataclasses.replace(fs, shift_mm=max(0.0, fs.shift_mm + cal.foot_selector.shift_offset_mm),
                             hysteresis_deg=max(0.0, fs.hysteresis_deg + cal.foot_selector.hysteresis_offset_deg))
    balls = settings.ball
    if cal.ball.deceleration_m_s2 is not None:
        profile = dataclasses.replace(balls.selected, rolling_deceleration_m_s2=cal.ball.deceleration_m_s2)
        balls = dataclasses.replace(balls, profiles=dataclasses.replace(balls.profiles, **{balls.profile: profile}))
    lookahead = b.latency_lookahead_ms + (cal.walk.request_latency_ms if settings.compensation.latency_lookahead
                                          else 0.0)
    return dataclasses.replace(settings, ball=balls,
                               behaviour=dataclasses.replace(b, foot_selector=fs, latency_lookahead_ms=lookahead),
                               compensation=dataclasses.replace(settings.compensation, enabled=False))


def compensate_request(req: MotionRequest, cal: RobotCalibration, limits, flc_gains: bool = True) -> MotionRequest:
    """The request that makes the calibrated robot achieve `req` (stand requests pass unchanged); `flc_gains`:
    also apply the calibration's FLC gain adjustment (the behaviour's requests, not a scripted walker's)."""
    if req.mode != MotionMode.WALK:
        return req
    w, g = cal.walk, cal.flc
    gy, gt = (g.vy_gain_scale, g.vtheta_gain_scale) if flc_gains else (1.0, 1.0)
    sx, sy, st = w.speed_scale
    vx = (req.vx - w.speed_bias_x_mm_s) / sx
    vy = (req.vy * gy - w.speed_bias_y_mm_s) / sy
    vt = (req.vtheta * gt - math.radians(w.speed_bias_theta_deg_s)) / st
    vt_max = math.radians(limits.vtheta_max_deg_s)
    return dataclasses.replace(req, vx=min(vx, limits.vx_max_mm_s / sx),
                               vy=max(-limits.vy_max_mm_s / sy, min(limits.vy_max_mm_s / sy, vy)),
                               vtheta=max(-vt_max / st, min(vt_max / st, vt)))


class CompensatingCognition:
    """Wraps a cognition; corrects the walk request of each output for the calibrated robot."""

    def __init__(self, inner, cal: RobotCalibration, limits, flc_gains: bool = True):
        self.inner = inner
        self.cal = cal
        self.limits = limits
        self.flc_gains = flc_gains

    def reset(self) -> None:
        reset = getattr(self.inner, "reset", None)
        if callable(reset):
            reset()

    def update(self, t_ns, frame, odometry, percepts) -> CognitionOutput | None:
        out = self.inner.update(t_ns, frame, odometry, percepts)
        if out is None:
            return None
        return dataclasses.replace(out, motion_request=compensate_request(out.motion_request, self.cal,
                                                                          self.limits, self.flc_gains))

    def __getattr__(self, name):  # the wrapped cognition's state (mode, filters ...) stays visible
        if name == "inner":
            raise AttributeError(name)
        return getattr(self.inner, name)


def compensated_cognition(settings, make_cognition):
    """`make_cognition(settings)` built from the compensated settings, wrapped to correct its requests."""
    return CompensatingCognition(make_cognition(compensated_settings(settings)), settings.calibration,
                                 settings.behaviour.limits)


def compensating(settings, cognition):
    """A scripted cognition (e.g. the t_walk measurement walker) with its requests corrected for the configured
    robot's walk (speed scale and bias; not the FLC gain adjustment, which belongs to the behaviour)."""
    return CompensatingCognition(cognition, settings.calibration, settings.behaviour.limits, flc_gains=False)
