"""The simulator playing a robot calibration as the "robot": a settings overlay (section `sim_gap`) and a derived
simulator calibration file (carpet rolling resistance, percept noise and latency) written next to it.

`dribble validate --profile CAL.yaml` goes through `profile_overlay`. Not played: joint offsets (the simulated
joints have none; on a robot the HAL boundary compensates them, hal/joint_offsets.py) and the walk speed bias
(`sim_gap` has scales only).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import yaml

from calibration.files import read_calibration
from calibration.schema import RobotCalibration
from dribble.core.configloader import read_layer
from dribble.core.paths import PROJECT_ROOT, project_path

#: where derived profile files are written (one folder per calibration content)
PROFILE_DIR = PROJECT_ROOT / "runs" / "calibration_profiles"


def reference_deceleration_m_s2() -> float:
    """Free-roll deceleration of the default configuration's ball profile (the simulator's nominal carpet)."""
    from dribble.robot.configuration import load_settings
    return load_settings().settings.ball.selected.rolling_deceleration_m_s2


def sim_calibration_data(cal: RobotCalibration) -> dict:
    """The reference simulator calibration (as a YAML tree) changed to play `cal`."""
    data = read_layer(project_path(cal.reference), "reference simulator calibration").data
    data = yaml.safe_load(yaml.safe_dump(dict(data)))  # a deep, plain copy
    # the simulated carpet's rolling resistance (sim_backend/ball_physics.py) as a factor on the ball profile's
    # deceleration, so the ball rolls out with the calibrated (absolute) deceleration; none: the reference carpet
    if cal.ball.deceleration_m_s2 is not None:
        data["world"]["rolling_resistance_scale"] = round(cal.ball.deceleration_m_s2 / reference_deceleration_m_s2(), 6)
    per = data["perception"]
    s, sp = cal.percept.ball_noise_scale, cal.percept.pose_noise_scale
    for key in ("distance_std_base_mm", "distance_std_per_m_mm", "bearing_std_deg"):
        per[key] = per[key] * s
    for key in ("pose_std_xy_mm", "pose_std_theta_deg"):
        per[key] = per[key] * sp
    per["latency_ms"] = max(0.0, per["latency_ms"] + cal.percept.latency_ms)
    return data


def overlay_data(cal: RobotCalibration, sim_calibration_file: str) -> dict:
    return {"sim_gap": {"enabled": True, "walk_speed_scale": list(cal.walk.speed_scale),
                        "request_latency_ms": cal.walk.request_latency_ms},
            "backend": {"pybullet": {"calibration_file": sim_calibration_file}}}


def profile_overlay(path: str | Path, out_dir: Path = PROFILE_DIR) -> Path:
    """Write the overlay and simulator calibration playing the robot calibration file `path`; return the
    overlay's path. Only what the simulator plays is taken from the file (its `calibration` section), so the
    behaviour does not also compensate the robot it plays against."""
    cal = read_calibration(path)
    sim = sim_calibration_data(cal)
    digest = hashlib.sha256(repr(cal).encode()).hexdigest()[:10]
    folder = out_dir / f"{Path(path).stem}-{digest}"
    folder.mkdir(parents=True, exist_ok=True)
    header = f"# Derived by calibration/play/profile.py from {path}; do not edit.\n"
    sim_path = folder / "sim_calibration.yaml"
    sim_path.write_text(header + yaml.safe_dump(sim, sort_keys=False))
    overlay = folder / "overlay.yaml"
    overlay.write_text(header + yaml.safe_dump(overlay_data(cal, str(sim_path)), sort_keys=False))
    return overlay
