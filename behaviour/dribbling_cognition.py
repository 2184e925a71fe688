"""The dribbling behaviour (the paper's "dribbling engine", §3.2) as the cognition of the loop.

Per cognition frame: world model (ball Kalman filter, robot pose) → geometry → foot selector + virtual ball →
either the FLC alignment (outside the pushing zone) or, inside it, vx from the pushing controller (the
interpolated Q-policy) with vy, vθ still from the FLC. When the ball has not been seen for a while the robot stops,
sweeps its head and then turns toward where the ball was last seen, and resumes when it is found again.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Optional, Sequence

from behaviour.alignment import AlignmentBehaviour
from behaviour.ball_filter import BallFilter
from behaviour.behaviour_settings import BehaviourSettings
from behaviour.dribbling_settings import DribblingSettings
from behaviour.head_control import HeadControl
from behaviour.latency_prediction import LatencyPredictor
from behaviour.pose_filter import PoseFilter
from behaviour.push_control import PushController, load_policy_controller
from behaviour.pushing_zone import PushingZone
from behaviour.rl.models import Observation
from dribble.core.ball import BallProfile
from dribble.core.representations import (
    BallModel,
    BallPercept,
    BehaviourMode,
    BehaviourState,
    CognitionOutput,
    MotionMode,
    MotionRequest,
    Odometry,
    RobotPose,
    SensorFrame,
)


@dataclass(frozen=True, slots=True)
class WorldView:
    """One frame's world model: the odometry used, the ball model, the robot pose (None before the first pose
    percept) and the head angles head control chose."""

    odometry: Odometry
    ball: BallModel
    pose: Optional[RobotPose]
    head_yaw: float
    head_pitch: float


class DribblingCognition:
    """`target_mm`: the target ⊕ in the field frame (the opponent goal centre); `ball`: the configured ball
    profile (`Settings.ball.selected`): the world model's rolling deceleration and head control's ball radius."""

    def __init__(self, behaviour: BehaviourSettings, dribbling: DribblingSettings, target_mm: tuple[float, float],
                 ball: BallProfile, push: Optional[PushController] = None):
        self.behaviour = behaviour
        self.dribbling = dribbling
        self.ball_profile = ball
        self.ball_filter = BallFilter(behaviour.ball_filter, ball.rolling_deceleration_mm_s2)
        self.pose_filter = PoseFilter(behaviour.pose_filter)
        self.head = HeadControl(behaviour.head, ball.radius_mm)
        self.alignment = AlignmentBehaviour(behaviour, target_mm)
        self.zone = PushingZone(dribbling.zone)
        self.push = push if push is not None else load_policy_controller(dribbling.policy)
        self.lookahead = LatencyPredictor(behaviour.latency_lookahead_ms, ball.rolling_deceleration_mm_s2)
        self.vx_now = 0.0
        self.last_gamma = 0.0
        self.lost_since_ns: Optional[int] = None
        self.mode = BehaviourMode.STAND

    def resume(self) -> None:
        """Start dribbling again after the robot did something else (the world model keeps its state)."""
        self.alignment.reset()
        self.zone.reset()
        self.push.reset()
        self.vx_now = 0.0
        self.lost_since_ns = None
        self.mode = BehaviourMode.STAND

    def reset(self) -> None:
        self.ball_filter.reset()
        self.pose_filter.reset()
        self.head.reset()
        self.alignment.reset()
        self.zone.reset()
        self.push.reset()
        self.lookahead.reset()
        self.vx_now = 0.0
        self.last_gamma = 0.0
        self.lost_since_ns = None
        self.mode = BehaviourMode.STAND

    def update(self, t_ns: int, frame: Optional[SensorFrame], odometry: Optional[Odometry],
               percepts: Sequence[object]) -> CognitionOutput:
        out = self.play(t_ns, self.perceive(t_ns, odometry, percepts))
        self.lookahead.record(out.motion_request)
        return out

    def perceive(self, t_ns: int, odometry: Optional[Odometry], percepts: Sequence[object]) -> WorldView:
        """The world model of one frame: ball and pose filters fed with the percepts and odometry, head control.
        Other percepts (e.g. GameController packets) are ignored."""
        odo = odometry if odometry is not None else Odometry(t_ns=t_ns, x=0.0, y=0.0, theta=0.0)
        balls = [p for p in percepts if isinstance(p, BallPercept)]
        poses = [p for p in percepts if isinstance(p, RobotPose)]
        ball = self.ball_filter.update(t_ns, odo, balls)
        pose = self.pose_filter.update(t_ns, odo, poses)
        head_yaw, head_pitch = self.head.update(t_ns, ball)
        return WorldView(odo, ball, pose, head_yaw, head_pitch)

    def play(self, t_ns: int, world: WorldView) -> CognitionOutput:
        """The dribbling decision on the world model of this frame (ball lost: search). The caller records the
        request it sends (`lookahead.record`)."""
        ball, pose, head_yaw, head_pitch = world.ball, world.pose, world.head_yaw, world.head_pitch
        if not ball.valid or pose is None:
            return self._search(t_ns, ball, head_yaw, head_pitch)
        self.lost_since_ns = None
        ahead_ball, ahead_pose = self.lookahead.predict(t_ns, ball, pose)  # identity unless a latency is set
        out = self.alignment.step(ahead_ball, ahead_pose)
        self.last_gamma = out.ball.gamma
        cmd = out.command
        rl_state = rl_action = -1
        pushing = self.dribbling.mode == "push_only" or self.zone.update(out.virtual)
        vx = cmd.vx
        if pushing:
            obs = Observation(rho=out.ball.rho, vb=ahead_ball.vx, vx=self.vx_now)
            decision = self.push.decide(t_ns, obs)
            vx, rl_state, rl_action = decision.vx, decision.rl_state, decision.rl_action
        self.vx_now = vx
        self.mode = BehaviourMode.PUSH if pushing else BehaviourMode.ALIGN
        request = MotionRequest(t_ns=t_ns, mode=MotionMode.WALK, vx=vx, vy=cmd.vy, vtheta=cmd.vtheta,
                                head_yaw=head_yaw, head_pitch=head_pitch)
        g = out.ball
        state = BehaviourState(t_ns=t_ns, mode=self.mode, rho=g.rho, gamma=g.gamma, phi=g.phi, alpha=g.alpha,
                               psi=g.psi, selected_foot=out.foot, virtual_ball=out.virtual_ball, rl_state=rl_state,
                               rl_action=rl_action)
        return CognitionOutput(request, state, ball)

    def _search(self, t_ns: int, ball: BallModel, head_yaw: float, head_pitch: float) -> CognitionOutput:
        if self.lost_since_ns is None:
            self.lost_since_ns = t_ns
        self.zone.reset()
        self.vx_now = 0.0
        lost_s = (t_ns - self.lost_since_ns) * 1e-9
        turning = lost_s >= self.dribbling.search.turn_after_s
        turn = math.radians(self.dribbling.search.turn_speed_deg_s)
        vtheta = math.copysign(turn, self.last_gamma) if turning else 0.0
        self.mode = BehaviourMode.SEARCH
        request = MotionRequest(t_ns=t_ns, mode=MotionMode.WALK if turning else MotionMode.STAND, vx=0.0, vy=0.0,
                                vtheta=vtheta, head_yaw=head_yaw, head_pitch=head_pitch)
        state = BehaviourState(t_ns=t_ns, mode=self.mode, rho=0.0, gamma=0.0, phi=0.0, alpha=0.0, psi=0.0,
                               selected_foot=self.alignment.selector.foot, virtual_ball=(0.0, 0.0), rl_state=-1,
                               rl_action=-1)
        return CognitionOutput(request, state, ball)


def create_cognition(settings, push: Optional[PushController] = None, policy: Optional[str] = None):
    """The dribbling cognition from the whole Settings (sections `behaviour`, `dribbling` and the target of
    `field`); `push` replaces the policy controller (training), `policy` names another pushing policy file than
    `dribbling.policy` (what-if replays). The composition root (dribble/robot/stack.py) wraps it when the robot's
    calibration is compensated."""
    dribbling = settings.dribbling
    if policy is not None:
        dribbling = dataclasses.replace(dribbling, policy=policy)
    return DribblingCognition(settings.behaviour, dribbling, settings.field.opponent_goal_mm, settings.ball.selected,
                              push)
