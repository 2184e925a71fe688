"""`dribble sim kick-test`: the robot walks straight into a resting ball; what does the foot do to it?

Per trial (issue 15): the simulated NAO (lockstep loop, walking engine, scripted forward walk at the requested
speed, no behaviour) walks from rest straight at a ball resting in front of its left or right foot (ball centre on
the centre line of that foot's sole outline). The approach is long enough to reach the requested speed and walk
`settle_s` at it, plus a seeded random part of one stride so that the foot meets the ball at every phase of the
gait; sensor and perception noise are seeded too. The robot keeps walking for `after_s` after the first contact.

Measured (ground truth, every 10 ms motion frame = physics step):
- first contact: the first frame with a contact point between the robot and the ball; which link, the contact
  height above the carpet, the contact point in the sole frame and the contact normal's elevation;
- foot speed: the touching link's velocity at the contact point in the frame before the contact (horizontal, and
  its component along the walking direction);
- ball speed just after contact: the ball's horizontal speed in the first frame after the first contact in which it
  touches nothing of the robot (separation; within `separation_window_s`), and the peak speed in that window;
- roll-out: how far the ball moved from its rest position until it stops, is touched again, or the window ends;
- rho > 500 mm within `after_s`: rho is the behaviour's robot-ball distance (robot frame origin = sole midpoint,
  to the ball centre, behaviour.geometry.dribble_geometry), 500 mm the paper's fault distance.

Compared with (per speed): the momentum-exchange estimate v_ball = (1 + e) v_foot (foot as an infinite mass,
head-on, e = the ball profile's foot restitution), its version along the measured contact normal
(1 + e)(v_foot . n)|n_h|, and the authors' kinematic contact model (dribble/offline/kinematic_model.py, §9c of
paper-reconstruction.md) run on the same approach.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
import sys
import time
from dataclasses import dataclass
from typing import Callable, Optional, Sequence

import numpy as np

from dribble.core import nao_model as nm
from dribble.offline.sim.evaluation_settings import load_sim_evaluation
from dribble.offline.sim.walk_trials import STAND_BEFORE_S, ScriptedCognition, WalkTask, walk_settings
from dribble.robot.stack import build_stack
from sim_backend.backend import PybulletBackend
from sim_backend.placement import rng_for

STREAM_KICK = 11
FALL_TILT_DEG = load_sim_evaluation().fall.trial_tilt_deg
REST_SPEED_MM_S = load_sim_evaluation().kick_test.rest_speed_mm_s
MM = 0.001


@dataclass(frozen=True)
class KickSpec:
    speeds_mm_s: tuple[float, ...]
    trials: int
    feet: tuple[str, ...]
    seed: int                  # trial k of every speed and foot has seed `seed + k`
    settle_s: float            # walked at the requested speed before the ball can be reached
    after_s: float             # observed after the first contact (the rho > 500 mm window)
    separation_window_s: float  # the ball must leave the foot within this to count as separated
    fault_rho_mm: float        # the paper's fault distance (rho beyond it: the ball is lost; scenes.yaml indices)

    def validate(self) -> None:
        from dribble.core.errors import DribbleError
        if self.trials < 1:
            raise DribbleError("kick-test: --trials must be >= 1")
        if not self.speeds_mm_s or any(not (0.0 < v <= 1000.0) for v in self.speeds_mm_s):
            raise DribbleError("kick-test: --speeds must be speeds in (0, 1000] mm/s")
        bad = [f for f in self.feet if f not in ("left", "right")]
        if bad or not self.feet:
            raise DribbleError(f"kick-test: --feet must be left and/or right, got {', '.join(bad) or 'none'}")


@dataclass
class KickTrial:
    speed_mm_s: float
    foot: str
    seed: int
    contact: bool
    fell: bool
    link: str = ""
    t_contact_s: float = math.nan
    robot_speed_mm_s: float = math.nan     # achieved walking speed over the last second before the contact
    foot_speed_mm_s: float = math.nan      # horizontal speed of the touching point, frame before the contact
    foot_speed_x_mm_s: float = math.nan    # ... its component along the walking direction
    normal_elevation_deg: float = math.nan  # of the contact normal pushing the ball (up = positive)
    normal_estimate_mm_s: float = math.nan  # (1 + e)(v_foot . n)|n_h|
    contact_height_mm: float = math.nan    # contact point above the carpet
    contact_x_mm: float = math.nan         # contact point in the sole frame (x forward, z up)
    contact_z_mm: float = math.nan
    ball_speed_mm_s: float = math.nan      # at separation
    ball_peak_mm_s: float = math.nan
    separated: bool = False
    deflection_deg: float = math.nan       # direction of the ball's motion at separation vs the walking direction
    ball_lift_mm: float = math.nan         # highest ball-centre rise above its rest height after the contact
    rollout_mm: float = math.nan
    rollout_end: str = ""
    rho_exceeded: bool = False
    rho_max_mm: float = math.nan
    contacts_after: int = 0                # separate touches during the window (first one included)


def approach(settings, speed: float, settle_s: float) -> tuple[float, float]:
    """(toe-to-ball gap mm, time s) that let the walk reach `speed` (its ramp, motion.walking: start steps, then
    accel_x_mm_s_per_step per step) and walk settle_s at it."""
    w = settings.motion.walking
    step_s = w.step_period_ms * 1e-3
    d, v, n = 0.0, 0.0, w.start_sway_steps
    while v < speed and n < 1000:
        v = min(speed, v + w.accel_x_mm_s_per_step)
        d += v * step_s
        n += 1
    return d + speed * settle_s, n * step_s + settle_s


def _sole_line_y_mm(side: str) -> float:
    """y of the centre line of a foot's sole outline, robot frame (stance feet at +-foot separation / 2)."""
    s = nm.SOLE
    offset = 0.5 * (s.outer - s.inner)  # outline centre relative to the sole frame, outwards
    return offset if side == "L" else -offset


def run_trial(settings, spec: KickSpec, speed: float, foot: str, seed: int) -> KickTrial:
    settings = walk_settings(settings)
    side = "L" if foot == "left" else "R"
    w = settings.motion.walking
    rng = rng_for(seed, STREAM_KICK)
    jitter = rng.uniform(0.0, 1.0)
    stride = 2.0 * speed * w.step_period_ms * 1e-3
    gap, t_arrive = approach(settings, speed, spec.settle_s)
    gap += jitter * stride
    radius = settings.ball.selected.radius_mm
    toe = max(row[2] for row in _foot_cal(settings).profile_mm)
    robot_x = -2500.0
    half_sep = 0.5 * w.foot_separation_mm
    ball_y = (half_sep if side == "L" else -half_sep) + _sole_line_y_mm(side)
    scene = dataclasses.replace(settings.backend.pybullet.scene, robot_x_mm=robot_x, robot_y_mm=0.0,
                                robot_theta_deg=0.0, ball_x_mm=robot_x + toe + gap + radius, ball_y_mm=ball_y,
                                randomise_xy_mm=0.0, randomise_theta_deg=0.0)
    pb = dataclasses.replace(settings.backend.pybullet, seed=seed, scene=scene, gui=False)
    settings = dataclasses.replace(settings, backend=dataclasses.replace(settings.backend, pybullet=pb))
    backend = PybulletBackend(settings)
    walk_time = 1.5 * (t_arrive + jitter * stride / speed) + 2.0 + spec.after_s  # the run ends after_s after contact
    task = WalkTask("kick", f"walk at {speed:g} mm/s into the ball", walk_time, lambda t: (speed, 0.0, 0.0),
                    (speed, 0.0, 0.0))
    loop = build_stack(settings, backend=backend, cognition=ScriptedCognition(task)).loop
    e = settings.ball.selected.foot_restitution
    period = 1.0 / backend.rate_hz
    trial = KickTrial(speed, foot, seed, contact=False, fell=False)
    st = {"k": 0, "prev_links": None, "contact_k": None, "sep_k": None, "rest": None, "ball0": None,
          "robot_hist": [], "touching": False, "z0": None, "done": False}

    def link_states(b):
        idx = list(b.robot.feet)
        out = {}
        for j, s in zip(idx, b.p.getLinkStates(b.robot.body, idx, computeLinkVelocity=1, computeForwardKinematics=1,
                                               physicsClientId=b.client)):
            out[j] = (np.array(s[0]), np.array(s[6]), np.array(s[7]))  # CoM position, linear, angular velocity
        return out

    def per_frame() -> bool:
        b = backend
        k = st["k"]
        st["k"] = k + 1
        if k == 0:
            return False
        gt = b.ground_truth()
        t = k * period
        if math.degrees(gt.torso_tilt) >= FALL_TILT_DEG:
            trial.fell = True
            return True
        bpos = np.array(b.p.getBasePositionAndOrientation(b.world.ball, physicsClientId=b.client)[0]) / MM
        if st["ball0"] is None:
            st["ball0"], st["z0"] = bpos.copy(), bpos[2]
        st["robot_hist"].append((t, gt.robot_x, gt.robot_y))
        cps = b.p.getContactPoints(bodyA=b.robot.body, bodyB=b.world.ball, physicsClientId=b.client)
        touching = bool(cps)
        new_touch = touching and not st["touching"]
        st["touching"] = touching
        states = link_states(b)
        if st["contact_k"] is None:
            if touching:
                _first_contact(b, trial, cps, st["prev_links"], t, e, st["robot_hist"])
                st["contact_k"] = k
                trial.contacts_after = 1
            st["prev_links"] = states
            return False
        # after the first contact
        trial.contacts_after += int(new_touch)
        bspeed = math.hypot(gt.ball_vx, gt.ball_vy)
        since = (k - st["contact_k"]) * period
        if since <= spec.separation_window_s:
            trial.ball_peak_mm_s = max(0.0 if math.isnan(trial.ball_peak_mm_s) else trial.ball_peak_mm_s, bspeed)
            if st["sep_k"] is None and not touching:
                st["sep_k"] = k
                trial.separated = True
                trial.ball_speed_mm_s = bspeed
                trial.deflection_deg = math.degrees(math.atan2(gt.ball_vy, gt.ball_vx))
        trial.ball_lift_mm = max(0.0 if math.isnan(trial.ball_lift_mm) else trial.ball_lift_mm, bpos[2] - st["z0"])
        rho = math.hypot(gt.ball_x - gt.robot_x, gt.ball_y - gt.robot_y)
        trial.rho_max_mm = max(0.0 if math.isnan(trial.rho_max_mm) else trial.rho_max_mm, rho)
        trial.rho_exceeded = trial.rho_exceeded or rho > spec.fault_rho_mm
        if st["rest"] is None and st["sep_k"] is not None:
            ended = ("touched again" if new_touch else "stopped" if bspeed < REST_SPEED_MM_S
                     else "window end" if since >= spec.after_s else "")
            if ended:
                st["rest"] = bpos.copy()
                trial.rollout_end = ended
                trial.rollout_mm = float(math.hypot(*(bpos[:2] - st["ball0"][:2])))
        if since >= spec.after_s:
            if st["rest"] is None:  # never separated: pushed along the whole window
                trial.rollout_end = "never separated"
                trial.rollout_mm = float(math.hypot(*(bpos[:2] - st["ball0"][:2])))
            st["done"] = True
            return True
        return False

    loop.run(duration_s=STAND_BEFORE_S + walk_time, done=per_frame)
    return trial


def _foot_cal(settings):
    from sim_backend.world_calibration import load_calibration
    return load_calibration(settings.backend.pybullet.calibration_file).foot


def _first_contact(b, trial: KickTrial, cps, prev_links, t: float, e: float, robot_hist) -> None:
    """Record the first contact: link, point, normal and the touching point's velocity one frame before."""
    trial.contact = True
    trial.t_contact_s = t
    deepest = min(cps, key=lambda c: c[8])  # smallest distance = deepest point
    link = deepest[3]
    names = {b.robot.feet[0]: "LFoot", b.robot.feet[1]: "RFoot"}
    trial.link = names.get(link) or next((n for n, j in b.robot.link_index.items() if j == link), str(link))
    point = np.array(deepest[5])
    n = -np.array(deepest[7])  # pybullet: normal on B (the ball) pointing to A (robot); the push is opposite
    trial.contact_height_mm = point[2] / MM
    trial.normal_elevation_deg = math.degrees(math.asin(max(-1.0, min(1.0, n[2]))))
    if link in b.robot.feet:
        soles = b.robot.sole_frames()
        o, rot = soles[0 if link == b.robot.feet[0] else 1]
        local = rot.T @ (point - o) / MM
        trial.contact_x_mm, trial.contact_z_mm = float(local[0]), float(local[2])
    if prev_links is not None and link in prev_links:
        com, v, w = prev_links[link]
        vp = v + np.cross(w, point - com)
        trial.foot_speed_mm_s = math.hypot(vp[0], vp[1]) / MM
        trial.foot_speed_x_mm_s = vp[0] / MM
        trial.normal_estimate_mm_s = (1.0 + e) * max(0.0, float(vp @ n)) * math.hypot(n[0], n[1]) / MM
    hist = [h for h in robot_hist if h[0] >= t - 1.0]
    if len(hist) >= 2 and hist[-1][0] > hist[0][0]:
        trial.robot_speed_mm_s = (hist[-1][1] - hist[0][1]) / (hist[-1][0] - hist[0][0])


# -- the authors' kinematic model on the same approach -----------------------------------------------------------------
def kinematic_trial(speed: float, seed: int, gap_mm: float, after_s: float, fault_rho_mm: float) -> dict:
    """The kinematic simulator (dribble/offline/kinematic_model.py, the authors' contact and rolling model with their
    parameters, behaviour/kinematic.yaml) walking at `speed` straight at a ball `gap_mm` + contact distance ahead;
    its speed limit raised to `speed` (it is defined up to 100 mm/s, the paper's walk)."""
    from dribble.offline.kinematic_model import KinematicScene, KinematicSim, load_kinematic_params
    p = load_kinematic_params()
    p = dataclasses.replace(p, vx_max_mm_s=max(p.vx_max_mm_s, speed))
    sim = KinematicSim(p)
    start = p.contact_distance_mm + gap_mm
    sim.reset(KinematicScene(0.0, 0.0, 0.0, start, 0.0), seed)
    t_contact, ball_speed, rho_max, exceeded = None, math.nan, 0.0, False
    steps = int(math.ceil((start / speed + 5.0 + after_s) / p.step_s))
    x0 = start
    rollout = math.nan
    for _ in range(steps):
        s = sim.step(speed, 0.0, 0.0)
        if s.contact and t_contact is None:
            t_contact = s.t_s
            ball_speed = math.hypot(s.ball_vx, s.ball_vy)
        elif s.contact and t_contact is not None and math.isnan(rollout):
            rollout = math.hypot(s.ball_x - x0, s.ball_y)
        if t_contact is not None:
            rho = math.hypot(s.ball_x - s.robot_x, s.ball_y - s.robot_y)
            rho_max = max(rho_max, rho)
            exceeded = exceeded or rho > fault_rho_mm
            if s.t_s - t_contact >= after_s:
                break
    if t_contact is not None and math.isnan(rollout):
        rollout = math.hypot(sim.bx - x0, sim.by)
    return {"contact": t_contact is not None, "ball_speed_mm_s": ball_speed, "rho_exceeded": exceeded,
            "rho_max_mm": rho_max, "rollout_mm": rollout}


# -- the experiment ----------------------------------------------------------------------------------------------------
def run(settings, spec: KickSpec, progress: Optional[Callable[[int, int, KickTrial, float], None]] = None) \
        -> list[KickTrial]:
    spec.validate()
    jobs = [(v, f, spec.seed + k) for v in spec.speeds_mm_s for f in spec.feet for k in range(spec.trials)]
    out = []
    t0 = time.perf_counter()
    for i, (v, f, seed) in enumerate(jobs):
        out.append(run_trial(settings, spec, v, f, seed))
        if progress is not None:
            progress(i + 1, len(jobs), out[-1], time.perf_counter() - t0)
    return out


def progress_bar(done: int, total: int, trial: KickTrial, elapsed: float) -> None:
    """A progress bar on stderr (one line per update when stderr is not a terminal)."""
    tty = sys.stderr.isatty()
    bar = "#" * int(30 * done / total)
    eta = elapsed / done * (total - done)
    line = (f"[{bar:<30s}] {done}/{total} trials  {trial.speed_mm_s:g} mm/s {trial.foot} seed {trial.seed}  "
            f"{elapsed:5.0f}s elapsed, ~{eta:4.0f}s left")
    sys.stderr.write(("\r" + line) if tty else (line + "\n"))
    if tty and done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def _median(values: Sequence[float]) -> float:
    vals = [v for v in values if not math.isnan(v)]
    return statistics.median(vals) if vals else math.nan


def _iqr(values: Sequence[float]) -> tuple[float, float]:
    vals = sorted(v for v in values if not math.isnan(v))
    if not vals:
        return (math.nan, math.nan)
    q = np.percentile(vals, [25, 75])
    return (float(q[0]), float(q[1]))


def summarise(settings, spec: KickSpec, trials: Sequence[KickTrial], kinematic_trials: int = 200) -> list[dict]:
    """Per requested speed (both feet pooled): medians [IQR] of the measured figures, the estimates and the
    kinematic model's figures over `kinematic_trials` seeded runs."""
    e = settings.ball.selected.foot_restitution
    rows = []
    for v in spec.speeds_mm_s:
        ts = [t for t in trials if t.speed_mm_s == v]
        hit = [t for t in ts if t.contact and not t.fell]
        gap, _ = approach(settings, v, spec.settle_s)
        kin = [kinematic_trial(v, s, gap, spec.after_s, spec.fault_rho_mm)
               for s in range(kinematic_trials)]
        kin_hit = [k for k in kin if k["contact"]]
        row = {
            "speed_mm_s": v, "trials": len(ts), "contacts": len(hit), "falls": sum(t.fell for t in ts),
            "robot_speed_mm_s": _median([t.robot_speed_mm_s for t in hit]),
            "foot_speed_mm_s": _median([t.foot_speed_mm_s for t in hit]),
            "foot_speed_iqr": _iqr([t.foot_speed_mm_s for t in hit]),
            "ball_speed_mm_s": _median([t.ball_speed_mm_s for t in hit]),
            "ball_speed_iqr": _iqr([t.ball_speed_mm_s for t in hit]),
            "ball_peak_mm_s": _median([t.ball_peak_mm_s for t in hit]),
            "separated": sum(t.separated for t in hit),
            "rollout_mm": _median([t.rollout_mm for t in hit]),
            "rollout_iqr": _iqr([t.rollout_mm for t in hit]),
            "rho_exceeded_fraction": (sum(t.rho_exceeded for t in hit) / len(hit)) if hit else math.nan,
            "contact_height_mm": _median([t.contact_height_mm for t in hit]),
            "contact_height_iqr": _iqr([t.contact_height_mm for t in hit]),
            "normal_elevation_deg": _median([t.normal_elevation_deg for t in hit]),
            "deflection_deg": _median([abs(t.deflection_deg) for t in hit]),
            "ball_lift_mm": _median([t.ball_lift_mm for t in hit]),
            "links": sorted({t.link for t in hit}),
            "momentum_estimate_mm_s": (1.0 + e) * _median([t.foot_speed_x_mm_s for t in hit]),
            "normal_estimate_mm_s": _median([t.normal_estimate_mm_s for t in hit]),
            "kinematic_ball_speed_mm_s": _median([k["ball_speed_mm_s"] for k in kin_hit]),
            "kinematic_rollout_mm": _median([k["rollout_mm"] for k in kin_hit]),
            "kinematic_rho_exceeded_fraction": (sum(k["rho_exceeded"] for k in kin_hit) / len(kin_hit))
            if kin_hit else math.nan,
        }
        rows.append(row)
    return rows


def _f(v: float, digits: int = 0) -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"


def markdown_table(rows: Sequence[dict]) -> str:
    head = ("| requested vx (mm/s) | walked (mm/s) | contacts | foot speed at contact (mm/s) | ball speed after "
            "contact (mm/s) | (1+e) v_foot (mm/s) | along normal (mm/s) | kinematic model (mm/s) | roll-out (mm) | "
            "kinematic roll-out (mm) | rho > 500 mm in 3 s | kinematic rho > 500 | contact height (mm) | normal "
            "elevation (deg) | ball deflection (deg) |")
    sep = "|" + "|".join(["---"] * (head.count("|") - 1)) + "|"
    lines = [head, sep]
    for r in rows:
        fi, bi, ri, hi = r["foot_speed_iqr"], r["ball_speed_iqr"], r["rollout_iqr"], r["contact_height_iqr"]
        lines.append(
            f"| {r['speed_mm_s']:g} | {_f(r['robot_speed_mm_s'])} | {r['contacts']}/{r['trials']} | "
            f"{_f(r['foot_speed_mm_s'])} [{_f(fi[0])}-{_f(fi[1])}] | {_f(r['ball_speed_mm_s'])} "
            f"[{_f(bi[0])}-{_f(bi[1])}] | {_f(r['momentum_estimate_mm_s'])} | {_f(r['normal_estimate_mm_s'])} | "
            f"{_f(r['kinematic_ball_speed_mm_s'])} | {_f(r['rollout_mm'])} [{_f(ri[0])}-{_f(ri[1])}] | "
            f"{_f(r['kinematic_rollout_mm'])} | {_f(100 * r['rho_exceeded_fraction'])} % | "
            f"{_f(100 * r['kinematic_rho_exceeded_fraction'])} % | {_f(r['contact_height_mm'], 1)} "
            f"[{_f(hi[0], 1)}-{_f(hi[1], 1)}] | {_f(r['normal_elevation_deg'])} | {_f(r['deflection_deg'])} |")
    return "\n".join(lines) + "\n"


def plot(rows: Sequence[dict], trials: Sequence[KickTrial], path: str, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    v = [r["speed_mm_s"] for r in rows]
    for t in trials:
        if t.contact and not t.fell:
            a1.scatter(t.speed_mm_s + (-2 if t.foot == "left" else 2), t.ball_speed_mm_s, s=8,
                       color="tab:blue" if t.foot == "left" else "tab:cyan", alpha=0.6)
    a1.plot(v, [r["ball_speed_mm_s"] for r in rows], "o-", color="tab:blue", label="simulated: ball after contact")
    a1.plot(v, [r["foot_speed_mm_s"] for r in rows], "s--", color="tab:gray", label="simulated: foot at contact")
    a1.plot(v, [r["momentum_estimate_mm_s"] for r in rows], "^:", color="tab:green", label="(1+e) v_foot")
    a1.plot(v, [r["kinematic_ball_speed_mm_s"] for r in rows], "x-", color="tab:red",
            label="kinematic model (authors)")
    a1.set_xlabel("requested walking speed (mm/s)")
    a1.set_ylabel("speed (mm/s)")
    a1.set_yscale("log")
    a1.set_ylim(10.0, 1e4)  # touches that barely moved the ball (< 10 mm/s) fall below the axis
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2.plot(v, [100 * r["rho_exceeded_fraction"] for r in rows], "o-", color="tab:blue", label="simulated")
    a2.plot(v, [100 * r["kinematic_rho_exceeded_fraction"] for r in rows], "x-", color="tab:red",
            label="kinematic model")
    a2.set_xlabel("requested walking speed (mm/s)")
    a2.set_ylabel("trials with rho > 500 mm within 3 s (%)")
    a2.set_ylim(-5, 105)
    a2.legend(fontsize=8)
    a2.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
