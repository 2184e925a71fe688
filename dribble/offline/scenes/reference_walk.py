"""t_walk, the paper's "time to walk the scene without the ball", measured fairly.

The reference is the dribbling behaviour itself — the same composition root, world model, omnidirectional walk,
alignment controller (FLC), foot selector and pushing zone as the dribble — walking the scene's path behind a
*ghost ball* instead of the real one, with the pushing controller at the controllers' maximum speed
(`constant` at `behaviour.limits.vx_max_mm_s`, the paper's "at maximum speed"):

- the real ball is moved off the field; the cognition gets the backend's pose percepts and, every cognition
  tick, an ideal percept of the ghost (ground truth, no noise, never out of view);
- the ghost starts at the scene's ball start and lies on the line from there to the target ⊕ (the opponent goal
  centre). An ideal push moves it along that line whenever the robot centre comes closer than `lead_mm`
  (scenes.yaml `reference_walk`): to the point of the line `lead_mm` from the robot, never backwards. So the
  robot approaches the ball start and aligns as in the dribble, then walks to the goal with the ball always
  exactly where a perfectly pushed ball would be;
- the walk ends when the robot crosses the opponent goal line.

Endpoints (which time ends where):
- t_f (the dribble, `SceneRunner`): the *ball* crosses the goal line between the posts;
- t_walk (paper's reading): the reference *robot* crosses the goal line;
- t_walk_matched: the reference robot first reaches the x at which the dribbling robot was when its ball crossed
  the line (`time_to_x` over the walk's trace) — both times then end with the robot at the same depth, so the
  ball running ahead of the robot no longer counts as time saved.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional, Sequence

from behaviour.geometry import field_to_robot
from dribble.core.representations import BallPercept, GroundTruth
from dribble.offline.scenes.definitions import SceneSpec

TRACE_PERIOD_S = 0.1
GHOST_PERCEPT_STD_MM = 1.0   # the ghost percept is exact; the filter still needs a positive measurement std


class GhostBall:
    """A point on the line start → target, pushed along it by the robot (ideal contact at `lead_mm`)."""

    def __init__(self, start: tuple[float, float], target: tuple[float, float], lead_mm: float):
        dx, dy = target[0] - start[0], target[1] - start[1]
        n = math.hypot(dx, dy)
        if n == 0.0:
            raise ValueError("ghost ball: the start is the target")
        self.start = start
        self.u = (dx / n, dy / n)
        self.lead = lead_mm
        self.s = 0.0

    @property
    def position(self) -> tuple[float, float]:
        return self.start[0] + self.s * self.u[0], self.start[1] + self.s * self.u[1]

    def update(self, robot_x: float, robot_y: float) -> tuple[float, float]:
        """Push the ghost if the robot centre is closer than `lead_mm`: it moves to the farther point of the line
        at exactly `lead_mm` from the robot (never backwards)."""
        gx, gy = self.position
        if math.hypot(robot_x - gx, robot_y - gy) < self.lead:
            rx, ry = robot_x - self.start[0], robot_y - self.start[1]
            a = rx * self.u[0] + ry * self.u[1]               # robot's position along the line
            d2 = max(0.0, rx * rx + ry * ry - a * a)           # squared distance from the line
            self.s = max(self.s, a + math.sqrt(max(0.0, self.lead * self.lead - d2)))
        return self.position


class GhostPercepts:
    """A `PerceptSource`: the backend's pose percepts, its ball percepts dropped, and an exact percept of the
    ghost ball in the robot frame (ground truth pose) at every poll."""

    def __init__(self, inner, ghost: GhostBall, ground_truth):
        self.inner = inner
        self.ghost = ghost
        self.ground_truth = ground_truth

    def poll(self, now_ns: int):
        out = [p for p in (self.inner.poll(now_ns) if self.inner is not None else ()) if not isinstance(p, BallPercept)]
        gt = self.ground_truth()
        gx, gy = self.ghost.position
        x, y = field_to_robot(gx, gy, gt.robot_x, gt.robot_y, gt.robot_theta)
        out.append(BallPercept(t_ns=now_ns, x=x, y=y, distance_std=GHOST_PERCEPT_STD_MM))
        return out


@dataclass
class ReferenceWalk:
    t_walk_s: float                      # the reference robot crossed the goal line (nan when it did not)
    reason: str                          # reached | timeout | fell | interrupted
    trace: list[tuple[float, float, float]] = field(default_factory=list)   # (t s, x mm, y mm), 10 Hz + the end

    def as_dict(self) -> dict:
        return {"t_walk_s": self.t_walk_s, "reason": self.reason, "trace": self.trace}


def time_to_x(trace: Sequence[Sequence[float]], x_end: float) -> Optional[float]:
    """First time at which the trace's x reaches `x_end` (linear interpolation between samples); None if never."""
    prev = None
    for t, x, _ in trace:
        if x >= x_end:
            if prev is None or prev[1] >= x_end:
                return float(t)
            t0, x0 = prev
            return float(t0 + (t - t0) * (x_end - x0) / (x - x0))
        prev = (t, x)
    return None


def reference_settings(settings):
    """The settings of the reference walk: the configured behaviour with the constant pushing controller at the
    controllers' maximum forward speed."""
    from dribble.offline.pushing_choice import PushingChoice
    return PushingChoice("constant", vx_mm_s=settings.behaviour.limits.vx_max_mm_s).apply(settings)


class ReferenceWalker:
    """Reference walks in one simulator world (built on the first walk, reused; `close()` when done)."""

    def __init__(self, settings, lead_mm: float):
        self.settings = reference_settings(settings)
        self.lead_mm = lead_mm
        self.session = None
        self.ghost: Optional[GhostBall] = None
        self.trace: list[tuple[float, float, float]] = []
        self._next = 0.0

    def _hook(self, gt: GroundTruth) -> None:
        self.ghost.update(gt.robot_x, gt.robot_y)
        t = gt.t_ns * 1e-9
        if t >= self._next:
            self.trace.append((t, gt.robot_x, gt.robot_y))
            self._next += TRACE_PERIOD_S

    def _open(self) -> None:
        from dribble.offline.sim.session import SimSession
        session = SimSession(self.settings, frame_hooks=[self._hook])   # the configured cognition
        backend = session.backend
        session.loop.percepts = GhostPercepts(backend.percept_source(), _Current(self), backend.ground_truth)
        session.open()
        self.session = session

    def walk(self, spec: SceneSpec, seed: int) -> ReferenceWalk:
        """The reference walk from `spec`'s (already jittered) start with noise seed `seed`."""
        if self.session is None:
            self._open()
        f = self.settings.field
        self.ghost = GhostBall((spec.ball_x_mm, spec.ball_y_mm), f.opponent_goal_mm, self.lead_mm)
        self.trace = []
        self._next = 0.0
        no_ball = SceneSpec(robot_x_mm=spec.robot_x_mm, robot_y_mm=spec.robot_y_mm,
                            robot_theta_deg=spec.robot_theta_deg, ball_x_mm=0.0,
                            ball_y_mm=f.half_width_mm + 1500.0, timeout_s=spec.timeout_s)
        run = self.session.episode(no_ball, seed, lambda gt: "reached" if gt.robot_x >= f.half_length_mm
                                   else ("timeout" if gt.t_ns * 1e-9 >= spec.timeout_s else None), spec.timeout_s)
        t_end = run.final.t_ns * 1e-9
        self.trace.append((t_end, run.final.robot_x, run.final.robot_y))
        return ReferenceWalk(t_end if run.reason == "reached" else float("nan"), run.reason, list(self.trace))

    def close(self) -> None:
        if self.session is not None:
            self.session.close()
            self.session = None


class _Current:
    """The walker's current ghost (a new one per walk) for the percept source built once."""

    def __init__(self, walker: ReferenceWalker):
        self.walker = walker

    @property
    def position(self) -> tuple[float, float]:
        return self.walker.ghost.position


def walk_reference(settings, spec: SceneSpec, lead_mm: float, seed: int) -> ReferenceWalk:
    """One reference walk in a world of its own."""
    walker = ReferenceWalker(settings, lead_mm)
    try:
        return walker.walk(spec, seed)
    finally:
        walker.close()
