"""Log replay: feed the logged cognition inputs into a fresh cognition and compare its outputs with the log.

For each "/cognition/input" marker (one per cognition frame) the inputs are rebuilt exactly: the SensorFrame and
Odometry whose t_ns the marker names (looked up among the recently logged ones — in realtime mode motion may log
them just after the marker) and the percepts logged right after the marker. The outputs the cognition thread
logged before the next marker are that frame's outputs. The fresh cognition's outputs are compared with them as
JSON text (floats are logged with round-trip precision, so equal text = bit-identical values); the first differing
field is named.

With the recorded config this is a check (`--check`: a correct, deterministic cognition reproduces every
output). With another config or policy it is a what-if on the recorded inputs: the inputs stay those of the match
(open loop), the report counts which decisions would have been different.
"""

from __future__ import annotations

import importlib
import inspect
import json
import time
from collections import OrderedDict, deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Optional, Sequence

from dribble.core import topics
from dribble.core.configloader import Layer, build, merge_layers, read_layer
from dribble.core.topics import MARKER_TOPIC, OUTPUT_TOPICS, PERCEPT_TOPICS
from dribble.offline.logs.reader import LogMessage, LogScanner
from dribble.robot.recording.recorder import LogError

#: top-level packages a log's "cognition" metadata may name (a log is data: it must not pick arbitrary code)
TRUSTED_PACKAGES = ("dribble", "behaviour", "motion", "rl")
_LOOKAHEAD = 512          # recent sensor frames / odometries kept for marker lookup
_MAX_PENDING = 2000       # cognition frames waiting for their inputs before the log is declared inconsistent
_EXAMPLES = 20


@dataclass(frozen=True)
class Divergence:
    frame: int
    t_ns: int
    topic: str
    field: str
    logged: Any
    replayed: Any

    def describe(self) -> str:
        return (f"cognition frame {self.frame} (t={self.t_ns * 1e-9:.3f} s): {self.topic} field '{self.field}' "
                f"logged {self.logged!r}, replayed {self.replayed!r}")


@dataclass
class ReplayReport:
    log: str
    cognition: str
    frames: int = 0
    identical_frames: int = 0
    divergent_frames: int = 0
    incomplete_frames: int = 0
    first_divergence: Optional[Divergence] = None
    differences: dict[str, int] = field(default_factory=dict)
    examples: list[Divergence] = field(default_factory=list)
    log_complete: bool = True
    log_problem: Optional[str] = None
    log_duration_s: float = 0.0
    wall_s: float = 0.0
    stopped_early: bool = False
    config_keys_from_defaults: list[str] = field(default_factory=list)
    cognition_s: float = 0.0          # wall time spent inside cognition.update (the rest is replay's own cost)

    @property
    def real_time_factor(self) -> float:
        return self.log_duration_s / self.wall_s if self.wall_s > 0 else float("inf")

    @property
    def identical(self) -> bool:
        return self.frames > 0 and self.divergent_frames == 0

    def as_dict(self) -> dict:
        rtf = self.real_time_factor
        return {"log": self.log, "cognition": self.cognition, "frames": self.frames,
                "identical_frames": self.identical_frames, "divergent_frames": self.divergent_frames,
                "incomplete_frames": self.incomplete_frames, "identical": self.identical,
                "first_divergence": None if self.first_divergence is None else self.first_divergence.__dict__,
                "differences": dict(sorted(self.differences.items())),
                "examples": [d.__dict__ for d in self.examples], "log_complete": self.log_complete,
                "log_problem": self.log_problem, "log_duration_s": self.log_duration_s, "wall_s": self.wall_s,
                "real_time_factor": rtf if rtf != float("inf") else None, "stopped_early": self.stopped_early,
                "cognition_s": self.cognition_s,
                "config_keys_from_defaults": list(self.config_keys_from_defaults)}


# -- settings and cognition from the log -------------------------------------------------------------------------
def settings_from_log(path: str | Path, metadata: dict, overlays: Sequence[str | Path] = ()):
    """The Settings the run was recorded with, with `overlays` (--config files, last wins) on top. Keys the
    recorded config lacks (added to the schema after the recording) come from today's defaults.yaml; their
    dotted names are returned too, so a report can say so. Returns (settings, keys_from_defaults)."""
    from dribble.core.configloader import flatten
    from dribble.robot.configuration import CONF_DIR, Settings
    config = metadata.get("config")
    if not isinstance(config, dict):
        raise LogError(f"{path}: the log has no recorded config (metadata 'config'); cannot rebuild the settings")
    layers = [read_layer(p, "given by --config") for p in reversed(list(overlays))]
    layers.append(Layer(f"{path} (recorded config)", config))
    defaults = read_layer(CONF_DIR / "defaults.yaml", "defaults: keys missing from the recorded config")
    layers.append(defaults)
    merged = merge_layers(layers)
    from_defaults = [".".join(k) for k, _ in flatten(merged.data) if merged.source_of(k) == defaults.source]
    return build(Settings, merged), from_defaults


def resolve_factory(spec: str, *, trusted: bool) -> Callable:
    """The callable named by "package.module:function". From a log (trusted=False) only project packages."""
    if not isinstance(spec, str) or spec.count(":") != 1:
        raise LogError(f"cognition factory {spec!r}: expected 'module:function'")
    module, func = spec.split(":")
    if not trusted and module.split(".")[0] not in TRUSTED_PACKAGES:
        raise LogError(f"cognition factory {spec!r} named by the log is outside the project packages "
                       f"{TRUSTED_PACKAGES}; give --cognition explicitly if you trust it")
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:
        raise LogError(f"cognition factory {spec!r}: cannot import {module} ({exc})") from None
    fn = getattr(mod, func, None)
    if not callable(fn):
        raise LogError(f"cognition factory {spec!r}: {module} has no function {func}")
    return fn


def make_cognition(factory: Callable, settings, policy: Optional[str] = None):
    if policy is None:
        return factory(settings)
    if "policy" not in inspect.signature(factory).parameters:
        raise LogError(f"cognition factory {factory.__module__}.{factory.__name__} takes no policy; "
                       "--policy cannot be used with it")
    return factory(settings, policy=policy)


# -- replay ------------------------------------------------------------------------------------------------------
class _Recent:
    """The last `size` messages of a topic by log time."""

    def __init__(self, size: int):
        self.size = size
        self.items: OrderedDict[int, LogMessage] = OrderedDict()

    def put(self, m: LogMessage) -> None:
        self.items[m.log_time] = m
        if len(self.items) > self.size:
            self.items.popitem(last=False)


@dataclass
class _Frame:
    index: int
    marker: Any
    percepts: list = field(default_factory=list)
    outputs: dict = field(default_factory=dict)


def _field_differences(logged: dict, replayed: dict) -> list[tuple[str, Any, Any]]:
    """Every field whose JSON differs, in field order (for an array: its first differing element)."""
    found = []
    for key in list(replayed) + [k for k in logged if k not in replayed]:
        a, b = logged.get(key), replayed.get(key)
        if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
            for i, (x, y) in enumerate(zip(a, b)):
                if json.dumps(x) != json.dumps(y):
                    found.append((f"{key}[{i}]", x, y))
                    break
        elif json.dumps(a) != json.dumps(b):
            found.append((key, a, b))
    return found or [("<encoding>", logged, replayed)]


def replay(log: str | Path, cognition_factory: Callable, *, settings=None, overlays: Sequence[str | Path] = (),
           policy: Optional[str] = None, stop_at_first: bool = False, cognition_name: str = "") -> ReplayReport:
    """Replay `log` through `cognition_factory(settings)` (settings: given, else rebuilt from the log)."""
    wall0 = time.perf_counter()
    scan = LogScanner(log, topics=(topics.SENSOR_FRAME, topics.ODOMETRY, MARKER_TOPIC) + PERCEPT_TOPICS + OUTPUT_TOPICS)
    from_defaults: list[str] = []
    if settings is None:
        settings, from_defaults = settings_from_log(scan.path, scan.metadata, overlays)
    cognition = make_cognition(cognition_factory, settings, policy)
    report = ReplayReport(log=str(scan.path), cognition=cognition_name or getattr(cognition_factory, "__name__", "?"),
                          config_keys_from_defaults=from_defaults)
    sensors, odoms = _Recent(_LOOKAHEAD), _Recent(_LOOKAHEAD)
    pending: deque[_Frame] = deque()
    current: Optional[_Frame] = None
    t_first = t_last = None
    n_markers = 0

    def ready(fr: _Frame) -> bool:
        m = fr.marker
        return ((m.sensor_t_ns is None or m.sensor_t_ns in sensors.items)
                and (m.odometry_t_ns is None or m.odometry_t_ns in odoms.items))

    def run(fr: _Frame) -> bool:
        m = fr.marker
        if len(fr.percepts) != m.percepts:
            raise LogError(f"{scan.path}: cognition frame {fr.index} had {m.percepts} percepts but the log holds "
                           f"{len(fr.percepts)} (messages dropped while recording?)")
        frame = None if m.sensor_t_ns is None else sensors.items[m.sensor_t_ns].decode()
        odo = None if m.odometry_t_ns is None else odoms.items[m.odometry_t_ns].decode()
        percepts = tuple(p.decode() for p in fr.percepts)
        t0 = time.perf_counter()
        out = cognition.update(m.t_ns, frame, odo, percepts)
        report.cognition_s += time.perf_counter() - t0
        produced = {} if out is None else {topics.MOTION_REQUEST: out.motion_request, topics.BALL_MODEL: out.ball_model,
                                           topics.BEHAVIOUR_STATE: out.behaviour_state,
                                           topics.MATCH_STATE: out.match_state,
                                           topics.GAME_REPORT: out.status_report}
        report.frames += 1
        found: list[Divergence] = []
        for topic in OUTPUT_TOPICS:
            lg, rp = fr.outputs.get(topic), produced.get(topic)
            if lg is None and rp is None:
                continue
            if lg is None or rp is None:
                found.append(Divergence(fr.index, m.t_ns, topic, "<message>", None if lg is None else "present",
                                        None if rp is None else "present"))
                continue
            text = rp.to_json().encode()
            if text != lg.data:
                for name, a, b in _field_differences(json.loads(lg.data), json.loads(text)):
                    found.append(Divergence(fr.index, m.t_ns, topic, name, a, b))
        if not found:
            report.identical_frames += 1
            return True
        report.divergent_frames += 1
        if report.first_divergence is None:
            report.first_divergence = found[0]
        for d in found:
            key = f"{d.topic}.{d.field.split('[')[0]}"
            report.differences[key] = report.differences.get(key, 0) + 1
            if len(report.examples) < _EXAMPLES:
                report.examples.append(d)
        return not stop_at_first

    keep_going = True
    messages = iter(scan)
    for msg in messages:
        t_first = msg.log_time if t_first is None else min(t_first, msg.log_time)
        t_last = msg.log_time if t_last is None else max(t_last, msg.log_time)
        topic = msg.topic
        if topic == topics.SENSOR_FRAME:
            sensors.put(msg)
        elif topic == topics.ODOMETRY:
            odoms.put(msg)
        elif topic == MARKER_TOPIC:
            if current is not None:
                pending.append(current)
            current = _Frame(n_markers, msg.decode())
            n_markers += 1
        elif current is not None and topic in PERCEPT_TOPICS:
            current.percepts.append(msg)
        elif current is not None and topic in OUTPUT_TOPICS:
            if topic in current.outputs:
                raise LogError(f"{scan.path}: two {topic} messages in cognition frame {current.index}")
            current.outputs[topic] = msg
        else:
            continue
        while pending and ready(pending[0]):
            if not run(pending.popleft()):
                keep_going = False
                break
        if not keep_going:
            report.stopped_early = True
            break
        if len(pending) > _MAX_PENDING:
            fr = pending[0]
            raise LogError(f"{scan.path}: cognition frame {fr.index} uses a SensorFrame/Odometry (t_ns "
                           f"{fr.marker.sensor_t_ns}/{fr.marker.odometry_t_ns}) that is not in the log")
    if keep_going:
        report.log_complete, report.log_problem = not scan.cut_at_end, scan.end_problem
        if current is not None:
            if not scan.cut_at_end:
                pending.append(current)
            else:
                report.incomplete_frames += 1  # its outputs may have been cut off
        while pending:
            fr = pending.popleft()
            if not ready(fr):
                if scan.cut_at_end:
                    report.incomplete_frames += 1 + len(pending)
                    break
                raise LogError(f"{scan.path}: cognition frame {fr.index} uses a SensorFrame/Odometry (t_ns "
                               f"{fr.marker.sensor_t_ns}/{fr.marker.odometry_t_ns}) that is not in the log")
            if not run(fr):
                report.stopped_early = True
                break
    else:
        scan.close()
    if n_markers == 0:
        raise LogError(f"{scan.path}: the log has no '{MARKER_TOPIC}' markers (recorded without the loop's "
                       "cognition observer?); nothing to replay")
    report.log_duration_s = (t_last - t_first) * 1e-9 if t_first is not None else 0.0
    report.wall_s = time.perf_counter() - wall0
    return report
