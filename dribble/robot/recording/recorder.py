"""The match-log recorder: every representation that crosses the loop boundary, to an MCAP file.

Use it as a loop observer (`Loop(..., observers=[recorder])`) and call `recorder.record(topic, rep)` for anything
else (simulator ground truth per frame: `GroundTruthTap`; episode results on "/episode/result").

Threads. `record()` runs in the producing thread (motion and cognition in realtime mode) and only appends
(topic, representation) to a bounded deque — no serialisation, no I/O, no lock. A writer thread serialises,
derives the Foxglove topics and writes. When the queue is full, `record()` either drops the message and counts it
(realtime: the motion thread must never wait for the disk) or waits for the writer (lockstep, `block_when_full`:
nothing is lost, the simulation just runs slower). Memory is bounded by the queue length and the chunk size.

Crash safety. Small chunks (`chunk_size`) and a flush whenever `flush_interval_s` of log time *or* of wall time
passed since the last flush: what the OS has received survives a SIGKILL, so a killed run loses at most the last
flush interval (< 1 s). The wall clock is read here only to schedule that I/O, never for any logged value.
"""

from __future__ import annotations

import json
import logging
import os
import threading
import time
from collections import deque
from pathlib import Path
from typing import Any, Callable, Mapping, Optional

from mcap.writer import CompressionType, Writer

from dribble.core import topics
from dribble.core.errors import DribbleError, RepresentationError
from dribble.core.jsonrepr import Representation
from dribble.core.topics import GROUND_TRUTH_TOPIC, schema_name
from dribble.robot.recording import FORMAT_NAME, FORMAT_VERSION, foxglove

log = logging.getLogger("dribble.robot.recording")


class LogError(DribbleError):
    """A log file cannot be written, read, recovered or replayed (the message says which file and why)."""


class Recorder:
    """Thread-safe MCAP recorder. `metadata` values must be JSON-serialisable (stored JSON-encoded)."""

    def __init__(self, path: str | os.PathLike, metadata: Mapping[str, Any], *, chunk_size: int = 32 * 1024,
                 flush_interval_s: float = 0.5, max_queue: int = 5000, block_when_full: bool = False,
                 scene_rate_hz: float = 10.0, ball_diameter_mm: float = 65.0,
                 target_xy_mm: Optional[tuple[float, float]] = None):
        if not 0.0 < flush_interval_s <= 1.0:
            raise LogError(f"flush_interval_s must be in (0, 1] s to lose at most 1 s, got {flush_interval_s}")
        self.path = Path(path)
        try:
            encoded = {str(k): json.dumps(v, sort_keys=True, allow_nan=False) for k, v in metadata.items()}
        except (TypeError, ValueError) as exc:
            raise LogError(f"{self.path}: log metadata is not JSON-serialisable ({exc})") from None
        try:
            self._file = open(self.path, "xb")  # never overwrite an existing log
        except FileExistsError:
            raise LogError(f"{self.path}: file exists; not overwriting it (choose another log name)") from None
        except OSError as exc:
            raise LogError(f"{self.path}: cannot create log ({exc.strerror})") from None
        self._writer = Writer(self._file, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        self._writer.start(profile="", library=f"{FORMAT_NAME} {FORMAT_VERSION}")
        self._writer.add_metadata(FORMAT_NAME, {"format_version": str(FORMAT_VERSION), **encoded})
        self._writer.flush()
        self._queue: deque = deque()
        self._max_queue = max_queue
        self._block = block_when_full
        self._space = threading.Event()
        self.dropped = 0
        self.unencodable = 0
        self.written = 0
        self.counts: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._schemas: dict[str, int] = {}
        self._flush_ns = int(flush_interval_s * 1e9)
        self._scene_period_ns = int(1e9 / scene_rate_hz)
        self._ball_d = ball_diameter_mm
        self._target = target_xy_mm
        self._last_tf: dict[str, int] = {}
        self._last_scene_ns: Optional[int] = None
        self._have_pose = False
        self._ball_estimate: Optional[tuple[float, float]] = None
        self._ball_truth: Optional[tuple[float, float]] = None
        self._label: Optional[str] = None
        self._scoreboard: Optional[str] = None
        self._error: Optional[BaseException] = None
        self._closing = False
        self._closed = False
        self._thread = threading.Thread(target=self._run, name="log-writer", daemon=True)
        self._thread.start()

    # -- producer side (any thread) -------------------------------------------------------------------------------
    def record(self, topic: str, rep: Representation) -> None:
        """Queue one representation for `topic` (cheap; never does I/O)."""
        q = self._queue
        if len(q) >= self._max_queue:
            if self._block and not self._closing:
                while len(q) >= self._max_queue and self._thread.is_alive():
                    self._space.clear()
                    self._space.wait(0.05)
            if len(q) >= self._max_queue:
                self.dropped += 1
                return
        if self._closed:
            self.dropped += 1
            return
        q.append((topic, rep))

    __call__ = record  # a Recorder is a loop observer

    # -- writer thread --------------------------------------------------------------------------------------------
    def _run(self) -> None:
        q = self._queue
        last_flush_wall = time.monotonic_ns()
        last_flush_log: Optional[int] = None
        pending = False
        try:
            while True:
                if not q:
                    if self._closing:
                        break
                    self._space.set()
                    time.sleep(0.005)
                else:
                    n = 0
                    while q and n < 500:
                        topic, rep = q.popleft()
                        t = self._write(topic, rep)
                        n += 1
                        if last_flush_log is None:
                            last_flush_log = t
                        if t - last_flush_log >= self._flush_ns:
                            self._writer.flush()
                            last_flush_log, last_flush_wall, pending = t, time.monotonic_ns(), False
                        else:
                            pending = True
                    if len(q) < self._max_queue // 2:
                        self._space.set()
                now = time.monotonic_ns()
                if pending and now - last_flush_wall >= self._flush_ns:
                    self._writer.flush()
                    last_flush_wall, pending = now, False
        except BaseException as exc:  # a write failed (disk full...): stop recording, report at close()
            self._error = exc
            self._space.set()

    def _channel(self, topic: str, name: str, schema: Callable[[], dict]) -> int:
        cid = self._channels.get(topic)
        if cid is None:
            sid = self._schemas.get(name)
            if sid is None:
                data = json.dumps(schema(), sort_keys=True).encode()
                sid = self._writer.register_schema(name, "jsonschema", data)
                self._schemas[name] = sid
            cid = self._writer.register_channel(topic, "json", sid, {})
            self._channels[topic] = cid
        return cid

    def _add(self, topic: str, name: str, schema: Callable[[], dict], t_ns: int, data: bytes) -> None:
        cid = self._channel(topic, name, schema)
        seq = self.counts.get(topic, 0)
        self._writer.add_message(cid, log_time=t_ns, data=data, publish_time=t_ns, sequence=seq)
        self.counts[topic] = seq + 1
        self.written += 1

    def _write(self, topic: str, rep: Representation) -> int:
        cls = type(rep)
        t_ns = int(getattr(rep, "t_ns", 0))
        try:
            data = rep.to_json().encode()
        except RepresentationError as exc:  # e.g. a NaN motion request: skip it, count it, keep recording
            self.unencodable += 1
            if self.unencodable == 1:
                log.warning("%s: %s on %s cannot be logged (%s); counting such messages", self.path,
                            cls.__name__, topic, exc)
            return t_ns
        self._add(topic, schema_name(cls), cls.json_schema, t_ns, data)
        self._derive_foxglove(topic, rep, t_ns)
        return t_ns

    def _derive_foxglove(self, topic: str, rep: Any, t_ns: int) -> None:
        name = type(rep).__name__
        if name == "RobotPose":
            self._have_pose = True
            self._tf(t_ns, "robot", rep.x, rep.y, rep.theta)
        elif topic == GROUND_TRUTH_TOPIC and name == "GroundTruth":
            self._tf(t_ns, "robot_truth", rep.robot_x, rep.robot_y, rep.robot_theta)
            if not self._have_pose:
                self._tf(t_ns, "robot", rep.robot_x, rep.robot_y, rep.robot_theta)
            self._ball_truth = (rep.ball_x, rep.ball_y)
            self._scene(t_ns)
        elif name == "BallModel":
            self._ball_estimate = (rep.x, rep.y) if rep.valid else None
            self._scene(t_ns)
        elif name == "BehaviourState":
            self._label = f"{rep.mode.value} rho={rep.rho:.0f}mm"
        elif name == "MatchState":
            penalty = "" if rep.penalty.value == "none" else f" PENALISED ({rep.penalty.value})"
            lost = "" if rep.connected else " (no GameController)"
            self._scoreboard = (f"{rep.our_score}:{rep.their_score}  {rep.state.value.upper()}{penalty}{lost}  "
                                f"{rep.action.value}")

    def _tf(self, t_ns: int, child: str, x: float, y: float, theta: float) -> None:
        last = self._last_tf.get(child)
        if last is not None and t_ns - last < self._scene_period_ns:
            return
        self._last_tf[child] = t_ns
        msg = foxglove.frame_transform(t_ns, child, x, y, theta)
        self._add(topics.TF_TOPIC, foxglove.FRAME_TRANSFORM, lambda: foxglove.FRAME_TRANSFORM_SCHEMA, t_ns,
                  json.dumps(msg, separators=(",", ":")).encode())

    def _scene(self, t_ns: int) -> None:
        if self._last_scene_ns is not None and t_ns - self._last_scene_ns < self._scene_period_ns:
            return
        self._last_scene_ns = t_ns
        msg = foxglove.scene_update(t_ns, ball_diameter_mm=self._ball_d, ball_estimate=self._ball_estimate,
                                    ball_truth=self._ball_truth, target=self._target, label=self._label,
                                    scoreboard=self._scoreboard)
        self._add(topics.SCENE_TOPIC, foxglove.SCENE_UPDATE, lambda: foxglove.SCENE_UPDATE_SCHEMA, t_ns,
                  json.dumps(msg, separators=(",", ":")).encode())

    # -- closing --------------------------------------------------------------------------------------------------
    def close(self) -> None:
        """Write everything queued, the end-of-log record and the MCAP summary; close the file."""
        if self._closed:
            return
        self._closing = True
        self._thread.join()
        try:
            while self._queue and self._error is None:  # anything a producer added while the writer stopped
                topic, rep = self._queue.popleft()
                self._write(topic, rep)
        except Exception as exc:  # noqa: BLE001 - reported below like any write failure
            self._error = exc
        self._closed = True
        try:
            if self._error is None:
                self._writer.add_metadata(FORMAT_NAME + "-end", {
                    "messages": str(self.written), "dropped": str(self.dropped),
                    "unencodable": str(self.unencodable)})
                self._writer.finish()
        finally:
            self._file.close()
        if self._error is not None:
            raise LogError(f"{self.path}: writing the log failed: {self._error!r}")
        if self.dropped:
            log.warning("%s: %d messages dropped (the writer could not keep up)", self.path, self.dropped)

    def __enter__(self) -> "Recorder":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class GroundTruthTap:
    """Loop observer that records the simulator's ground truth once per motion frame (on "/sensor_frame")."""

    def __init__(self, recorder: Recorder, ground_truth: Callable[[], Any]):
        self.recorder = recorder
        self.ground_truth = ground_truth

    def __call__(self, topic: str, rep: Representation) -> None:
        if topic == topics.SENSOR_FRAME:
            gt = self.ground_truth()
            if gt is not None:
                self.recorder.record(GROUND_TRUTH_TOPIC, gt)


