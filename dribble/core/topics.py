"""Topic names: the one table of where each representation is published (loop observers, MCAP channels), and
which representation class each log schema name stands for (the reader's side of the recorder's channels)."""

from __future__ import annotations

from dribble.core.jsonrepr import Representation
from dribble.core.representations import ALL_REPRESENTATIONS, BallPercept, GameControllerState, RobotPose

SCHEMA_PREFIX = "dribble."

# motion thread, every motion frame
SENSOR_FRAME = "/sensor_frame"
MOTION_REQUEST_APPLIED = "/motion_request_applied"   # the request motion acted on (cognition's, or a safe stand)
JOINT_REQUEST = "/joint_request"
ODOMETRY = "/odometry"
LOOP_TIMING = "/loop_timing"
SAFETY = "/safety"
# cognition thread, every cognition frame: the marker, the new percepts, then the outputs
MARKER_TOPIC = "/cognition/input"
BALL_PERCEPT = "/ball_percept"
ROBOT_POSE = "/robot_pose"
MOTION_REQUEST = "/motion_request"
BALL_MODEL = "/ball_model"
BEHAVIOUR_STATE = "/behaviour_state"
GAME_STATE = "/gamecontroller/state"          # a new GameController packet (a cognition input, like a percept)
GAME_REPORT = "/gamecontroller/report"        # what the robot reported to the GameController
MATCH_STATE = "/match/state"                  # the match behaviour's game state and action (behaviour/game_states.py)
# evaluation and the Foxglove 3D view
GROUND_TRUTH_TOPIC = "/sim/ground_truth"
REFEREE_TOPIC = "/sim/referee"                # the simulated referee's and GameController's decisions (sim match)
EPISODE_TOPIC = "/episode/result"
TF_TOPIC = "/tf"
SCENE_TOPIC = "/scene"

#: topics written by cognition in one cognition frame, after its "/cognition/input" marker
PERCEPT_TOPICS = (BALL_PERCEPT, ROBOT_POSE, GAME_STATE)
OUTPUT_TOPICS = (MOTION_REQUEST, BALL_MODEL, BEHAVIOUR_STATE, MATCH_STATE, GAME_REPORT)
#: the topic of each percept class
PERCEPT_TOPIC: dict[type, str] = {BallPercept: BALL_PERCEPT, RobotPose: ROBOT_POSE, GameControllerState: GAME_STATE}

_BY_SCHEMA: dict[str, type[Representation]] = {SCHEMA_PREFIX + c.__name__: c for c in ALL_REPRESENTATIONS}


def schema_name(cls: type[Representation]) -> str:
    return SCHEMA_PREFIX + cls.__name__


def class_for_schema(name: str) -> type[Representation] | None:
    """The representation class a schema name denotes, or None (a foreign or Foxglove schema)."""
    return _BY_SCHEMA.get(name)
