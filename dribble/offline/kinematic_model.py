"""A fast kinematic model of the omnidirectional walk and the ball, after the authors' own simulator
(`mov.c`, `Episode.m`; paper-reconstruction.md §9c [MED]). Field frame (origin at the field centre, x towards the
opponent goal), mm, mm/s, rad; one `step` is one control period `step_s`.

Per step:
1. the requested (vx, vy, vθ) enters a queue of `latency_steps` steps (per-step latency);
2. it is clipped to the speed limits and rate-limited (at most Δv per step, i.e. an acceleration limit);
3. multiplicative actuation noise: each component times clip(1 + gain·N(0,1), 1 ± clip_i·noise_level);
4. the robot pose integrates the resulting velocity (mid-point heading);
5. the ball rolls: speed ← sqrt(max(0, v² − 2·F_r·v·T_s)) along its heading;
6. contact, when the robot centre is closer than `contact_distance_mm` to the ball and moves towards it: new ball
   heading = bearing(robot→ball) + heading_noise·N, new speed = (k·|v_r| + speed_noise·N)·cos(Δheading)·|v_r|/100
   (Δheading between the robot's direction of travel and the new ball heading); N is scaled by the ball-noise
   level ball_noise_base + ball_noise_per_noise·noise_level.
Percepts are derived from the true state with relative noise `perception_noise_fraction·noise_level`.

The model is a point robot: it serves tuning (Eq. 2) and 1-D/2-D ball-pushing RL, not balance or foot contact.

Speed range (issue 20): kinematic.yaml's speed limits are the paper's 2014 walk (100 mm/s, 40 mm/s, 40 deg/s);
`for_speed_range` replaces them by the walk's configured maxima when the behaviour runs over the walk's range, so a
model spanning 20 .. 300 mm/s (M1-fast) is not clipped at 100. The rate limits (Δv per step) stay the authors'.
The contact law is the authors' and was fitted to a 2014 walk at ≤ 100 mm/s: the kick grows with |v_r|² (1010 mm/s
ball speed at 100 mm/s, 9000 mm/s at 300 mm/s), whereas the pybullet kick test (results/ball_contact.md) measures a
ball speed about 3.3 times the walking speed (367 mm/s at 100, 827 mm/s at 254) — above ≈ 60 mm/s this model
over-kicks, increasingly with speed, so fast pushing is penalised (the ball runs away: faults) more than in the
simulator. It is kept as the authors' model; results/fast_pushing.md reports what that means for M1-fast.
Reuse: `reset(scene, seed)`, `step(vx, vy, vtheta) -> KinematicState`, `percepts(t_ns)`, `ball_in_robot_frame()`.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from behaviour.geometry import field_to_robot, wrap_angle
from dribble.core.configloader import load_file, param
from dribble.core.representations import BallPercept, RobotPose

DEFAULT_PARAMS_FILE = Path(__file__).resolve().parent / "kinematic.yaml"


@dataclass(frozen=True)
class KinematicParams:
    step_s: float = param(gt=0.0, hi=1.0, unit="s", doc="T_s, control period")
    latency_steps: int = param(lo=0, hi=20, doc="a request acts this many steps later")
    vx_min_mm_s: float = param(lo=-500.0, hi=0.0, unit="mm/s")
    vx_max_mm_s: float = param(gt=0.0, hi=1000.0, unit="mm/s")
    vy_max_mm_s: float = param(gt=0.0, hi=1000.0, unit="mm/s")
    vtheta_max_deg_s: float = param(gt=0.0, hi=360.0, unit="deg/s")
    dvx_max_mm_s: float = param(gt=0.0, hi=1000.0, unit="mm/s", doc="largest change of vx per step")
    dvy_max_mm_s: float = param(gt=0.0, hi=1000.0, unit="mm/s")
    dvtheta_max_deg_s: float = param(gt=0.0, hi=360.0, unit="deg/s")
    noise_level: float = param(lo=0.0, hi=10.0, doc="NOISE of mov.c")
    actuation_noise_gain: float = param(lo=0.0, hi=10.0)
    actuation_noise_clip: tuple[float, float, float] = param(lo=0.0, hi=10.0, doc="n_i / noise_level")
    ball_friction_mm_s2: float = param(lo=0.0, hi=10000.0, unit="mm/s^2", doc="F_r")
    contact_distance_mm: float = param(gt=0.0, hi=1000.0, unit="mm")
    contact_heading_noise_deg: float = param(lo=0.0, hi=180.0, unit="deg")
    contact_speed_gain: float = param(lo=0.0, hi=100.0)
    contact_speed_noise_mm_s: float = param(lo=0.0, hi=1000.0, unit="mm/s")
    ball_noise_base: float = param(lo=0.0, hi=10.0)
    ball_noise_per_noise: float = param(lo=0.0, hi=10.0)
    perception_noise_fraction: float = param(lo=0.0, hi=1.0, doc="relative position noise per unit noise_level")


def load_kinematic_params(path: str | Path = DEFAULT_PARAMS_FILE) -> KinematicParams:
    return load_file(KinematicParams, path, role="kinematic model parameters")


def for_speed_range(params: KinematicParams, settings) -> KinematicParams:
    """The parameters with the speed limits of `behaviour.speed_range`: 'walk' takes the walk's forward, sideways
    and turn maxima (`motion.walking.max_speed_*`, one definition), 'paper' keeps kinematic.yaml's."""
    if settings.behaviour.speed_range != "walk":
        return params
    w = settings.motion.walking
    return dataclasses.replace(params, vx_max_mm_s=w.max_speed_forward_mm_s, vy_max_mm_s=w.max_speed_side_mm_s,
                               vtheta_max_deg_s=w.max_speed_turn_deg_s)


@dataclass(frozen=True, slots=True)
class KinematicScene:
    """Initial state, field frame (mm, rad, mm/s)."""

    robot_x: float
    robot_y: float
    robot_theta: float
    ball_x: float
    ball_y: float
    ball_vx: float = 0.0
    ball_vy: float = 0.0


@dataclass(frozen=True, slots=True)
class KinematicState:
    """True state after a step, field frame."""

    t_s: float
    robot_x: float
    robot_y: float
    robot_theta: float
    robot_vx: float      # executed velocity, robot frame, mm/s
    robot_vy: float
    robot_vtheta: float  # rad/s
    ball_x: float
    ball_y: float
    ball_vx: float
    ball_vy: float
    contact: bool


class KinematicSim:
    _BATCH = 4096

    def __init__(self, params: KinematicParams):
        self.p = params
        p = params
        self._lim = (p.vx_min_mm_s, p.vx_max_mm_s, p.vy_max_mm_s, math.radians(p.vtheta_max_deg_s))
        self._dv = (p.dvx_max_mm_s, p.dvy_max_mm_s, math.radians(p.dvtheta_max_deg_s))
        self._nclip = tuple(c * p.noise_level for c in p.actuation_noise_clip)
        self._ball_noise = p.ball_noise_base + p.ball_noise_per_noise * p.noise_level
        self._percept_noise = p.perception_noise_fraction * p.noise_level
        self.reset(KinematicScene(0.0, 0.0, 0.0, 1000.0, 0.0), 0)

    def reset(self, scene: KinematicScene, seed: int) -> KinematicState:
        self.rng = np.random.default_rng(seed)
        self._normals = self.rng.standard_normal(self._BATCH)
        self._ni = 0
        self.t_s = 0.0
        self.rx, self.ry, self.rth = scene.robot_x, scene.robot_y, wrap_angle(scene.robot_theta)
        self.bx, self.by = scene.ball_x, scene.ball_y
        self.bvx, self.bvy = scene.ball_vx, scene.ball_vy
        self.cmd = (0.0, 0.0, 0.0)          # rate-limited command (before noise)
        self.vel = (0.0, 0.0, 0.0)          # executed velocity
        self.queue: deque[tuple[float, float, float]] = deque([(0.0, 0.0, 0.0)] * self.p.latency_steps)
        self.contact = False
        return self.state()

    def _n(self) -> float:
        if self._ni >= self._BATCH:
            self._normals = self.rng.standard_normal(self._BATCH)
            self._ni = 0
        v = self._normals[self._ni]
        self._ni += 1
        return float(v)

    def state(self) -> KinematicState:
        return KinematicState(self.t_s, self.rx, self.ry, self.rth, self.vel[0], self.vel[1], self.vel[2],
                              self.bx, self.by, self.bvx, self.bvy, self.contact)

    def step(self, vx: float, vy: float, vtheta: float) -> KinematicState:
        """Advance one control period with the requested walk speed (robot frame: mm/s, mm/s, rad/s)."""
        p, ts = self.p, self.p.step_s
        self.queue.append((vx, vy, vtheta))
        rvx, rvy, rvth = self.queue.popleft()
        vxmin, vxmax, vymax, vthmax = self._lim
        want = (min(max(rvx, vxmin), vxmax), min(max(rvy, -vymax), vymax), min(max(rvth, -vthmax), vthmax))
        cmd = tuple(c + min(max(w - c, -d), d) for c, w, d in zip(self.cmd, want, self._dv))
        self.cmd = cmd
        g = p.actuation_noise_gain
        vel = tuple(c * min(max(1.0 + g * self._n(), 1.0 - n), 1.0 + n) for c, n in zip(cmd, self._nclip))
        self.vel = vel
        # robot pose
        th_mid = self.rth + 0.5 * vel[2] * ts
        c, s = math.cos(th_mid), math.sin(th_mid)
        wx, wy = c * vel[0] - s * vel[1], s * vel[0] + c * vel[1]   # field-frame robot velocity
        self.rx += wx * ts
        self.ry += wy * ts
        self.rth = wrap_angle(self.rth + vel[2] * ts)
        # ball rolling
        speed = math.hypot(self.bvx, self.bvy)
        if speed > 0.0:
            new = math.sqrt(max(0.0, speed * speed - 2.0 * p.ball_friction_mm_s2 * speed * ts))
            self.bx += self.bvx * ts
            self.by += self.bvy * ts
            f = new / speed
            self.bvx *= f
            self.bvy *= f
        # contact
        dx, dy = self.bx - self.rx, self.by - self.ry
        dist = math.hypot(dx, dy)
        vr = math.hypot(wx, wy)
        self.contact = dist < p.contact_distance_mm and (wx * dx + wy * dy) > 0.0
        if self.contact:
            heading = math.atan2(dy, dx) + math.radians(p.contact_heading_noise_deg) * self._ball_noise * self._n()
            dh = wrap_angle(heading - math.atan2(wy, wx))
            kick = (p.contact_speed_gain * vr + p.contact_speed_noise_mm_s * self._ball_noise * self._n())
            kick = max(0.0, kick * math.cos(dh) * vr / 100.0)
            self.bvx, self.bvy = kick * math.cos(heading), kick * math.sin(heading)
        self.t_s += ts
        return self.state()

    # -- percepts derived from the true state ----------------------------------------------------------------------
    def ball_in_robot_frame(self, noisy: bool = True) -> tuple[float, float]:
        x, y = field_to_robot(self.bx, self.by, self.rx, self.ry, self.rth)
        if noisy and self._percept_noise > 0.0:
            x *= 1.0 + self._percept_noise * self._n()
            y *= 1.0 + self._percept_noise * self._n()
        return x, y

    def percepts(self, t_ns: int) -> tuple[BallPercept, RobotPose]:
        """A ball percept (robot frame) and a pose percept (field frame) of the current true state."""
        x, y = self.ball_in_robot_frame(noisy=True)
        std = max(1.0, self._percept_noise * math.hypot(x, y))
        sigma = self._percept_noise * 1000.0   # pose noise: the relative noise at 1 m
        pose = RobotPose(t_ns=t_ns, x=self.rx + sigma * self._n(), y=self.ry + sigma * self._n(),
                         theta=self.rth, std_xy=max(1.0, sigma), std_theta=math.radians(1.0))
        return BallPercept(t_ns=t_ns, x=x, y=y, distance_std=std), pose
