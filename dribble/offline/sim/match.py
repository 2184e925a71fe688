"""`dribble sim match`: one robot plays a match in pybullet under the scripted GameController and the simulated
referee, recorded into one MCAP log.

The stack is the robot's (dribble/robot/stack.py, `cognition.provider: match`), in lockstep. The scripted
GameController (dribble/offline/fakes/fake_gamecontroller.py: GameModel, ScriptRunner, FakeGameController) runs in
the same simulated time: each motion frame the script advances, the referee (dribble/offline/sim/referee.py)
decides on the ground truth of the previous frame, and the fake GameController sends its real encoded packet when
one is due (2 Hz) through an in-memory datagram link (hal/datagrams.py) to the robot's real GameController client,
which reads it in the next cognition frame and sends its status reports back the same way. No UDP, no wall clock.

The match ends after `minutes` of simulated time (the GameController's FINISHED, unless the script finished it
before); the run goes on until the robot has sat down and released its stiffness (at most `after_finished_s`).
Measured: goals, the time from each kick-off to the goal, ball outs and placements, falls, penalties (when the
robot's stand request followed the packet, when it stood, when it walked again after being unpenalised), time per
game state.
"""

from __future__ import annotations

import dataclasses
import math
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

from dribble.core import topics
from dribble.core.errors import DribbleError
from dribble.core.game_state import GameControllerState, GameState, MatchAction, MatchState, Penalty
from dribble.core.jsonrepr import Representation
from dribble.core.representations import MotionMode, MotionRequest
from dribble.offline.fakes.fake_gamecontroller import FakeGameController, IllegalAction, S
from dribble.offline.fakes.gamecontroller_script import GameScript
from dribble.offline.sim.match_settings import SimMatchSettings
from dribble.offline.sim.referee import Referee
from dribble.offline.sim.session import simulation_settings

#: what the log names as its cognition factory: the composition root's builder (provider + compensation)
COGNITION_BUILDER = "dribble.robot.stack:build_cognition"
TRACE_PERIOD_NS = 100_000_000     # robot and ball paths for the report, 10 Hz
STOPPED_MM_S = 20.0               # the robot stands: ground-truth speed below this (over 0.2 s)


@dataclass
class _Frame:
    t_ns: int
    packet_penalised: Optional[bool] = None     # a packet arrived this frame: was it penalising us
    mode: Optional[MotionMode] = None
    speed: float = 0.0                           # |(vx, vy)| requested, mm/s
    vtheta: float = 0.0
    action: Optional[MatchAction] = None


class MatchTap:
    """Loop observer (cognition thread): per cognition frame, the GameController packet, the request and action."""

    def __init__(self) -> None:
        self.frames: list[_Frame] = []

    def __call__(self, topic: str, rep: Representation) -> None:
        if topic == topics.MARKER_TOPIC:
            self.frames.append(_Frame(rep.t_ns))  # type: ignore[attr-defined]
        elif not self.frames:
            return
        elif topic == topics.GAME_STATE and isinstance(rep, GameControllerState):
            self.frames[-1].packet_penalised = rep.penalised
        elif topic == topics.MOTION_REQUEST and isinstance(rep, MotionRequest):
            f = self.frames[-1]
            f.mode, f.speed, f.vtheta = rep.mode, math.hypot(rep.vx, rep.vy), rep.vtheta
        elif topic == topics.MATCH_STATE and isinstance(rep, MatchState):
            self.frames[-1].action = rep.action


@dataclass
class MatchResult:
    summary: dict
    folder: Path
    log: Optional[Path]
    robot_path: list = field(default_factory=list)
    ball_path: list = field(default_factory=list)


def _s(t_ns: Optional[int]) -> Optional[float]:
    return None if t_ns is None else round(t_ns / S, 3)


def _stopped_after(trace: list[tuple[int, float, float]], t0: int) -> Optional[float]:
    """Seconds from t0 until the ground-truth robot speed stays below STOPPED_MM_S for 0.2 s (10 Hz trace)."""
    for i in range(1, len(trace) - 2):
        if trace[i][0] < t0:
            continue
        ok = True
        for j in range(i, i + 2):
            (ta, xa, ya), (tb, xb, yb) = trace[j], trace[j + 1]
            if math.hypot(xb - xa, yb - ya) / max((tb - ta) / S, 1e-9) > STOPPED_MM_S:
                ok = False
                break
        if ok:
            return round((trace[i][0] - t0) / S, 3)
    return None


def _penalty_figures(rec, tap: MatchTap, sent: list, our_team: int, player: int, trace) -> dict:
    """The robot's reaction to one penalty, from the cognition frames and the packets the GameController sent."""
    out: dict = {"t_s": _s(rec.t_ns), "penalty": rec.penalty.value, "source": rec.source,
                 "duration_s": rec.duration_s, "unpenalised_t_s": _s(rec.end_ns),
                 "carried_to_reentry_t_s": _s(rec.placed_ns), "reentry_side": "left" if rec.side_left else "right"}
    send = next((t for t, c in sent if t >= rec.t_ns and _penalised_in(c, our_team, player)), None)
    frames = tap.frames
    i = next((k for k, f in enumerate(frames) if f.t_ns >= rec.t_ns and f.packet_penalised), None)
    out["packet_sent_t_s"] = _s(send)
    out["packet_received_t_s"] = None if i is None else _s(frames[i].t_ns)
    if i is None:
        return out
    out["packet_to_frame_ms"] = None if send is None else round((frames[i].t_ns - send) / 1e6, 3)
    # read by the first cognition frame after it was sent (none ran in between), at most one cognition period plus
    # one motion frame later (lockstep cognition frames fall on motion frames)
    out["read_by_the_next_cognition_frame"] = send is not None and (i == 0 or frames[i - 1].t_ns < send)
    j = next((k for k in range(i, len(frames)) if frames[k].mode is MotionMode.STAND and frames[k].speed == 0.0
              and frames[k].vtheta == 0.0), None)
    out["stop_request_frames_after_packet"] = None if j is None else j - i
    was_moving = i > 0 and frames[i - 1].mode is MotionMode.WALK
    out["was_walking"] = was_moving
    out["robot_stood_after_s"] = _stopped_after(trace, frames[i].t_ns)
    if rec.end_ns is not None:
        k = next((n for n in range(i, len(frames)) if frames[n].t_ns >= rec.end_ns
                  and frames[n].packet_penalised is False), None)
        out["unpenalised_packet_t_s"] = None if k is None else _s(frames[k].t_ns)
        if k is not None:
            w = next((n for n in range(k, len(frames)) if frames[n].mode is MotionMode.WALK), None)
            out["walking_again_after_s"] = None if w is None else round((frames[w].t_ns - frames[k].t_ns) / S, 3)
            out["first_action_after"] = None if frames[k].action is None else frames[k].action.value
    return out


def _penalised_in(c, team: int, player: int) -> bool:
    for t in c.teams:
        if t.team_number == team:
            return t.players[player - 1].penalty is not Penalty.NONE
    return False


def match_settings(settings):
    """The settings of a simulated match: the simulator in lockstep, the match cognition."""
    s = simulation_settings(settings)
    return dataclasses.replace(s, cognition=dataclasses.replace(s.cognition, provider="match"))


def run_match(settings, setup: SimMatchSettings, script: GameScript, script_name: str, *, minutes: float,
              goalkeeper: bool, seed: int, folder: Path, record: bool = True,
              progress: Optional[Callable[[dict], None]] = None,
              stop: Optional[threading.Event] = None) -> MatchResult:
    from dribble.robot.stack import build_stack
    from hal.datagrams import memory_link
    from hal.registry import create_backend
    from sim_backend.placement import Scene

    if not minutes > 0:
        raise DribbleError(f"--minutes must be positive, got {minutes}")
    settings = match_settings(settings)
    pb = dataclasses.replace(settings.backend.pybullet, seed=seed)
    settings = dataclasses.replace(settings, backend=dataclasses.replace(settings.backend, pybullet=pb))
    gc = settings.gamecontroller
    teams = [t.number for t in script.game.teams]
    if gc.team_number not in teams:
        raise DribbleError(f"{script_name}: the script's teams are {teams[0]} and {teams[1]}, not our team "
                           f"{gc.team_number} (gamecontroller.team_number)")
    stop = stop or threading.Event()
    wall0 = time.perf_counter()
    gc_end, robot_end = memory_link(("127.0.0.1", gc.return_port), ("127.0.0.1", gc.data_port))
    fake = FakeGameController(script, gc, data_port=gc.data_port, return_port=gc.return_port, transport=gc_end,
                              send_offset_ns=int(round(setup.gamecontroller_phase_ms * 1e6)))
    fake.keep_sent = True
    log_path = folder / "match.mcap" if record else None
    recorder = None if log_path is None else _recorder(log_path, settings, seed, script_name, minutes, goalkeeper)
    tap = MatchTap()
    backend = create_backend(settings)
    stack = None
    trace: list[tuple[int, float, float]] = []
    robot_path: list = []
    ball_path: list = []
    try:
        observers = (tap,) if recorder is None else (recorder, tap)
        stack = build_stack(settings, backend=backend, observers=observers, gamecontroller_transport=robot_end)
        loop = stack.loop
        loop.manage_backend = False
        loop.hal.open("lockstep")
        f = settings.field
        backend.reset(Scene(setup.start.x_mm, setup.start.y_mm, math.radians(setup.start.theta_deg),
                            setup.ball_start_x_mm, setup.ball_start_y_mm), seed)
        keeper = None
        if goalkeeper:
            g = setup.goalkeeper
            keeper = backend.add_static_robot(g.x_mm, g.y_mm, math.radians(g.theta_deg),
                                              settings.motion.walking.hip_height_mm)

        def on_event(e) -> None:
            if recorder is not None:
                recorder.record(topics.REFEREE_TOPIC, e)

        referee = Referee(fake.model, f, setup, settings.match, 0.5 * settings.ball.selected.diameter_mm,
                          gc.team_number, gc.player_number, backend.move_ball, backend.move_robot, on_event)
        model = fake.model
        end_ns = int(round(minutes * 60 * S))
        after_ns = int(round(setup.referee.after_finished_s * S))
        finished_at: Optional[int] = None
        next_trace = 0
        next_progress = 0
        stepper = loop.lockstep()
        gt = backend.ground_truth()
        stopped_by = "end"
        try:
            while True:
                t = stepper.t_ns
                if stop.is_set():
                    stopped_by = "signal"
                    break
                try:
                    fake.runner.advance_to(t)
                    if finished_at is None and t >= end_ns:
                        if model.true.state in (GameState.READY, GameState.SET, GameState.PLAYING):
                            model.set_state(GameState.FINISHED)
                        finished_at = t
                except IllegalAction as exc:
                    raise DribbleError(f"{script_name}: {exc} (the game at that time: "
                                       f"{model.true.state.value}, changed by the referee)") from None
                referee.decide(t, gt)
                if finished_at is None and model.true.state is GameState.FINISHED:
                    finished_at = t
                fake.step(t)
                stepper.step()
                gt = backend.ground_truth()
                if recorder is not None:
                    recorder.record(topics.GROUND_TRUTH_TOPIC, gt)
                referee.touched(backend.touching_ball(backend.robot_body),
                                keeper is not None and backend.touching_ball(keeper))
                if t >= next_trace:
                    trace.append((t, gt.robot_x, gt.robot_y))
                    robot_path.append((gt.robot_x, gt.robot_y))
                    ball_path.append((gt.ball_x, gt.ball_y))
                    next_trace += TRACE_PERIOD_NS
                if progress is not None and t >= next_progress:
                    next_progress += 5 * S
                    a, b = model.true.teams[0].score, model.true.teams[1].score
                    progress({"t_s": t / S, "end_s": (end_ns + after_ns) / S, "state": model.true.state.value,
                              "score": f"{a}:{b}", "wall_s": time.perf_counter() - wall0})
                if finished_at is not None and (t - finished_at >= after_ns or stepper.motion.finished):
                    break                 # sat down and released (a limp simulated robot is not worth simulating)
        except BaseException:
            stepper.abort()
            raise
        run = stepper.finish(stopped_by, settle=True)
    finally:
        if stack is not None:
            stack.close()
        else:
            robot_end.close()
        fake.close()
        if recorder is not None:
            recorder.close()
    wall = time.perf_counter() - wall0
    summary = _summary(settings, referee, fake, tap, trace, run, script_name, minutes, goalkeeper, seed, wall,
                       stack.gamecontroller.stats() if stack.gamecontroller is not None else {}, log_path)
    return MatchResult(summary, folder, log_path, robot_path, ball_path)


def _recorder(path: Path, settings, seed: int, script_name: str, minutes: float, goalkeeper: bool):
    """The match log: metadata for `dribble replay` (the effective settings, the cognition builder)."""
    from dribble.robot.recording.metadata import run_metadata
    from dribble.robot.recording.recorder import Recorder
    pb = settings.backend.pybullet
    meta = run_metadata(settings, seed=seed, robot="nao-sim", cognition=COGNITION_BUILDER,
                        calibration=pb.calibration_file, scene="match", backend="pybullet", script=script_name,
                        minutes=minutes, opponents="goalkeeper" if goalkeeper else "none")
    return Recorder(path, meta, block_when_full=True, ball_diameter_mm=settings.ball.selected.diameter_mm,
                    target_xy_mm=settings.field.opponent_goal_mm)


def _summary(settings, referee: Referee, fake: FakeGameController, tap: MatchTap, trace, run, script_name: str,
             minutes: float, goalkeeper: bool, seed: int, wall: float, client_stats: dict, log_path) -> dict:
    gc = settings.gamecontroller
    lg = referee.log
    model = fake.model
    ours = next(t for t in model.true.teams if t.number == gc.team_number)
    theirs = next(t for t in model.true.teams if t.number != gc.team_number)
    kick_offs = [{"t_s": _s(k.t_ns), "team": k.team, "goal_t_s": _s(k.goal_ns), "goal_team": k.goal_team,
                  "to_goal_s": None if k.goal_ns is None else round((k.goal_ns - k.t_ns) / S, 3)}
                 for k in lg.kick_offs]
    goals = [{"t_s": k["goal_t_s"], "team": k["goal_team"], "kick_off_t_s": k["t_s"], "kick_off_team": k["team"],
              "from_kick_off_s": k["to_goal_s"]} for k in kick_offs if k["goal_t_s"] is not None]
    ball_outs = [{"t_s": _s(t), "kind": o.kind, "team": o.team, "left_at_mm": [round(w[0], 1), round(w[1], 1)],
                  "placed_at_mm": None if o.place is None else [o.place[0], o.place[1]]}
                 for t, o, w in lg.ball_outs]
    placements = [{"t_s": _s(e.t_ns), "detail": e.detail, "at_mm": [e.x, e.y]} for e in lg.events
                  if e.kind.value in ("ball_placed", "kick_in", "goal_kick", "corner_kick")]
    penalties = [_penalty_figures(p, tap, fake.sent, gc.team_number, gc.player_number, trace) for p in lg.penalties]
    sim_s = run.sim_time_s
    return {
        "minutes": minutes, "seed": seed, "field": settings.field.name, "ball": settings.ball.profile,
        "opponents": "goalkeeper" if goalkeeper else "none", "script": script_name,
        "team": gc.team_number, "player": gc.player_number,
        "score": {"ours": ours.score, "theirs": theirs.score},
        "goals": goals, "kick_offs": kick_offs, "ball_outs": ball_outs, "ball_placements": placements,
        "falls": [{"t_s": _s(a), "up_or_carried_t_s": _s(b)} for a, b in lg.falls],
        "penalties": penalties,
        "state_time_s": {k: round(v / S, 3) for k, v in sorted(lg.state_ns.items())},
        "referee_events": [{"t_s": _s(e.t_ns), "kind": e.kind.value, "detail": e.detail} for e in lg.events],
        "gamecontroller": {"packets_sent": fake.stats.packets_sent, "status_reports_received": fake.stats.returns,
                           "bad_reports": dict(fake.stats.bad_returns), "client": client_stats},
        "cognition_frames": run.cognition_frames, "motion_frames": run.motion_frames,
        "final_posture": run.final_posture, "stopped_by": run.stopped_by, "safety_events": run.safety_event_count,
        "sim_s": round(sim_s, 3), "wall_s": round(wall, 3), "real_time_factor": round(sim_s / wall, 2),
        "log": None if log_path is None else str(log_path),
    }


def markdown(summary: dict) -> str:
    s = summary
    lines = [f"# Simulated match: {s['score']['ours']}:{s['score']['theirs']}", "",
             f"{s['minutes']:g} minutes on the {s['field']} field, ball {s['ball']}, opponents: {s['opponents']}, "
             f"script {s['script']}, seed {s['seed']}; team {s['team']} player {s['player']}. "
             f"{s['sim_s']:.0f} s simulated in {s['wall_s']:.0f} s wall (RTF {s['real_time_factor']:.1f}); "
             f"final posture: {s['final_posture']}.", "",
             "| | |", "|---|---|",
             f"| goals (ours:theirs) | {s['score']['ours']}:{s['score']['theirs']} |",
             f"| kick-offs | {len(s['kick_offs'])} |",
             f"| ball outs | {len(s['ball_outs'])} |",
             f"| ball placements by the referee | {len(s['ball_placements'])} |",
             f"| falls | {len(s['falls'])} |",
             f"| penalties | {len(s['penalties'])} |",
             f"| GameController packets sent / status reports received | {s['gamecontroller']['packets_sent']} / "
             f"{s['gamecontroller']['status_reports_received']} |", ""]
    if s["kick_offs"]:
        lines += ["## Kick-offs", "", "| PLAYING at (s) | kick-off | goal at (s) | scored by | kick-off to goal (s) |",
                  "|---|---|---|---|---|"]
        for k in s["kick_offs"]:
            lines.append(f"| {k['t_s']:.1f} | {k['team']} | {_fmt(k['goal_t_s'])} | {k['goal_team'] or '-'} | "
                         f"{_fmt(k['to_goal_s'])} |")
        lines.append("")
    if s["penalties"]:
        lines += ["## Penalties", "",
                  "| at (s) | penalty | by | packet sent / received (s) | read by the next cognition frame | stand "
                  "request (frames after the packet) | robot stood after (s) | unpenalised (s) | walking again "
                  "after (s) |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for p in s["penalties"]:
            lines.append(f"| {p['t_s']:.1f} | {p['penalty']} | {p['source']} | {_fmt(p.get('packet_sent_t_s'))} / "
                         f"{_fmt(p.get('packet_received_t_s'))} | "
                         f"{'yes' if p.get('read_by_the_next_cognition_frame') else 'no'} | "
                         f"{_fmt(p.get('stop_request_frames_after_packet'))} "
                         f"| {_fmt(p.get('robot_stood_after_s'))} | {_fmt(p.get('unpenalised_packet_t_s'))} | "
                         f"{_fmt(p.get('walking_again_after_s'))} |")
        lines.append("")
    if s["ball_outs"]:
        lines += ["## Ball outs", "", "| at (s) | decision | for | left at (mm) | placed at (mm) |",
                  "|---|---|---|---|---|"]
        for b in s["ball_outs"]:
            lines.append(f"| {b['t_s']:.1f} | {b['kind']} | {b['team']} | {b['left_at_mm']} | {b['placed_at_mm']} |")
        lines.append("")
    if s["falls"]:
        lines += ["## Falls", "", "| at (s) | up or carried (s) |", "|---|---|"]
        lines += [f"| {x['t_s']:.1f} | {_fmt(x['up_or_carried_t_s'])} |" for x in s["falls"]]
        lines.append("")
    lines += ["## Time per game state (the GameController's)", "", "| state | s |", "|---|---|"]
    lines += [f"| {k} | {v:.1f} |" for k, v in s["state_time_s"].items()]
    lines += ["", "## Referee and GameController events", ""]
    lines += [f"- {e['t_s']:.2f} s {e['kind']}: {e['detail']}" for e in s["referee_events"]]
    return "\n".join(lines) + "\n"


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.2f}"
    return str(v)
