"""Tuning a calibration's behaviour adjustment in the simulator playing it (`dribble tune-compensation`).

The paper closed the gap between simulator and robot by adjusting the FLC by hand. Here that adjustment is a
measured step: the simulator plays the calibration fitted from the robot's logs, the behaviour compensates it,
and each FLC gain scale of a grid (vy and vθ scaled together, `flc.vy_gain_scale` = `flc.vtheta_gain_scale`) is
run on the scenes. The scale with the shortest mean dribbling time (a failed run counts as its time plus a
penalty) is written into a copy of the calibration, with every candidate's figure in its provenance.
Each candidate is a `dribble validate` run folder, so finished runs are kept: interruptible and resumable (on
either executor: the runs of all candidates are one sweep of units, dribble/offline/executor).
The tuning never sees the robot itself, only the calibration fitted from its logs.
"""

from __future__ import annotations

import json
import math
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path

import yaml

from calibration.files import calibration_section, is_calibration_file, read_calibration, write_calibration_file
from dribble.core.errors import DribbleError

#: default grid of FLC gain scales
DEFAULT_GAINS = (0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6)


@dataclass(frozen=True)
class TuneSpec:
    calibration: str                 # the fitted calibration the simulator plays and the behaviour compensates
    gains: tuple[float, ...]
    scenes: tuple[str, ...]
    runs: int
    seed: int                        # validate seed block: run i of a scene uses noise seed seed·1000 + i
    out: str
    failure_penalty_s: float = 60.0

    def check(self) -> None:
        if not self.gains:
            raise DribbleError("--gains: give at least one gain scale")
        bad = [g for g in self.gains if not (math.isfinite(g) and 0.0 < g <= 5.0)]
        if bad:
            raise DribbleError(f"--gains: every gain scale must be in (0, 5], got {bad}")
        if len(set(self.gains)) != len(self.gains):
            raise DribbleError(f"--gains: repeated values in {list(self.gains)}")
        if self.runs < 1:
            raise DribbleError("--runs must be at least 1")
        path = Path(self.calibration)
        if not path.is_file():
            raise DribbleError(f"--calibration {path}: file not found")
        if not is_calibration_file(path):
            raise DribbleError(f"--calibration {path}: not a robot calibration (no top-level 'calibration' section)")
        read_calibration(path)  # schema errors now, with file and key


def calibration_with_gain(data: dict, gain: float) -> dict:
    """The calibration tree `data` with both FLC gain scales set to `gain`."""
    out = yaml.safe_load(yaml.safe_dump(dict(data)))
    out["flc"] = {"vy_gain_scale": float(gain), "vtheta_gain_scale": float(gain)}
    return out


def candidate_name(gain: float) -> str:
    return f"gain-{gain:.3f}"


def objective(runs: list[dict], penalty_s: float) -> float:
    """Mean dribbling time over all runs; a failed run counts as its time plus `penalty_s`."""
    if not runs:
        raise DribbleError("tune-compensation: a candidate finished no runs")
    return statistics.fmean(r["time_s"] + (0.0 if r["success"] else penalty_s) for r in runs)


def tune(spec: TuneSpec, executor, progress: bool = True) -> dict:
    """Run every candidate (resuming finished runs) and return the per-candidate figures and the best gain.

    The runs of all candidates are one sweep on `executor` (dribble/offline/executor): each run is a unit of work,
    so the candidates run side by side on every worker."""
    from calibration.play.profile import profile_overlay
    from dribble.offline.validation import ValidateSpec, load_runs, run_sweep, summarise

    spec.check()
    out = Path(spec.out)
    cal_path = Path(spec.calibration).resolve()
    data = calibration_section(cal_path)
    played = str(profile_overlay(cal_path))  # the simulator plays the fitted calibration
    vspecs = []
    for gain in spec.gains:
        name = candidate_name(gain)
        cand = out / "candidates" / f"{name}.yaml"
        write_calibration_file(cand, f"# Candidate of dribble tune-compensation (FLC gain scale {gain}); do not "
                                     "edit.\n", calibration_with_gain(data, gain))
        # the candidate calibration is the behaviour's robot calibration (compensated); the simulator plays `played`
        vspecs.append(ValidateSpec(scenes=spec.scenes, runs=spec.runs, seed=spec.seed, out=str(out / name),
                                   profile_overlays=(played,), config=(str(cand.resolve()),), walks=False))
    if progress:
        sys.stderr.write(f"tune-compensation: {len(spec.gains)} candidates (FLC gain scales "
                         f"{', '.join(f'{g:g}' for g in spec.gains)}) x {len(spec.scenes)} scenes x {spec.runs} "
                         "runs\n")
    run_sweep(vspecs, executor)
    candidates = []
    for gain, vspec in zip(spec.gains, vspecs):
        scenes_file = vspec.scene_file()
        summary = summarise(vspec, [scenes_file.scene_name(s) for s in vspec.scenes])
        label = vspec.pushing[0].label
        runs = [r for scene in summary["scenes"] for r in load_runs(Path(vspec.out), label, scene, vspec.seeds)]
        entry = {"gain": gain, "objective_s": objective(runs, spec.failure_penalty_s),
                 "runs": len(runs), "failures": sum(not r["success"] for r in runs),
                 "scenes": {s: {"t_f_mean_s": e["controllers"][label]["t_f_s"]["mean"],
                                "success_rate": e["controllers"][label]["success"]["mean"],
                                "time_increased_mean_pct": e["controllers"][label]["time_increased_pct"]["mean"]}
                            for s, e in summary["scenes"].items()}}
        candidates.append(entry)
        if progress:
            sys.stderr.write(f"tune-compensation: gain {gain}: mean dribbling time {entry['objective_s']:.2f} s "
                             f"({entry['failures']} failed of {entry['runs']})\n")
    # the shortest time; on a tie, the smaller change from the fitted calibration's gain of 1
    best = min(candidates, key=lambda c: (round(c["objective_s"], 6), abs(c["gain"] - 1.0)))
    result = {"calibration": str(spec.calibration), "played_overlay": played, "scenes": list(spec.scenes),
              "runs": spec.runs, "seed": spec.seed, "failure_penalty_s": spec.failure_penalty_s,
              "candidates": candidates, "best_gain": best["gain"], "best_objective_s": best["objective_s"]}
    (out / "tune.json").write_text(json.dumps(result, indent=1, allow_nan=False))
    return result


def write_tuned_calibration(spec: TuneSpec, result: dict, path: Path) -> Path:
    """The input calibration with the chosen FLC gain scale and the tuning in its provenance."""
    data = calibration_with_gain(calibration_section(spec.calibration), result["best_gain"])
    data["calibration_of"] = path.stem
    prov = data.setdefault("provenance", {})
    prov["source"] = f"{prov.get('source', 'unknown')}; FLC gain scale: dribble tune-compensation"
    figures = ", ".join(f"{c['gain']:g}: {c['objective_s']:.2f} s" for c in result["candidates"])
    seeds = f"{spec.seed * 1000}..{spec.seed * 1000 + spec.runs - 1}"
    earlier = [f for f in (prov.get("fits") or []) if not str(f).startswith("flc")]  # superseded FLC notes
    prov["fits"] = earlier + [
        f"flc.vy_gain_scale = flc.vtheta_gain_scale = {result['best_gain']:g} (dribble tune-compensation: the "
        f"simulator playing {spec.calibration}, behaviour compensating it; scenes {','.join(spec.scenes)} x "
        f"{spec.runs} runs, noise seeds {seeds}; mean dribbling time per gain, a failure +"
        f"{spec.failure_penalty_s:g} s: {figures})"]
    header = (f"# {spec.calibration} with its FLC gain adjustment tuned by `dribble tune-compensation`\n"
              "# (calibration/fit/tune.py). Keys not listed come from dribble/conf/defaults.yaml (section\n"
              "# calibration).\n"
              f"# Use it with --robot {path.stem} (when it is in calibration/robots/) or --config {path}.\n")
    return write_calibration_file(path, header, data)
