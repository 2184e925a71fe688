"""Calibration logs of the simulator: the scripted walk of fit.yaml `excitation` (speed steps on one axis at a time,
head straight ahead), the ball launched rolling ahead of the robot, everything recorded (requests, ground truth,
percepts) with the MCAP recorder. `dribble calibrate record` writes one; `dribble calibrate nominal-walk` measures
the nominal walk's response from such logs of the nominal simulator."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace
from typing import Optional, Sequence

from calibration.fit.fit_settings import ExcitationSettings, ExcitationStep, load_fit_settings
from dribble.core.errors import DribbleError
from dribble.core.representations import CognitionOutput, MotionMode, MotionRequest


class SpeedSteps:
    """A cognition that walks a schedule of `ExcitationStep`s (time from the start of the episode)."""

    def __init__(self, schedule: Sequence[ExcitationStep]):
        self.schedule = tuple(schedule)
        self._t0: Optional[int] = None

    def reset(self) -> None:
        self._t0 = None

    def step_at(self, t_s: float) -> ExcitationStep:
        current = self.schedule[0]
        for step in self.schedule:
            if t_s >= step.at_s:
                current = step
        return current

    def update(self, t_ns, frame, odometry, percepts):
        if self._t0 is None:
            self._t0 = t_ns
        s = self.step_at((t_ns - self._t0) * 1e-9)
        if s.mode == "stand":
            return CognitionOutput(MotionRequest.stand(t_ns))
        return CognitionOutput(MotionRequest(t_ns=t_ns, mode=MotionMode.WALK, vx=s.vx_mm_s, vy=s.vy_mm_s,
                                             vtheta=math.radians(s.vtheta_deg_s)))


def record_excitation_log(path: str | Path, overlays: Sequence[str] = (), seed: int = 1, robot: str = "Default",
                          location: str = "Default", scenario: str = "Default",
                          excitation: Optional[ExcitationSettings] = None, duration_s: Optional[float] = None,
                          launch_ball: bool = True) -> Path:
    """Record one calibration log at `path` (never overwritten): the simulator with the settings of `robot`,
    `location`, `scenario` and `overlays` (e.g. a profile overlay playing a calibration) walks the excitation
    schedule for its duration (`duration_s` shortens it) with noise seed `seed`."""
    from dribble.offline.scenes.runner import make_recorder
    from dribble.offline.sim.session import SimSession, simulation_settings
    from dribble.robot.configuration import load_settings
    from dribble.robot.recording.recorder import GroundTruthTap
    ex = excitation or load_fit_settings().excitation
    length = ex.duration_s if duration_s is None else duration_s
    if not length > 0.0:
        raise DribbleError(f"calibration log: duration {length:g} s must be positive")
    path = Path(path)
    if path.exists():
        raise DribbleError(f"{path}: exists (calibration logs are never overwritten)")
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.name + ".partial")   # renamed when complete: an interrupted log is not kept
    partial.unlink(missing_ok=True)
    settings = simulation_settings(load_settings(robot, location, scenario, list(overlays)).settings)
    session = SimSession(settings, SpeedSteps(ex.schedule))
    recorder = make_recorder(partial, session.settings, seed, "calibration-excitation")
    session.loop.observers = (recorder, GroundTruthTap(recorder, session.backend.ground_truth))
    state = {"launched": not launch_ball or ex.ball_launch_speed_mm_s == 0.0}

    def launch(gt) -> None:
        if not state["launched"]:
            b = session.backend
            v = ex.ball_launch_speed_mm_s * 1e-3
            b.p.resetBaseVelocity(b.world.ball, (v, 0.0, 0.0), (0.0, v / b.world.ball_radius_m, 0.0),
                                  physicsClientId=b._client)
            state["launched"] = True

    session.frame_hooks.append(launch)
    (rx, ry), (bx, by) = ex.robot_start_mm, ex.ball_start_mm
    scene = SimpleNamespace(robot_x_mm=rx, robot_y_mm=ry, robot_theta=0.0, ball_x_mm=bx, ball_y_mm=by)
    try:
        with session:
            run = session.episode(scene, seed, lambda gt: "done" if gt.t_ns * 1e-9 >= length else None, length)
    finally:
        recorder.close()
    if run.reason != "done":
        partial.unlink(missing_ok=True)
        raise DribbleError(f"{path}: the calibration walk ended early ({run.reason}); nothing kept")
    partial.replace(path)
    return path
