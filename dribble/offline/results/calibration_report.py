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
    return json.loads(Path(path).read_text(encoding="utf-8"))


def finite(x) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x)
