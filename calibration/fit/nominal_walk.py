"""The nominal simulated walk's response to the excitation (`dribble calibrate nominal-walk`): a measured data file,
calibration/fit/nominal_walk.yaml, used by `dribble calibrate` when it is given no --baseline logs.

It is measured, never typed in: the nominal simulator (default settings) records one log of the fit.yaml
`excitation` per seed, the walk fit (calibration/fit/fitting.py) of those logs, pooled, gives per axis the gain
(achieved / requested), the bias and the lag from request to motion, and the file keeps how it was made (command,
git revision, date, machine, seeds, logs) and a digest of everything the response depends on besides the code
(walking settings, simulator physics and world calibration, ball, excitation, walk-fit settings). A file whose
digest differs from the current settings' is stale: `dribble calibrate` refuses it, and says how to re-measure.
"""

from __future__ import annotations

import dataclasses
import datetime
import hashlib
import json
import math
import platform
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import yaml

from calibration.fit import fitting as fit
from calibration.fit.fit_settings import FitSettings, load_fit_settings
from dribble.core.configloader import load_file, param, parse_layer, read_layer
from dribble.core.errors import DribbleError
from dribble.core.paths import project_path


@dataclass(frozen=True)
class AxisResponseRecord:
    gain: float = param(gt=0.0, hi=5.0, doc="achieved / requested speed")
    gain_ci95: tuple[float, float] = param(doc="bootstrap 95 % interval")
    bias: float = param(lo=-1000.0, hi=1000.0, doc="achieved − gain·requested (mm/s; deg/s for vtheta)")
    lag_ms: float = param(lo=-1000.0, hi=5000.0, unit="ms", doc="request to motion")
    lag_ci95_ms: tuple[float, float] = param(unit="ms", doc="bootstrap 95 % interval")
    residual_rms: float = param(lo=0.0, doc="fit residual (mm/s; deg/s for vtheta)")
    n: int = param(lo=1, doc="motion frames fitted")


@dataclass(frozen=True)
class NominalWalkProvenance:
    command: str = param(doc="the command that measured it")
    revision: str = param(doc="git revision of the code")
    date: str = param(doc="UTC date")
    machine: str = param(doc="where it ran")
    seeds: tuple[int, ...] = param(doc="noise seeds of the nominal logs")
    logs: tuple[str, ...] = param(doc="the logs fitted")
    settings_digest: str = param(doc="sha256 of what the response depends on besides the code")


@dataclass(frozen=True)
class NominalWalk:
    vx: AxisResponseRecord
    vy: AxisResponseRecord
    vtheta: AxisResponseRecord
    provenance: NominalWalkProvenance

    def response(self, axis: str) -> fit.AxisResponse:
        r: AxisResponseRecord = getattr(self, axis)
        bias = math.radians(r.bias) if axis == "vtheta" else r.bias
        return fit.AxisResponse(r.gain, bias, r.lag_ms)


def settings_digest(settings, cfg: FitSettings) -> str:
    """sha256 of everything the nominal walk's response depends on besides the code: the walking settings, the
    simulator's physics (seed, GUI and scene aside), its world calibration file's content, the ball, the cognition rate,
    the excitation and the walk fit's settings."""
    pb = dataclasses.replace(settings.backend.pybullet, seed=0, gui=False, scene=None,
                             calibration_file="")
    world = read_layer(project_path(settings.backend.pybullet.calibration_file), "simulator calibration").data
    parts = {"walking": repr(settings.motion.walking), "pybullet": repr(pb), "world": json.dumps(world, sort_keys=True),
             "ball": repr(settings.ball.selected), "cognition_hz": repr(settings.loop.cognition_hz),
             "excitation": repr(cfg.excitation),
             "walk_fit": repr(cfg.walk)}
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()


def current_digest(cfg: FitSettings | None = None) -> str:
    from dribble.robot.configuration import load_settings
    return settings_digest(load_settings().settings, cfg or load_fit_settings())


def load_nominal_walk(path: str | Path | None = None, cfg: FitSettings | None = None,
                      check_current: bool = True) -> NominalWalk:
    """The measured nominal walk (fit.yaml `nominal_walk.file` by default); DribbleError when it is missing or,
    with `check_current`, measured with other settings than the current ones."""
    cfg = cfg or load_fit_settings()
    p = project_path(path or cfg.nominal_walk.file)
    remeasure = f"re-measure it with `dribble calibrate nominal-walk --out {path or cfg.nominal_walk.file}`"
    if not p.is_file():
        raise DribbleError(f"{p}: the nominal walk's response is not measured; {remeasure}, or give --baseline logs")
    nominal = load_file(NominalWalk, p, role="nominal walk response")
    if check_current and nominal.provenance.settings_digest != current_digest(cfg):
        raise DribbleError(f"{p}: measured at {nominal.provenance.revision} with other walking, simulator or "
                           f"excitation settings than the current ones (settings digest differs); {remeasure}, "
                           "or give --baseline logs of the nominal simulator")
    return nominal


def _record(a: fit.AxisFit, axis: str) -> dict:
    conv = math.degrees if axis == "vtheta" else float
    return {"gain": round(a.scale.value, 5), "gain_ci95": [round(v, 5) for v in a.scale.ci95],
            "bias": round(conv(a.bias.value), 4), "lag_ms": round(a.lag_ms.value, 2),
            "lag_ci95_ms": [round(v, 2) for v in a.lag_ms.ci95], "residual_rms": round(conv(a.scale.residual_rms), 4),
            "n": int(a.scale.n)}


def measure(out: Path, seeds: Sequence[int] | None = None, log_dir: Path | None = None, command: str = "",
            bootstrap_seed: int = 0, progress: bool = True) -> tuple[Path, dict]:
    """Record the nominal logs (kept in `log_dir`: a second call reuses them), fit them, write `out`."""
    import sys

    from calibration.fit.excitation import record_excitation_log
    from calibration.fit.logdata import read_series
    from dribble.core.provenance import git_revision
    from dribble.robot.configuration import load_settings
    cfg = load_fit_settings()
    seeds = tuple(cfg.nominal_walk.seeds if seeds is None else seeds)
    if not seeds or len(set(seeds)) != len(seeds) or any(s < 0 for s in seeds):
        raise DribbleError(f"--seeds: give distinct seeds >= 0, got {list(seeds)}")
    settings = load_settings().settings
    digest = settings_digest(settings, cfg)
    log_dir = Path(log_dir or Path("runs") / "nominal_walk" / digest[:12])
    logs = []
    for s in seeds:
        p = log_dir / f"nominal-{s}.mcap"
        if not p.exists():
            if progress:
                sys.stderr.write(f"nominal-walk: recording {p}\n")
            record_excitation_log(p, seed=s)
        logs.append(p)
    series = [read_series(p) for p in logs]
    fits, missing, _ = fit.walk_fits(series, fit.walk_ramps(settings.motion.walking, cfg), cfg, bootstrap_seed)
    if missing:
        raise DribbleError("nominal-walk: the excitation leaves axes unidentified: "
                           + "; ".join(f"{a}: {why}" for a, why in missing.items()))
    data = {"vx": _record(fits["vx"], "vx"), "vy": _record(fits["vy"], "vy"),
            "vtheta": _record(fits["vtheta"], "vtheta"),
            "provenance": {"command": command or "dribble calibrate nominal-walk", "revision": git_revision(),
                           "date": datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0).isoformat(),
                           "machine": f"{platform.node()} ({platform.machine()}, {_cores()} cores)",
                           "seeds": list(seeds), "logs": [str(p) for p in logs], "settings_digest": digest}}
    header = ("# The nominal simulated walk's response to the calibration excitation (calibration/fit/fit.yaml):\n"
              "# measured by `dribble calibrate nominal-walk` (calibration/fit/nominal_walk.py); do not edit.\n"
              "# gain = achieved / requested, bias = achieved − gain·requested (mm/s, deg/s for vtheta), lag from\n"
              "# request to motion; 95 % intervals by moving-block bootstrap over the pooled logs.\n")
    text = header + yaml.safe_dump(data, sort_keys=False, width=120)
    parse_layer(text, str(out))
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".partial")
    tmp.write_text(text)
    try:
        load_file(NominalWalk, tmp, role="nominal walk response")
    except DribbleError:
        tmp.unlink()
        raise
    tmp.replace(out)
    return out, data


def _cores() -> int:
    import os
    return os.cpu_count() or 1
