"""`dribble log plot LOG`: trajectories, ρ and vx over time, behaviour mode switches (one PNG); a match log (one
with the match behaviour's MatchState) gets the game-state timeline above them."""

from __future__ import annotations

import math
from pathlib import Path

from dribble.core import topics
from dribble.core.topics import GROUND_TRUTH_TOPIC
from dribble.offline.logs.reader import LogScanner
from dribble.robot.recording.recorder import LogError

_TOPICS = (GROUND_TRUTH_TOPIC, topics.ROBOT_POSE, topics.BALL_MODEL, topics.BEHAVIOUR_STATE, topics.MOTION_REQUEST,
           topics.MOTION_REQUEST_APPLIED, topics.MATCH_STATE, topics.REFEREE_TOPIC)
#: colours of the game states in the timeline
STATE_COLOURS = {"initial": "#bdbdbd", "standby": "#9e9e9e", "ready": "#64b5f6", "set": "#ffd54f",
                 "playing": "#81c784", "finished": "#616161"}
JUMP_MM = 300.0   # consecutive path samples farther apart than this: a robot or ball carried (the line is broken)


def _series(path: str | Path) -> dict:
    scan = LogScanner(path, topics=_TOPICS)
    s: dict = {k: [] for k in ("gt", "pose", "ball", "state", "request", "applied", "match", "referee")}
    for m in scan:
        r = m.decode()
        if m.topic == topics.MATCH_STATE:
            s["match"].append(r)
        elif m.topic == topics.REFEREE_TOPIC:
            s["referee"].append(r)
        elif m.topic == GROUND_TRUTH_TOPIC:
            s["gt"].append(r)
        elif m.topic == topics.ROBOT_POSE:
            s["pose"].append(r)
        elif m.topic == topics.BALL_MODEL:
            s["ball"].append(r)
        elif m.topic == topics.BEHAVIOUR_STATE:
            s["state"].append(r)
        elif m.topic == topics.MOTION_REQUEST:
            s["request"].append(r)
        else:
            s["applied"].append(r)
    s["complete"], s["problem"] = scan.complete, scan.problem
    return s


def _ball_in_field(balls: list, poses: list) -> tuple[list[float], list[float]]:
    """Ball model (robot frame) → field frame with the latest robot pose at each ball time (poses time-sorted)."""
    xs, ys = [], []
    j = -1
    for b in balls:
        if not b.valid:
            continue
        while j + 1 < len(poses) and poses[j + 1][0] <= b.t_ns:
            j += 1
        if j < 0:
            continue
        _, px, py, pt = poses[j]
        c, sn = math.cos(pt), math.sin(pt)
        xs.append(px + c * b.x - sn * b.y)
        ys.append(py + sn * b.x + c * b.y)
    return xs, ys


def _broken(xs: list[float], ys: list[float]) -> tuple[list[float], list[float]]:
    """A path with NaN inserted where consecutive samples jump (carried by a referee), so no line is drawn there."""
    bx: list[float] = []
    by: list[float] = []
    for i, (x, y) in enumerate(zip(xs, ys)):
        if i and math.hypot(x - xs[i - 1], y - ys[i - 1]) > JUMP_MM:
            bx.append(math.nan)
            by.append(math.nan)
        bx.append(x)
        by.append(y)
    return bx, by


def _spans(match: list, key) -> list[tuple[str, float, float]]:
    """(value, start s, end s) runs of `key(MatchState)` over the log."""
    out: list[tuple[str, float, float]] = []
    for a, b in zip(match, match[1:] + match[-1:]):
        v = key(a)
        t0, t1 = a.t_ns * 1e-9, b.t_ns * 1e-9
        if out and out[-1][0] == v and abs(out[-1][2] - t0) < 1e-6:
            out[-1] = (v, out[-1][1], t1)
        else:
            out.append((v, t0, t1))
    return out


def _timeline(ax, match: list, referee: list) -> None:
    """Game states (as the robot obeyed them), penalties, goals and the referee's ball decisions over time."""
    for value, t0, t1 in _spans(match, lambda m: m.state.value):
        ax.broken_barh([(t0, t1 - t0)], (1.0, 0.8), color=STATE_COLOURS.get(value, "white"))
    for value, t0, t1 in _spans(match, lambda m: m.penalty.value):
        if value != "none":
            ax.broken_barh([(t0, t1 - t0)], (0.1, 0.8), color="#e53935")
            ax.text(t0, 0.5, f" {value}", va="center", fontsize=7)
    for value, t0, t1 in _spans(match, lambda m: "lost" if not m.connected else "ok"):
        if value == "lost":
            ax.broken_barh([(t0, t1 - t0)], (1.0, 0.8), color="none", hatch="//", edgecolor="k")
    prev = None
    for m in match:
        if prev is not None and (m.our_score, m.their_score) != (prev.our_score, prev.their_score):
            ax.axvline(m.t_ns * 1e-9, color="k", lw=1.2)
            ax.text(m.t_ns * 1e-9, 2.05, f"{m.our_score}:{m.their_score}", ha="center", fontsize=8)
        prev = m
    for e in referee:
        if e.kind.value in ("kick_in", "goal_kick", "corner_kick"):
            ax.plot(e.t_ns * 1e-9, 2.3, "v", color="tab:orange", ms=5)
    import matplotlib.patches as mpatches
    handles = [mpatches.Patch(color=c, label=k) for k, c in STATE_COLOURS.items()]
    handles.append(mpatches.Patch(color="#e53935", label="penalised"))
    ax.legend(handles=handles, ncol=len(handles), fontsize=7, loc="upper right", frameon=False)
    ax.set_ylim(0.0, 3.3)
    ax.set_yticks([0.5, 1.4], ["penalty", "state"])
    ax.set_xlabel("t [s]   (black lines: goals, ours:theirs; triangles: ball out, placed by the referee)",
                  fontsize=8)
    ax.set_title("game (the GameController states the robot obeyed)")


def plot_log(path: str | Path, out: str | Path, *, overwrite: bool = False) -> Path:
    out = Path(out)
    if out.exists() and not overwrite:
        raise LogError(f"{out}: file exists; not overwriting it (give another -o or --force)")
    s = _series(path)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if s["match"]:
        fig = plt.figure(figsize=(12, 10))
        grid = fig.add_gridspec(3, 2, height_ratios=(0.8, 3, 3))
        _timeline(fig.add_subplot(grid[0, :]), s["match"], s["referee"])
        axes = [[fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])],
                [fig.add_subplot(grid[2, 0]), fig.add_subplot(grid[2, 1])]]
    else:
        fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    ax = axes[0][0]
    poses = [(g.t_ns, g.robot_x, g.robot_y, g.robot_theta) for g in s["gt"]] or \
        [(p.t_ns, p.x, p.y, p.theta) for p in s["pose"]]
    if s["gt"]:
        ax.plot(*_broken([g.robot_x for g in s["gt"]], [g.robot_y for g in s["gt"]]), label="robot (ground truth)")
        ax.plot(*_broken([g.ball_x for g in s["gt"]], [g.ball_y for g in s["gt"]]), label="ball (ground truth)")
    if s["pose"]:
        ax.plot([p.x for p in s["pose"]], [p.y for p in s["pose"]], ".", ms=3, label="robot pose estimate")
    bx, by = _ball_in_field(s["ball"], poses)
    if bx:
        ax.plot(bx, by, ".", ms=2, label="ball model")
    ax.set_title("trajectories (field frame)")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_aspect("equal", adjustable="datalim")
    if ax.lines:
        ax.legend(fontsize=8)

    ax = axes[0][1]
    if s["state"]:
        ax.plot([b.t_ns * 1e-9 for b in s["state"]], [b.rho for b in s["state"]], label="ρ (robot-ball)")
        ax.plot([b.t_ns * 1e-9 for b in s["state"]], [b.psi for b in s["state"]], label="ψ (ball-target)")
        ax.legend(fontsize=8)
    ax.set_title("distances")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("[mm]")

    ax = axes[1][0]
    for key, label, style in (("request", "vx requested", "-"), ("applied", "vx applied by motion", "--")):
        if s[key]:
            ax.plot([r.t_ns * 1e-9 for r in s[key]], [r.vx for r in s[key]], style, label=label)
    if ax.lines:
        ax.legend(fontsize=8)
    ax.set_title("forward speed")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("vx [mm/s]")

    ax = axes[1][1]
    modes = ["stand", "search", "align", "push"]
    if s["state"]:
        t = [b.t_ns * 1e-9 for b in s["state"]]
        ax.step(t, [modes.index(b.mode.value) for b in s["state"]], where="post")
        prev = None
        for b in s["state"]:
            if prev is not None and b.mode != prev:
                ax.axvline(b.t_ns * 1e-9, color="grey", lw=0.5)
            prev = b.mode
    ax.set_yticks(range(len(modes)), modes)
    ax.set_title("behaviour mode (switches marked)")
    ax.set_xlabel("t [s]")
    title = f"{Path(path).name}" + ("" if s["complete"] else "  (truncated log)")
    fig.suptitle(title)
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=100)
    except OSError as exc:
        raise LogError(f"{out}: cannot write the plot ({exc.strerror})") from None
    finally:
        plt.close(fig)
    return out
