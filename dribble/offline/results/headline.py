"""Headline figures, machine-readable (results/headline.json), and the slice check that keeps them honest.

Each headline entry is one published figure — its per-run values, mean, standard deviation, 95 % confidence
interval — and a *slice*: a small re-run of the same experiment (the first m runs, the same seeds) that a CI test
can afford (tests/offline/test_results_slice.py, ~1 min). The slice passes when it

- reproduces the published values of those seeds exactly (same code, same seeds: a deterministic run), or
- is statistically consistent with the published figure: its mean lies within the half-width of the 95 %
  prediction interval for the mean of m runs, t_{0.975, n−1}·sd·√(1/m + 1/n) (`slice_interval` is that interval
  around the published mean; wider than the published CI of the n-run mean, which a 2- or 3-run slice would miss
  by chance too often), of the published mean *of the same seeds* (`slice_expected_mean`): the slice re-runs
  those seeds, so its mean is compared with theirs, not with the mean of all n (which a slice of unlucky seeds
  may lie outside of even when nothing changed).

So a change of code or physics that moves a headline figure beyond its statistical spread fails the check, and
says which `dribble results` target to re-make.
"""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path
from typing import Optional, Sequence

from dribble.core.errors import DribbleError

REPRODUCED_REL = 1e-6


def entry(metric: str, values: Sequence[Optional[float]], slice_recipe: dict, unit: str,
          per_run_keys: Sequence) -> dict:
    """A headline entry from its per-run values (in run/seed order; None: a failed run without a value) and the
    slice that re-runs its first m."""
    from dribble.offline.stats import mean_ci, prediction_interval
    vals = [None if v is None else float(v) for v in values]
    c = mean_ci([v for v in vals if v is not None])
    m = int(slice_recipe["m"])
    lo, hi = prediction_interval(c.mean, c.sd, c.n, m)
    expected = vals[:m]
    ok = [v for v in expected if v is not None]
    return {"metric": metric, "unit": unit, **c.as_dict(), "per_run": dict(zip([str(k) for k in per_run_keys], vals)),
            "failed_runs": sum(v is None for v in vals), "slice": slice_recipe,
            "slice_interval": [None if not math.isfinite(lo) else lo, None if not math.isfinite(hi) else hi],
            "slice_expected": expected, "slice_expected_mean": sum(ok) / len(ok) if ok else None}


def slice_bounds(e: dict) -> tuple[Optional[float], Optional[float]]:
    """The interval a slice's mean must lie in: the published mean of the slice's seeds ± the half-width of the
    published 95 % prediction interval for m runs (None, None: no spread or no successful published run)."""
    lo, hi = e["slice_interval"]
    centre = e.get("slice_expected_mean")
    if lo is None or hi is None or centre is None:
        return None, None
    half = (hi - lo) / 2.0
    return centre - half, centre + half


def check_slice(e: dict, values: Sequence[float]) -> tuple[bool, str]:
    """(passed, explanation) of a slice's values against its headline entry."""
    vals = [float(v) for v in values]
    expected = e["slice_expected"]
    if len(vals) != int(e["slice"]["m"]):
        return False, f"{e['metric']}: the slice gave {len(vals)} values, expected {e['slice']['m']}"
    if all((b is None and not math.isfinite(a)) or (b is not None and abs(a - b) <= REPRODUCED_REL * max(1.0, abs(b)))
           for a, b in zip(vals, expected)):
        return True, f"{e['metric']}: reproduced exactly ({vals})"
    failed = sum(not math.isfinite(v) for v in vals)
    if failed > sum(b is None for b in expected):
        return False, (f"{e['metric']}: {failed} of the slice's {len(vals)} runs failed (published: "
                       f"{e.get('failed_runs', 0)} failed of {e['n'] + e.get('failed_runs', 0)}); values {vals}")
    vals = [v for v in vals if math.isfinite(v)]
    m = sum(vals) / len(vals)
    lo, hi = slice_bounds(e)
    if lo is None or hi is None:
        return False, f"{e['metric']}: published figure has no spread to compare with"
    ok = lo <= m <= hi
    return ok, (f"{e['metric']}: slice mean {m:.4g} {e['unit']} {'inside' if ok else 'OUTSIDE'} "
                f"[{lo:.4g}, {hi:.4g}], the published mean of the same seeds ± the half-width of the 95 % prediction "
                f"interval for {len(vals)} runs (published mean "
                f"{e['mean']:.4g} ± CI [{e['ci95'][0]:.4g}, {e['ci95'][1]:.4g}], n = {e['n']}; made at "
                f"{e.get('revision')} by target {e.get('target')}); the slice's own runs: {vals}, published "
                f"for the same seeds: {expected}")


# -- the slices -------------------------------------------------------------------------------------------------

def run_slice(recipe: dict, workers: int = 2, out: Optional[Path] = None) -> list[float]:
    """Run a slice recipe and return its per-run values (same order as the published ones)."""
    kind = recipe["kind"]
    with tempfile.TemporaryDirectory(prefix=f"slice-{kind}-") as tmp:
        where = Path(out) if out is not None else Path(tmp)
        if kind == "train":
            return _train_slice(recipe, where, workers)
        if kind == "validate":
            return _validate_slice(recipe, where, workers)
        if kind == "flc":
            return _flc_slice(recipe)
    raise DribbleError(f"unknown slice kind {kind!r}")


def _train_slice(r: dict, out: Path, workers: int) -> list[float]:
    from dribble.offline.training.runner import TrainSpec, read_episodes, train
    a = r["args"]
    spec = TrainSpec(model=a["model"], reward=a["reward"], episodes=a["episodes"], runs=r["m"], sim=a["sim"],
                     seed=a["seed"], out=str(out), eval_episodes=a["eval_episodes"], config=tuple(a.get("config", ())))
    from dribble.offline.executor import make_executor
    with make_executor("local", workers, progress=False) as executor:
        train([spec], executor)
    vals = []
    for k in range(r["m"]):
        cols = read_episodes(spec.run_dir(k) / "eval.csv")
        vals.append(float(cols[a["metric"]].mean()))
    return vals


def _validate_slice(r: dict, out: Path, workers: int) -> list[float]:
    from dribble.offline.pushing_choice import parse_pushing
    from dribble.offline.validation import ValidateSpec, load_runs, resolve_profile, validate
    a = r["args"]
    _, overlays = resolve_profile(a["profile"])
    choice = parse_pushing(a["pushing"])
    spec = ValidateSpec(scenes=(a["scene"],), runs=r["m"], seed=a["seed_block"], out=str(out),
                        profile_overlays=overlays, pushing=(choice,), jitter=a["jitter"], walks=False)
    from dribble.offline.executor import make_executor
    with make_executor("local", workers, progress=False) as executor:
        validate(spec, executor)
    runs = load_runs(out, choice.label, spec.scene_file().scene_name(a["scene"]), spec.seeds)
    return [float(x["time_s"]) if x["success"] else math.nan for x in runs]


def _flc_slice(r: dict) -> list[float]:
    from behaviour.alignment import AlignmentBehaviour
    from behaviour.flc_params import load_tuned_controller, resolve_params_path
    from dribble.offline.flc_tuning.alignment_episodes import evaluate
    from dribble.offline.flc_tuning.de_tuning import load_tuning_setup
    from dribble.offline.kinematic_model import KinematicScene, KinematicSim, load_kinematic_params
    from dribble.robot.configuration import load_settings
    a = r["args"]
    settings = load_settings().settings
    setup = load_tuning_setup()
    ctl = load_tuned_controller(settings.behaviour.limits, resolve_params_path(a["flc_parameters"]))
    target = settings.field.opponent_goal_mm
    scenes = [KinematicScene(*s) for s in a["scenes"][:r["m"]]]
    res = evaluate(lambda: AlignmentBehaviour(settings.behaviour, target, ctl), KinematicSim(load_kinematic_params()),
                   scenes, a["noise_seed"], target, setup.aligned, settings.field)
    return [float(x.time_s) for x in res]


# -- the file ---------------------------------------------------------------------------------------------------

def read_headlines(path: Path) -> dict:
    if not path.is_file():
        return {}
    try:
        return json.loads(path.read_text(encoding="utf-8")).get("entries", {})
    except ValueError as exc:
        raise DribbleError(f"{path}: not a headline file ({exc})") from None


def write_headlines(path: Path, entries: dict) -> None:
    doc = {"about": "Headline figures of results/, machine-readable, each with the slice that re-checks it "
                    "(dribble/offline/results/headline.py; tests/offline/test_results_slice.py). Written by "
                    "`dribble results`.", "entries": dict(sorted(entries.items()))}
    tmp = path.with_name(path.name + ".partial")
    tmp.write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n", encoding="utf-8")
    tmp.replace(path)
