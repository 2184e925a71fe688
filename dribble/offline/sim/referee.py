"""The simulated referee of `dribble sim match`: the rules a single dribbler meets, applied to the scripted
GameController's game (dribble/offline/fakes/fake_gamecontroller.py GameModel) and to the simulated world.

Rules, as B-Human's simulator referee applies them (B-Human Code Release 2025, Src/Libs/SimulatedNao/
GameController.cpp: `updateBall`, `placeForPenalty`, the automatic state switches; facts only):

- the ball is out when all of it has crossed a line (its centre beyond the line's outer edge by the radius);
- over the opponent goal line between the posts (centre |y| < post centre): a goal for us; over ours: for them;
  a goal starts READY with the other team's kick-off, and the ball is placed on the centre mark when SET begins;
- over a goal line elsewhere: the defending team gets a goal kick if the attacking team touched the ball last
  (ball on the corner of the goal area on that side), else the attacking team a corner kick (ball on the corner
  of the field on that side);
- over a touch line: a kick-in for the team that did not touch the ball last, on the touch line where it left
  (clipped to the goal lines);
- READY becomes SET once the robot has not moved for `ready_settled_s` (or the ready time is over: GameModel),
  SET becomes PLAYING after `set_to_playing_s` (the referee's whistle);
- a robot off the carpet is penalised for leaving the field, a robot fallen for `fallen_penalty_after_s` as
  fallen/inactive (GameController3's penalty times: `penalty_s` + `penalty_increment_s` per earlier incremental
  penalty of the team for leaving the field); a penalised robot (these and scripted penalties alike) is carried to
  the re-entry position of the rules (behaviour.game_states.reentry_pose: the line through the own penalty mark,
  outside the touch line on the side it was on, facing into the field) `pickup_delay_s` after its penalty, standing;
  it is unpenalised when its time is over (the fake GameController's prompt assistant referee).

Simplifications (documented, not rules): every goal counts (no "touched by two robots after a kick-off or set play"
check), no illegal-position penalties, a set play the GameController would refuse is skipped (the ball is still
placed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Optional

from behaviour.game_states import reentry_pose
from behaviour.match_settings import MatchSettings
from dribble.core.field import FieldGeometry
from dribble.core.game_state import GameState, Penalty, RefereeEvent, RefereeEventKind, SetPlay
from dribble.core.representations import GroundTruth
from dribble.offline.fakes.fake_gamecontroller import GameModel, IllegalAction, S
from dribble.offline.sim.match_settings import RefereeSettings, SimMatchSettings

OURS, THEIRS = "ours", "theirs"


@dataclass(frozen=True)
class BallOut:
    """A referee decision on a ball that left the field: `kind` goal | own_goal | kick_in | goal_kick |
    corner_kick, `team` ours | theirs (who scores, or who takes the set play), `place` where the ball goes (None:
    it stays, for a goal)."""

    kind: str
    team: str
    place: Optional[tuple[float, float]]


def ball_out(f: FieldGeometry, r: RefereeSettings, ball_radius_mm: float, x: float, y: float,
             last_touch: Optional[str]) -> Optional[BallOut]:
    """The decision for a ball at (x, y) (field frame; we attack +x), None while any of it is on the field.
    `last_touch`: ours, theirs or None (nobody since it was placed: counts as ours, the only player on the ball)."""
    edge = 0.5 * f.line_width_mm + ball_radius_mm
    over_goal_line = abs(x) > f.half_length_mm + edge
    over_touch_line = abs(y) > f.half_width_mm + edge
    if not (over_goal_line or over_touch_line):
        return None
    toucher = last_touch or OURS
    other = THEIRS if toucher == OURS else OURS
    side = 1.0 if y >= 0.0 else -1.0
    if abs(x) > f.half_length_mm:                # beyond a goal line: its rules (GameController.cpp updateBall)
        if abs(y) < f.goal_post_centre_y_mm:
            return BallOut("goal", OURS, None) if x > 0.0 else BallOut("own_goal", THEIRS, None)
        attacker = OURS if x > 0.0 else THEIRS          # the team attacking the goal behind this line
        end = math.copysign(1.0, x)
        if toucher == attacker:
            defender = THEIRS if attacker == OURS else OURS
            return BallOut("goal_kick", defender, (end * (f.half_length_mm - r.goal_area_depth_mm),
                                                  side * r.goal_area_half_width_mm))
        return BallOut("corner_kick", attacker, (end * f.half_length_mm, side * f.half_width_mm))
    return BallOut("kick_in", other, (max(-f.half_length_mm, min(f.half_length_mm, x)), side * f.half_width_mm))


@dataclass
class PenaltyRecord:
    t_ns: int
    penalty: Penalty
    source: str                     # script | referee
    duration_s: float
    end_ns: Optional[int] = None
    placed_ns: Optional[int] = None
    side_left: bool = True


@dataclass
class KickOffRecord:
    t_ns: int                       # PLAYING began (the whistle)
    team: str                       # ours | theirs
    goal_ns: Optional[int] = None
    goal_team: Optional[str] = None


@dataclass
class RefereeLog:
    events: list[RefereeEvent] = field(default_factory=list)
    kick_offs: list[KickOffRecord] = field(default_factory=list)
    ball_outs: list[tuple[int, BallOut, tuple[float, float]]] = field(default_factory=list)
    falls: list[list] = field(default_factory=list)           # [t_ns fell, t_ns up or None]
    penalties: list[PenaltyRecord] = field(default_factory=list)
    state_ns: dict[str, int] = field(default_factory=dict)


class Referee:
    """Acts on `model` (the scripted GameController's game) and on the world through `move_ball(x, y)` and
    `move_robot(x, y, theta)`. Call `decide(t_ns, gt)` once per motion frame before the frame runs (with the
    ground truth after the previous frame) and `touched(ours, theirs)` after it."""

    def __init__(self, model: GameModel, f: FieldGeometry, setup: SimMatchSettings, rules: MatchSettings,
                 ball_radius_mm: float, our_team: int, our_player: int, move_ball: Callable[[float, float], None],
                 move_robot: Callable[[float, float, float], None],
                 on_event: Callable[[RefereeEvent], None] = lambda e: None) -> None:
        numbers = [t.number for t in model.true.teams]
        if our_team not in numbers:
            raise ValueError(f"our team {our_team} (gamecontroller.team_number) is not in the script's teams "
                             f"{numbers[0]} and {numbers[1]}")
        self.model = model
        self.f = f
        self.setup = setup
        self.r = setup.referee
        self.rules = rules                # the robots' match settings: the re-entry position of the rules
        self.ball_r = ball_radius_mm
        self.ours = our_team
        self.theirs = numbers[1] if numbers[0] == our_team else numbers[0]
        self.player = our_player
        self.move_ball = move_ball
        self.move_robot = move_robot
        self.on_event = on_event
        self.log = RefereeLog()
        self.last_touch: Optional[str] = None
        self.in_play = False
        self._state = model.true.state
        self._state_since = 0
        self._t_prev = 0
        self._still_pose: Optional[tuple[float, float, float]] = None
        self._still_since = 0
        self._fallen_since: Optional[int] = None
        self._penalty = Penalty.NONE
        self._incremental = 0

    # -- helpers ---------------------------------------------------------------------------------------------
    def _team(self, who: str) -> int:
        return self.ours if who == OURS else self.theirs

    def _event(self, t_ns: int, kind: RefereeEventKind, detail: str, x: float = 0.0, y: float = 0.0) -> None:
        e = RefereeEvent(t_ns=t_ns, kind=kind, detail=detail, x=x, y=y)
        self.log.events.append(e)
        self.on_event(e)

    def _my_penalty(self) -> Penalty:
        for t in self.model.true.teams:
            if t.number == self.ours:
                return t.penalty[self.player - 1]
        return Penalty.NONE

    def _penalise(self, t_ns: int, penalty: Penalty, duration_s: float, why: str) -> None:
        try:
            self.model.penalise(self.ours, self.player, penalty, duration_s)
        except IllegalAction:
            return
        self._note_penalty(t_ns, penalty, "referee", duration_s)
        self._event(t_ns, RefereeEventKind.PENALISED, f"{penalty.value} ({why}), {duration_s:g} s")

    def _note_penalty(self, t_ns: int, penalty: Penalty, source: str, duration_s: float) -> None:
        self._penalty = penalty
        self.log.penalties.append(PenaltyRecord(t_ns, penalty, source, duration_s))

    # -- the referee's frame ---------------------------------------------------------------------------------
    def decide(self, t_ns: int, gt: GroundTruth) -> None:
        m = self.model
        state = m.true.state
        dt = t_ns - self._t_prev
        self._t_prev = t_ns
        self.log.state_ns[self._state.value] = self.log.state_ns.get(self._state.value, 0) + dt
        if state is not self._state:
            self._enter(t_ns, state)
        self._watch_penalty(t_ns, gt)
        if m.true.state in (GameState.READY, GameState.SET, GameState.PLAYING):
            self._watch_robot(t_ns, gt)
        state = m.true.state
        if state is GameState.READY:
            self._ready(t_ns, gt)
        elif state is GameState.SET and t_ns - self._state_since >= int(round(self.r.set_to_playing_s * S)):
            m.set_state(GameState.PLAYING)
            self._enter(t_ns, GameState.PLAYING)
        elif state is GameState.PLAYING and self.in_play:
            self._watch_ball(t_ns, gt)

    def _enter(self, t_ns: int, state: GameState) -> None:
        prev, self._state, self._state_since = self._state, state, t_ns
        g = self.model.true
        self._event(t_ns, RefereeEventKind.STATE, f"{prev.value} -> {state.value}"
                    + (f" (kick-off team {g.kicking})" if state is GameState.READY else ""))
        if state is GameState.READY:
            self.in_play = False
            self._still_pose = None
        elif state is GameState.SET:
            x, y = self.setup.ball_start_x_mm, self.setup.ball_start_y_mm
            self.move_ball(x, y)
            self._event(t_ns, RefereeEventKind.BALL_PLACED, "kick-off: ball on the centre mark", x, y)
        elif state is GameState.PLAYING:
            self.in_play, self.last_touch = True, None
            if g.kick_off and g.kicking is not None:
                self.log.kick_offs.append(KickOffRecord(t_ns, OURS if g.kicking == self.ours else THEIRS))

    def _ready(self, t_ns: int, gt: GroundTruth) -> None:
        pose = (gt.robot_x, gt.robot_y, gt.robot_theta)
        moved = self._still_pose is None or (
            math.hypot(pose[0] - self._still_pose[0], pose[1] - self._still_pose[1]) > self.r.settled_motion_mm
            or abs(math.remainder(pose[2] - self._still_pose[2], math.tau)) > math.radians(self.r.settled_motion_deg))
        if moved:
            self._still_pose, self._still_since = pose, t_ns
        settled = int(round(self.r.ready_settled_s * S))
        if t_ns - self._state_since >= settled and t_ns - self._still_since >= settled:
            self.model.set_state(GameState.SET)
            self._enter(t_ns, GameState.SET)

    def _watch_robot(self, t_ns: int, gt: GroundTruth) -> None:
        penalised = self._my_penalty() is not Penalty.NONE
        fallen = gt.torso_tilt > math.radians(self.r.fallen_tilt_deg)
        if fallen and self._fallen_since is None:
            self._fallen_since = t_ns
            self.log.falls.append([t_ns, None])
            self._event(t_ns, RefereeEventKind.FALL, f"tilt {math.degrees(gt.torso_tilt):.0f} deg", gt.robot_x,
                        gt.robot_y)
        elif not fallen and self._fallen_since is not None:
            self._fallen_since = None
            self.log.falls[-1][1] = t_ns
        if penalised:
            return
        f = self.f
        if abs(gt.robot_x) > f.half_length_mm + f.border_mm or abs(gt.robot_y) > f.half_width_mm + f.border_mm:
            duration = self.r.penalty_s + self.r.penalty_increment_s * self._incremental
            self._incremental += 1
            self._penalise(t_ns, Penalty.LEAVING_THE_FIELD, duration, "off the carpet")
        elif self._fallen_since is not None and \
                t_ns - self._fallen_since >= int(round(self.r.fallen_penalty_after_s * S)):
            self._penalise(t_ns, Penalty.INACTIVE_PLAYER, self.r.penalty_s,
                           f"fallen for {self.r.fallen_penalty_after_s:g} s")

    def _watch_penalty(self, t_ns: int, gt: GroundTruth) -> None:
        """Scripted penalties, the end of every penalty, and carrying the penalised robot to its re-entry point."""
        now = self._my_penalty()
        if now is not Penalty.NONE and self._penalty is Penalty.NONE:       # a scripted penalty
            remaining = 0.0
            for t in self.model.true.teams:
                if t.number == self.ours:
                    remaining = t.penalty_ns[self.player - 1] / S
            self._note_penalty(t_ns, now, "script", remaining)
            self._event(t_ns, RefereeEventKind.PENALISED, f"{now.value} (script), {remaining:g} s")
        elif now is Penalty.NONE and self._penalty is not Penalty.NONE:
            self._penalty = Penalty.NONE
            rec = self.log.penalties[-1]
            rec.end_ns = t_ns
            self._event(t_ns, RefereeEventKind.UNPENALISED, f"{rec.penalty.value} over")
        if now is Penalty.NONE or not self.log.penalties:
            return
        rec = self.log.penalties[-1]
        if rec.placed_ns is None and t_ns - rec.t_ns >= int(round(self.r.pickup_delay_s * S)):
            rec.side_left = gt.robot_y >= 0.0
            p = reentry_pose(self.f, self.rules, rec.side_left)
            self.move_robot(p.x, p.y, p.theta)
            rec.placed_ns = t_ns
            self._fallen_since = None
            if self.log.falls and self.log.falls[-1][1] is None:
                self.log.falls[-1][1] = t_ns
            self._event(t_ns, RefereeEventKind.ROBOT_PLACED, "penalised: carried to the re-entry position", p.x,
                        p.y)

    def _watch_ball(self, t_ns: int, gt: GroundTruth) -> None:
        out = ball_out(self.f, self.r, self.ball_r, gt.ball_x, gt.ball_y, self.last_touch)
        if out is None:
            return
        m = self.model
        where = (gt.ball_x, gt.ball_y)
        self.log.ball_outs.append((t_ns, out, where))
        if out.kind in ("goal", "own_goal"):
            m.goal(self._team(out.team))
            self.in_play = False
            for k in reversed(self.log.kick_offs):
                if k.goal_ns is None:
                    k.goal_ns, k.goal_team = t_ns, out.team
                break
            a, b = m.true.teams[0].score, m.true.teams[1].score
            self._event(t_ns, RefereeEventKind.GOAL if out.kind == "goal" else RefereeEventKind.OWN_GOAL,
                        f"goal for {out.team} ({a}:{b}), kick-off for the other team", *where)
            self._enter(t_ns, m.true.state)
            return
        assert out.place is not None
        self.move_ball(*out.place)
        self.last_touch = None
        kind = {"kick_in": RefereeEventKind.KICK_IN, "goal_kick": RefereeEventKind.GOAL_KICK,
                "corner_kick": RefereeEventKind.CORNER_KICK}[out.kind]
        try:
            m.start_set_play(SetPlay(out.kind), self._team(out.team))
            note = ""
        except IllegalAction as exc:
            note = f" (set play not started: {exc})"
        self._event(t_ns, kind, f"{out.kind.replace('_', ' ')} for {out.team}, ball placed{note}", *out.place)

    def touched(self, ours: bool, theirs: bool) -> None:
        """Ball contacts of the last frame (ours: our robot; theirs: the opponent goalkeeper)."""
        if ours:
            self.last_touch = OURS
        elif theirs:
            self.last_touch = THEIRS
