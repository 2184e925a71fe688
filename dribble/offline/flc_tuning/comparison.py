"""Comparison of alignment controllers on held-out scenes: linear (Eq. 1) vs untuned FLC vs tuned FLC —
time to alignment, final |φ| and |γ| (of the virtual ball), path length — as a Markdown table and a PNG with the
paths of all controllers on one plot per scene.

Simulators are pluggable: a `SimulatorEntry` names a factory of objects with the `episodes.Simulator` interface
(`reset(scene, seed)`, `step(vx, vy, vtheta)` returning a state with robot_x/robot_y/robot_theta/ball_x/ball_y/
t_s/contact and optionally `fell`, `ball_in_robot_frame()`; a `close()` is called after the comparison). The
kinematic model and the pybullet stack (`dribble.offline.flc_tuning.pybullet_alignment`, registered by `dribble
tune-flc`, so behaviour
never imports the simulator) plug in the same way. matplotlib is imported lazily.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

from behaviour.alignment import AlignmentBehaviour
from behaviour.behaviour_settings import BehaviourSettings
from behaviour.controllers import AlignmentController
from dribble.core.field import FieldGeometry
from dribble.offline.flc_tuning.alignment_episodes import AlignedCriteria, EpisodeResult, evaluate
from dribble.offline.kinematic_model import KinematicScene
from dribble.offline.scenes.definitions import SCENES_FILE, load_scenes


def paper_scenes(path: Path = SCENES_FILE) -> list[tuple[str, KinematicScene]]:
    """The paper's Fig. 3 scenes from the one scenes file (dribble/offline/scenes/scenes.yaml), as kinematic starts."""
    scenes = load_scenes(path).scenes
    return [(f"scene {name.removeprefix('scene')}", KinematicScene(s.robot_x_mm, s.robot_y_mm, s.robot_theta,
                                                                  s.ball_x_mm, s.ball_y_mm))
            for name, s in scenes.items()]


@dataclass(frozen=True)
class SimulatorEntry:
    name: str
    factory: Callable[[], object]


@dataclass(frozen=True)
class ComparisonResult:
    simulator: str
    scene_names: tuple[str, ...]
    results: dict[str, list[EpisodeResult]]   # controller name -> one result per scene


def compare(controllers: dict[str, AlignmentController], behaviour: BehaviourSettings, sim: SimulatorEntry,
            scenes: Sequence[tuple[str, KinematicScene]], seed: int, criteria: AlignedCriteria,
            field: FieldGeometry) -> ComparisonResult:
    target = field.opponent_goal_mm
    s = sim.factory()
    results = {}
    try:
        for name, ctl in controllers.items():
            results[name] = evaluate(lambda c=ctl: AlignmentBehaviour(behaviour, target, c), s,
                                     [sc for _, sc in scenes], seed, target, criteria, field, record=True)
    finally:
        close = getattr(s, "close", None)
        if callable(close):
            close()
    return ComparisonResult(sim.name, tuple(n for n, _ in scenes), results)


def _mean(xs: Sequence[float]) -> float:
    return sum(xs) / len(xs) if xs else float("nan")


def ball_travel_mm(r: EpisodeResult) -> float:
    """Distance the ball rolled during a recorded episode (sum over the steps)."""
    b = r.ball_path
    return sum(math.hypot(q[0] - p[0], q[1] - p[1]) for p, q in zip(b, b[1:]))


def summary(cmp: ComparisonResult) -> dict[str, dict[str, float]]:
    from dribble.offline.stats import mean_ci
    out = {}
    for name, rs in cmp.results.items():
        out[name] = {
            "time_ci": mean_ci([r.time_s for r in rs]).as_dict(),
            "fitness_ci": mean_ci([r.time_s / (r.rho0_mm / 1000.0) for r in rs]).as_dict(),
            "reached": sum(r.reached for r in rs), "scenes": len(rs), "falls": sum(r.fell for r in rs),
            "mean_time_s": _mean([r.time_s for r in rs]),
            "mean_abs_phi_deg": _mean([abs(math.degrees(r.final_phi)) for r in rs]),
            "mean_abs_gamma_deg": _mean([abs(math.degrees(r.final_gamma)) for r in rs]),
            "mean_path_mm": _mean([r.path_length_mm for r in rs]),
            "fitness_s_per_m": _mean([r.time_s / (r.rho0_mm / 1000.0) for r in rs]),
            "mean_contacts": _mean([r.contacts for r in rs]),
            "mean_ball_travel_mm": _mean([ball_travel_mm(r) for r in rs]),
        }
    return out


def markdown(cmp: ComparisonResult, criteria: AlignedCriteria, field: FieldGeometry, png_name: str | None) -> str:
    lines = [f"### Simulator: {cmp.simulator}", "",
             f"An episode ends aligned at the ball (ρ < {criteria.rho_mm:g} mm, |φ_V| < {criteria.phi_deg:g}°, "
             f"|γ_V| < {criteria.gamma_deg:g}°), at {criteria.max_time_s:g} s or when the ball leaves the field "
             f"(|x| > {field.half_length_mm:g} mm or |y| > {field.half_width_mm:g} mm) "
             f"(not reached: time = {criteria.max_time_s:g} s). Final φ_V, γ_V: of the virtual ball. Means: "
             f"contact steps (control steps with a robot–ball contact) and ball travel (how far the ball rolled) "
             f"per episode.", "",
             "| scene | controller | reached | time to alignment (s) | final abs φ (°) | final abs γ (°) | "
             "path length (mm) | t/ρ₀ (s/m) |",
             "|---|---|---|---|---|---|---|---|"]
    for i, scene in enumerate(cmp.scene_names):
        for name, rs in cmp.results.items():
            r = rs[i]
            done = "yes" if r.reached else ("no (fell)" if r.fell else "no")
            lines.append(f"| {scene} | {name} | {done} | {r.time_s:.1f} | "
                         f"{abs(math.degrees(r.final_phi)):.1f} | {abs(math.degrees(r.final_gamma)):.1f} | "
                         f"{r.path_length_mm:.0f} | {r.time_s / (r.rho0_mm / 1000.0):.2f} |")
    from dribble.offline.validation import _ci
    lines += ["", "Mean over the held-out scenes [95 % CI over the scenes]:", "",
              "| controller | reached | mean time (s) | mean final abs φ (°) | mean final abs γ (°) | "
              "mean path (mm) | F of Eq. (2) (s/m) | contact steps | ball travel (mm) |",
              "|---|---|---|---|---|---|---|---|---|"]
    m_all = summary(cmp)
    for name, m in m_all.items():
        lines.append(f"| {name} | {m['reached']}/{m['scenes']} | {_ci(m['time_ci'])} | "
                     f"{m['mean_abs_phi_deg']:.1f} | {m['mean_abs_gamma_deg']:.1f} | {m['mean_path_mm']:.0f} | "
                     f"{_ci(m['fitness_ci'], 2)} | {m['mean_contacts']:.1f} | {m['mean_ball_travel_mm']:.0f} |")
    sig = significance(cmp)
    if sig is not None:
        from dribble.offline.stats import SIGNIFICANCE_NOTE
        from dribble.offline.validation import _diff, _p
        lines += ["", f"Tuned FLC minus the best baseline ({sig['best']}: the lowest mean F of Eq. (2) of the "
                  "baselines): time to alignment " + _diff(sig["time"]) + f" s (p {_p(sig['time'])}), F "
                  + _diff(sig["fitness"], 2) + f" s/m (p {_p(sig['fitness'])}), reached "
                  + _diff(sig["reached"], 0, 100) + f" % (p {_p(sig['reached'])}). " + SIGNIFICANCE_NOTE]
    if png_name:
        lines += ["", f"![paths]({png_name})"]
    return "\n".join(lines) + "\n"


def significance(cmp: ComparisonResult, subject: str = "tuned FLC") -> dict | None:
    """The subject against the best of the other controllers (lowest mean F of Eq. 2): Welch's t on the per-scene
    time and F, Fisher's exact test on the reached counts."""
    from dribble.offline.stats import fisher, welch
    if subject not in cmp.results or len(cmp.results) < 2:
        return None
    fit = {n: [r.time_s / (r.rho0_mm / 1000.0) for r in rs] for n, rs in cmp.results.items()}
    others = [n for n in cmp.results if n != subject]
    best = min(others, key=lambda n: _mean(fit[n]))
    a, b = cmp.results[subject], cmp.results[best]
    return {"best": best, "time": welch([r.time_s for r in a], [r.time_s for r in b]).as_dict(),
            "fitness": welch(fit[subject], fit[best]).as_dict(),
            "reached": fisher(sum(r.reached for r in a), len(a), sum(r.reached for r in b), len(b)).as_dict()}


def plot_paths(cmp: ComparisonResult, target: tuple[float, float], path: Path) -> None:
    """One subplot per scene with every controller's robot path and the ball's start, PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(cmp.scene_names)
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.6 * rows), squeeze=False)
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    for i, scene in enumerate(cmp.scene_names):
        ax = axes[i // cols][i % cols]
        for j, (name, rs) in enumerate(cmp.results.items()):
            r = rs[i]
            xs = [p[0] / 1000 for p in r.path]
            ys = [p[1] / 1000 for p in r.path]
            ax.plot(xs, ys, color=colours[j % 4], lw=1.4, label=f"{name} ({r.time_s:.1f} s"
                    f"{'' if r.reached else (', fell' if r.fell else ', not reached')})")
            ax.plot(xs[-1:], ys[-1:], "o", color=colours[j % 4], ms=3)
            bx = [p[0] / 1000 for p in r.ball_path]
            by = [p[1] / 1000 for p in r.ball_path]
            if bx and (abs(bx[-1] - bx[0]) > 0.01 or abs(by[-1] - by[0]) > 0.01):
                ax.plot(bx, by, ":", color=colours[j % 4], lw=1.0)
        first = next(iter(cmp.results.values()))[i]
        ax.plot(first.path[0][0] / 1000, first.path[0][1] / 1000, "ks", ms=5)
        ax.plot(first.ball_path[0][0] / 1000, first.ball_path[0][1] / 1000, "o", color="k", mfc="white", ms=7)
        ax.annotate("", xy=(target[0] / 1000, target[1] / 1000),
                    xytext=(first.ball_path[0][0] / 1000, first.ball_path[0][1] / 1000),
                    arrowprops=dict(arrowstyle="->", color="0.6", lw=0.8))
        ax.set_title(scene, fontsize=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=6, loc="best")
        ax.set_xlabel("x (m)", fontsize=7)
        ax.set_ylabel("y (m)", fontsize=7)
        ax.tick_params(labelsize=6)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.suptitle(f"Alignment paths ({cmp.simulator}); square: robot start, circle: ball, grey arrow: to target",
                 fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
