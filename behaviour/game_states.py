"""The match behaviour (`cognition.provider: match`): the dribbling cognition obeying the SPL GameController.

Inputs: the GameController packets arrive as cognition inputs (GameControllerState percepts,
hal/gamecontroller_source.py) next to the camera's percepts; everything below depends only on the inputs of each
frame, so a log replay reproduces it exactly. Per game state (the newest packet's; no valid packet for
`gamecontroller.timeout_ms`: `match.without_gamecontroller`):

    INITIAL, STANDBY   stand (head tracks or searches the ball)
    READY              walk to the kick-off position of `match.ready` (ours or theirs, by the packet's kicking
                       team; behaviour/walk_to_pose.py), then stand; without a pose estimate stand and look around
    SET                stand, track the ball
    PLAYING            the dribbling behaviour toward the opponent goal once the ball is
                       free: the packet's `ball_free` (our kick-off or set play, or none running), or — during their
                       kick-off or set play — once the ball has moved `restrictions.ball_moved_mm` from where it lay
                       (ball model in the odometry frame); until then stand, and step away when closer to the ball
                       than `restrictions.keep_away_mm`. Ball lost for `search.walk_after_s` (e.g. back from a
                       penalty): walk to where it was last seen (field frame) until `search.near_mm` from there;
                       then, and without such a place, the dribbling behaviour's search (stop, sweep, turn)
    penalised          stand still from the very frame the packet arrives in (a request for pick-up alike:
                       RoboCupGameControlReturnData v4 has no acknowledgement field, the robot keeps reporting);
                       when unpenalised the pose filter is seeded with the rules' re-entry position (`match.reentry`:
                       the line through the own penalty mark, outside the touch line on the side the robot was on,
                       facing into the field) and the ball model is cleared, then it plays
    FINISHED           MotionMode.SIT: motion walks to a stand, sits down and releases the stiffness
    fallen             (torso roll or pitch beyond `match.fallen_angle_deg`) no walk requests; reported as fallen

The robot's RobotStatusReport (pose estimate, ball, fallen) is an output at `gamecontroller.return_rate_hz` while a
GameController is connected; the client sends it. Every frame also outputs a MatchState (what was obeyed and done).
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

from behaviour.dribbling_cognition import DribblingCognition, WorldView
from behaviour.dribbling_cognition import create_cognition as create_dribbling
from behaviour.geometry import robot_to_field
from behaviour.match_settings import FieldPose, MatchSettings
from behaviour.walk_to_pose import WalkToPose
from dribble.core.field import FieldGeometry
from dribble.core.game_state import (
    GameControllerState,
    GameState,
    KickingTeam,
    MatchAction,
    MatchState,
    Penalty,
    RobotStatusReport,
    SetPlay,
)
from dribble.core.representations import (
    BehaviourState,
    CognitionOutput,
    MotionMode,
    MotionRequest,
    Odometry,
    RobotPose,
    SensorFrame,
)


def _pose_rad(p: FieldPose) -> tuple[float, float, float]:
    return (p.x_mm, p.y_mm, math.radians(p.theta_deg))


def reentry_pose(field: FieldGeometry, settings: MatchSettings, left: bool) -> RobotPose:
    """The rules' re-entry position on the left (y > 0) or right touch line, facing into the field, with the
    configured uncertainty (t_ns 0: the caller's odometry gives the time)."""
    r = settings.reentry
    x = -field.half_length_mm + r.own_penalty_mark_from_goal_line_mm
    y = field.half_width_mm + r.beyond_touchline_mm
    return RobotPose(t_ns=0, x=x, y=y if left else -y, theta=-0.5 * math.pi if left else 0.5 * math.pi,
                     std_xy=r.std_xy_mm, std_theta=math.radians(r.std_theta_deg))


class MatchCognition:
    """`timeout_ms` and `return_rate_hz`: of the `gamecontroller` section (the client's, so both agree on when the
    GameController is lost and how often to report)."""

    def __init__(self, settings: MatchSettings, field: FieldGeometry, timeout_ms: float, return_rate_hz: float,
                 dribbling: DribblingCognition) -> None:
        self.s = settings
        self.field = field
        self.d = dribbling
        self.timeout_ns = int(round(timeout_ms * 1e6))
        self.report_period_ns = int(round(1e9 / return_rate_hz))
        self.walker = WalkToPose(settings.walk)
        self.searcher = WalkToPose(settings.walk)
        self.search_after_ns = int(round(settings.search.walk_after_s * 1e9))
        self.fallen_angle = math.radians(settings.fallen_angle_deg)
        self.lost_after_ns = int(round(dribbling.behaviour.head.lost_after_s * 1e9))
        self.reset_match()

    def reset_match(self) -> None:
        self.gc: Optional[GameControllerState] = None
        self.gc_t: Optional[int] = None
        self.was_penalised = False
        self.dribbling_active = False
        self.ready_target: Optional[tuple[float, float, float]] = None
        self.wait_key: Optional[tuple] = None
        self.wait_ref: Optional[tuple[float, float]] = None
        self.released = False
        self.keeping_away = False
        self.next_report_ns: Optional[int] = None
        self.relocalised_at: list[int] = []
        self.ball_field: Optional[tuple[float, float]] = None   # where the ball was last seen (field frame)
        self.ball_field_ns: Optional[int] = None
        self.walker.reset()
        self.searcher.reset()

    def reset(self) -> None:
        self.d.reset()
        self.reset_match()

    # -- one frame -------------------------------------------------------------------------------------------
    def update(self, t_ns: int, frame: Optional[SensorFrame], odometry: Optional[Odometry],
               percepts: Sequence[object]) -> CognitionOutput:
        packets = [p for p in percepts if isinstance(p, GameControllerState)]
        others = [p for p in percepts if not isinstance(p, GameControllerState)]
        if packets:
            self.gc, self.gc_t = packets[-1], packets[-1].t_ns
        connected = self.gc is not None and self.gc_t is not None and t_ns - self.gc_t <= self.timeout_ns
        odo = odometry if odometry is not None else Odometry(t_ns=t_ns, x=0.0, y=0.0, theta=0.0)
        if connected:
            assert self.gc is not None
            if self.was_penalised and not self.gc.penalised:
                self._relocalise(t_ns, odo)
            self.was_penalised = self.gc.penalised
        world = self.d.perceive(t_ns, odometry, others)
        if world.pose is not None and self._ball_seen(t_ns, world):
            p = world.pose
            self.ball_field = robot_to_field(world.ball.x, world.ball.y, p.x, p.y, p.theta)
            self.ball_field_ns = world.ball.last_seen_ns
        fallen = frame is not None and max(abs(frame.torso_angles[0]), abs(frame.torso_angles[1])) > self.fallen_angle
        request, action, behaviour, free = self._decide(t_ns, connected, fallen, world)
        self.d.lookahead.record(request)
        return CognitionOutput(request, behaviour, world.ball, self._match_state(t_ns, connected, action, free),
                               self._report(t_ns, connected, fallen, world))

    def _relocalise(self, t_ns: int, odo: Odometry) -> None:
        """Unpenalised: the robot stands at the re-entry position on the side its estimate was on."""
        est = self.d.pose_filter.pose
        left = est is None or est[1] >= 0.0
        self.d.pose_filter.seed(odo, reentry_pose(self.field, self.s, left))
        self.d.ball_filter.reset()
        self.relocalised_at.append(t_ns)

    # -- decisions -------------------------------------------------------------------------------------------
    def _situation(self, connected: bool) -> tuple[GameState, KickingTeam, SetPlay, Penalty]:
        if connected:
            assert self.gc is not None
            return self.gc.state, self.gc.kicking_team, self.gc.set_play, self.gc.penalty
        fallback = GameState.PLAYING if self.s.without_gamecontroller == "play" else GameState.INITIAL
        return fallback, KickingTeam.NONE, SetPlay.NONE, Penalty.NONE

    def _decide(self, t_ns: int, connected: bool, fallen: bool, world: WorldView) \
            -> tuple[MotionRequest, MatchAction, Optional[BehaviourState], bool]:
        state, kicking, _, penalty = self._situation(connected)
        yaw, pitch = world.head_yaw, world.head_pitch
        free = False

        def stand(action: MatchAction, mode: MotionMode = MotionMode.STAND, head=(yaw, pitch)):
            return MotionRequest(t_ns=t_ns, mode=mode, vx=0.0, vy=0.0, vtheta=0.0, head_yaw=head[0],
                                 head_pitch=head[1]), action, None, free

        if state is not GameState.READY:
            self.ready_target = None
            self.walker.reset()
        if state is GameState.PLAYING and penalty is Penalty.NONE and not fallen:
            free = self._ball_free(t_ns, connected, world)
        if not (free and state is GameState.PLAYING and penalty is Penalty.NONE and not fallen):
            self.dribbling_active = False
        if free or state is not GameState.PLAYING:
            self.keeping_away = False
        if state is GameState.FINISHED:
            return stand(MatchAction.SIT, MotionMode.SIT, (0.0, 0.0))
        if penalty is not Penalty.NONE:
            return stand(MatchAction.PENALISED)
        if fallen:
            return stand(MatchAction.FALLEN)
        if state is GameState.READY:
            return self._ready(t_ns, kicking, world)
        if state is not GameState.PLAYING:
            return stand(MatchAction.STAND)
        if free:
            go = self._go_to_ball(t_ns, world)
            if go is not None:
                self.dribbling_active = False
                return go, MatchAction.GO_TO_BALL, None, True
            if not self.dribbling_active:
                self.d.resume()
                self.dribbling_active = True
            out = self.d.play(t_ns, world)
            return out.motion_request, MatchAction.DRIBBLE, out.behaviour_state, True
        return self._wait(t_ns, world)

    def _go_to_ball(self, t_ns: int, world: WorldView) -> Optional[MotionRequest]:
        """The ball lost for a while and last seen far away: a walk request toward that place, else None."""
        if self._ball_seen(t_ns, world) or world.pose is None or self.ball_field_ns is None \
                or self.ball_field is None or t_ns - self.ball_field_ns < self.search_after_ns:
            self.searcher.reset()
            return None
        p = world.pose
        bx, by = self.ball_field
        if math.hypot(bx - p.x, by - p.y) < self.s.search.near_mm:
            self.searcher.reset()
            return None
        cmd = self.searcher.step((p.x, p.y, p.theta), (bx, by, math.atan2(by - p.y, bx - p.x)))
        return MotionRequest(t_ns=t_ns, mode=MotionMode.WALK, vx=cmd.vx, vy=cmd.vy, vtheta=cmd.vtheta,
                             head_yaw=world.head_yaw, head_pitch=world.head_pitch)

    def _ready(self, t_ns: int, kicking: KickingTeam, world: WorldView):
        target = _pose_rad(self.s.ready.our_kick_off if kicking is KickingTeam.OURS else self.s.ready.their_kick_off)
        if target != self.ready_target:
            self.ready_target = target
            self.walker.reset()
        yaw, pitch = world.head_yaw, world.head_pitch
        if world.pose is None:
            return MotionRequest(t_ns=t_ns, mode=MotionMode.STAND, vx=0.0, vy=0.0, vtheta=0.0, head_yaw=yaw,
                                 head_pitch=pitch), MatchAction.LOCALISE, None, False
        p = world.pose
        cmd = self.walker.step((p.x, p.y, p.theta), target)
        if cmd.arrived:
            return MotionRequest(t_ns=t_ns, mode=MotionMode.STAND, vx=0.0, vy=0.0, vtheta=0.0, head_yaw=yaw,
                                 head_pitch=pitch), MatchAction.STAND, None, False
        return MotionRequest(t_ns=t_ns, mode=MotionMode.WALK, vx=cmd.vx, vy=cmd.vy, vtheta=cmd.vtheta, head_yaw=yaw,
                             head_pitch=pitch), MatchAction.WALK_TO_POSITION, None, False

    def _ball_seen(self, t_ns: int, world: WorldView) -> bool:
        b = world.ball
        return b.valid and t_ns - b.last_seen_ns <= self.lost_after_ns

    def _ball_free(self, t_ns: int, connected: bool, world: WorldView) -> bool:
        """PLAYING and not penalised: the packet frees the ball, or the ball moved during their kick-off or set
        play (the packet cannot tell that the kicking team has touched the ball)."""
        if not connected:
            return self.s.without_gamecontroller == "play"
        assert self.gc is not None
        if self.gc.ball_free:
            self.wait_key = None
            return True
        key = (self.gc.set_play, self.gc.kicking_team)
        if key != self.wait_key:
            self.wait_key, self.wait_ref, self.released = key, None, False
        if self.released:
            return True
        if self._ball_seen(t_ns, world):
            o = world.odometry
            here = robot_to_field(world.ball.x, world.ball.y, o.x, o.y, o.theta)   # odometry frame
            if self.wait_ref is None:
                self.wait_ref = here
            elif math.hypot(here[0] - self.wait_ref[0], here[1] - self.wait_ref[1]) > self.s.restrictions.ball_moved_mm:
                self.released = True
        return self.released

    def _wait(self, t_ns: int, world: WorldView):
        r = self.s.restrictions
        yaw, pitch = world.head_yaw, world.head_pitch
        b = world.ball
        rho = math.hypot(b.x, b.y)
        limit = r.keep_away_release_mm if self.keeping_away else r.keep_away_mm
        self.keeping_away = self._ball_seen(t_ns, world) and 1e-6 < rho < limit
        if self.keeping_away:
            w = self.s.walk
            vx = max(-w.vx_back_mm_s, min(w.vx_max_mm_s, -r.keep_away_speed_mm_s * b.x / rho))
            vy = max(-w.vy_max_mm_s, min(w.vy_max_mm_s, -r.keep_away_speed_mm_s * b.y / rho))
            return MotionRequest(t_ns=t_ns, mode=MotionMode.WALK, vx=vx, vy=vy, vtheta=0.0, head_yaw=yaw,
                                 head_pitch=pitch), MatchAction.KEEP_AWAY, None, False
        return MotionRequest(t_ns=t_ns, mode=MotionMode.STAND, vx=0.0, vy=0.0, vtheta=0.0, head_yaw=yaw,
                             head_pitch=pitch), MatchAction.WAIT, None, False

    # -- outputs ---------------------------------------------------------------------------------------------
    def _match_state(self, t_ns: int, connected: bool, action: MatchAction, free: bool) -> MatchState:
        state, kicking, set_play, penalty = self._situation(connected)
        gc = self.gc
        return MatchState(t_ns=t_ns, connected=connected, state=state, set_play=set_play, kicking_team=kicking,
                          penalty=penalty, action=action, ball_free=free,
                          our_score=gc.our_score if gc is not None else 0,
                          their_score=gc.their_score if gc is not None else 0,
                          packet_number=gc.packet_number if gc is not None else -1,
                          packet_t_ns=gc.t_ns if gc is not None else -1)

    def _report(self, t_ns: int, connected: bool, fallen: bool, world: WorldView) -> Optional[RobotStatusReport]:
        if not connected or (self.next_report_ns is not None and t_ns < self.next_report_ns):
            return None
        self.next_report_ns = t_ns + self.report_period_ns
        p = world.pose
        b = world.ball
        seen = self.d.ball_filter.last_seen_ns
        return RobotStatusReport(t_ns=t_ns, fallen=fallen, x=p.x if p else 0.0, y=p.y if p else 0.0,
                                 theta=p.theta if p else 0.0,
                                 ball_age_s=None if seen is None else max(0.0, (t_ns - seen) * 1e-9),
                                 ball_x=b.x if seen is not None else 0.0, ball_y=b.y if seen is not None else 0.0)


def create_match_cognition(settings, push=None, policy: Optional[str] = None) -> MatchCognition:
    """The match cognition from the whole Settings: the dribbling cognition (sections `behaviour`, `dribbling`,
    `field`; `push`/`policy` as there) inside the game states of section `match`, with the GameController timeout
    and report rate of section `gamecontroller`."""
    gc = settings.gamecontroller
    return MatchCognition(settings.match, settings.field, gc.timeout_ms, gc.return_rate_hz,
                          create_dribbling(settings, push=push, policy=policy))
