"""results/calibration.md from the outputs of the `calibration` results target (dribble/offline/results/targets.py):
the recovery of known perturbations from simulator logs (section 1) and the compensation study (section 2).

Reads only files: the JSON that `dribble calibrate`, `dribble tune-compensation` and `dribble validate` print or
write, the calibration files (calibration/robots/, calibration/fit/nominal_walk.yaml) and the fit's parameters
(calibration/fit/fit.yaml), so it stays below the tools that made them.
"""

from __future__ import annotations

import json
import math
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import yaml

from calibration.files import read_calibration
from dribble.core.errors import DribbleError
from dribble.core.paths import PROJECT_ROOT

FIT_FILE = PROJECT_ROOT / "calibration" / "fit" / "fit.yaml"
NOMINAL_WALK_FILE = PROJECT_ROOT / "calibration" / "fit" / "nominal_walk.yaml"
ROBOTS = PROJECT_ROOT / "calibration" / "robots"
AXES = ("vx", "vy", "vtheta")


def fit_settings() -> dict:
    return yaml.safe_load(FIT_FILE.read_text(encoding="utf-8"))


@dataclass(frozen=True)
class Quantity:
    """One fitted quantity of a calibration: its key in `dribble calibrate --json`, the true value, tolerance."""

    label: str
    key: str
    true: float
    tolerance: float | None          # absolute (latency) or relative (the rest); None: not checked
    relative: bool
    unit: str = ""
    digits: int = 3

    def error(self, value: float) -> float:
        return value / self.true - 1.0 if self.relative else value - self.true

    def within(self, value: float) -> bool | None:
        if self.tolerance is None:
            return None
        return abs(self.error(value)) <= self.tolerance + 1e-12

    def fmt(self, v: float) -> str:
        return f"{v:.{self.digits}f}{(' ' + self.unit) if self.unit else ''}"

    def fmt_error(self, value: float) -> str:
        e = self.error(value)
        return f"{100 * e:+.1f} %" if self.relative else f"{e:+.1f} {self.unit}"


def quantities(robot: str, acceptance: dict) -> list[Quantity]:
    """The checked quantities of the known calibration calibration/robots/<robot>.yaml."""
    cal = read_calibration(ROBOTS / f"{robot}.yaml")
    ball = cal.ball.deceleration_m_s2
    qs = [Quantity(f"walk speed scale {a}", f"walk.speed_scale[{k}]", cal.walk.speed_scale[k],
                   acceptance["speed_scale_rel"], True) for k, a in enumerate(AXES)]
    qs.append(Quantity("request latency (pooled over the axes)", "walk.request_latency_ms",
                       cal.walk.request_latency_ms, acceptance["latency_ms"], False, "ms", 1))
    qs += [Quantity(f"  latency of {a} alone", f"walk.latency_ms[{a}]", cal.walk.request_latency_ms, None, False,
                    "ms", 1) for a in AXES]
    qs.append(Quantity("ball percept noise scale", "percept.ball_noise_scale", cal.percept.ball_noise_scale,
                       acceptance["ball_noise_scale_rel"], True))
    if ball is not None:
        qs.append(Quantity("ball deceleration", "ball.deceleration_m_s2", ball, acceptance["deceleration_rel"], True,
                           "m/s²"))
    qs.append(Quantity("ball percept latency", "percept.latency_ms", cal.percept.latency_ms, None, False, "ms", 0))
    return qs


def _yes(ok: bool | None) -> str:
    return "—" if ok is None else ("yes" if ok else "**no**")


def _ci(e: dict, q: Quantity) -> str:
    return f"{e['ci95'][0]:.{q.digits}f}–{e['ci95'][1]:.{q.digits}f}"


def recovery_table(robot: str, fit: dict, fit_nominal: dict, acceptance: dict) -> str:
    """Known perturbations against the fit of two log pairs (with baseline) and of the same logs against the
    measured nominal walk (without baseline)."""
    rows = ["| quantity | true | fitted (vs --baseline logs) | 95 % CI | error | within tolerance | fitted vs the "
            "measured nominal walk | within tolerance |", "|---|---|---|---|---|---|---|---|"]
    for q in quantities(robot, acceptance):
        e, n = fit["values"].get(q.key), fit_nominal["values"].get(q.key)
        if e is None:
            rows.append(f"| {q.label} | {q.fmt(q.true)} | not identified | | | | | |")
            continue
        tol = "" if q.tolerance is None else (f" (±{100 * q.tolerance:g} %)" if q.relative
                                              else f" (±{q.tolerance:g} {q.unit})")
        rows.append(f"| {q.label} | {q.fmt(q.true)} | {q.fmt(e['value'])} | {_ci(e, q)} | {q.fmt_error(e['value'])} "
                    f"| {_yes(q.within(e['value']))}{tol if q.tolerance is not None else ''} | "
                    f"{q.fmt(n['value']) if n else '—'} | {_yes(q.within(n['value'])) if n else '—'} |")
    return "\n".join(rows)


def spread_table(robot: str, pairs: Sequence[dict], seeds: Sequence[int], acceptance: dict) -> str:
    """Single log pairs, one per seed: mean, sd, range and how many within tolerance."""
    rows = ["| quantity | true | mean | sd | min – max | within tolerance |", "|---|---|---|---|---|---|"]
    for q in quantities(robot, acceptance):
        xs = [p["values"][q.key]["value"] for p in pairs if q.key in p["values"]]
        if not xs:
            continue
        ok = [q.within(x) for x in xs]
        within = "—" if ok[0] is None else f"{sum(bool(o) for o in ok)}/{len(xs)}"
        sd = statistics.stdev(xs) if len(xs) > 1 else float("nan")
        rows.append(f"| {q.label} | {q.fmt(q.true)} | {q.fmt(statistics.fmean(xs))} | {sd:.{q.digits}f} | "
                    f"{min(xs):.{q.digits}f} – {max(xs):.{q.digits}f} | {within} |")
    rows.append(f"\nSeeds {', '.join(str(s) for s in seeds)}: each robot log with the nominal log of the same seed "
                "as its baseline.")
    return "\n".join(rows)


def schedule_table(fit: dict) -> str:
    ex = fit["excitation"]
    rows = ["| from (s) | mode | vx (mm/s) | vy (mm/s) | vθ (°/s) |", "|---|---|---|---|---|"]
    for s in ex["schedule"]:
        rows.append(f"| {s['at_s']:g} | {s['mode']} | {s['vx_mm_s']:g} | {s['vy_mm_s']:g} | {s['vtheta_deg_s']:g} |")
    return "\n".join(rows)


def nominal_walk_table(path: Path = NOMINAL_WALK_FILE) -> str:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    rows = ["| axis | gain (achieved / requested) | 95 % CI | lag (ms) | 95 % CI | bias | residual rms |",
            "|---|---|---|---|---|---|---|"]
    for a in AXES:
        r = data[a]
        unit = "°/s" if a == "vtheta" else "mm/s"
        rows.append(f"| {a} | {r['gain']:.4f} | {r['gain_ci95'][0]:.4f}–{r['gain_ci95'][1]:.4f} | {r['lag_ms']:.1f} | "
                    f"{r['lag_ci95_ms'][0]:.1f}–{r['lag_ci95_ms'][1]:.1f} | {r['bias']:.2f} {unit} | "
                    f"{r['residual_rms']:.2f} {unit} |")
    p = data["provenance"]
    rows.append(f"\nMeasured by `{p['command']}` at git revision `{p['revision']}` on {p['date']} ({p['machine']}), "
                f"seeds {', '.join(str(s) for s in p['seeds'])}; settings digest `{p['settings_digest'][:12]}`.")
    return "\n".join(rows)


def same_values(a: Path, b: Path) -> bool:
    """Whether two calibration files describe the same robot (provenance aside)."""
    ca, cb = read_calibration(a), read_calibration(b)
    keys = ("walk", "joint_offsets_deg", "foot_selector", "flc", "percept", "ball")
    return all(getattr(ca, k) == getattr(cb, k) for k in keys)


def load_json(path: Path) -> dict:
    """A JSON input of the report; a missing or unreadable one is one DribbleError naming it."""
    path = Path(path)
    if not path.is_file():
        raise DribbleError(f"calibration report: input {path} is missing (made by the `calibration` results "
                           "target: dribble results --only calibration)")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise DribbleError(f"calibration report: input {path} is not readable JSON ({e})") from None
    if not isinstance(data, dict):
        raise DribbleError(f"calibration report: input {path}: expected a JSON object")
    return data


def finite(x) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x)


# -- the whole study: what the `calibration` results target runs and where its files are -------------------------

CONDITIONS = ("nominal", "perturbed", "compensated")
#: the compared figures: (key in the summary, per-run key of `dribble validate --json`, label, digits)
METRICS = (("t_f_s", "t_f_per_run_s", "t_f (s)", 1),
           ("time_increased_pct", "time_increased_per_run_pct", "% time increased (paper)", 2),
           ("time_increased_matched_pct", "time_increased_matched_per_run_pct", "% time increased (matched)", 2))
#: the figure of the acceptance check (issue 10: "% time increased closer to the unperturbed figure")
VERDICT_METRIC = "time_increased_pct"


@dataclass(frozen=True)
class Study:
    """What the `calibration` results target runs (the sizes are set in dribble/offline/results/targets.py)."""

    robot: str                       # calibration/robots/<robot>.yaml: the known perturbations
    fitted: str                      # name of the fitted calibration (shipped: calibration/robots/<fitted>.yaml)
    pair_seeds: tuple[int, ...]      # the fit of section 1: robot and nominal baseline logs of these seeds
    spread_seeds: tuple[int, ...]    # single log pairs, one fit per seed
    runs: int                        # scene-1 validation runs per condition
    seed_block: int                  # the validation seed block (held out: not the tuning's)
    tune_options: tuple[str, ...] = ()   # options of `dribble tune-compensation` beyond its defaults (none: its grid)

    @property
    def tuned(self) -> str:
        return f"{self.fitted}_tuned"

    @property
    def robot_file(self) -> str:
        return f"calibration/robots/{self.robot}.yaml"


@dataclass(frozen=True)
class StudyFiles:
    """The files of the study in its work folder (written by the target, read by `report`)."""

    work: Path

    def log(self, who: str, seed: int) -> Path:
        return self.work / "logs" / f"{who}-{seed}.mcap"

    @property
    def fit_pair(self) -> Path:
        return self.work / "fit_pair.json"

    @property
    def fit_nominal_walk(self) -> Path:
        return self.work / "fit_nominal_walk.json"

    def fit_single(self, seed: int) -> Path:
        return self.work / f"fit_single-{seed}.json"

    def calibration(self, name: str) -> Path:
        return self.work / f"{name}.yaml"

    @property
    def tune(self) -> Path:
        return self.work / "tune.json"

    @property
    def tune_runs(self) -> Path:
        return self.work / "tune"

    def validation(self, condition: str) -> Path:
        return self.work / f"validate-{condition}.json"

    def validation_runs(self, condition: str) -> Path:
        return self.work / f"validate-{condition}"


def condition_options(study: Study, files: StudyFiles, condition: str) -> tuple[str, ...]:
    """The `dribble validate` options of a condition beyond the scenes, runs, seed block and output."""
    if condition == "nominal":
        return ("--profile", "sim")
    if condition == "perturbed":
        return ("--profile", study.robot_file)
    if condition == "compensated":
        return ("--profile", study.robot_file, "--config", str(files.calibration(study.tuned)))
    raise DribbleError(f"calibration study: unknown condition {condition!r} (known: {', '.join(CONDITIONS)})")


def _subject(data: dict, path: Path) -> dict:
    """The one scene's subject controller of a `dribble validate --json` object."""
    scenes = data.get("scenes")
    if not isinstance(scenes, dict) or len(scenes) != 1:
        raise DribbleError(f"calibration report: {path}: expected the validation of exactly one scene, got "
                           f"{sorted(scenes) if isinstance(scenes, dict) else scenes!r}")
    (scene,) = scenes.values()
    try:
        entry = scene["controllers"][data["subject"]]
    except (KeyError, TypeError):
        raise DribbleError(f"calibration report: {path}: no figures of the subject controller") from None
    for _, key, _, _ in METRICS:
        if not isinstance(entry.get(key), list):
            raise DribbleError(f"calibration report: {path}: no per-run list {key!r} (made by an older "
                               "`dribble validate`?)")
    return entry


def per_run(entry: dict, key: str) -> list[float]:
    return [float(v) for v in entry[key] if v is not None]


def closer_verdict(nominal: Sequence[float], perturbed: Sequence[float], compensated: Sequence[float]) -> dict:
    """Whether compensation brings the perturbed robot's figure closer to the nominal one: the compensated mean is
    nearer the nominal mean than the perturbed mean is, and compensated differs from perturbed (Welch, p < 0.05)."""
    from dribble.offline.stats import mean_ci, welch
    n, p, c = mean_ci(nominal), mean_ci(perturbed), mean_ci(compensated)
    vs_p, vs_n = welch(compensated, perturbed), welch(compensated, nominal)
    gap_before, gap_after = abs(p.mean - n.mean), abs(c.mean - n.mean)
    closer = gap_after < gap_before
    tested = math.isfinite(vs_p.p)
    yes = closer and tested and vs_p.significant
    if yes:
        why = "nearer the nominal mean, and the change from perturbed is significant"
    elif not closer:
        why = "not nearer the nominal mean than the perturbed robot"
    elif not tested:
        why = "nearer the nominal mean, but too few runs to test the change from perturbed"
    else:
        why = "nearer the nominal mean, but the change from perturbed is not significant (p ≥ 0.05)"
    return {"closer": yes, "nearer_nominal_mean": closer, "gap_perturbed": gap_before, "gap_compensated": gap_after,
            "compensated_vs_perturbed": vs_p.as_dict(), "compensated_vs_nominal": vs_n.as_dict(), "why": why}


def _fmt(m, digits: int) -> str:
    from dribble.offline.stats import fmt_ci
    return fmt_ci(m, digits)


def validation_section(study: Study, files: StudyFiles) -> tuple[str, dict]:
    """Section 2's tables (conditions with 95 % CIs, differences with Welch p) and the measured verdict."""
    from dribble.offline.stats import fmt_diff, fmt_p, mean_ci, proportion_ci, welch
    entries = {c: _subject(load_json(files.validation(c)), files.validation(c)) for c in CONDITIONS}
    what = {"nominal": ("nominal simulator (`--profile sim`)", "plain"),
            "perturbed": (f"`{study.robot}` played by the simulator (`--profile {study.robot_file}`)", "plain"),
            "compensated": (f"`{study.robot}` played by the simulator", f"compensating the fitted, tuned calibration "
                            f"(`--config {files.calibration(study.tuned)}`)")}
    rows = ["| condition | robot | behaviour | success | " + " | ".join(label for _, _, label, _ in METRICS) +
            " | t_walk (s) |", "|---|---|---|---|" + "---|" * len(METRICS) + "---|"]
    summary: dict = {"conditions": {}, "comparisons": {}}
    for c in CONDITIONS:
        e = entries[c]
        succ = proportion_ci(int(e["successes"]), int(e["runs"]))
        cis = {k: mean_ci(per_run(e, key)) for k, key, _, _ in METRICS}
        t_walk = f"{e['t_walk_s']['mean']:.1f}" if finite(e["t_walk_s"].get("mean")) else "–"
        rows.append(f"| {c} | {what[c][0]} | {what[c][1]} | {e['successes']}/{e['runs']} | " +
                    " | ".join(_fmt(cis[k], d) for k, _, _, d in METRICS) + f" | {t_walk} |")
        summary["conditions"][c] = {"runs": e["runs"], "successes": e["successes"], "success": succ.as_dict(),
                                    "seeds": e["seeds"], **{k: cis[k].as_dict() for k in cis},
                                    "t_walk_s": e["t_walk_s"]}
    diff_rows = ["| figure | compensated − perturbed [95 % CI] | Welch p | compensated − nominal [95 % CI] | Welch p "
                 "| compensated closer to nominal |", "|---|---|---|---|---|---|"]
    for k, key, label, d in METRICS:
        v = closer_verdict(*(per_run(entries[c], key) for c in CONDITIONS))
        vp = welch(per_run(entries["compensated"], key), per_run(entries["perturbed"], key))
        vn = welch(per_run(entries["compensated"], key), per_run(entries["nominal"], key))
        diff_rows.append(f"| {label} | {fmt_diff(vp, d)} | {fmt_p(vp.p)} | {fmt_diff(vn, d)} | {fmt_p(vn.p)} | "
                         f"{'**yes**' if v['closer'] else '**no**'} ({v['why']}) |")
        summary["comparisons"][k] = v
    verdict = summary["comparisons"][VERDICT_METRIC]
    summary["verdict"] = {"metric": VERDICT_METRIC, "compensated_closer_to_nominal": verdict["closer"],
                          "why": verdict["why"]}
    return "\n".join(rows) + "\n\n" + "\n".join(diff_rows), summary


def tune_section(tune: dict) -> tuple[str, dict]:
    cands = sorted(tune["candidates"], key=lambda c: c["gain"])
    head = "| FLC gain scale | " + " | ".join(
        f"**{c['gain']:g}**" if c["gain"] == tune["best_gain"] else f"{c['gain']:g}" for c in cands) + " |"
    line = "| mean dribbling time (s) | " + " | ".join(
        f"**{c['objective_s']:.2f}**" if c["gain"] == tune["best_gain"] else f"{c['objective_s']:.2f}"
        for c in cands) + " |"
    fails = "| failed runs | " + " | ".join(f"{c['failures']}/{c['runs']}" for c in cands) + " |"
    seeds = (tune["seed"] * 1000, tune["seed"] * 1000 + tune["runs"] - 1)
    info = {"best_gain": tune["best_gain"], "best_objective_s": tune["best_objective_s"], "seed_block": tune["seed"],
            "seeds": list(seeds), "scenes": tune["scenes"], "runs": tune["runs"],
            "failure_penalty_s": tune["failure_penalty_s"],
            "candidates": [{k: c[k] for k in ("gain", "objective_s", "runs", "failures")} for c in cands]}
    return "\n".join([head, "|---|" + "---|" * len(cands), line, fails]), info


def _shipped_note(work_file: Path, name: str) -> tuple[str, bool | None]:
    shipped = ROBOTS / f"{name}.yaml"
    if not shipped.is_file():
        return f"`calibration/robots/{name}.yaml` is not shipped.", None
    same = same_values(work_file, shipped)
    a, b = read_calibration(work_file), read_calibration(shipped)

    def brief(c) -> str:
        return (f"vx scale {c.walk.speed_scale[0]:.4f}, latency {c.walk.request_latency_ms:.1f} ms, noise "
                f"×{c.percept.ball_noise_scale:.3f}, deceleration "
                f"{'–' if c.ball.deceleration_m_s2 is None else f'{c.ball.deceleration_m_s2:.4f} m/s²'}, FLC gains "
                f"{c.flc.vy_gain_scale:g}/{c.flc.vtheta_gain_scale:g}")
    if same:
        return f"Same values as the shipped `calibration/robots/{name}.yaml` ({brief(a)}).", True
    return (f"**Differs** from the shipped `calibration/robots/{name}.yaml`: this run {brief(a)}; shipped "
            f"{brief(b)}. This study used this run's file.", False)


def recovery_summary(robot: str, fit: dict, acceptance: dict) -> dict:
    out = {}
    for q in quantities(robot, acceptance):
        e = fit["values"].get(q.key)
        out[q.key] = {"label": q.label.strip(), "true": q.true, "tolerance": q.tolerance, "relative": q.relative,
                      "fitted": None if e is None else e["value"], "ci95": None if e is None else e["ci95"],
                      "within_tolerance": None if e is None else q.within(e["value"])}
    return out


def report(study: Study, files: StudyFiles) -> tuple[str, dict]:
    """results/calibration.md and its JSON summary from the study's files (DribbleError naming a missing one)."""
    settings = fit_settings()
    acceptance = settings["acceptance"]
    fit = load_json(files.fit_pair)
    fit_nominal = load_json(files.fit_nominal_walk)
    singles = [load_json(files.fit_single(s)) for s in study.spread_seeds]
    tune = load_json(files.tune)
    for f in (files.calibration(study.fitted), files.calibration(study.tuned)):
        if not f.is_file():
            raise DribbleError(f"calibration report: input {f} is missing (made by the `calibration` results target)")
    section2, vsummary = validation_section(study, files)
    tune_table, tune_info = tune_section(tune)
    rec = recovery_summary(study.robot, fit, acceptance)
    checked = [r["within_tolerance"] for r in rec.values() if r["within_tolerance"] is not None]
    fitted_note, fitted_same = _shipped_note(files.calibration(study.fitted), study.fitted)
    tuned_note, tuned_same = _shipped_note(files.calibration(study.tuned), study.tuned)
    truth = read_calibration(ROBOTS / f"{study.robot}.yaml")
    pair = ", ".join(str(s) for s in study.pair_seeds)
    ex = settings["excitation"]
    not_identified = "; ".join(f"{k}: {why}" for k, why in sorted(fit["not_identified"].items())) or "none"
    v = vsummary["verdict"]
    cond = vsummary["conditions"]
    tw = vsummary["comparisons"][VERDICT_METRIC]
    md = f"""# Reality-gap calibration (issue 10)

Re-made by `dribble results --only calibration` (dribble/offline/results/targets.py, report:
dribble/offline/results/calibration_report.py); every figure below is read from the files that run wrote in
`{files.work}`.

What the code does: `calibration/fit/` fits a robot calibration from logs (`dribble calibrate`, parameters
`calibration/fit/fit.yaml`); a robot calibration is a configuration overlay `calibration/robots/NAME.yaml` (section
`calibration`, schema `calibration/schema.py`, defaults in `dribble/conf/defaults.yaml`). `dribble validate
--profile CAL.yaml` makes the simulator play a calibration as the robot (`calibration/play/profile.py`). Selecting
a calibration as the robot's own — `--robot NAME`, or `--config FILE` with a calibration file — makes the behaviour
compensate it (`calibration/compensation.py`, on while `compensation.enabled`): requests corrected for the speed
scale and bias, the request latency looked ahead (`behaviour/latency_prediction.py`), the foot selector and ball
filter adjusted, the FLC's vy and vθ multiplied by the calibration's gain adjustment. `dribble tune-compensation`
(`calibration/fit/tune.py`) chooses that gain adjustment in the simulator playing the fitted calibration (§2).
`calibration/experiments/` holds the study's ablation overlays (`no_latency_lookahead.yaml`: compensation without
the look-ahead; not run by this target).

## 1. Recovering known perturbations from simulator logs

Robot: `{study.robot_file}` played by the simulator: forward walk ×{truth.walk.speed_scale[0]:g}, request latency
+{truth.walk.request_latency_ms:g} ms, ball percept noise ×{truth.percept.ball_noise_scale:g}, ball deceleration
{truth.ball.deceleration_m_s2 if truth.ball.deceleration_m_s2 is not None else 'nominal'} m/s². Logs:
{ex['duration_s']:g} s of the scripted walk of `calibration/fit/fit.yaml` (`excitation`), the ball launched at
{ex['ball_launch_speed_mm_s']:g} mm/s ahead of the robot, recorded by `dribble calibrate record --profile
{study.robot_file} --seed S` (the robot) and `--profile sim --seed S` (the nominal simulator, the baseline):

{schedule_table(settings)}

### Fit of the log pair (seeds {pair})

`dribble calibrate --log` (robot logs of seeds {pair}) `--baseline` (nominal logs of the same seeds) `-o
{files.calibration(study.fitted)}`; the last columns fit the same robot logs without baseline, against the measured
nominal walk (`calibration/fit/nominal_walk.yaml`). Tolerances: `calibration/fit/fit.yaml` `acceptance`.

{recovery_table(study.robot, fit, fit_nominal, acceptance)}

Within tolerance: {sum(bool(c) for c in checked)}/{len(checked)} checked quantities. Not identified by these logs
(written as nominal): {not_identified}.

{fitted_note}

### Single log pairs

{spread_table(study.robot, singles, study.spread_seeds, acceptance)}

### The measured nominal walk (the reference without --baseline)

{nominal_walk_table()}

## 2. Scene 1: nominal, perturbed and compensated robot ({study.runs} runs each)

### The pipeline

1. `dribble calibrate` fits `{files.calibration(study.fitted)}` from the robot's logs (§1).
2. The paper adjusted the FLC by hand for the real robot; here that is a measured step. `dribble tune-compensation
   --calibration {files.calibration(study.fitted)} -o {files.calibration(study.tuned)}`: the simulator plays the
   *fitted* calibration (not the true perturbations), the behaviour compensates it, and each FLC gain scale of the
   grid (vy and vθ together) runs scenes {','.join(tune_info['scenes'])}, {tune_info['runs']} runs each, noise seeds
   {tune_info['seeds'][0]}–{tune_info['seeds'][1]} (tune-compensation's own seed block {tune_info['seed_block']},
   disjoint from the validation's); a failed run counts +{tune_info['failure_penalty_s']:g} s. The shortest mean
   dribbling time wins ({tune_info['best_gain']:g}) and is written into the tuned file with every candidate's
   figure in its provenance:

{tune_table}

   {tuned_note}
3. The behaviour compensates the tuned file (`--config {files.calibration(study.tuned)}`; with the shipped file:
   `--robot {study.tuned}`) on the "robot": the simulator playing the *true* perturbations `{study.robot_file}`.

### Results

`dribble validate --scenes 1 --runs {study.runs} --seed {study.seed_block}` per condition: validation seed block
{study.seed_block} (noise and start-jitter seeds {study.seed_block * 1000}–{study.seed_block * 1000 + study.runs - 1}),
the project's held-out reporting block (block 0 was used while `behaviour.aim_depth_mm` was chosen, block
{tune_info['seed_block']} by tune-compensation). t_walk is the same profile's reference walk from the same start; with
compensation the walker's requests are corrected for the walk too (speed scale and bias, not the FLC gains).
% time increased = 100·(t_f − t_walk)/t_walk per successful run: *paper* reading (t_walk ends when the robot crosses
the goal line) and *matched* (t_walk ends at the depth the dribbling robot had at t_f). Means with 95 % t-intervals
in brackets (dribble/offline/stats.py).

{section2}

"Compensated closer to nominal" is measured: yes when the compensated mean is nearer the nominal mean than the
perturbed mean is *and* compensated differs from perturbed (Welch's t-test, p < 0.05).

**Verdict (issue 10's acceptance: scene-1 % time increased, paper reading): compensated closer to nominal:
{'yes' if v['compensated_closer_to_nominal'] else 'no'}** — {v['why']}. Nominal
{_fmt_mean(cond['nominal'][VERDICT_METRIC])} %, perturbed {_fmt_mean(cond['perturbed'][VERDICT_METRIC])} %,
compensated {_fmt_mean(cond['compensated'][VERDICT_METRIC])} % (gap to nominal {tw['gap_perturbed']:.2f} →
{tw['gap_compensated']:.2f} points).

Not compensated: percept noise (the ball filter weighs each percept by the uncertainty it reports, and the
simulator playing a calibration reports its scaled noise). Not played by the simulator: joint offsets and the walk
speed bias (`calibration/play/profile.py`). Not tuned: the foot selector offsets (set by hand).
"""
    summary = {"study": {"robot": study.robot, "fitted": study.fitted, "pair_seeds": list(study.pair_seeds),
                         "spread_seeds": list(study.spread_seeds), "runs": study.runs,
                         "seed_block": study.seed_block},
               "recovery": rec, "all_within_tolerance": bool(checked) and all(checked),
               "fitted_same_as_shipped": fitted_same, "tuned_same_as_shipped": tuned_same,
               "tune": tune_info, **vsummary}
    return md, summary


def _fmt_mean(d: dict) -> str:
    m, (lo, hi) = d["mean"], d["ci95"]
    if not finite(m):
        return "–"
    return f"{m:.2f}" + (f" [{lo:.2f}, {hi:.2f}]" if finite(lo) and finite(hi) else "")
