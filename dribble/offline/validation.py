"""`dribble validate`: the paper's Table 5 in the simulator — N seeded, jittered runs per scene and per pushing
controller, each beside its baselines, with 95 % confidence intervals and significance tests.

Per scene and pushing controller (`--pushing`, the first one is the subject, the others its baselines): success
rate, dribbling time t_f, the reference walk time t_walk and % time increased in both readings (the paper's:
t_f when the ball crosses the line against t_walk when the robot does; matched endpoints: t_walk until the
reference robot reaches the depth the dribbling robot had at t_f — dribble/offline/scenes/reference_walk.py), and
% faults; every figure with its 95 % interval, and the subject against the best baseline (Welch's t on t_f,
Fisher's exact test on the success rate; dribble/offline/stats.py). Markdown + CSV + `summary.json` + one PNG per
scene with all runs of the subject overlaid.

Runs that vary: run i of a scene uses the noise seed `seed·1000 + i` (the *seed block* `seed`) and starts from
the scene jittered by that seed (scenes.yaml `jitter`, `--no-jitter` to switch off); its reference walk uses the
same seed and start, and all pushing controllers see the same starts and seeds. Seed blocks used elsewhere, so not
for reporting: block 0 was used while `behaviour.aim_depth_mm` was chosen, block 7 by `dribble tune-compensation`.

Resumable: runs are units of work on an executor (dribble/offline/executor: worker processes of this machine, or
Ray tasks); each finished run comes back to this process, which writes it at once to
`OUT/<controller>/runs/<scene>-<seed>.json` (its wall-clock figures to `OUT/<controller>/timing/`, its log with
`--record` to `OUT/<controller>/logs/`) and each reference walk to `OUT/walk/<scene>-<seed>.json`; a second call
with the same OUT, on either executor, skips them. The run files are the same bytes on every executor.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from dribble.core.errors import DribbleError
from dribble.offline.pushing_choice import PushingChoice

_WORKER: dict = {}

#: seed blocks not to report on (used while developing or tuning)
USED_SEED_BLOCKS = {0: "used while behaviour.aim_depth_mm was chosen", 7: "used by dribble tune-compensation"}


@dataclass(frozen=True)
class ValidateSpec:
    scenes: tuple[str, ...]
    runs: int
    seed: int
    out: str
    profile_overlays: tuple[str, ...]
    robot: str = "Default"
    location: str = "Default"
    scenario: str = "Default"
    config: tuple[str, ...] = ()
    scenes_file: str | None = None
    record: bool = False
    pushing: tuple[PushingChoice, ...] = field(default=(PushingChoice("policy"),))
    jitter: bool = True
    walks: bool = True               # False: no reference walks (t_walk and % time increased left out)

    @property
    def seeds(self) -> list[int]:
        """The noise (and jitter) seed of each run of a scene (run i: seed·1000 + i)."""
        return [self.seed * 1000 + i for i in range(self.runs)]

    def scene_file(self):
        from dribble.offline.scenes.definitions import SCENES_FILE, load_scenes
        return load_scenes(Path(self.scenes_file) if self.scenes_file else SCENES_FILE)

    def load(self):
        from dribble.robot.configuration import load_settings
        return load_settings(self.robot, self.location, self.scenario, self.config + self.profile_overlays)

    def start(self, scene: str, seed: int, scenes=None):
        """The (jittered) start of run `seed` of `scene` (scenes: the loaded scene file, else it is loaded)."""
        from dribble.offline.scenes.definitions import jittered
        scenes = self.scene_file() if scenes is None else scenes
        spec = scenes.scene(scene)
        return jittered(spec, seed, scenes.jitter) if self.jitter else spec


def run_path(out: Path, label: str, scene: str, seed: int) -> Path:
    return out / label / "runs" / f"{scene}-{seed:06d}.json"


def walk_path(out: Path, scene: str, seed: int) -> Path:
    return out / "walk" / f"{scene}-{seed:06d}.json"


def timing_path(out: Path, label: str, scene: str, seed: int) -> Path:
    """Wall-clock figures of a run (wall time, motion-loop timing): beside the results, not in them, so the result
    files of a sweep are the same bytes on every executor and machine."""
    return out / label / "timing" / f"{scene}-{seed:06d}.json"


def log_path(out: Path, label: str, scene: str, seed: int) -> Path:
    return out / label / "logs" / f"{scene}-{seed:06d}.mcap"


def _write_atomic(path: Path, data: dict | bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".partial")
    if isinstance(data, bytes):
        tmp.write_bytes(data)
    else:
        tmp.write_text(json.dumps(data))
    tmp.replace(path)


#: fields of a scene result that are wall-clock measurements, not results (they go to timing_path)
TIMING_FIELDS = ("wall_s", "motion_timing")


def _settings(spec: ValidateSpec, choice: Optional[PushingChoice]):
    from dribble.offline.sim.session import simulation_settings
    s = spec.load().settings
    return simulation_settings(choice.apply(s) if choice is not None else s)


class ValidationUnits:
    """What the runs of one ValidateSpec need, loaded by the driver: the simulator settings of every pushing
    controller and of the reference walks, and the scenes. Workers get this, never a path: the configuration
    files, profiles and scenes file exist on the driver's machine only."""

    def __init__(self, spec: ValidateSpec):
        self.scenes = spec.scene_file()
        self.settings = {c.label: _settings(spec, c) for c in spec.pushing}
        self.walk_settings = _settings(spec, None) if spec.walks else None
        self.pushing = {c.label: c.spec for c in spec.pushing}
        self.record = spec.record
        #: worker-side caches (a simulator world per worker) are keyed by this, so a worker that ran another
        #: spec's units (tune-compensation's candidates share the workers) never reuses a world of other settings
        self.key = hashlib.sha256(repr((self.scenes, self.settings, self.walk_settings)).encode()).hexdigest()[:16]


class ValidationSweep:
    """The unit function of a sweep over one or more specs: item (part, kind, label, scene, seed, start) → the
    run's data, returned to the driver (which writes every file)."""

    def __init__(self, parts: list[ValidationUnits | None]):   # None: a spec with nothing left to run
        self.parts = tuple(parts)

    def __call__(self, item: tuple) -> dict:
        part, kind, label, scene, seed, start = item
        units = self.parts[part]
        if kind == "walk":
            w = _cached(("walk", units.key, ""), lambda: _new_walker(units)).walk(start, seed)
            return {"kind": "walk", "data": {"scene": scene, "seed": seed, **w.as_dict(), "start": start.__dict__}}
        return _dribble(units, label, scene, seed, start)


def _cached(key: tuple, make):
    """The worker's simulator world for `key` (one per worker process: a new one closes the other)."""
    if key not in _WORKER:
        for k in list(_WORKER):
            _WORKER.pop(k).close()
        _WORKER[key] = make()
    return _WORKER[key]


def _new_walker(units: ValidationUnits):
    from dribble.offline.scenes.reference_walk import ReferenceWalker
    return ReferenceWalker(units.walk_settings, units.scenes.reference_walk.lead_mm)


def _dribble(units: ValidationUnits, label: str, scene: str, seed: int, start) -> dict:
    import tempfile

    from dribble.offline.scenes.runner import SceneRunner, episode_summary, make_recorder, record_runs, result_dict
    runner = _cached(("dribble", units.key, label), lambda: SceneRunner(units.settings[label], units.scenes))
    recorder, log = None, None
    with tempfile.TemporaryDirectory(prefix="dribble-validate-") as tmp:
        if units.record:   # written here, sent back: the driver writes it into OUT
            recorder = make_recorder(Path(tmp) / "run.mcap", runner.session.settings, seed, scene)
            record_runs(runner, recorder)
        try:
            r = runner.run(scene, seed, start)
            if recorder is not None:
                from dribble.core.topics import EPISODE_TOPIC
                recorder.record(EPISODE_TOPIC, episode_summary(r, runner.field))
        finally:
            if recorder is not None:
                record_runs(runner, None)
                recorder.close()
        if recorder is not None:
            log = (Path(tmp) / "run.mcap").read_bytes()
    res = result_dict(r)
    timing = {k: res.pop(k) for k in TIMING_FIELDS}
    data = {**res, "pushing": units.pushing[label], "robot_path": r.robot_path, "ball_path": r.ball_path}
    return {"kind": "dribble", "label": label, "data": data, "timing": timing, "log": log}


def jobs(spec: ValidateSpec, names: list[str]) -> list[tuple]:
    """The runs still missing, (kind, label, scene, seed): reference walks first, then the dribbles controller by
    controller."""
    out = Path(spec.out)
    todo = [("walk", "", n, s) for n in names for s in spec.seeds if spec.walks and not walk_path(out, n, s).is_file()]
    todo += [("dribble", c.label, n, s) for c in spec.pushing for n in names for s in spec.seeds
             if not run_path(out, c.label, n, s).is_file()]
    return todo


def check_spec(spec: ValidateSpec) -> list[str]:
    """Bad input is one clear error now, before any run: unknown scene, configuration, profile, policy file.
    Returns the scene names."""
    from dribble.robot.stack import build_push_controller
    scenes_file = spec.scene_file()
    for s in spec.scenes:
        scenes_file.scene(s)
    settings = spec.load().settings
    for c in spec.pushing:
        build_push_controller(c.apply(settings))
    return [scenes_file.scene_name(s) for s in spec.scenes]


def _task_name(prefix: str, kind: str, label: str, scene: str, seed: int) -> str:
    return f"{prefix}{'reference walk' if kind == 'walk' else label} {scene}-{seed:06d}"


def _describe(name: str, r: dict) -> str:
    d = r["data"]
    if r["kind"] == "walk":
        return f"{name}: {d['reason']} {d['t_walk_s']:.1f} s"
    return f"{name}: {'goal' if d['success'] else d['reason']} in {d['time_s']:.1f} s"


def run_sweep(specs: list[ValidateSpec], executor) -> int:
    """Every missing run of every spec as one sweep on `executor`; the driver writes each run's files as it comes
    (run, timing, log), so an interrupted sweep resumes on any executor. Returns the number of runs done now."""
    parts, items, where = [], [], []
    names_of = [check_spec(spec) for spec in specs]
    for i, (spec, names) in enumerate(zip(specs, names_of)):
        Path(spec.out).mkdir(parents=True, exist_ok=True)
        todo = jobs(spec, names)
        if not todo:
            parts.append(None)
            continue
        units = ValidationUnits(spec)
        parts.append(units)
        prefix = f"{Path(spec.out).name}: " if len(specs) > 1 else ""
        for kind, label, scene, seed in todo:
            items.append((i, kind, label, scene, seed, spec.start(scene, seed, units.scenes)))
            where.append(_task_name(prefix, kind, label, scene, seed))
    if not items:
        return 0
    sweep = ValidationSweep(parts)
    for idx, r in executor.map_unordered(sweep, items, names=where, label="validate", describe=_describe):
        i, kind, label, scene, seed, _ = items[idx]
        out = Path(specs[i].out)
        if kind == "walk":
            _write_atomic(walk_path(out, scene, seed), r["data"])
            continue
        if r["log"] is not None:
            _write_atomic(log_path(out, label, scene, seed), r["log"])
        _write_atomic(timing_path(out, label, scene, seed), r["timing"])
        _write_atomic(run_path(out, label, scene, seed), r["data"])   # last: the run counts as done
    return len(items)


def validate(spec: ValidateSpec, executor) -> dict:
    """Run the missing runs of `spec` on `executor` (dribble/offline/executor) and summarise all its runs."""
    run_sweep([spec], executor)
    scenes_file = spec.scene_file()
    return summarise(spec, [scenes_file.scene_name(s) for s in spec.scenes])


# -- summary -----------------------------------------------------------------------------------------------------

def load_runs(out: Path, label: str, scene: str, seeds: list[int]) -> list[dict]:
    return [json.loads(p.read_text()) for p in (run_path(out, label, scene, s) for s in seeds) if p.is_file()]


def load_walks(out: Path, scene: str, seeds: list[int]) -> dict[int, dict]:
    walks = {}
    for s in seeds:
        p = walk_path(out, scene, s)
        if p.is_file():
            walks[s] = json.loads(p.read_text())
    return walks


def run_indices(run: dict, walk: Optional[dict]) -> dict:
    """t_walk and % time increased of one run in both readings (None where undefined: a failed run or walk)."""
    from dribble.offline.scenes.reference_walk import time_to_x
    out = {"t_walk_s": None, "t_walk_matched_s": None, "time_increased_pct": None,
           "time_increased_matched_pct": None}
    if walk is None or walk["reason"] != "reached":
        return out
    tw = walk["t_walk_s"]
    out["t_walk_s"] = tw
    if run["success"]:
        out["time_increased_pct"] = 100.0 * (run["time_s"] - tw) / tw
        twm = time_to_x(walk["trace"], run["robot_final_x_mm"])
        if twm is not None and twm > 0.0:
            out["t_walk_matched_s"] = twm
            out["time_increased_matched_pct"] = 100.0 * (run["time_s"] - twm) / twm
    return out


def _values(rows: list[dict], key: str) -> list[float]:
    return [r[key] for r in rows if r.get(key) is not None]


def controller_summary(runs: list[dict], walks: dict[int, dict], timeout_s: float) -> dict:
    from dribble.offline.stats import mean_ci, proportion_ci
    rows = [{**r, **run_indices(r, walks.get(r["seed"]))} for r in runs]
    ok = [r for r in rows if r["success"]]
    return {
        "runs": len(rows), "successes": len(ok), "seeds": [r["seed"] for r in rows],
        "success": proportion_ci(len(ok), len(rows)).as_dict(),
        "t_f_s": mean_ci(_values(ok, "time_s")).as_dict(),
        "t_f_per_run_s": [r["time_s"] if r["success"] else None for r in rows],
        "time_with_failures_s": mean_ci([r["time_s"] if r["success"] else timeout_s for r in rows]).as_dict(),
        "t_walk_s": mean_ci(_values(rows, "t_walk_s")).as_dict(),
        "t_walk_matched_s": mean_ci(_values(ok, "t_walk_matched_s")).as_dict(),
        "time_increased_pct": mean_ci(_values(ok, "time_increased_pct")).as_dict(),
        "time_increased_matched_pct": mean_ci(_values(ok, "time_increased_matched_pct")).as_dict(),
        # per run, in the order of "seeds" (None: a failed run or walk), for comparisons across validations
        "time_increased_per_run_pct": [r["time_increased_pct"] for r in rows],
        "time_increased_matched_per_run_pct": [r["time_increased_matched_pct"] for r in rows],
        "faults_pct": mean_ci(_values(rows, "faults_pct")).as_dict(),
        "failures": sorted({r["reason"] for r in rows if not r["success"]}),
    }


def best_baseline(table: dict[str, dict], baselines: list[str]) -> Optional[str]:
    """The baseline with the lowest mean time when a failed run counts at the scene's timeout."""
    scored = [(table[b]["time_with_failures_s"]["mean"], i, b) for i, b in enumerate(baselines)
              if table[b]["runs"] and table[b]["time_with_failures_s"]["mean"] is not None]
    return min(scored)[2] if scored else None


def compare_to_baseline(subject: dict, baseline: dict) -> dict:
    from dribble.offline.stats import fisher, welch
    ta = [v for v in subject["t_f_per_run_s"] if v is not None]
    tb = [v for v in baseline["t_f_per_run_s"] if v is not None]
    return {"t_f": welch(ta, tb).as_dict(),
            "success": fisher(subject["successes"], subject["runs"], baseline["successes"], baseline["runs"]).as_dict()}


def summarise(spec: ValidateSpec, names: list[str]) -> dict:
    out = Path(spec.out)
    seeds = spec.seeds
    scenes_file = spec.scene_file()
    labels = [c.label for c in spec.pushing]
    result: dict = {"seed_block": spec.seed, "seeds": [seeds[0], seeds[-1]], "jitter": spec.jitter,
                    "jitter_ranges": scenes_file.jitter.__dict__ if spec.jitter else None,
                    "pushing": {c.label: c.spec for c in spec.pushing}, "subject": labels[0], "scenes": {}}
    for name in names:
        walks = load_walks(out, name, seeds)
        timeout = scenes_file.scene(name).timeout_s
        table = {lab: controller_summary(load_runs(out, lab, name, seeds), walks, timeout) for lab in labels}
        entry = {"controllers": table}
        best = best_baseline(table, labels[1:])
        if best is not None:
            entry["best_baseline"] = best
            entry["subject_vs_best"] = compare_to_baseline(table[labels[0]], table[best])
        result["scenes"][name] = entry
    return result


# -- outputs -----------------------------------------------------------------------------------------------------

def _ci(d: dict, digits: int = 1, scale: float = 1.0) -> str:
    from dribble.offline.stats import MeanCI, fmt_ci
    lo, hi = d["ci95"]
    nan = float("nan")
    return fmt_ci(MeanCI(nan if d["mean"] is None else d["mean"], nan if lo is None else lo,
                         nan if hi is None else hi, d["n"], nan if d["sd"] is None else d["sd"]), digits, scale)


def _diff(d: dict, digits: int = 1, scale: float = 1.0) -> str:
    from dribble.offline.stats import Difference, fmt_diff
    nan = float("nan")
    lo, hi = d["ci95"]
    return fmt_diff(Difference(nan if d["diff"] is None else d["diff"], nan if lo is None else lo,
                               nan if hi is None else hi, nan, d["test"]), digits, scale)


def _p(d: dict) -> str:
    from dribble.offline.stats import fmt_p
    return fmt_p(float("nan") if d["p"] is None else d["p"])


ENDPOINT_NOTE = (
    "Endpoints: t_f ends when the *ball* crosses the goal line between the posts. t_walk is the same behaviour "
    "walking the same path without the ball (the dribbling cognition behind an ideally pushed ghost ball, pushing "
    "controller at the maximum speed; dribble/offline/scenes/reference_walk.py), from the same jittered start "
    "with the same seed; in the paper's reading it ends when the *robot* crosses the goal line, so the ball "
    "running ahead of the dribbling robot counts as time saved. The matched-endpoint t_walk ends when the "
    "reference robot reaches the depth (x) the dribbling robot had at t_f. % time increased = 100·(t_f − "
    "t_walk)/t_walk per run, over successful runs.")


def markdown(spec: ValidateSpec, summary: dict, profile: str, command: str) -> str:
    from dribble.offline.stats import SIGNIFICANCE_NOTE
    seeds = summary["seeds"]
    jit = summary["jitter_ranges"]
    ball = spec.load().settings.ball
    lines = [f"# Validation ({profile} profile)", "", f"Command: `{command}`", "",
             f"Ball: {ball.profile} ({ball.selected.description}, {ball.selected.diameter_mm:g} mm, "
             f"{ball.selected.mass_g:g} g).", "",
             f"Seed block {summary['seed_block']}: run i uses the noise seed {summary['seed_block']}·1000 + i "
             f"({seeds[0]}–{seeds[1]}). " + (f"Starts jittered per run: robot ±{jit['robot_xy_mm']:g} mm in x "
                                             f"and y, ±{jit['robot_theta_deg']:g}° heading; ball "
                                             f"±{jit['ball_xy_mm']:g} mm (scenes.yaml `jitter`)." if jit else
                                             "Starts not jittered (`--no-jitter`)."), ""]
    used = USED_SEED_BLOCKS.get(summary["seed_block"])
    if used:
        lines += [f"**Warning: seed block {summary['seed_block']} was {used}; these figures are not held out.**",
                  ""]
    lines += ["Pushing controllers (`--pushing`): " + ", ".join(
        f"`{lab}` ({'subject' if lab == summary['subject'] else 'baseline'}: {sp})"
        for lab, sp in summary["pushing"].items()) + ".", "",
        "| scene | pushing | runs | success | t_f (s) | t_walk (s) | % time increased (paper) | "
        "t_walk matched (s) | % time increased (matched) | faults (%) |", "|" + "---|" * 10]
    for name, entry in summary["scenes"].items():
        for lab, e in entry["controllers"].items():
            lines.append(f"| {name} | {lab} | {e['runs']} | {_ci(e['success'], 0, 100)} % | {_ci(e['t_f_s'])} | "
                         f"{_ci(e['t_walk_s'])} | {_ci(e['time_increased_pct'])} | {_ci(e['t_walk_matched_s'])} | "
                         f"{_ci(e['time_increased_matched_pct'])} | {_ci(e['faults_pct'])} |")
    if any("best_baseline" in e for e in summary["scenes"].values()):
        lines += ["", f"Subject (`{summary['subject']}`) against the best baseline of each scene (lowest mean time "
                  "with a failed run counted at the scene's timeout):", "",
                  "| scene | best baseline | Δ t_f (s) | p (Welch) | Δ success (%) | p (Fisher) |", "|" + "---|" * 6]
        for name, entry in summary["scenes"].items():
            if "best_baseline" not in entry:
                continue
            c = entry["subject_vs_best"]
            lines.append(f"| {name} | {entry['best_baseline']} | {_diff(c['t_f'])} | {_p(c['t_f'])} | "
                         f"{_diff(c['success'], 0, 100)} | {_p(c['success'])} |")
    lines += ["", ENDPOINT_NOTE, "", "faults = share of the run with ρ > 500 mm (ground truth), approach included. "
              + SIGNIFICANCE_NOTE, ""]
    for name in summary["scenes"]:
        lines.append(f"![{name}]({name}.png)")
    return "\n".join(lines) + "\n"


def write_outputs(spec: ValidateSpec, summary: dict, profile: str, command: str) -> None:
    from dribble.offline.scenes.runner import SceneResult, plot_runs
    out = Path(spec.out)
    with open(out / "validation.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["profile", "scene", "pushing", "runs", "success_rate", "t_f_mean_s", "t_f_ci_lo_s", "t_f_ci_hi_s",
                    "t_f_sd_s", "t_walk_mean_s", "time_increased_mean_pct", "t_walk_matched_mean_s",
                    "time_increased_matched_mean_pct", "faults_mean_pct"])
        for name, entry in summary["scenes"].items():
            for lab, e in entry["controllers"].items():
                w.writerow([profile, name, lab, e["runs"], e["success"]["mean"], e["t_f_s"]["mean"],
                            *e["t_f_s"]["ci95"], e["t_f_s"]["sd"], e["t_walk_s"]["mean"],
                            e["time_increased_pct"]["mean"], e["t_walk_matched_s"]["mean"],
                            e["time_increased_matched_pct"]["mean"], e["faults_pct"]["mean"]])
    (out / "summary.json").write_text(json.dumps({"profile": profile, "command": command, **summary}, indent=1,
                                                 allow_nan=False))
    (out / "validation.md").write_text(markdown(spec, summary, profile, command))
    subject = spec.pushing[0].label
    fld = spec.load().settings.field
    for name in summary["scenes"]:
        rs = load_runs(out, subject, name, spec.seeds)
        results = [SceneResult(scene=r["scene"], seed=r["seed"], success=r["success"], reason=r["reason"],
                               time_s=r["time_s"], faults_pct=r["faults_pct"],
                               robot_path=[tuple(p) for p in r["robot_path"]],
                               ball_path=[tuple(p) for p in r["ball_path"]]) for r in rs]
        if results:
            plot_runs(out / f"{name}.png", fld, results, f"{name}, {profile} profile, {subject}: {len(rs)} runs")


def resolve_profile(profile: str) -> tuple[str, tuple[str, ...]]:
    """'sim' (no overlay), 'robot-like' (calibration/sim/robot_like.yaml), any overlay file or a robot calibration."""
    from dribble.core.paths import CALIBRATION_DIR
    if profile == "sim":
        return "sim", ()
    if profile == "robot-like":
        return "robot-like", (str(CALIBRATION_DIR / "sim" / "robot_like.yaml"),)
    p = Path(profile)
    if not p.is_file():
        raise DribbleError(f"--profile {profile}: expected sim, robot-like or a calibration overlay file "
                           "(file not found)")
    from calibration.files import is_calibration_file
    if is_calibration_file(p):  # a robot calibration: the simulator plays it (calibration/play/profile.py)
        from calibration.play.profile import profile_overlay
        return p.stem, (str(profile_overlay(p)),)
    return p.stem, (str(p),)


def table_for_json(summary: dict) -> dict:
    def clean(v):
        if isinstance(v, float):
            return v if math.isfinite(v) else None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, list):
            return [clean(x) for x in v]
        return v
    return clean(summary)
