"""The executor contract: independent units of work run somewhere, their results come back to the driver.

An `Executor` runs a picklable, module-level `fn` over `items` and hands every result back to the calling process
(the driver), which writes the result files itself. So the files do not depend on where a unit ran: a sweep gives
the same bytes on every executor, and an interrupted sweep resumes on any of them.

- `map_unordered(fn, items, names=...)`: independent units (validation runs, training runs); yields
  `(item_index, result)` as units finish. A unit that fails (exception, or its worker process died) is run again up
  to `RetryPolicy.retries` times; units still failing then are reported together, by name, in one `TaskFailed`
  once every other unit has finished (or at the first failure with `fail_fast=True`).
- `ordered_map(label)`: a map-like callable `(fn, iterable) -> list` with results in input order, for scipy's
  `differential_evolution(workers=...)`; any unit failing for good stops it at once.
- Ctrl-C (KeyboardInterrupt in the driver) stops the units still running, and re-raises; the results already
  yielded are the caller's (written by it as they came).

The unit itself runs inside `run_unit` in the worker: it decides there whether an exception is worth a retry, so
no exception object has to travel back (only its type name, message and the place it was raised).
"""

from __future__ import annotations

import copyreg
import os
import traceback
import types
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Iterator, Sequence, TextIO

from dribble.core.errors import DribbleError
from dribble.offline.progress import Progress

#: environment of every worker process (both executors): one BLAS/OpenMP thread per process. Parallelism comes
#: from the processes; and a result must not depend on a worker's thread count (a threaded BLAS sums in another
#: order), so local and Ray workers compute bit-identical floats.
WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
              "NUMEXPR_NUM_THREADS": "1"}

EXECUTORS = ("local", "ray")

#: command-line options that choose where the units of a sweep run; they never change a result, so the commands
#: recorded in result files leave them out (a sweep gives the same bytes on every executor and worker count)
EXECUTOR_OPTIONS = ("--executor", "--ray-address", "--retries", "--workers")


def without_executor_options(argv: Sequence[str]) -> list[str]:
    """`argv` without the EXECUTOR_OPTIONS and their values (`--workers 2` and `--workers=2` alike)."""
    out: list[str] = []
    skip = False
    for a in argv:
        if skip:
            skip = False
        elif a.split("=", 1)[0] in EXECUTOR_OPTIONS:
            skip = "=" not in a
        else:
            out.append(a)
    return out


def frozen_mapping(items: dict) -> types.MappingProxyType:
    return types.MappingProxyType(items)


def _reduce_mappingproxy(m: types.MappingProxyType):
    return frozen_mapping, (dict(m),)


# The configuration loader freezes mappings as MappingProxyType (dribble/core/configloader.py), which the standard
# pickler refuses; units get the configuration the driver loaded (not the paths of its files, which a worker on
# another machine does not have), so a frozen mapping travels as a copy and is frozen again on arrival.
copyreg.pickle(types.MappingProxyType, _reduce_mappingproxy)


class ExecutorError(DribbleError):
    """A user-facing executor error with one complete message (the CLI prints it, no traceback)."""


@dataclass(frozen=True)
class Failure:
    """One unit that failed for good."""

    name: str
    attempts: int
    reason: str          # one line: "ValueError: bad seed (at dribble/scene_run.py:120 in run)" or "worker died ..."
    detail: str = ""     # the worker's traceback text, when there is one (for --verbose / logs, not for the user)


class TaskFailed(ExecutorError):
    """Units that still failed after their retries; `failures` names each one."""

    def __init__(self, label: str, failures: Sequence[Failure], total: int, finished: int):
        self.failures = tuple(failures)
        self.label, self.total, self.finished = label, total, finished
        lines = [f"{label}: {len(self.failures)} of {total} tasks failed ({finished} finished; their results are "
                 f"kept):"]
        for f in self.failures:
            tries = f"after {f.attempts} attempts" if f.attempts > 1 else "not retried"
            lines.append(f"  {f.name}: {f.reason} ({tries})")
        super().__init__("\n".join(lines))


@dataclass(frozen=True)
class RetryPolicy:
    """How often a failing unit is run again.

    retries: further attempts after the first, for a worker that died (process killed, out of memory, node lost)
        and, when `retry_exceptions` allows, for an exception raised by the unit.
    retry_exceptions: True: any exception is retried; False: none; a tuple of exception types: only those.
    no_retry: exception types never retried (e.g. the project's DribbleError: a bad input fails the same way again).
    """

    retries: int = 2
    retry_exceptions: bool | tuple[type[BaseException], ...] = True
    no_retry: tuple[type[BaseException], ...] = ()

    def __post_init__(self):
        if not isinstance(self.retries, int) or isinstance(self.retries, bool) or self.retries < 0:
            raise ExecutorError(f"retries must be a whole number >= 0, got {self.retries!r}")
        if not isinstance(self.retry_exceptions, bool) and not (
                isinstance(self.retry_exceptions, tuple)
                and all(isinstance(t, type) and issubclass(t, BaseException) for t in self.retry_exceptions)):
            raise ExecutorError("retry_exceptions must be True, False or a tuple of exception types, got "
                                f"{self.retry_exceptions!r}")

    def retryable(self, exc: BaseException) -> bool:
        if self.no_retry and isinstance(exc, self.no_retry):
            return False
        if isinstance(self.retry_exceptions, bool):
            return self.retry_exceptions
        return isinstance(exc, self.retry_exceptions)


# -- what runs in the worker ------------------------------------------------------------------------------------

OK, RETRY, FAIL = "ok", "retry", "fail"


def describe_exception(exc: BaseException) -> tuple[str, str]:
    """(one-line reason naming the exception and where it was raised, full traceback text)."""
    tb = traceback.extract_tb(exc.__traceback__)
    where = ""
    if tb:
        last = tb[-1]
        where = f" (at {_short_path(last.filename)}:{last.lineno} in {last.name})"
    msg = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    reason = f"{type(exc).__name__}: {msg}{where}" if msg else f"{type(exc).__name__}{where}"
    return reason, "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))


def _short_path(path: str) -> str:
    parts = path.replace("\\", "/").split("/")
    return "/".join(parts[-2:]) if len(parts) > 2 else path


def run_unit(fn: Callable[[Any], Any], item: Any, policy: RetryPolicy) -> tuple[str, Any]:
    """Run one unit: (OK, result), (RETRY, (reason, detail)) or (FAIL, (reason, detail)).

    KeyboardInterrupt and SystemExit are not caught: they end the worker (the driver counts that as a death).
    """
    try:
        return OK, fn(item)
    except Exception as exc:  # noqa: BLE001 - every exception of a unit is reported by its name
        reason, detail = describe_exception(exc)
        return (RETRY if policy.retryable(exc) else FAIL), (reason, detail)


# -- the contract -----------------------------------------------------------------------------------------------

def check_names(items: Sequence[Any], names: Sequence[str] | None, label: str) -> list[str]:
    if names is None:
        return [f"{label} #{i}" for i in range(len(items))]
    names = [str(n) for n in names]
    if len(names) != len(items):
        raise ExecutorError(f"{label}: {len(items)} items but {len(names)} names")
    seen: set[str] = set()
    dup = sorted({n for n in names if n in seen or seen.add(n)})
    if dup:
        raise ExecutorError(f"{label}: task names must be unique, repeated: {', '.join(dup[:5])}")
    return names


class TaskProgress(Progress):
    """The progress line of one map: a finished unit is described by the caller's `describe(name, result)`."""

    def __init__(self, label: str, total: int, enabled: bool, stream: TextIO | None,
                 describe: Callable[[str, Any], str] | None = None):
        super().__init__(label, total, enabled, stream)
        self.describe = describe

    def task_done(self, name: str, result: Any) -> None:
        what = name
        if self.describe is not None:
            try:
                what = self.describe(name, result)
            except Exception:  # noqa: BLE001 - a progress text never stops a sweep
                what = name
        self.finished(what)


class Executor(ABC):
    """Runs units of work in worker processes; results always come back to the driver."""

    name: str = ""

    def __init__(self, workers: int, policy: RetryPolicy | None = None, progress: bool = True,
                 stream: TextIO | None = None):
        if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
            raise ExecutorError(f"workers must be a whole number >= 1, got {workers!r}")
        self.workers = workers
        self.policy = policy if policy is not None else RetryPolicy()
        self.progress = progress
        self.stream = stream

    def map_unordered(self, fn: Callable[[Any], Any], items: Iterable[Any], *, names: Sequence[str] | None = None,
                      label: str = "tasks", fail_fast: bool = False,
                      describe: Callable[[str, Any], str] | None = None) -> Iterator[tuple[int, Any]]:
        """Yield (index into items, result) as units finish; raise TaskFailed at the end if any failed for good.

        describe(name, result): what the progress line says about a finished unit (default: its name)."""
        items = list(items)
        names = check_names(items, names, label)
        if not items:
            return iter(())
        return self._run(fn, items, names, label, fail_fast,
                         TaskProgress(label, len(items), self.progress, self.stream, describe=describe))

    def ordered_map(self, label: str = "evaluations", progress: bool = False) -> Callable:
        """A map-like callable for scipy's `differential_evolution(workers=...)`: results in input order."""
        return _OrderedMap(self, label, progress)

    @abstractmethod
    def _run(self, fn, items: list, names: list[str], label: str, fail_fast: bool,
             progress: TaskProgress) -> Iterator[tuple[int, Any]]:
        """The backend's loop (a generator): it must stop every unit still running when closed or interrupted."""

    @abstractmethod
    def close(self) -> None:
        """Stop the workers (and a Ray started by this executor)."""

    def describe(self) -> str:
        return f"{self.name} executor, {self.workers} workers"

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class _OrderedMap:
    """`workers=` of scipy.optimize.differential_evolution: called as `self(func, iterable)`; returns a list."""

    def __init__(self, executor: Executor, label: str, progress: bool):
        self.executor, self.label, self.progress = executor, label, progress
        self.calls = 0

    def __call__(self, fn: Callable[[Any], Any], iterable: Iterable[Any]) -> list:
        self.calls += 1
        items = list(iterable)
        names = [f"{self.label} {self.calls}.{i}" for i in range(len(items))]
        out: list[Any] = [None] * len(items)
        ex = self.executor
        prog = TaskProgress(f"{self.label} {self.calls}", len(items), self.progress and ex.progress, ex.stream)
        if not items:
            return out
        gen = ex._run(fn, items, names, self.label, True, prog)
        try:
            for i, r in gen:
                out[i] = r
        finally:
            gen.close()
        return out


def worker_environment() -> dict[str, str]:
    """WORKER_ENV, unless the user set a variable of it explicitly (then theirs, on both executors)."""
    return {k: os.environ.get(k, v) for k, v in WORKER_ENV.items()}
