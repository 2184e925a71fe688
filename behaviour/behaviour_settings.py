"""Configuration schema of the behaviour package (section `behaviour` of dribble/conf/defaults.yaml).

Reconstructed values (paper-reconstruction.md, RECON/LOW) are documented as such in defaults.yaml.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from dribble.core.configloader import param


@dataclass(frozen=True)
class WalkLimits:
    """Output saturation of the alignment controllers (paper-reconstruction.md §2 [MED])."""

    vx_min_mm_s: float = param(lo=-500.0, hi=500.0, unit="mm/s", doc="V_offset, lowest forward speed")
    vx_max_mm_s: float = param(gt=0.0, hi=500.0, unit="mm/s")
    vy_max_mm_s: float = param(gt=0.0, hi=500.0, unit="mm/s")
    vtheta_max_deg_s: float = param(gt=0.0, hi=360.0, unit="deg/s")

    def validate(self) -> str | None:
        if self.vx_min_mm_s > self.vx_max_mm_s:
            return "vx_min_mm_s > vx_max_mm_s"
        return None


@dataclass(frozen=True)
class LinearGains:
    """Fixed gains of Eq. (1): vx = K_rho rho, vy = -K_phi_y phi, vtheta = K_gamma gamma - K_phi_theta phi."""

    k_rho_per_s: float = param(lo=0.0, hi=100.0, unit="1/s")
    k_phi_y_mm_s_per_deg: float = param(lo=0.0, hi=100.0, unit="mm/s/deg")
    k_gamma_per_s: float = param(lo=0.0, hi=100.0, unit="1/s")
    k_phi_theta_per_s: float = param(lo=0.0, hi=100.0, unit="1/s")


@dataclass(frozen=True)
class FootSelectorSettings:
    """Eqs. (3)–(5): virtual ball and foot choice."""

    shift_mm: float = param(lo=0.0, hi=200.0, unit="mm",
                            doc="S_amp, mid-point between the feet to the flattest edge of the foot (RECON)")
    use_foot_geometry: bool = param(doc="take S_amp from dribble.core.nao_model SOLE and HIP_OFFSET_Y instead of "
                                             "shift_mm")
    hysteresis_deg: float = param(lo=0.0, hi=90.0, unit="deg", doc="h of Eq. (5) (RECON)")
    switch_distance_mm: float = param(lo=0.0, hi=5000.0, unit="mm", doc="rho_fs of Eq. (5) (RECON)")
    initial_foot: Literal["left", "right"] = param()


@dataclass(frozen=True)
class BallFilterSettings:
    """Kalman filter on ball position and velocity in the robot frame (the rolling deceleration is the configured
    ball profile's, section `ball`)."""

    process_accel_std_mm_s2: float = param(gt=0.0, hi=1e5, unit="mm/s^2", doc="white acceleration noise")
    odometry_std_fraction: float = param(lo=0.0, hi=1.0, doc="odometry translation noise per mm travelled")
    initial_velocity_std_mm_s: float = param(gt=0.0, hi=1e5, unit="mm/s")
    max_age_s: float = param(gt=0.0, hi=60.0, unit="s", doc="ball invalid when unseen this long")
    max_velocity_mm_s: float = param(gt=0.0, hi=1e5, unit="mm/s", doc="estimated speed is clipped to this")


@dataclass(frozen=True)
class PoseFilterSettings:
    """Robot pose: pose percepts fused with odometry."""

    odometry_std_fraction: float = param(lo=0.0, hi=1.0, doc="translation noise per mm travelled")
    odometry_theta_std_per_rad: float = param(lo=0.0, hi=1.0, doc="rotation noise per rad turned")
    min_std_xy_mm: float = param(lo=0.0, hi=1e4, unit="mm")
    min_std_theta_deg: float = param(lo=0.0, hi=180.0, unit="deg")


@dataclass(frozen=True)
class HeadControlSettings:
    """Keep the camera on the ball; sweep when it is lost (the ball radius is the configured ball profile's)."""

    camera_height_mm: float = param(gt=0.0, hi=1000.0, unit="mm", doc="camera above ground while walking (RECON)")
    camera_tilt_deg: float = param(lo=-90.0, hi=90.0, unit="deg", doc="lower camera pitched down (BH V6: 39.7)")
    max_speed_deg_s: float = param(gt=0.0, hi=500.0, unit="deg/s")
    lost_after_s: float = param(gt=0.0, hi=60.0, unit="s", doc="ball model older than this -> sweep")
    sweep_amplitude_deg: float = param(lo=0.0, hi=119.5, unit="deg")
    sweep_period_s: float = param(gt=0.0, hi=60.0, unit="s")
    sweep_pitch_deg: float = param(lo=-38.5, hi=29.5, unit="deg")


@dataclass(frozen=True)
class BehaviourSettings:
    """The dribbling behaviour (package behaviour/)."""

    controller: Literal["linear", "flc"] = param(doc="alignment controller")
    flc_parameters: str = param(doc="tuned FLC parameter file, relative to behaviour/flc/ (or absolute); "
                                    "'none' = the rule bases' own (untuned) values")
    aim_depth_mm: float = param(lo=0.0, hi=5000.0, unit="mm",
                                doc="the dribbling behaviour aims this far behind the target (the opponent goal "
                                    "centre of `field`; +x, into the goal), so "
                                    "the ball-target direction stays defined when the ball reaches the goal line")
    speed_range: Literal["paper", "walk"] = param(
        doc="the alignment's speed maxima: 'paper' = the `limits` block (the paper's 2014 walk); 'walk' = the walk's "
            "configured maxima (motion.walking.max_speed_forward/side/turn) replace vx_max, vy_max and vtheta_max "
            "when the settings are loaded (dribble/robot/configuration.py); a policy of a model over the walk's "
            "range (M1-fast) needs 'walk' (behaviour/push_control.py)")
    limits: WalkLimits
    linear: LinearGains
    foot_selector: FootSelectorSettings
    ball_filter: BallFilterSettings
    pose_filter: PoseFilterSettings
    head: HeadControlSettings
    latency_lookahead_ms: float = param(lo=0.0, hi=1000.0, unit="ms",
                                        doc="act on the world this far ahead (extra walk request latency of a "
                                            "calibrated robot; behaviour/latency_prediction.py); 0 = off")
