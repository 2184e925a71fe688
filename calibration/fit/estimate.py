"""`dribble calibrate`'s work: read logs, fit what they identify, write the calibration file with provenance."""

from __future__ import annotations

import datetime
import math
from pathlib import Path
from typing import Sequence

from calibration.files import write_calibration_file
from calibration.fit import fitting as fit
from calibration.fit.fit_settings import FitSettings, load_fit_settings
from calibration.fit.logdata import CalibrationLogError, read_series


def _load(paths: Sequence[str], cfg: FitSettings):
    series = []
    for p in paths:
        s = read_series(p)
        if s.duration_s < cfg.min_log_s:
            raise CalibrationLogError(f"{p}: too short ({s.duration_s:.1f} s of ground truth; at least "
                                      f"{cfg.min_log_s:g} s needed)")
        series.append(s)
    return series


def calibrate(logs: Sequence[str], baseline: Sequence[str] = (), reference: str = "calibration/sim/sim_default.yaml",
              seed: int = 0, nominal_walk: str | None = None) -> dict:
    """Fit every identifiable value; the result maps calibration keys to estimates plus what was not identified.
    Walk values are relative to the `baseline` logs' fit, or without them to the measured nominal walk
    (`nominal_walk`: its file, default fit.yaml `nominal_walk.file`)."""
    from calibration.fit.nominal_walk import load_nominal_walk
    from dribble.robot.configuration import load_settings
    from sim_backend.world_calibration import load_calibration
    cfg = load_fit_settings()
    if not logs:
        raise CalibrationLogError("no --log given")
    series = _load(logs, cfg)
    base = _load(baseline, cfg) if baseline else []
    ramps = fit.walk_ramps(load_settings().settings.motion.walking, cfg)
    perception = load_calibration(reference).perception
    fits, missing, walk_segments = fit.walk_fits(series, ramps, cfg, seed)
    if base:
        base_fits = fit.walk_fits(base, ramps, cfg, seed)[0]
        relative_to = "relative to --baseline logs"
    else:
        nominal = load_nominal_walk(nominal_walk, cfg)
        base_fits = {}
        relative_to = (f"relative to the nominal walk measured in {nominal_walk or cfg.nominal_walk.file} "
                       f"({nominal.provenance.revision}, {nominal.provenance.date})")
    values: dict[str, fit.Estimate] = {}
    latencies = []
    for k, axis in enumerate(fit.AXES):
        if axis not in fits:
            continue
        if base:
            if axis not in base_fits:
                missing[axis] = "not excited in the --baseline logs"
                continue
            ref = fit.response_of(base_fits[axis])
        else:
            ref = nominal.response(axis)
        rel = fit.relative_walk(fits[axis], ref)
        values[f"walk.speed_scale[{k}]"] = rel["scale"]
        unit = "theta_deg_s" if axis == "vtheta" else ("x_mm_s" if axis == "vx" else "y_mm_s")
        bias = rel["bias"]
        if axis == "vtheta":
            bias = fit.Estimate(math.degrees(bias.value), tuple(math.degrees(v) for v in bias.ci95),
                                math.degrees(bias.residual_rms), bias.n)
        values[f"walk.speed_bias_{unit}"] = bias
        values[f"walk.latency_ms[{axis}]"] = rel["latency_ms"]
        latencies.append(rel["latency_ms"])
    if latencies:  # one request latency for the whole walk: the axes' estimates pooled
        values["walk.request_latency_ms"] = fit.pooled_latency(latencies)
    decel, ball_segments = fit.ball_deceleration(series, cfg)
    values["ball.deceleration_m_s2"] = decel
    noise, p_lat, percept_segments = fit.percept_fits(series, perception, cfg)
    if base:  # the receipt delay is quantised by the cognition period: the baseline's cancels it
        b_lat = fit.percept_fits(base, perception, cfg)[1]
        p_lat = fit.Estimate(p_lat.value - b_lat.value, (p_lat.ci95[0] - b_lat.value, p_lat.ci95[1] - b_lat.value),
                             p_lat.residual_rms, p_lat.n)
    values["percept.ball_noise_scale"] = noise
    values["percept.latency_ms"] = p_lat
    from dribble.core.provenance import git_revision
    made = (f"at {git_revision()} on "
            f"{datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0).isoformat()}")
    return {"logs": list(logs), "baseline": list(baseline), "reference": reference, "relative_to": relative_to,
            "made": made,
            "values": {k: v.as_dict() for k, v in values.items()},
            "not_identified": {**{f"walk {a}": why for a, why in missing.items()},
                               "percept.pose_noise_scale": "not fitted", "joint_offsets_deg": "not fitted",
                               "foot_selector": "not fitted (behaviour adjustment, set by hand)",
                               "flc": "not fitted (behaviour adjustment, tuned by dribble tune-compensation)"},
            "segments": walk_segments + ball_segments + percept_segments}


def calibration_tree(result: dict, name: str) -> dict:
    """The calibration file's content (identified keys only; the rest comes from defaults.yaml)."""
    v = {k: e["value"] for k, e in result["values"].items()}
    scale = [round(v.get(f"walk.speed_scale[{k}]", 1.0), 4) for k in range(3)]
    walk = {"speed_scale": scale}
    for key in ("speed_bias_x_mm_s", "speed_bias_y_mm_s", "speed_bias_theta_deg_s"):
        if f"walk.{key}" in v:
            walk[key] = round(v[f"walk.{key}"], 3)
    if "walk.request_latency_ms" in v:
        walk["request_latency_ms"] = round(max(0.0, v["walk.request_latency_ms"]), 1)
    fits = [f"{k} = {e['value']:.4g} (95 % CI {e['ci95'][0]:.4g}..{e['ci95'][1]:.4g}, residual rms "
            f"{e['residual_rms']:.3g}, n={e['n']})" for k, e in result["values"].items()]
    fits += [f"{k}: {why}" for k, why in result["not_identified"].items()]
    return {"calibration_of": name, "reference": result["reference"], "walk": walk,
            "percept": {"ball_noise_scale": round(v["percept.ball_noise_scale"], 4),
                        "latency_ms": round(v["percept.latency_ms"], 1)},
            "ball": {"deceleration_m_s2": round(v["ball.deceleration_m_s2"], 4)},
            "provenance": {"source": f"dribble calibrate {result['made']} ({result['relative_to']})",
                           "logs": result["logs"] + [f"baseline: {b}" for b in result["baseline"]],
                           "segments": result["segments"], "fits": fits}}


def write_calibration(result: dict, out: Path) -> Path:
    """Write the calibration file; it replaces `out` only after it parses and passes the schema."""
    header = ("# Fitted by `dribble calibrate` (calibration/fit/estimate.py); values relative to the reference\n"
              "# simulator calibration. Keys not listed come from dribble/conf/defaults.yaml (section calibration).\n")
    return write_calibration_file(out, header, calibration_tree(result, out.stem))
