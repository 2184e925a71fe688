"""The robot's GameController client: RoboCupGameControlData in (UDP `data_port`), RoboCupGameControlReturnData out
(UDP `return_port` of the GameController host), poll-style with the time passed in and no thread of its own.

`poll(now_ns)` reads the datagrams waiting on a non-blocking socket bound to (`bind_address`, `data_port`), at most
`max_per_poll`, and returns the game state of the newest valid packet among them, or None when none arrived (the
previous one stays in `latest`). A packet is valid when it passes every check of hal/gamecontroller_protocol.py and
names our team; every other datagram is dropped, counted by kind (`stats()`) and logged — the 1st, 2nd, 3rd, 10th,
100th, ... of each kind, so a neighbouring field's GameController cannot flood the log — and never raised.

`report(now_ns, status)` sends our RoboCupGameControlReturnData at `return_rate_hz` (the GameController3 README asks
for 0.5 to 2 Hz) to the host the newest valid packet came from, while the GameController is not lost (a valid
packet within `timeout_ms`). It returns True when it sent. Send failures and reports float32 cannot carry are
counted and logged, never raised.

Real games bind 0.0.0.0: the GameController broadcasts, and a socket bound to one interface's unicast address does
not receive broadcasts. Tests bind 127.0.0.1.
"""

from __future__ import annotations

import logging
import socket
from collections import Counter
from typing import Optional

from dribble.core.errors import BackendError
from dribble.core.game_state import GameControllerState, RobotStatusReport
from hal.gamecontroller_protocol import (
    GameControllerPacketError,
    ReturnData,
    decode_control,
    encode_return,
    game_state_for,
)
from hal.gamecontroller_settings import GameControllerSettings

log = logging.getLogger("dribble.gamecontroller")

def _log_this(count: int) -> bool:
    """Log the 1st, 2nd, 3rd, then the 10th, 100th, 1000th ... occurrence."""
    if count <= 3:
        return True
    while count % 10 == 0:
        count //= 10
    return count == 1


class GameControllerClient:
    """`transport`: None opens a UDP socket bound to (`bind_address`, `data_port`); a socket-like object instead
    (hal/datagrams.py: the in-memory link of a lockstep simulation) is used as given and closed with the client."""

    def __init__(self, cfg: GameControllerSettings, transport=None) -> None:
        self.cfg = cfg
        self.counts: Counter[str] = Counter()
        self.last_error = ""
        self.latest: Optional[GameControllerState] = None
        self.gc_host: Optional[str] = None
        self._last_valid_ns: Optional[int] = None
        self._next_report_ns: Optional[int] = None
        self._period_ns = int(round(1e9 / cfg.return_rate_hz))
        self._timeout_ns = int(cfg.timeout_ms * 1e6)
        if transport is not None:
            self._sock = transport
            return
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            sock.bind((cfg.bind_address, cfg.data_port))
        except OSError as exc:
            sock.close()
            raise BackendError(f"GameController: cannot receive on {cfg.bind_address}:{cfg.data_port} "
                               f"({exc.strerror or exc})") from None
        sock.setblocking(False)
        self._sock = sock

    @property
    def port(self) -> int:
        """The UDP port actually bound (the configured one, or the free port chosen for data_port 0)."""
        if self._sock is None:
            raise BackendError("GameController client is closed")
        return self._sock.getsockname()[1]

    # -- receiving -----------------------------------------------------------------------------------------------
    def poll(self, now_ns: int) -> Optional[GameControllerState]:
        newest: Optional[GameControllerState] = None
        if self._sock is None:
            return None
        limit = self.cfg.max_packet_bytes
        for _ in range(self.cfg.max_per_poll):
            try:
                data, source = self._sock.recvfrom(limit + 1)
            except (BlockingIOError, InterruptedError):
                break
            except OSError as exc:
                self._drop("receive_errors", f"receive failed: {exc.strerror or exc}")
                break
            if len(data) > limit:
                self._drop("oversized", f"datagram of more than {limit} B from {source[0]}")
                continue
            try:
                state = game_state_for(decode_control(data), self.cfg.team_number, self.cfg.player_number, now_ns)
            except GameControllerPacketError as exc:
                self._drop(exc.kind, f"{exc} (from {source[0]})")
                continue
            if self.latest is not None and source[0] == self.gc_host:
                gap = (state.packet_number - self.latest.packet_number) % 256
                if gap > 1:
                    self.counts["sequence_gaps"] += 1
            self.counts["packets"] += 1
            if source[0] != self.gc_host:
                if self.gc_host is not None:
                    log.warning("GameController: packets for our team now come from %s (before: %s)",
                                source[0], self.gc_host)
                self.gc_host = source[0]
            self._last_valid_ns = now_ns
            self.latest = newest = state
        return newest

    def connected(self, now_ns: int) -> bool:
        """A valid packet arrived within `timeout_ms`."""
        return self._last_valid_ns is not None and now_ns - self._last_valid_ns <= self._timeout_ns

    def _drop(self, kind: str, why: str) -> None:
        self.counts[kind] += 1
        self.last_error = why
        n = self.counts[kind]
        if _log_this(n):
            level = logging.INFO if kind == "team" else logging.WARNING
            log.log(level, "GameController: dropped a datagram (%s, #%d of this kind): %s", kind, n, why)

    # -- sending -------------------------------------------------------------------------------------------------
    def report(self, now_ns: int, status: RobotStatusReport) -> bool:
        """Send `status` if a report is due and the GameController is known and not lost; True when sent."""
        if self._sock is None or self.gc_host is None or not self.connected(now_ns):
            return False
        if self._next_report_ns is not None and now_ns < self._next_report_ns:
            return False
        # keep the rate when called late by less than a period, restart the schedule after longer gaps
        due = self._next_report_ns
        self._next_report_ns = (due + self._period_ns if due is not None and now_ns - due < self._period_ns
                                else now_ns + self._period_ns)
        try:
            data = encode_return(self._return_data(status))
        except ValueError as exc:                               # NaN, inf or beyond float32 in the report
            self._drop("unsendable_reports", f"status report not sent: {exc}")
            return False
        try:
            self._sock.sendto(data, (self.gc_host, self.cfg.return_port))
        except OSError as exc:
            self._drop("send_errors", f"cannot send to {self.gc_host}:{self.cfg.return_port}: "
                                      f"{exc.strerror or exc}")
            return False
        self.counts["reports_sent"] += 1
        return True

    def _return_data(self, s: RobotStatusReport) -> ReturnData:
        age = -1.0 if s.ball_age_s is None else s.ball_age_s   # the header's "-1.f if we haven't seen it"
        return ReturnData(self.cfg.player_number, self.cfg.team_number, s.fallen, (s.x, s.y, s.theta), age,
                          (s.ball_x, s.ball_y))

    # -- housekeeping --------------------------------------------------------------------------------------------
    def stats(self) -> dict:
        return {**{k: int(v) for k, v in sorted(self.counts.items())}, "last_error": self.last_error,
                "gamecontroller": self.gc_host or ""}

    def close(self) -> None:
        if self._sock is not None:
            self._sock.close()
            self._sock = None

    def __enter__(self) -> "GameControllerClient":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
