"""The two tasks of the loop. The same task code runs under both drivers (lockstep and realtime).

MotionTask (one call = one motion frame, paced by the backend):
    read SensorFrame → pick the request (cognition's latest, or a safe stand when the watchdog or the backend says
    so) → engine.update → HAL boundary write (clamped) → publish SensorFrame and Odometry for cognition.

CognitionTask (one call = one cognition frame, camera rate):
    latest SensorFrame/Odometry + new percepts (camera, GameController packets) → cognition.update → publish
    MotionRequest (and behaviour state, match state, the GameController status report).
    Observers first get a "/cognition/input" marker (which SensorFrame/Odometry, how many percepts) and the new
    percepts, then the outputs: enough for `dribble replay` to rebuild every frame's inputs from a log.
"""

from __future__ import annotations

import enum
import logging
import time
from collections import deque
from typing import Callable, Optional, Protocol, Sequence

from dribble.core import topics
from dribble.core.errors import BackendError
from dribble.core.jsonrepr import Representation
from dribble.core.representations import (
    CognitionInput,
    CognitionOutput,
    LoopTiming,
    MotionMode,
    MotionRequest,
    Odometry,
    Percept,
    SafetyEvent,
    SensorFrame,
)
from dribble.robot.loop.buffers import LatestValue
from dribble.robot.loop.clock import Clock
from dribble.robot.loop.timing import FrameTimer
from dribble.robot.loop.watchdog import Watchdog
from hal.backend import PerceptSource
from hal.boundary import HalBoundary
from motion.engine import MotionEngine, MotionOutput

log = logging.getLogger("dribble.loop")

#: observer(topic, representation) — called in the producing thread for every published representation
Observer = Callable[[str, Representation], None]


class Cognition(Protocol):
    def update(self, t_ns: int, frame: Optional[SensorFrame], odometry: Optional[Odometry],
               percepts: Sequence[Percept]) -> Optional[CognitionOutput]:
        """One cognition frame; None means no new request this frame (the watchdog counts the silence)."""


class Channels:
    """The latest-value buffers between the threads."""

    def __init__(self) -> None:
        self.sensor: LatestValue[SensorFrame] = LatestValue()
        self.odometry: LatestValue[Odometry] = LatestValue()
        self.motion_request: LatestValue[MotionRequest] = LatestValue()


class EventLog:
    """Safety events: logged once when they happen, kept for the run summary (the first `keep_first` and the last
    `keep_last`: a flood never hides the event that started it), sent to observers."""

    def __init__(self, observers: Sequence[Observer], keep_first: int = 100, keep_last: int = 900):
        self.first: list[SafetyEvent] = []
        self.last: deque[SafetyEvent] = deque(maxlen=keep_last)
        self.keep_first = keep_first
        self.count = 0
        self._observers = observers

    @property
    def events(self) -> list[SafetyEvent]:
        return self.first + list(self.last)

    def emit(self, t_ns: int, source: str, reason: str) -> None:
        ev = SafetyEvent(t_ns=t_ns, source=source, reason=reason)
        if len(self.first) < self.keep_first:
            self.first.append(ev)
        else:
            self.last.append(ev)
        self.count += 1
        log.warning("%s: %s", source, reason)
        for obs in self._observers:
            obs(topics.SAFETY, ev)


class Phase(str, enum.Enum):
    """Where motion is in the lifecycle (dribble/robot/loop/tasks.py MotionTask)."""

    RUN = "run"                  # the motion engine follows cognition (or a safe stand)
    STOPPING_WALK = "stopping"   # the motion engine comes to a stand before sitting down
    REST = "rest"                # the posture engine sits down, then releases the stiffness
    GETTING_UP = "getting_up"    # the posture engine stands up again; then the motion engine takes over


class MotionTask:
    """One motion frame per `step()`. The lifecycle: start from the measured posture (the HAL boundary's guard
    ramps the stiffness); when stopping (with `safety.lifecycle.stop_posture: rest`), when the robot side has been
    lost for `robot_lost_ms`, or when cognition asks to sit (MotionMode.SIT), walk to a stand, sit down in the
    crouch and release the stiffness (posture engine); when the reason ends (frames again, cognition asks to walk
    or stand), get up and hand over to the motion engine."""

    def __init__(self, hal: HalBoundary, engine: MotionEngine, posture, channels: Channels, clock: Clock,
                 watchdog: Watchdog, timer: FrameTimer, events: EventLog, read_timeout_s: float, lifecycle,
                 observers: Sequence[Observer] = ()):
        self.hal = hal
        self.engine = engine
        self.posture = posture
        self.channels = channels
        self.clock = clock
        self.watchdog = watchdog
        self.timer = timer
        self.events = events
        self.read_timeout_s = read_timeout_s
        self.stop_rests = lifecycle.stop_posture == "rest"
        self.robot_lost_ns = int(lifecycle.robot_lost_ms * 1e6)
        self.observers = tuple(observers)
        self.frames = 0
        self.last_frame: Optional[SensorFrame] = None
        self.safe_reason: Optional[str] = None       # why motion currently ignores cognition (None = following)
        self.shutting_down = False
        self.read_failures = 0
        self.safe_frames = 0
        self.phase = Phase.RUN
        self.rest_reason: Optional[str] = None
        self._failing_since: Optional[int] = None
        self._engine_started = False
        self._last_wall_ns: Optional[int] = None
        self.last_request: Optional[MotionRequest] = None

    @property
    def finished(self) -> bool:
        """The stop is complete: resting with the stiffness released, or (stop posture stand) standing."""
        if self.stop_rests:
            return self.phase is Phase.REST and self.posture.released
        return self.phase is Phase.RUN and bool(self.engine.is_standing)

    @property
    def final_posture(self) -> str:
        if self.phase is Phase.REST and self.posture.released:
            return "rest (stiffness released)"
        if self.phase is Phase.RUN and self.engine.is_standing:
            return "stand"
        return "moving"

    def step(self) -> bool:
        """Run one motion frame. Returns False when nothing could be done (no sensor frame ever received)."""
        backend_error: Optional[str] = None
        try:
            frame = self.hal.read(self.read_timeout_s)
        except BackendError as exc:
            backend_error = str(exc)
            frame = self.last_frame
        t0 = time.perf_counter_ns()
        now = self.clock.now_ns()
        if backend_error is not None:
            self.read_failures += 1
            if self.read_failures == 1:
                self._failing_since = now
                self.events.emit(now, "backend", f"read failed: {backend_error}; ramping to a safe stand")
        elif self.read_failures:
            self.events.emit(now, "backend", f"frames again after {self.read_failures} failed read(s)")
            self.read_failures = 0
            self._failing_since = None
        if frame is None:
            if backend_error is not None:
                self.hal.write_hold(now)   # answer the robot's frame (if it needs one) with a limp hold
            return False
        recovered = backend_error is None and self.rest_reason == "robot side lost"
        self.last_frame = frame
        request = self._choose_request(now, backend_error)
        if not self._engine_started:
            self.engine.reset(now, frame)
            self._engine_started = True
        out = self._lifecycle(now, frame, request, backend_error, recovered)
        try:
            self.hal.write(out.joint_request)
        except BackendError as exc:
            if backend_error is None:
                self.events.emit(now, "backend", f"write failed: {exc}")
        fresh = backend_error is None
        if fresh:  # a stale frame (read failed) is not passed on as new
            self.channels.sensor.put(frame, now)
        self.channels.odometry.put(out.odometry, now)
        self.frames += 1
        self.last_request = request

        wall = time.perf_counter_ns()
        period = 0 if self._last_wall_ns is None else wall - self._last_wall_ns
        self._last_wall_ns = wall
        compute = wall - t0
        missed = self.timer.record(compute, period)
        if self.observers:
            timing = LoopTiming(t_ns=now, frame=frame.frame, compute_us=compute / 1e3, period_us=period / 1e3,
                                deadline_miss=missed)
            for obs in self.observers:
                if fresh:
                    obs(topics.SENSOR_FRAME, frame)
                obs(topics.MOTION_REQUEST_APPLIED, request)
                obs(topics.JOINT_REQUEST, out.joint_request)
                obs(topics.ODOMETRY, out.odometry)
                obs(topics.LOOP_TIMING, timing)
        return True

    # -- lifecycle ---------------------------------------------------------------------------------------------
    def _rest_reason(self, now: int, request: MotionRequest, backend_error: Optional[str]) -> Optional[str]:
        if self.shutting_down and self.stop_rests:
            return "stopping"
        if backend_error is not None and self._failing_since is not None \
                and now - self._failing_since >= self.robot_lost_ns:
            return "robot side lost"
        if request.mode is MotionMode.SIT:
            return "cognition asks to sit"
        if self.safe_reason is not None and self.rest_reason is not None:
            return self.rest_reason  # a safe-stand substitute (silent cognition, a bad frame) never gets it up
        return None

    def _lifecycle(self, now: int, frame: SensorFrame, request: MotionRequest, backend_error: Optional[str],
                   recovered: bool) -> MotionOutput:
        if recovered:  # the robot side is back: its posture and stiffness are whatever they are now
            self.hal.restart()
            self.posture.reset(now, frame)
        reason = self._rest_reason(now, request, backend_error)
        if reason is not None:
            if reason != self.rest_reason:
                self.events.emit(now, "lifecycle", f"{reason}: sitting down and releasing stiffness")
            self.rest_reason = reason
            if self.phase is Phase.RUN:
                self.phase = Phase.STOPPING_WALK
            elif self.phase is Phase.GETTING_UP:
                self.posture.rest()
                self.phase = Phase.REST
            if self.phase is Phase.STOPPING_WALK:
                if not self.engine.is_standing:
                    return self.engine.update(now, frame, MotionRequest.stand(now))
                self.posture.reset(now, frame)
                self.posture.rest()
                self.phase = Phase.REST
            return self.posture.update(now, frame, request)
        if self.rest_reason is not None:  # the reason ended: get up (or just walk on, if still standing)
            self.events.emit(now, "lifecycle", f"{self.rest_reason}: no longer; getting up")
            self.rest_reason = None
            if self.phase is Phase.REST:
                self.posture.stand()
                self.phase = Phase.GETTING_UP
            elif self.phase is Phase.STOPPING_WALK:
                self.phase = Phase.RUN
        if self.phase is Phase.GETTING_UP:
            out = self.posture.update(now, frame, request)
            if self.posture.is_standing:
                self.engine.reset(now, frame)
                self.phase = Phase.RUN
            return out
        return self.engine.update(now, frame, request)

    def _choose_request(self, now: int, backend_error: Optional[str]) -> MotionRequest:
        latest = self.channels.motion_request.get()
        reason: Optional[str]
        if self.shutting_down:
            reason = "shutdown"
        elif backend_error is not None:
            reason = "backend failure"
        else:
            reason = self.watchdog.cognition_silent_reason(now, latest.stamp_ns)
            if reason is None and latest.value is not None and not latest.value.is_finite():
                reason = "non-finite motion request from cognition"
        if reason is None:
            if self.safe_reason is not None:
                self.events.emit(now, "watchdog", "cognition requests again; following them")
            self.safe_reason = None
            return latest.value  # type: ignore[return-value]
        if reason != self.safe_reason:
            silent_at_start = latest.stamp_ns is None and self.frames == 0
            if not silent_at_start and reason not in ("shutdown", "backend failure"):
                age = "" if latest.stamp_ns is None else f" (last request {(now - latest.stamp_ns) / 1e6:.0f} ms ago)"
                self.events.emit(now, "watchdog", f"{reason}{age}: ramping to a safe stand")
            self.safe_reason = reason
        self.safe_frames += 1
        head = latest.value
        stand = MotionRequest.stand(now)
        if head is not None and head.is_finite():
            stand = MotionRequest(t_ns=now, mode=stand.mode, vx=0.0, vy=0.0, vtheta=0.0,
                                  head_yaw=head.head_yaw, head_pitch=head.head_pitch)
        return stand


class CognitionTask:
    def __init__(self, cognition: Cognition, percepts: Optional[PerceptSource], channels: Channels, clock: Clock,
                 timer: FrameTimer, observers: Sequence[Observer] = ()):
        self.cognition = cognition
        self.percepts = percepts
        self.channels = channels
        self.clock = clock
        self.timer = timer
        self.observers = tuple(observers)
        self.frames = 0
        self.calls = 0
        self.skipped = 0
        self.last_output: Optional[CognitionOutput] = None
        self._last_wall_ns: Optional[int] = None

    def step(self) -> Optional[CognitionOutput]:
        t0 = time.perf_counter_ns()
        now = self.clock.now_ns()
        frame = self.channels.sensor.get().value
        odometry = self.channels.odometry.get().value
        new = tuple(self.percepts.poll(now)) if self.percepts is not None else ()
        if self.observers:  # the inputs of this frame, before the outputs (what a log replay feeds back in)
            marker = CognitionInput(t_ns=now, frame=self.calls, sensor_t_ns=None if frame is None else frame.t_ns,
                                    odometry_t_ns=None if odometry is None else odometry.t_ns, percepts=len(new))
            for obs in self.observers:
                obs(topics.MARKER_TOPIC, marker)
                for p in new:
                    obs(topics.PERCEPT_TOPIC[type(p)], p)
        self.calls += 1
        out = self.cognition.update(now, frame, odometry, new)
        if out is None:  # cognition produced nothing this frame (e.g. overran): motion's watchdog will notice
            self.skipped += 1
            return None
        self.channels.motion_request.put(out.motion_request, now)
        self.frames += 1
        self.last_output = out
        wall = time.perf_counter_ns()
        period = 0 if self._last_wall_ns is None else wall - self._last_wall_ns
        self._last_wall_ns = wall
        self.timer.record(wall - t0, period)
        for obs in self.observers:
            obs(topics.MOTION_REQUEST, out.motion_request)
            if out.ball_model is not None:
                obs(topics.BALL_MODEL, out.ball_model)
            if out.behaviour_state is not None:
                obs(topics.BEHAVIOUR_STATE, out.behaviour_state)
            if out.match_state is not None:
                obs(topics.MATCH_STATE, out.match_state)
            if out.status_report is not None:  # the GameController client sends it (hal/gamecontroller_source.py)
                obs(topics.GAME_REPORT, out.status_report)
        return out
