"""Representations: the typed, immutable data that crosses a module or thread boundary.

Conventions (everywhere in the project):
- lengths mm, speeds mm/s, angles rad, angular speeds rad/s, time stamps integer nanoseconds (`t_ns`) of the clock
  the loop passes in (simulated time in lockstep, monotonic wall time in realtime);
- robot frame: origin between the feet on the ground, x forward, y left, z up; field frame: origin at the field
  centre, x towards the opponent goal, y left;
- joint arrays have 25 entries in the NAO V6 LoLA order (`dribble.core.nao_model.JOINT_NAMES`).

Each class has an exact JSON form and a JSON Schema (`dribble.core.jsonrepr`), used by the MCAP logger and the replay.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Optional, Union

from dribble.core.game_state import GameControllerState, MatchState, RefereeEvent, RobotStatusReport
from dribble.core.jsonrepr import Representation, field
from dribble.core.nao_model import NUM_JOINTS

JOINTS = NUM_JOINTS


def _check_len(owner: str, name: str, value: tuple, length: int) -> None:
    if len(value) != length:
        raise ValueError(f"{owner}.{name} must have {length} entries, got {len(value)}")


@dataclass(frozen=True, slots=True)
class SensorFrame(Representation):
    """One motion frame of robot sensor readings, as delivered by a HAL backend."""

    t_ns: int = field(unit="ns", doc="time stamp of the reading")
    frame: int = field(doc="backend frame counter")
    joint_angles: tuple[float, ...] = field(unit="rad", length=JOINTS, doc="measured joint angles, LoLA order")
    joint_currents: tuple[float, ...] = field(unit="A", length=JOINTS)
    joint_temperatures: tuple[float, ...] = field(unit="degC", length=JOINTS)
    gyroscope: tuple[float, float, float] = field(unit="rad/s", doc="torso angular rate (x roll, y pitch, z yaw)")
    accelerometer: tuple[float, float, float] = field(unit="mm/s^2", doc="torso specific force, robot frame")
    torso_angles: tuple[float, float] = field(unit="rad", doc="torso roll and pitch estimate")
    fsr: tuple[float, ...] = field(unit="N", length=8,
                                   doc="foot pressure: left FL, FR, RL, RR then right FL, FR, RL, RR")
    battery_charge: float = field(doc="0..1", lo=0.0, hi=1.0)

    def __post_init__(self) -> None:
        _check_len("SensorFrame", "joint_angles", self.joint_angles, JOINTS)
        _check_len("SensorFrame", "joint_currents", self.joint_currents, JOINTS)
        _check_len("SensorFrame", "joint_temperatures", self.joint_temperatures, JOINTS)
        _check_len("SensorFrame", "fsr", self.fsr, 8)

    def non_finite_fields(self) -> list[str]:
        """Names of fields holding NaN or inf (a corrupt reading the HAL boundary must not pass on).

        Runs every motion frame: one C-level sum per field first (NaN and inf propagate through a sum, so a finite
        sum means a clean field); only a frame that fails it is scanned value by value."""
        if math.isfinite(sum(self.joint_angles) + sum(self.joint_currents) + sum(self.joint_temperatures)
                         + sum(self.gyroscope) + sum(self.accelerometer) + sum(self.torso_angles) + sum(self.fsr)
                         + self.battery_charge):
            return []
        bad = []
        for name in ("joint_angles", "joint_currents", "joint_temperatures", "gyroscope", "accelerometer",
                     "torso_angles", "fsr"):
            for x in getattr(self, name):
                if not math.isfinite(x):
                    bad.append(name)
                    break
        if not math.isfinite(self.battery_charge):
            bad.append("battery_charge")
        return bad


@dataclass(frozen=True, slots=True)
class JointRequest(Representation):
    """Joint position targets and stiffness for one motion frame."""

    t_ns: int = field(unit="ns")
    angles: tuple[float, ...] = field(unit="rad", length=JOINTS)
    stiffness: tuple[float, ...] = field(length=JOINTS, doc="0 (limp) .. 1 (full motor force)")

    def __post_init__(self) -> None:
        _check_len("JointRequest", "angles", self.angles, JOINTS)
        _check_len("JointRequest", "stiffness", self.stiffness, JOINTS)


class MotionMode(str, enum.Enum):
    STAND = "stand"
    WALK = "walk"
    SIT = "sit"      # sit down in the rest posture and release the stiffness (e.g. the GameController's FINISHED)


@dataclass(frozen=True, slots=True)
class MotionRequest(Representation):
    """What cognition asks of motion: an omnidirectional walk speed (robot frame) and a head target."""

    t_ns: int = field(unit="ns")
    mode: MotionMode
    vx: float = field(unit="mm/s")
    vy: float = field(unit="mm/s")
    vtheta: float = field(unit="rad/s")
    head_yaw: float = field(unit="rad", default=0.0)
    head_pitch: float = field(unit="rad", default=0.0)

    @staticmethod
    def stand(t_ns: int) -> "MotionRequest":
        return MotionRequest(t_ns=t_ns, mode=MotionMode.STAND, vx=0.0, vy=0.0, vtheta=0.0)

    def is_finite(self) -> bool:
        return all(math.isfinite(v) for v in (self.vx, self.vy, self.vtheta, self.head_yaw, self.head_pitch))


@dataclass(frozen=True, slots=True)
class Odometry(Representation):
    """Planned displacement of the robot accumulated by motion since start (odometry frame: start pose)."""

    t_ns: int = field(unit="ns")
    x: float = field(unit="mm")
    y: float = field(unit="mm")
    theta: float = field(unit="rad")


@dataclass(frozen=True, slots=True)
class BallPercept(Representation):
    """One detection of the ball in a camera image, in the robot frame at capture time."""

    t_ns: int = field(unit="ns", doc="capture time of the image")
    x: float = field(unit="mm")
    y: float = field(unit="mm")
    distance_std: float = field(unit="mm", doc="1-sigma measurement uncertainty", lo=0.0)


@dataclass(frozen=True, slots=True)
class RobotPose(Representation):
    """Robot pose on the field (field frame), with uncertainty."""

    t_ns: int = field(unit="ns")
    x: float = field(unit="mm")
    y: float = field(unit="mm")
    theta: float = field(unit="rad")
    std_xy: float = field(unit="mm", lo=0.0)
    std_theta: float = field(unit="rad", lo=0.0)


@dataclass(frozen=True, slots=True)
class BallModel(Representation):
    """Filtered ball state in the robot frame."""

    t_ns: int = field(unit="ns")
    x: float = field(unit="mm")
    y: float = field(unit="mm")
    vx: float = field(unit="mm/s")
    vy: float = field(unit="mm/s")
    position_std: float = field(unit="mm", lo=0.0)
    last_seen_ns: int = field(unit="ns", doc="time of the last percept used; age = t_ns - last_seen_ns")
    valid: bool = field(doc="false until the first percept, and after the ball aged out")

    @property
    def age_s(self) -> float:
        return (self.t_ns - self.last_seen_ns) * 1e-9


class BehaviourMode(str, enum.Enum):
    STAND = "stand"
    SEARCH = "search"
    ALIGN = "align"
    PUSH = "push"


class Foot(str, enum.Enum):
    LEFT = "left"
    RIGHT = "right"


@dataclass(frozen=True, slots=True)
class BehaviourState(Representation):
    """What the dribbling behaviour decided in one cognition frame, and why (geometry of the paper's Fig. 1)."""

    t_ns: int = field(unit="ns")
    mode: BehaviourMode
    rho: float = field(unit="mm", doc="robot-ball distance")
    gamma: float = field(unit="rad", doc="robot-ball angle")
    phi: float = field(unit="rad", doc="robot-ball-target complementary angle")
    alpha: float = field(unit="rad", doc="robot-target angle")
    psi: float = field(unit="mm", doc="ball-target distance")
    selected_foot: Foot
    virtual_ball: tuple[float, float] = field(unit="mm", doc="virtual ball V = ball + S, robot frame")
    rl_state: int = field(doc="discrete RL state index, -1 when not pushing")
    rl_action: int = field(doc="discrete RL action index, -1 when not pushing")


@dataclass(frozen=True, slots=True)
class SafetyEvent(Representation):
    """A safety reaction of the loop (watchdog, backend failure, shutdown) and its reason."""

    t_ns: int = field(unit="ns")
    source: str = field(doc="who raised it: watchdog, backend, shutdown, limits")
    reason: str


@dataclass(frozen=True, slots=True)
class LoopTiming(Representation):
    """Timing of one motion frame (for logs and live statistics)."""

    t_ns: int = field(unit="ns")
    frame: int
    compute_us: float = field(unit="us", doc="time from sensor frame available to request written")
    period_us: float = field(unit="us", doc="wall time since the previous frame (0 in lockstep)")
    deadline_miss: bool


@dataclass(frozen=True, slots=True)
class GroundTruth(Representation):
    """Simulator ground truth (evaluation and logging only: the behaviour never sees it). Field frame."""

    t_ns: int = field(unit="ns")
    robot_x: float = field(unit="mm")
    robot_y: float = field(unit="mm")
    robot_theta: float = field(unit="rad")
    ball_x: float = field(unit="mm")
    ball_y: float = field(unit="mm")
    ball_vx: float = field(unit="mm/s")
    ball_vy: float = field(unit="mm/s")
    torso_tilt: float = field(unit="rad", doc="angle between torso z axis and world vertical")


@dataclass(frozen=True, slots=True)
class EpisodeSummary(Representation):
    """The result of one episode (scene run): outcome and performance indices, for logs and reports."""

    t_ns: int = field(unit="ns", doc="time the episode ended")
    episode: int = field(doc="episode index within the run")
    scene: str = field(doc="scene name")
    outcome: str = field(doc="why the episode ended, e.g. success, timeout, ball_out, fall")
    success: bool
    time_s: float = field(unit="s", doc="episode duration")
    faults_pct: float = field(unit="%", doc="share of time with a fault (e.g. ball too far from the robot)")
    final_psi: float = field(unit="mm", doc="ball-target distance at the end")


@dataclass(frozen=True, slots=True)
class CognitionInput(Representation):
    """Marker of one cognition frame's inputs (written before its percepts and outputs; for exact log replay)."""

    t_ns: int = field(unit="ns", doc="cognition frame time")
    frame: int = field(doc="cognition frame counter (every call of cognition.update)")
    sensor_t_ns: int | None = field(unit="ns", doc="t_ns of the SensorFrame used, null if none yet")
    odometry_t_ns: int | None = field(unit="ns", doc="t_ns of the Odometry used, null if none yet")
    percepts: int = field(doc="number of new percepts given to this frame (logged right after this marker)")


#: what a percept source delivers to cognition (a GameController packet is a cognition input like a ball percept)
Percept = Union[BallPercept, RobotPose, GameControllerState]


@dataclass(frozen=True, slots=True)
class CognitionOutput:
    """The contract between a cognition and the loop: what one cognition frame produces.

    The loop sends `motion_request` to motion and every non-None field to the observers (the log);
    `status_report` also goes to the GameController client (an observer of "/gamecontroller/report")."""

    motion_request: MotionRequest
    behaviour_state: Optional[BehaviourState] = None
    ball_model: Optional[BallModel] = None
    match_state: Optional[MatchState] = None
    status_report: Optional[RobotStatusReport] = None


ALL_REPRESENTATIONS: tuple[type[Representation], ...] = (
    SensorFrame, JointRequest, MotionRequest, Odometry, BallPercept, RobotPose, BallModel, BehaviourState,
    SafetyEvent, LoopTiming, GroundTruth, EpisodeSummary, CognitionInput, GameControllerState, RobotStatusReport,
    MatchState, RefereeEvent,
)
