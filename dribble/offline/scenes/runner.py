"""Dribbling scenes in the pybullet simulator: one run (the demo), t_walk, and the indices of the paper's Table 5.

- t_f: time until the ball crosses the opponent goal line between the posts (success), or the run ends otherwise.
- t_walk: the same path walked without the ball at maximum speed by the same behaviour, in the same simulator
  (dribble/offline/scenes/reference_walk.py: the dribbling behaviour behind an ideally pushed ghost ball); the
  paper's reading ends it when the robot crosses the goal line, the matched-endpoint variant when the robot
  reaches the depth the dribbling robot had at t_f.
- % time increased = 100 · (t_f − t_walk) / t_walk (both readings).
- % faults = share of t_f with ρ (ground truth robot–ball distance) above 500 mm (reconstruction §6).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Optional, Sequence

import numpy as np

from dribble.core.field import FieldGeometry
from dribble.core.representations import GroundTruth
from dribble.offline.scenes.definitions import ScenesFile, SceneSpec, scene_outcome
from dribble.offline.sim.session import SimSession
from dribble.robot.loop.tasks import Observer

#: what a log names as its cognition factory: the composition root's builder (provider + compensation)
COGNITION_BUILDER = "dribble.robot.stack:build_cognition"

TRACE_PERIOD_S = 0.1  # sampling period of the robot and ball paths kept for plots


@dataclass
class SceneResult:
    scene: str
    seed: int
    success: bool
    reason: str
    time_s: float
    faults_pct: float
    robot_final_x_mm: float = float("nan")   # where the dribbling robot was at the end (the matched endpoint)
    start: dict = field(default_factory=dict)   # the (jittered) start of the run, SceneSpec fields
    robot_path: list[tuple[float, float]] = field(default_factory=list)
    ball_path: list[tuple[float, float]] = field(default_factory=list)
    wall_s: float = 0.0
    safety_events: int = 0
    motion_timing: dict = field(default_factory=dict)

    def indices(self, t_walk_s: float) -> dict:
        return {"scene": self.scene, "seed": self.seed, "success": self.success, "end_reason": self.reason,
                "time_s": self.time_s, "t_walk_s": t_walk_s,
                "time_increased_pct": 100.0 * (self.time_s - t_walk_s) / t_walk_s,
                "faults_pct": self.faults_pct, "wall_s": self.wall_s}


class _Tracker:
    """Samples ground truth after every frame: faults time and a 10 Hz trace of robot and ball."""

    def __init__(self, fault_rho_mm: float) -> None:
        self.fault_rho_mm = fault_rho_mm
        self.reset()

    def reset(self) -> None:
        self.last_t = 0.0
        self.fault_s = 0.0
        self.next_trace = 0.0
        self.robot: list[tuple[float, float]] = []
        self.ball: list[tuple[float, float]] = []

    def __call__(self, gt: GroundTruth) -> None:
        t = gt.t_ns * 1e-9
        if math.hypot(gt.ball_x - gt.robot_x, gt.ball_y - gt.robot_y) > self.fault_rho_mm:
            self.fault_s += t - self.last_t
        self.last_t = t
        if t >= self.next_trace:
            self.robot.append((gt.robot_x, gt.robot_y))
            self.ball.append((gt.ball_x, gt.ball_y))
            self.next_trace += TRACE_PERIOD_S


class SceneRunner:
    """Runs dribbling scenes with one simulator world and one cognition (None: the configured one)."""

    def __init__(self, settings, scenes: ScenesFile, cognition=None, observers: Sequence[Observer] = ()):
        self.scenes = scenes
        self.field = settings.field
        self.tracker = _Tracker(scenes.indices.fault_rho_mm)
        self.session = SimSession(settings, cognition, observers=observers, frame_hooks=[self.tracker])
        self.cognition = self.session.cognition
        self.session.open()

    def run(self, name: str, seed: int, start: Optional[SceneSpec] = None) -> SceneResult:
        """One run of scene `name` with noise seed `seed`, from the scene's start or from `start` (jittered)."""
        import time
        spec = start or self.scenes.scene(name)
        f = self.field
        self.tracker.reset()

        def end(gt: GroundTruth) -> Optional[str]:
            return scene_outcome(f, gt.ball_x, gt.ball_y, gt.t_ns * 1e-9, spec.timeout_s)

        w0 = time.perf_counter()
        run = self.session.episode(spec, seed, end, spec.timeout_s)
        t = run.final.t_ns * 1e-9
        tr = self.tracker
        tr.robot.append((run.final.robot_x, run.final.robot_y))
        tr.ball.append((run.final.ball_x, run.final.ball_y))
        return SceneResult(scene=self.scenes.scene_name(name), seed=seed, success=run.reason == "goal",
                           reason=run.reason, time_s=t, faults_pct=100.0 * tr.fault_s / max(t, 1e-9),
                           robot_final_x_mm=run.final.robot_x, start=asdict(spec),
                           robot_path=list(tr.robot), ball_path=list(tr.ball), wall_s=time.perf_counter() - w0,
                           safety_events=len(run.result.safety_events),
                           motion_timing=run.result.motion_timing.as_dict())

    def close(self) -> None:
        self.session.close()


def measure_t_walk(settings, scenes: ScenesFile, name: str, seed: int = 0,
                   start: Optional[SceneSpec] = None) -> float:
    """t_walk of a scene (paper's reading: the reference robot crosses the goal line; see reference_walk.py) from
    the scene's start, or from `start` (a jittered one)."""
    from dribble.core.errors import DribbleError
    from dribble.offline.scenes.reference_walk import walk_reference
    walk = walk_reference(settings, start or scenes.scene(name), scenes.reference_walk.lead_mm, seed)
    if walk.reason != "reached":
        raise DribbleError(f"t_walk of {name}: the reference walk did not reach the goal line ({walk.reason})")
    return walk.t_walk_s


def plot_runs(path, field: FieldGeometry, results: Sequence[SceneResult], title: str) -> None:
    """Field, target, and robot (blue) and ball (orange) paths of one or many runs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    f = field
    fig, ax = plt.subplots(figsize=(8, 5.6))
    ax.add_patch(plt.Rectangle((-f.half_length_mm, -f.half_width_mm), 2 * f.half_length_mm, 2 * f.half_width_mm,
                               fill=True, color="#2e7d32", alpha=0.25, zorder=0))
    ax.plot([f.half_length_mm] * 2, [-f.goal_half_width_mm, f.goal_half_width_mm], color="gold", lw=5,
            label="opponent goal")
    ax.plot(*f.opponent_goal_mm, "k+", ms=14, mew=2, label="target")
    alpha = 1.0 if len(results) == 1 else max(0.15, 1.0 / math.sqrt(len(results)))
    for i, r in enumerate(results):
        rp, bp = np.array(r.robot_path), np.array(r.ball_path)
        ax.plot(rp[:, 0], rp[:, 1], color="tab:blue", alpha=alpha, lw=1.2, label="robot" if i == 0 else None)
        ax.plot(bp[:, 0], bp[:, 1], color="tab:orange", alpha=alpha, lw=1.2, label="ball" if i == 0 else None)
        ax.plot(rp[0, 0], rp[0, 1], "o", color="tab:blue", ms=5)
        ax.plot(bp[0, 0], bp[0, 1], "o", color="tab:orange", ms=5)
    ax.set_xlim(-f.half_length_mm - 200, f.half_length_mm + 300)
    ax.set_ylim(-f.half_width_mm - 200, f.half_width_mm + 200)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def result_dict(r: SceneResult) -> dict:
    return {k: v for k, v in asdict(r).items() if k not in ("robot_path", "ball_path")}


def make_recorder(path, settings, seed: int, scene: str):
    """An MCAP recorder for one simulated scene run (metadata for `dribble replay`; never overwrites a file)."""
    from dribble.robot.recording.metadata import run_metadata
    from dribble.robot.recording.recorder import Recorder
    pb = settings.backend.pybullet
    meta = run_metadata(settings, seed=seed, robot="nao-sim", cognition=COGNITION_BUILDER,
                        calibration=pb.calibration_file, scene=scene, backend="pybullet")
    return Recorder(path, meta, block_when_full=True, ball_diameter_mm=settings.ball.selected.diameter_mm,
                    target_xy_mm=settings.field.opponent_goal_mm)


def record_runs(runner: SceneRunner, recorder) -> None:
    """Send the runner's loop data and the simulator's ground truth to `recorder` (None: stop recording)."""
    if recorder is None:
        runner.session.loop.observers = ()
        return
    from dribble.robot.recording.recorder import GroundTruthTap
    runner.session.loop.observers = (recorder, GroundTruthTap(recorder, runner.session.backend.ground_truth))


def episode_summary(result: SceneResult, field: FieldGeometry):
    """The /episode/result message of a scene run."""
    from dribble.core.representations import EpisodeSummary
    bx, by = result.ball_path[-1]
    tx, ty = field.opponent_goal_mm
    psi = math.hypot(tx - bx, ty - by)
    return EpisodeSummary(t_ns=int(round(result.time_s * 1e9)), episode=0, scene=result.scene, outcome=result.reason,
                          success=result.success, time_s=result.time_s, faults_pct=result.faults_pct, final_psi=psi)
