"""`dribble log info LOG`: what a log holds (topics, counts, duration, episode results, metadata summary)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from dribble.core import topics as _topics
from dribble.core.topics import EPISODE_TOPIC, class_for_schema
from dribble.offline.logs.reader import LogScanner

_SUMMARY_KEYS = ("robot", "seed", "code_version", "cognition", "scene", "backend")


def log_info(path: str | Path) -> dict[str, Any]:
    scan = LogScanner(path)
    topics: dict[str, dict[str, Any]] = {}
    episodes: list[dict] = []
    game = _GameSummary()
    t_first = t_last = None
    for m in scan:
        if m.topic == _topics.MATCH_STATE:
            game.add(m.decode())
        elif m.topic == _topics.REFEREE_TOPIC:
            game.referee(m.decode())
        entry = topics.get(m.topic)
        if entry is None:
            known = class_for_schema(m.schema_name) is not None or m.schema_name.startswith("foxglove.")
            entry = topics[m.topic] = {"schema": m.schema_name, "count": 0, "first_ns": m.log_time,
                                       "last_ns": m.log_time, "known": known}
        entry["count"] += 1
        entry["first_ns"] = min(entry["first_ns"], m.log_time)
        entry["last_ns"] = max(entry["last_ns"], m.log_time)
        t_first = m.log_time if t_first is None else min(t_first, m.log_time)
        t_last = m.log_time if t_last is None else max(t_last, m.log_time)
        if m.topic == EPISODE_TOPIC:
            episodes.append(m.decode().to_json_dict())
    end = scan.other_metadata.get("dribble-log-end", {})
    return {
        "path": str(scan.path),
        "format_version": scan.format_version,
        "written_by": scan.library,
        "complete": scan.complete,
        "problem": scan.problem,
        "recording_cut": scan.end_problem if scan.complete else None,
        "messages": sum(t["count"] for t in topics.values()),
        "dropped": int(end["dropped"]) if "dropped" in end else None,
        "unencodable": int(end["unencodable"]) if "unencodable" in end else None,
        "start_ns": t_first,
        "end_ns": t_last,
        "duration_s": (t_last - t_first) * 1e-9 if t_first is not None else 0.0,
        "topics": dict(sorted(topics.items())),
        "episodes": episodes,
        "game": game.as_dict(),
        "metadata": {k: scan.metadata[k] for k in _SUMMARY_KEYS if k in scan.metadata},
        "metadata_keys": sorted(scan.metadata),
    }


class _GameSummary:
    """Per game state, from the match behaviour's MatchState (one per cognition frame): time in each state and
    action, goals (score changes), penalties, time without a GameController; the simulated referee's decisions.
    Times of goals and penalties: seconds since the first cognition frame."""

    def __init__(self) -> None:
        self.frames = 0
        self.t0 = None
        self.prev = None
        self.state_ns: dict[str, int] = {}
        self.action_ns: dict[str, int] = {}
        self.lost_ns = 0
        self.goals: list[dict] = []
        self.penalties: list[dict] = []
        self.referee_counts: dict[str, int] = {}

    def add(self, ms) -> None:
        self.frames += 1
        if self.t0 is None:
            self.t0 = ms.t_ns
        t_s = (ms.t_ns - self.t0) * 1e-9
        p = self.prev
        if p is not None:
            dt = ms.t_ns - p.t_ns
            self.state_ns[p.state.value] = self.state_ns.get(p.state.value, 0) + dt
            self.action_ns[p.action.value] = self.action_ns.get(p.action.value, 0) + dt
            if not p.connected:
                self.lost_ns += dt
            for team, before, after in (("ours", p.our_score, ms.our_score), ("theirs", p.their_score,
                                                                             ms.their_score)):
                if after > before:
                    self.goals.append({"t_s": t_s, "team": team, "score": f"{ms.our_score}:"
                                                                                     f"{ms.their_score}"})
            if ms.penalty.value != "none" and p.penalty.value == "none":
                self.penalties.append({"t_s": t_s, "penalty": ms.penalty.value, "end_s": None, "end": None})
            elif ms.penalty.value == "none" and p.penalty.value != "none" and self.penalties:
                self.penalties[-1]["end_s"] = t_s
                self.penalties[-1]["end"] = "unpenalised" if ms.connected else "GameController lost"
        self.prev = ms

    def referee(self, ev) -> None:
        self.referee_counts[ev.kind.value] = self.referee_counts.get(ev.kind.value, 0) + 1

    def as_dict(self) -> dict | None:
        if self.frames == 0:
            return None
        last = self.prev
        return {"frames": self.frames, "state_s": {k: v * 1e-9 for k, v in sorted(self.state_ns.items())},
                "action_s": {k: v * 1e-9 for k, v in sorted(self.action_ns.items())},
                "without_gamecontroller_s": self.lost_ns * 1e-9, "goals": self.goals, "penalties": self.penalties,
                "final_score": f"{last.our_score}:{last.their_score}", "final_state": last.state.value,
                "referee": dict(sorted(self.referee_counts.items()))}


def format_info(info: dict[str, Any]) -> str:
    lines = [f"log        {info['path']}  (format {info['format_version']}, written by {info['written_by']})",
             f"complete   {'yes' if info['complete'] else 'NO: ' + str(info['problem'])}"
             + ("" if info["complete"] else "  (dribble log recover can salvage it)"),
             *([f"recording  cut: {info['recording_cut']}"] if info.get("recording_cut") else []),
             f"duration   {info['duration_s']:.3f} s, {info['messages']} messages"
             + (f", {info['dropped']} dropped while recording" if info.get("dropped") else "")
             + (f", {info['unencodable']} not loggable (NaN/inf)" if info.get("unencodable") else "")]
    for k, v in info["metadata"].items():
        lines.append(f"{k:10s} {v}")
    lines.append("topics:")
    width = max([len(t) for t in info["topics"]] + [5])
    for topic, t in info["topics"].items():
        span = (t["last_ns"] - t["first_ns"]) * 1e-9
        rate = (t["count"] - 1) / span if span > 0 else 0.0
        flag = "" if t["known"] else "  (unknown schema: ignored by replay)"
        lines.append(f"  {topic:{width}s} {t['count']:8d}  {rate:7.1f} Hz  {t['schema']}{flag}")
    if info["episodes"]:
        lines.append("episodes:")
        for e in info["episodes"]:
            lines.append(f"  #{e['episode']} {e['scene']}: {e['outcome']} (success={e['success']}), "
                         f"time {e['time_s']:.2f} s, faults {e['faults_pct']:.1f} %, final psi {e['final_psi']:.0f} mm")
    g = info.get("game")
    if g:
        lines.append(f"game (match behaviour, {g['frames']} cognition frames; times since the first): final score "
                     f"{g['final_score']} "
                     f"(ours:theirs), final state {g['final_state']}, "
                     f"{g['without_gamecontroller_s']:.1f} s without a GameController")
        lines.append("  time per state:  " + ", ".join(f"{k} {v:.1f} s" for k, v in g["state_s"].items()))
        lines.append("  time per action: " + ", ".join(f"{k} {v:.1f} s" for k, v in g["action_s"].items()))
        for x in g["goals"]:
            lines.append(f"  goal for {x['team']} at {x['t_s']:.1f} s ({x['score']})")
        for x in g["penalties"]:
            end = "still penalised at the end" if x["end_s"] is None else f"{x['end']} at {x['end_s']:.1f} s"
            lines.append(f"  penalty {x['penalty']} at {x['t_s']:.1f} s, {end}")
        if g["referee"]:
            lines.append("  simulated referee: " + ", ".join(f"{k} {v}" for k, v in g["referee"].items()))
    return "\n".join(lines)
