"""The GameController client in the loop: a percept source (each valid packet becomes a GameControllerState
cognition input, logged after the "/cognition/input" marker and replayed like a ball percept) and an observer of
"/gamecontroller/report" (the status report the cognition produced is sent to the GameController).

The composition root (dribble/robot/stack.py) merges it with the camera's percept source (`MergedPercepts`) and adds
it to the loop's observers when the cognition obeys the GameController (`cognition.provider: match`). Both calls
run in the cognition thread. A log replay builds the cognition only, never this: replay opens no socket.
"""

from __future__ import annotations

from typing import Optional, Sequence

from dribble.core import topics
from dribble.core.game_state import RobotStatusReport
from dribble.core.jsonrepr import Representation
from dribble.core.representations import Percept
from hal.backend import PerceptSource
from hal.gamecontroller import GameControllerClient


class GameControllerSource:
    def __init__(self, client: GameControllerClient) -> None:
        self.client = client

    def poll(self, now_ns: int) -> Sequence[Percept]:
        state = self.client.poll(now_ns)
        return () if state is None else (state,)

    def __call__(self, topic: str, rep: Representation) -> None:
        if topic == topics.GAME_REPORT and isinstance(rep, RobotStatusReport):
            self.client.report(rep.t_ns, rep)

    def stats(self) -> dict:
        return self.client.stats()

    def close(self) -> None:
        self.client.close()


class MergedPercepts:
    """Several percept sources as one: each poll returns their percepts in source order (camera first, then the
    GameController), the order in which they are logged and replayed."""

    def __init__(self, sources: Sequence[Optional[PerceptSource]]) -> None:
        self.sources = tuple(s for s in sources if s is not None)

    def poll(self, now_ns: int) -> Sequence[Percept]:
        out: list[Percept] = []
        for s in self.sources:
            out.extend(s.poll(now_ns))
        return out

    def stats(self) -> dict:
        """The first source's counters that has any (the percept socket's), for `dribble run --json`."""
        for s in self.sources:
            st = getattr(s, "stats", None)
            if callable(st) and not isinstance(s, GameControllerSource):
                return st()
        return {}
