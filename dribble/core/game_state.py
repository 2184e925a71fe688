"""Game-state representations: what the behaviour needs to know from the SPL GameController, in the robot's terms.

`GameControllerState` is built from one valid RoboCupGameControlData packet for one robot (our team number and
player number, hal/gamecontroller_protocol.py `game_state_for`): "ours" and "theirs" instead of team indices, our own
penalty instead of the 2 x 20 player table. `RobotStatusReport` is what the robot tells the GameController in
return (RoboCupGameControlReturnData). Both are `Representation`s (exact JSON form, JSON Schema), so they are logged
to MCAP like the others.

Times from the packet are whole seconds as the GameController sends them (it rounds remaining times up); `t_ns` is
the receive time (the `now_ns` of the poll that read the packet), not a clock of the GameController.

The enums' values are the log form; the wire codes of each member are in hal/gamecontroller_protocol.py.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Optional

from dribble.core.jsonrepr import Representation, field


class GameState(str, enum.Enum):
    """The main game state (STATE_* of the header). STANDBY lies between INITIAL and READY (since GC3 v18)."""

    INITIAL = "initial"
    STANDBY = "standby"
    READY = "ready"
    SET = "set"
    PLAYING = "playing"
    FINISHED = "finished"


class GamePhase(str, enum.Enum):
    """GAME_PHASE_*: normal play, penalty shoot-out, overtime, or a timeout (state then reads INITIAL)."""

    NORMAL = "normal"
    PENALTY_SHOOTOUT = "penalty_shootout"
    OVERTIME = "overtime"
    TIMEOUT = "timeout"


class SetPlay(str, enum.Enum):
    """SET_PLAY_*: the active set play. A kick-off is not a set play on the wire (it reads NONE)."""

    NONE = "none"
    GOAL_KICK = "goal_kick"
    PUSHING_FREE_KICK = "pushing_free_kick"
    CORNER_KICK = "corner_kick"
    KICK_IN = "kick_in"
    PENALTY_KICK = "penalty_kick"


class Penalty(str, enum.Enum):
    """PENALTY_*: a player's penalty. SUBSTITUTE: not in the game; MANUAL: penalised by hand (chest button)."""

    NONE = "none"
    ILLEGAL_BALL_CONTACT = "illegal_ball_contact"
    PLAYER_PUSHING = "player_pushing"
    ILLEGAL_MOTION_IN_SET = "illegal_motion_in_set"
    INACTIVE_PLAYER = "inactive_player"
    ILLEGAL_POSITION = "illegal_position"
    LEAVING_THE_FIELD = "leaving_the_field"
    REQUEST_FOR_PICKUP = "request_for_pickup"
    LOCAL_GAME_STUCK = "local_game_stuck"
    ILLEGAL_POSITION_IN_SET = "illegal_position_in_set"
    PLAYER_STANCE = "player_stance"
    ILLEGAL_MOTION_IN_STANDBY = "illegal_motion_in_standby"
    SUBSTITUTE = "substitute"
    MANUAL = "manual"


class TeamColour(str, enum.Enum):
    """TEAM_*: jersey colours."""

    BLUE = "blue"
    RED = "red"
    YELLOW = "yellow"
    BLACK = "black"
    WHITE = "white"
    GREEN = "green"
    ORANGE = "orange"
    PURPLE = "purple"
    BROWN = "brown"
    GRAY = "gray"


class CompetitionPhase(str, enum.Enum):
    """COMPETITION_PHASE_*: a play-off game is a "long" game (the clock stops in READY and SET)."""

    ROUND_ROBIN = "round_robin"
    PLAYOFF = "playoff"


class CompetitionType(str, enum.Enum):
    """COMPETITION_TYPE_*."""

    NORMAL = "normal"
    MOST_PASSES = "most_passes"


class KickingTeam(str, enum.Enum):
    """Who takes the next kick-off or the active set play, seen from this robot.

    NONE: no team has it, or the GameController hides it (it does so for set plays other than the kick-off when
    the competition sets hideKickingSide)."""

    OURS = "ours"
    THEIRS = "theirs"
    NONE = "none"


@dataclass(frozen=True, slots=True)
class GameControllerState(Representation):
    """The game as the GameController announced it in one packet, seen from this robot (team and player number)."""

    t_ns: int = field(unit="ns", doc="time the packet was received (now_ns of the poll that read it)")
    packet_number: int = field(doc="the GameController's packet counter (0..255, wraps)")
    state: GameState
    phase: GamePhase
    set_play: SetPlay
    kicking_team: KickingTeam = field(doc="next kick-off or active set play: ours, theirs, none (or hidden)")
    first_half: bool
    half_remaining_s: int = field(unit="s", doc="seconds left in the half (negative past the end)")
    secondary_time_s: int = field(unit="s", doc="secondary timer: remaining ready time, kick-off or set play time")
    penalty: Penalty = field(doc="this robot's penalty")
    penalty_remaining_s: int = field(unit="s", doc="estimated seconds until this robot may be unpenalised")
    our_team_number: int
    their_team_number: int
    our_score: int
    their_score: int
    our_goalkeeper: int = field(doc="player number of our goalkeeper, 0 if none")
    players_per_team: int
    competition_phase: CompetitionPhase
    competition_type: CompetitionType
    our_message_budget: int = field(doc="team messages our team may still send in this game")

    def __post_init__(self) -> None:
        if not 0 <= self.packet_number <= 255:
            raise ValueError(f"GameControllerState.packet_number must be in 0..255, got {self.packet_number}")
        for name in ("penalty_remaining_s", "our_score", "their_score", "our_goalkeeper", "players_per_team",
                     "our_message_budget", "our_team_number", "their_team_number"):
            if getattr(self, name) < 0:
                raise ValueError(f"GameControllerState.{name} must be >= 0, got {getattr(self, name)}")

    @property
    def penalised(self) -> bool:
        """True for any penalty, including SUBSTITUTE (a substitute is not in the game either)."""
        return self.penalty is not Penalty.NONE

    @property
    def our_kick_off(self) -> bool:
        """Our team has the (next or running) kick-off: the kick-off is announced with set play NONE."""
        return self.kicking_team is KickingTeam.OURS and self.set_play is SetPlay.NONE

    @property
    def ball_free(self) -> bool:
        """This robot may play the ball as far as the packet tells: PLAYING, not penalised, and either our team
        has the kick-off or set play, or no team has one (opponent kick-off or set play running, or a set play
        whose kicking team is hidden: wait). The kick-off's end by the ball being touched is not in the packet;
        the behaviour has to watch the ball for that."""
        if self.state is not GameState.PLAYING or self.penalised:
            return False
        if self.kicking_team is KickingTeam.OURS:
            return True
        return self.kicking_team is KickingTeam.NONE and self.set_play is SetPlay.NONE


@dataclass(frozen=True, slots=True)
class RobotStatusReport(Representation):
    """What this robot reports to the GameController (RoboCupGameControlReturnData). Field frame for the pose
    (x towards the goal we attack, as the header defines it), robot frame for the ball."""

    t_ns: int = field(unit="ns")
    fallen: bool = field(doc="the robot is fallen and cannot play")
    x: float = field(unit="mm")
    y: float = field(unit="mm")
    theta: float = field(unit="rad")
    ball_age_s: Optional[float] = field(unit="s", lo=0.0, doc="time since the ball was last seen, null if never seen")
    ball_x: float = field(unit="mm", doc="last ball position, robot frame (0 if never seen)")
    ball_y: float = field(unit="mm")

    def __post_init__(self) -> None:
        if self.ball_age_s is not None and not self.ball_age_s >= 0.0:
            raise ValueError(f"RobotStatusReport.ball_age_s must be >= 0 or None (never seen), got {self.ball_age_s}")


class MatchAction(str, enum.Enum):
    """What the match behaviour (behaviour/game_states.py) does in one cognition frame."""

    STAND = "stand"                    # INITIAL, STANDBY, SET, no GameController (stand), arrived in READY
    WALK_TO_POSITION = "walk_to_position"  # READY: walking to the kick-off position
    LOCALISE = "localise"              # READY without a pose estimate: stand and look around
    WAIT = "wait"                      # PLAYING, the ball is not free yet (their kick-off or set play)
    KEEP_AWAY = "keep_away"            # waiting, too close to the ball: step away from it
    DRIBBLE = "dribble"                # PLAYING, the ball is free: the dribbling behaviour (searches when lost)
    GO_TO_BALL = "go_to_ball"          # PLAYING, the ball lost for a while: walk to where it was last seen
    PENALISED = "penalised"            # penalised: stand still
    FALLEN = "fallen"                  # lying on the ground: no walk requests
    SIT = "sit"                        # FINISHED: sit down, release stiffness


@dataclass(frozen=True, slots=True)
class MatchState(Representation):
    """The match behaviour's view of the game in one cognition frame: the game state it obeys (from the newest
    GameController packet, or the configured fallback without one), what it does, and why."""

    t_ns: int = field(unit="ns")
    connected: bool = field(doc="a valid GameController packet arrived within gamecontroller.timeout_ms")
    state: GameState = field(doc="the game state obeyed (without a GameController: the configured fallback)")
    set_play: SetPlay
    kicking_team: KickingTeam
    penalty: Penalty
    action: MatchAction
    ball_free: bool = field(doc="this robot may play the ball (the packet's ball_free, or the ball has moved "
                                "during their kick-off or set play)")
    our_score: int
    their_score: int
    packet_number: int = field(doc="of the newest packet (-1: none yet)")
    packet_t_ns: int = field(unit="ns", doc="receive time of the newest packet (-1: none yet)")


class RefereeEventKind(str, enum.Enum):
    """What the simulated referee (dribble/offline/sim/referee.py) decided."""

    GOAL = "goal"
    OWN_GOAL = "own_goal"
    KICK_IN = "kick_in"
    GOAL_KICK = "goal_kick"
    CORNER_KICK = "corner_kick"
    BALL_PLACED = "ball_placed"
    FALL = "fall"
    PENALISED = "penalised"
    UNPENALISED = "unpenalised"
    ROBOT_PLACED = "robot_placed"
    STATE = "state"


@dataclass(frozen=True, slots=True)
class RefereeEvent(Representation):
    """One decision of the simulated referee or the scripted GameController in `dribble sim match` (simulation
    only, like GroundTruth: the robot never sees it). Field frame."""

    t_ns: int = field(unit="ns")
    kind: RefereeEventKind
    detail: str = field(doc="human-readable: which rule, which team, the new state")
    x: float = field(unit="mm", doc="where (the ball or the robot), 0 when not applicable")
    y: float = field(unit="mm")


GAME_STATE_REPRESENTATIONS: tuple[type[Representation], ...] = (GameControllerState, RobotStatusReport, MatchState,
                                                               RefereeEvent)
