"""A scripted GameController for tests and laptops (`dribble fake-gamecontroller`), on loopback only.

`GameModel` is the game as the GameController keeps it, with the rules of GameController3 v5.0.0
(game_controller_core/src/actions/*.rs, timer.rs; facts only) that a scripted single-robot game meets:

- transitions: INITIAL → STANDBY or READY, STANDBY → READY, READY → SET, SET → PLAYING, PLAYING → READY (a kick-off
  without a goal, e.g. a global game stuck), READY/SET/PLAYING → FINISHED, FINISHED → INITIAL of the second half;
- READY starts a kick-off for the team that has it (first_kick_off_team, then `kick_offs` events, the other team
  after a goal, the other team of the first half's first kick-off in the second half); the ready timer
  (ready_duration_s) moves to SET by itself; in PLAYING the kick-off lasts kick_off_duration_s, a set play
  set_play_duration_s, then kickingTeam reads 255 again;
- the half's clock runs in PLAYING and, outside play-off ("long") games, in READY and SET once the half has
  started; it runs past zero (negative); penalty timers run in READY and PLAYING;
- a goal raises the score and starts READY with the other team's kick-off; packets keep showing the game as it was
  for goal_delay_s after a goal and playing_delay_s after SET → PLAYING (the robots are expected to notice the goal
  and the whistle themselves), unless another event comes first;
- kickingTeam is hidden (255) during set plays other than the kick-off when hide_kicking_side is set;
- a set play may start while a kick-off or set play of the other team runs (it replaces it), not during one of the
  same team (start_set_play.rs `is_legal`).

One simplification, documented because the real tool differs: when a penalty's time has run out, the fake
unpenalises the robot at once (a prompt assistant referee); GameController3 waits for the operator except for
motion-in-standby/set penalties.

`FakeGameController` sends the model's packet at `send_rate_hz` to 127.0.0.1:`data_port` from a socket bound to
127.0.0.1:`return_port`, and reads the robots' return packets from it (counted, checked like GameController3 does).
`step(now_ns)` does one round with the time passed in (tests drive it in lockstep); `serve()` is the realtime loop.
"""

from __future__ import annotations

import copy
import socket
import threading
import time
from collections import Counter
from dataclasses import dataclass, field
from typing import Callable, Optional

from dribble.core.errors import BackendError, ConfigError
from dribble.core.game_state import (
    CompetitionPhase,
    CompetitionType,
    GamePhase,
    GameState,
    Penalty,
    SetPlay,
    TeamColour,
)
from dribble.offline.fakes.gamecontroller_script import GameScript, GameSpec, timeline
from hal.gamecontroller_protocol import (
    KICKING_TEAM_NONE,
    MAX_NUM_PLAYERS,
    ControlData,
    GameControllerPacketError,
    ReturnData,
    RobotInfo,
    TeamInfo,
    decode_return,
    encode_control,
)
from hal.gamecontroller_settings import GameControllerSettings

S = 1_000_000_000
LOOPBACK = "127.0.0.1"

LEGAL_TRANSITIONS: dict[GameState, tuple[GameState, ...]] = {
    GameState.INITIAL: (GameState.STANDBY, GameState.READY),
    GameState.STANDBY: (GameState.READY,),
    GameState.READY: (GameState.SET, GameState.FINISHED),
    GameState.SET: (GameState.PLAYING, GameState.FINISHED),
    GameState.PLAYING: (GameState.READY, GameState.FINISHED),
    GameState.FINISHED: (GameState.INITIAL,),
}


class IllegalAction(ValueError):
    """An action the GameController would not allow in the current game state."""


def _secs(ns: int) -> int:
    """Whole seconds rounded up, as the GameController sends remaining times."""
    return -((-ns) // S)


@dataclass
class _Team:
    number: int
    field_player_colour: TeamColour
    goalkeeper_colour: TeamColour
    goalkeeper: int
    score: int = 0
    penalty: list = field(default_factory=lambda: [Penalty.NONE] * MAX_NUM_PLAYERS)
    penalty_ns: list = field(default_factory=lambda: [0] * MAX_NUM_PLAYERS)


@dataclass
class _Game:
    state: GameState
    first_half: bool
    primary_ns: int
    next_kick_off: int
    first_kick_off_of_half: int
    teams: list
    kick_off: bool = False                    # the running or prepared set play is a kick-off
    set_play: SetPlay = SetPlay.NONE
    kicking: Optional[int] = None
    secondary_ns: Optional[int] = None        # None: secondary timer stopped
    secondary_to_set: bool = False            # at zero: READY → SET (else: the set play ends)


class GameModel:
    """The scripted game; every action raises IllegalAction when the GameController would refuse it."""

    def __init__(self, spec: GameSpec) -> None:
        self.spec = spec
        teams = [_Team(t.number, TeamColour(t.field_player_colour), TeamColour(t.goalkeeper_colour), t.goalkeeper)
                 for t in spec.teams]
        self._half_ns = int(round(spec.half_duration_s * S))
        self.true = _Game(GameState.INITIAL, True, self._half_ns, spec.first_kick_off_team,
                          spec.first_kick_off_team, teams)
        self._shown: Optional[_Game] = None       # the game the packets show during a goal/playing delay
        self._reveal_ns = 0
        self.t_ns = 0
        self.events: list[str] = []               # one line per change, for the CLI

    # -- time ----------------------------------------------------------------------------------------------------
    def advance(self, dt_ns: int) -> None:
        if dt_ns < 0:
            raise ValueError(f"time runs forward only (dt {dt_ns} ns)")
        if self._shown is not None:
            if dt_ns >= self._reveal_ns:          # the delay ends within dt: from then on the true game shows
                head = self._reveal_ns
                self._reveal()
                self._advance_game(self.true, head)
                self.t_ns += head
                dt_ns -= head
            else:
                self._reveal_ns -= dt_ns
                self._advance_game(self._shown, dt_ns)
        self._advance_game(self.true, dt_ns)
        self.t_ns += dt_ns

    def _advance_game(self, g: _Game, dt_ns: int) -> None:
        t_ns = self.t_ns
        while dt_ns > 0:
            step = dt_ns
            if g.secondary_ns is not None:
                step = min(step, max(g.secondary_ns, 0))
            penalty_runs = g.state in (GameState.READY, GameState.PLAYING)
            if penalty_runs:
                for t in g.teams:
                    for ns in t.penalty_ns:
                        if ns > 0:
                            step = min(step, ns)
            if self._primary_runs(g):
                g.primary_ns -= step
            if g.secondary_ns is not None:
                g.secondary_ns -= step
            if penalty_runs:
                for t in g.teams:
                    for i, ns in enumerate(t.penalty_ns):
                        if ns > 0:
                            t.penalty_ns[i] = ns - step
            dt_ns -= step
            t_ns += step
            self._expire(g, t_ns)

    def _primary_runs(self, g: _Game) -> bool:
        if g.state is GameState.PLAYING:
            return True
        return (g.state in (GameState.READY, GameState.SET) and not self.spec.long_game
                and g.primary_ns != self._half_ns)

    def _expire(self, g: _Game, t_ns: int) -> None:
        if g.secondary_ns is not None and g.secondary_ns <= 0:
            g.secondary_ns = None
            if g.secondary_to_set:
                g.secondary_to_set = False
                g.state = GameState.SET
                self._note(g, "set (ready time over)", t_ns)
            else:
                g.set_play, g.kick_off, g.kicking = SetPlay.NONE, False, None
                self._note(g, "kick-off / set play time over: kicking team none", t_ns)
        for t in g.teams:
            for i, ns in enumerate(t.penalty_ns):
                if t.penalty[i] is not Penalty.NONE and ns <= 0 and t.penalty[i] is not Penalty.SUBSTITUTE:
                    t.penalty[i], t.penalty_ns[i] = Penalty.NONE, 0
                    self._note(g, f"team {t.number} player {i + 1} unpenalised (time over)", t_ns)

    def _note(self, g: _Game, text: str, t_ns: Optional[int] = None) -> None:
        if g is self.true:
            self.events.append(f"{(self.t_ns if t_ns is None else t_ns) / S:7.1f} s: {text}")

    def _reveal(self) -> None:
        self._shown = None
        self._reveal_ns = 0

    def _delay(self, delay_s: float) -> None:
        """Packets keep showing the current game for `delay_s` (the change that follows is not visible yet)."""
        self._reveal()
        if delay_s > 0:
            self._shown = copy.deepcopy(self.true)
            self._reveal_ns = int(round(delay_s * S))

    # -- actions -------------------------------------------------------------------------------------------------
    def _team(self, number: int) -> _Team:
        for t in self.true.teams:
            if t.number == number:
                return t
        raise IllegalAction(f"team {number} is not playing (teams {self.true.teams[0].number} and "
                            f"{self.true.teams[1].number})")

    def _other(self, number: int) -> int:
        a, b = self.true.teams
        return b.number if number == a.number else a.number

    def set_kick_off(self, team: int) -> None:
        self._team(team)
        self.true.next_kick_off = team

    def set_state(self, target: GameState) -> None:
        g = self.true
        if target not in LEGAL_TRANSITIONS[g.state]:
            allowed = ", ".join(s.value for s in LEGAL_TRANSITIONS[g.state])
            last = f"; last change at {self.events[-1].strip()}" if self.events else ""
            raise IllegalAction(f"the GameController does not go from {g.state.value} to {target.value} "
                                f"(from {g.state.value}: {allowed}{last})")
        if target is GameState.INITIAL and not g.first_half:
            raise IllegalAction("the game is over (both halves played)")
        if target is GameState.PLAYING:
            self._delay(self.spec.playing_delay_s)
        else:
            self._reveal()
        if target is GameState.READY:
            self._start_kick_off(g, g.next_kick_off)
        elif target is GameState.SET:
            g.state, g.secondary_ns, g.secondary_to_set = GameState.SET, None, False
        elif target is GameState.PLAYING:
            g.state = GameState.PLAYING
            if g.kick_off:
                g.secondary_ns = int(round(self.spec.kick_off_duration_s * S))
        elif target is GameState.FINISHED:
            g.state, g.set_play, g.kick_off, g.kicking, g.secondary_ns = (GameState.FINISHED, SetPlay.NONE, False,
                                                                           None, None)
        elif target is GameState.INITIAL:                # second half
            g.state, g.first_half, g.primary_ns = GameState.INITIAL, False, self._half_ns
            g.next_kick_off = g.first_kick_off_of_half = self._other(g.first_kick_off_of_half)
        else:
            g.state = target
        self._note(g, target.value + (f" (kick-off team {g.kicking})" if target is GameState.READY else ""))

    def _start_kick_off(self, g: _Game, team: int) -> None:
        if g.state is not GameState.PLAYING and g.primary_ns == self._half_ns:
            g.first_kick_off_of_half = team
        g.state, g.kick_off, g.set_play, g.kicking = GameState.READY, True, SetPlay.NONE, team
        g.secondary_ns, g.secondary_to_set = int(round(self.spec.ready_duration_s * S)), True

    def goal(self, team: int) -> None:
        t = self._team(team)
        if self.true.state is not GameState.PLAYING:
            raise IllegalAction(f"a goal needs state playing, the game is in {self.true.state.value}")
        self._delay(self.spec.goal_delay_s)
        t.score += 1
        self._start_kick_off(self.true, self._other(team))
        self._note(self.true, f"goal for team {team} ({self.true.teams[0].score}:{self.true.teams[1].score}); "
                              f"ready (kick-off team {self.true.kicking})")

    def start_set_play(self, set_play: SetPlay, team: int) -> None:
        self._team(team)
        g = self.true
        running = g.kick_off or g.set_play is not SetPlay.NONE
        if g.state is not GameState.PLAYING or (running and g.kicking == team):
            raise IllegalAction(f"a set play needs state playing without a kick-off or set play running for the "
                                f"same team (state {g.state.value}, kick-off {g.kick_off}, set play "
                                f"{g.set_play.value}, kicking team {g.kicking})")
        if set_play in (SetPlay.NONE, SetPlay.PENALTY_KICK):
            raise IllegalAction(f"set play {set_play.value} cannot be scripted")
        self._reveal()
        g.set_play, g.kicking, g.kick_off = set_play, team, False
        g.secondary_ns, g.secondary_to_set = int(round(self.spec.set_play_duration_s * S)), False
        self._note(g, f"{set_play.value} for team {team}")

    def penalise(self, team: int, player: int, penalty: Penalty, duration_s: float) -> None:
        t = self._team(team)
        if not 1 <= player <= MAX_NUM_PLAYERS:
            raise IllegalAction(f"player number {player} outside 1..{MAX_NUM_PLAYERS}")
        if penalty is Penalty.NONE:
            raise IllegalAction("penalty 'none' is no penalty (unpenalise instead)")
        if t.penalty[player - 1] is not Penalty.NONE:
            raise IllegalAction(f"team {team} player {player} is already penalised "
                                f"({t.penalty[player - 1].value})")
        self._reveal()
        t.penalty[player - 1] = penalty
        t.penalty_ns[player - 1] = int(round(duration_s * S))
        self._note(self.true, f"team {team} player {player} penalised: {penalty.value} ({duration_s:g} s)")

    def unpenalise(self, team: int, player: int) -> None:
        t = self._team(team)
        if not 1 <= player <= MAX_NUM_PLAYERS or t.penalty[player - 1] is Penalty.NONE:
            raise IllegalAction(f"team {team} player {player} is not penalised")
        self._reveal()
        t.penalty[player - 1], t.penalty_ns[player - 1] = Penalty.NONE, 0
        self._note(self.true, f"team {team} player {player} unpenalised")

    # -- the packet ----------------------------------------------------------------------------------------------
    @property
    def shown(self) -> _Game:
        return self._shown if self._shown is not None else self.true

    def control_data(self, packet_number: int) -> ControlData:
        g = self.shown
        if g.state in (GameState.INITIAL, GameState.STANDBY):
            kicking = g.next_kick_off
        elif g.kicking is None or g.state is GameState.FINISHED:
            kicking = KICKING_TEAM_NONE
        elif self.spec.hide_kicking_side and not g.kick_off:
            kicking = KICKING_TEAM_NONE
        else:
            kicking = g.kicking
        teams = tuple(TeamInfo(
            t.number, t.field_player_colour, t.goalkeeper_colour, t.goalkeeper, min(t.score, 255), 0, 0,
            self.spec.message_budget,
            tuple(RobotInfo(p, min(max(_secs(ns), 0), 255) if p is not Penalty.NONE else 0)
                  for p, ns in zip(t.penalty, t.penalty_ns))) for t in g.teams)
        return ControlData(
            packet_number=packet_number % 256, players_per_team=self.spec.players_per_team,
            competition_phase=CompetitionPhase.PLAYOFF if self.spec.long_game else CompetitionPhase.ROUND_ROBIN,
            competition_type=CompetitionType.NORMAL, game_phase=GamePhase.NORMAL, state=g.state,
            set_play=g.set_play, first_half=g.first_half, kicking_team=kicking,
            secs_remaining=max(-32768, min(32767, _secs(g.primary_ns))),
            secondary_time=0 if g.secondary_ns is None else max(-32768, min(32767, _secs(g.secondary_ns))),
            teams=teams)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------------------------------
# Running a script


class ScriptRunner:
    """Applies a script's events to a GameModel at their times (time in ns since the script's start)."""

    def __init__(self, script: GameScript) -> None:
        self.script = script
        self.model = GameModel(script.game)
        self._events = timeline(script)
        self._next = 0

    @property
    def done(self) -> bool:
        return self.model.t_ns >= int(round(self.script.end_s * S))

    def advance_to(self, t_ns: int) -> None:
        """Run the game to `t_ns`; IllegalAction (with the event's key) if an event is not allowed at its time."""
        while self._next < len(self._events) and int(round(self._events[self._next][0] * S)) <= t_ns:
            at_s, key, event = self._events[self._next]
            self.model.advance(int(round(at_s * S)) - self.model.t_ns)
            try:
                self._apply(key.split("[")[0], event)
            except IllegalAction as exc:
                raise IllegalAction(f"{key}: at {at_s:g} s: {exc}") from None
            self._next += 1
        if t_ns > self.model.t_ns:
            self.model.advance(t_ns - self.model.t_ns)

    def _apply(self, kind: str, e) -> None:
        m = self.model
        if kind == "states":
            m.set_state(GameState(e.state))
        elif kind == "kick_offs":
            m.set_kick_off(e.team)
        elif kind == "goals":
            m.goal(e.team)
        elif kind == "set_plays":
            m.start_set_play(SetPlay(e.set_play), e.team)
        elif kind == "penalties":
            m.penalise(e.team, e.player, Penalty(e.penalty), e.duration_s)
        else:
            raise TypeError(f"unknown event list {kind!r}")


def dry_run(script: GameScript, source: str) -> None:
    """Play the whole script once; ConfigError naming `source` and the event the GameController would refuse."""
    a, b = script.game.teams
    if a.number == b.number:
        raise ConfigError(f"{source}: game.teams: both teams have number {a.number}")
    if script.game.first_kick_off_team not in (a.number, b.number):
        raise ConfigError(f"{source}: game.first_kick_off_team: team {script.game.first_kick_off_team} is not "
                          f"playing (teams {a.number} and {b.number})")
    for t, key, _ in timeline(script):
        if t > script.end_s:
            raise ConfigError(f"{source}: {key}.at_s: {t:g} s is after end_s ({script.end_s:g} s)")
    try:
        ScriptRunner(script).advance_to(int(round(script.end_s * S)))
    except IllegalAction as exc:
        raise ConfigError(f"{source}: {exc}") from None


# ---------------------------------------------------------------------------------------------------------------
# The network side


@dataclass
class FakeGameControllerStats:
    packets_sent: int = 0
    returns: int = 0
    bad_returns: Counter = field(default_factory=Counter)
    returns_by_player: Counter = field(default_factory=Counter)   # "team/player" -> count
    last_return: Optional[ReturnData] = None
    late_sends: int = 0
    stopped_by: str = ""

    def as_dict(self) -> dict:
        return {"packets_sent": self.packets_sent, "returns": self.returns,
                "bad_returns": dict(sorted(self.bad_returns.items())),
                "returns_by_player": dict(sorted(self.returns_by_player.items())), "late_sends": self.late_sends,
                "stopped_by": self.stopped_by}


class FakeGameController:
    """`transport`: None binds a UDP socket to 127.0.0.1:`return_port`; a socket-like object instead (hal/datagrams.py:
    the in-memory link of `dribble sim match`) is used as given. `send_offset_ns`: the send schedule's phase after
    the first `step` (a GameController is not synchronised with the robot's frames)."""

    def __init__(self, script: GameScript, cfg: GameControllerSettings, *, data_port: int, return_port: int,
                 transport=None, send_offset_ns: int = 0):
        self.runner = ScriptRunner(script)
        self.data_port = data_port
        self.stats = FakeGameControllerStats()
        self._period_ns = int(round(1e9 / cfg.fake.send_rate_hz))
        self._t0: Optional[int] = None
        self._next_send: Optional[int] = None
        self._packet_number = 0
        self._send_offset_ns = send_offset_ns       # the first packet this long after the script's start
        #: (send time, packet) of every packet sent, when `keep_sent` is set (the simulated match measures delays)
        self.keep_sent = False
        self.sent: list[tuple[int, ControlData]] = []
        if transport is not None:
            self._sock = transport
            return
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self._sock.bind((LOOPBACK, return_port))
        except OSError as exc:
            self._sock.close()
            raise BackendError(f"fake GameController: cannot bind {LOOPBACK}:{return_port} "
                               f"({exc.strerror or exc})") from None
        self._sock.setblocking(False)

    @property
    def model(self) -> GameModel:
        return self.runner.model

    @property
    def return_port(self) -> int:
        return self._sock.getsockname()[1]

    def step(self, now_ns: int) -> None:
        """Run the script to `now_ns` (the first call is its start), send a packet when one is due, read returns."""
        if self._t0 is None:
            self._t0, self._next_send = now_ns, now_ns + self._send_offset_ns
        self.runner.advance_to(now_ns - self._t0)
        assert self._next_send is not None
        if now_ns >= self._next_send:
            if now_ns - self._next_send > self._period_ns:
                self.stats.late_sends += 1
                self._next_send = now_ns
            packet = self.model.control_data(self._packet_number)
            data = encode_control(packet)
            if self.keep_sent:
                self.sent.append((now_ns, packet))
            try:
                self._sock.sendto(data, (LOOPBACK, self.data_port))
            except OSError:
                pass        # nobody listening yet on loopback (ICMP port unreachable): a GC keeps sending
            self._packet_number = (self._packet_number + 1) % 256
            self.stats.packets_sent += 1
            self._next_send += self._period_ns
        self._read_returns()

    def _read_returns(self) -> None:
        while True:
            try:
                data = self._sock.recv(4096)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                return      # an ICMP error of an earlier send, reported on this socket
            try:
                r = decode_return(data)
            except GameControllerPacketError as exc:
                self.stats.bad_returns[exc.kind] += 1
                continue
            self.stats.returns += 1
            self.stats.returns_by_player[f"{r.team_number}/{r.player_number}"] += 1
            self.stats.last_return = r

    def serve(self, stop: Optional[threading.Event] = None, on_event: Optional[Callable[[str], None]] = None,
              duration_s: Optional[float] = None) -> FakeGameControllerStats:
        """Realtime loop on the monotonic clock until the script's end_s, `duration_s` or `stop`."""
        stop = stop or threading.Event()
        start = time.monotonic_ns()
        end_ns = int(round((self.runner.script.end_s if duration_s is None else duration_s) * S))
        shown = 0
        while True:
            now = time.monotonic_ns()
            if stop.is_set():
                self.stats.stopped_by = "signal"
                break
            if now - start >= end_ns:
                self.stats.stopped_by = "end"
                break
            self.step(now)
            events = self.model.events
            if on_event is not None:
                for line in events[shown:]:
                    on_event(line)
            shown = len(events)
            wait_ns = min(self._next_send or now, start + end_ns) - time.monotonic_ns()
            stop.wait(max(0.0, min(wait_ns / 1e9, 0.05)))
        return self.stats

    def close(self) -> None:
        self._sock.close()

    def __enter__(self) -> "FakeGameController":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def load_script(path) -> GameScript:
    """Read and check a script (dribble/offline/fakes/gamecontroller_script.py): it is played through once, so
    every problem is one ConfigError naming the file and the key or event."""
    from dribble.core.configloader import load_file
    script = load_file(GameScript, path, "fake GameController script")
    dry_run(script, str(path))
    return script
