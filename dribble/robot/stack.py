"""The composition root: the one place where a robot stack is assembled from the settings.

Every command, benchmark, test helper and the gymnasium environment builds its stack here, on the robot and in the
simulator alike (the same code path, as in B-Human):

    backend    `backend.name` → the HAL registry (hal/registry.py; the simulator is imported only when chosen)
    engine     `motion.engine` → the walking or the stand engine; with `sim_gap.enabled` (the simulator playing a
               physical robot; pybullet only) wrapped by the reality-gap engine (calibration/play/gap_engine.py)
    cognition  `cognition.provider` → a registered provider (like B-Human's module/provider selection), wrapped by
               the calibration compensation when the robot's calibration is compensated (calibration/compensation.py);
               a provider that obeys the GameController (`match`) gets the GameController client as a further
               percept source and as the observer sending its status reports
    percepts   `cognition.percepts` → the backend's own (simulated camera), the perception socket, or none
    offsets    the calibration's joint zero offsets, applied at the HAL boundary (hal/joint_offsets.py)
    observers  given by the caller (the MCAP recorder, ground-truth taps)

Providers are named "module:function" and imported only when chosen, so a robot process loads exactly what its
configuration uses.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Any, Callable, Optional, Sequence

from dribble.core.errors import ConfigError
from dribble.robot.loop.drivers import Loop
from dribble.robot.loop.tasks import Cognition, Observer
from hal.backend import Backend, PerceptSource
from hal.joint_offsets import JointOffsets
from motion.engine import MotionEngine

#: cognition.provider → "module:factory(settings)"
COGNITIONS: dict[str, str] = {
    "dribbling": "behaviour.dribbling_cognition:create_cognition",
    "look_around": "behaviour.look_around:create_look_around",
    "match": "behaviour.game_states:create_match_cognition",
}

#: providers whose cognition obeys the GameController: the stack adds the GameController client
#: (hal/gamecontroller_source.py) as a percept source and as the observer that sends the status reports
GAMECONTROLLER_PROVIDERS = frozenset({"match"})

#: motion.engine → "module:factory(settings)"
ENGINES: dict[str, str] = {
    "walk": "motion.walking_engine:create_walking_engine",
    "stand": "motion.stand_engine:create_stand_engine",
}

#: the reality-gap wrapper of the simulator playing a physical robot (`sim_gap.enabled`)
GAP_ENGINE = "calibration.play.gap_engine:GapEngine"


def _load(target: str, what: str) -> Callable[..., Any]:
    module_name, _, attr = target.partition(":")
    return getattr(importlib.import_module(module_name), attr)


def build_engine(settings) -> MotionEngine:
    """The motion engine named by `motion.engine` (and the reality-gap wrapper when the simulator plays a robot)."""
    name = settings.motion.engine
    if name not in ENGINES:
        raise ConfigError(f"motion.engine: unknown engine {name!r} (known: {', '.join(sorted(ENGINES))})")
    engine = _load(ENGINES[name], "engine")(settings)
    if settings.sim_gap.enabled:
        if settings.backend.name != "pybullet":
            raise ConfigError(f"sim_gap.enabled: the reality gap is played by the simulator only, not by backend "
                              f"'{settings.backend.name}'")
        engine = _load(GAP_ENGINE, "engine wrapper")(engine, settings.sim_gap)
    return engine


def build_cognition(settings, provider: Optional[str] = None, **options: Any) -> Cognition:
    """The cognition named by `cognition.provider` (or `provider`), compensated for the robot's calibration when
    `compensation.enabled` and the calibration changes anything. `options` go to the provider's factory (the
    dribbling provider takes `push=` for training and `policy=` for what-if replays)."""
    name = provider or settings.cognition.provider
    if name not in COGNITIONS:
        raise ConfigError(f"cognition.provider: unknown provider {name!r} (known: {', '.join(sorted(COGNITIONS))})")
    factory = _load(COGNITIONS[name], "cognition")
    from calibration.compensation import compensated_cognition, compensates
    if compensates(settings):
        return compensated_cognition(settings, lambda s: factory(s, **options))
    return factory(settings, **options)


def compensated(settings, cognition: Cognition) -> Cognition:
    """A scripted cognition (a measurement walker, a trial script) with its walk requests corrected for the
    configured robot's walk, as the behaviour's are (speed scale and bias only)."""
    from calibration.compensation import compensates, compensating
    return compensating(settings, cognition) if compensates(settings) else cognition


def joint_offsets(settings) -> Optional[JointOffsets]:
    """The calibration's joint zero offsets for the HAL boundary (None when there are none)."""
    try:
        offsets = JointOffsets.from_degrees(settings.calibration.joint_offsets_deg)
    except ValueError as exc:
        raise ConfigError(f"calibration.joint_offsets_deg: {exc}") from None
    return None if offsets.is_zero else offsets


@dataclass
class Stack:
    """One robot's assembled stack. `loop` drives it; `close()` releases what the stack opened itself."""

    settings: Any
    backend: Backend
    engine: MotionEngine
    cognition: Cognition
    loop: Loop
    percepts: Optional[PerceptSource]
    owned: list = field(default_factory=list)
    gamecontroller: Any = None   # the GameController client (hal/gamecontroller_source.py) if the provider obeys it

    def close(self) -> None:
        while self.owned:
            self.owned.pop().close()

    def __enter__(self) -> "Stack":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def build_percepts(settings, backend: Backend, owned: list) -> Optional[PerceptSource]:
    source = settings.cognition.percepts
    if source == "backend":
        return backend.percept_source()
    if source == "socket":
        from hal.percept_socket import SocketPerceptSource
        sock = SocketPerceptSource(settings.backend.percept_socket)
        owned.append(sock)
        return sock
    return None


def build_gamecontroller(settings, owned: list, transport=None):
    """The GameController client as a percept source and report observer (hal/gamecontroller_source.py); on UDP
    (`gamecontroller.bind_address`, `data_port`) unless a socket-like `transport` is given (the in-memory link of
    a lockstep simulation, hal/datagrams.py)."""
    from hal.gamecontroller import GameControllerClient
    from hal.gamecontroller_source import GameControllerSource
    source = GameControllerSource(GameControllerClient(settings.gamecontroller, transport=transport))
    owned.append(source)
    return source


def build_stack(settings, *, backend: Optional[Backend] = None, engine: Optional[MotionEngine] = None,
                cognition: Optional[Cognition] = None, percepts: Optional[PerceptSource] = None,
                observers: Sequence[Observer] = (), gamecontroller_transport=None) -> Stack:
    """Assemble the stack the settings describe. `backend`, `engine`, `cognition` and `percepts` replace the
    configured ones (a benchmark's instrumented engine or synthetic ball, a training agent's cognition, a scripted
    walker); everything else — joint offsets, the reality-gap and compensation wrappers, the GameController
    client of a provider that obeys it (`gamecontroller_transport`: instead of UDP) — follows the
    configuration."""
    from hal.registry import create_backend
    backend = backend if backend is not None else create_backend(settings)
    if settings.loop.clock not in backend.supported_modes:
        raise ConfigError(f"loop.clock: backend '{backend.name}' cannot run with the {settings.loop.clock} clock "
                          f"(supports: {', '.join(backend.supported_modes)})")
    engine = engine if engine is not None else build_engine(settings)
    cognition = cognition if cognition is not None else build_cognition(settings)
    owned: list = []
    if percepts is None:
        percepts = build_percepts(settings, backend, owned)
    gamecontroller = None
    if settings.cognition.provider in GAMECONTROLLER_PROVIDERS:
        from hal.gamecontroller_source import MergedPercepts
        try:
            gamecontroller = build_gamecontroller(settings, owned, gamecontroller_transport)
        except BaseException:
            while owned:
                owned.pop().close()
            raise
        percepts = MergedPercepts((percepts, gamecontroller))
        observers = (*observers, gamecontroller)
    from motion.posture_engine import create_posture_engine
    loop = Loop(settings.loop, settings.safety, backend, engine, create_posture_engine(settings), cognition,
                percepts=percepts, observers=observers, joint_offsets=joint_offsets(settings))
    return Stack(settings, backend, engine, cognition, loop, percepts, owned, gamecontroller)
