"""The `local` executor: spawned worker processes on this machine, one pipe each.

Not `multiprocessing.Pool`: when a Pool worker dies (killed, out of memory, a crash in a C extension) the Pool
starts a new process but the unit it was running is lost and `imap_unordered` waits for it forever. Here every
worker has its own pipe, the driver knows which unit each one runs, and a worker that dies is seen at once
(its process sentinel), replaced, and its unit run again (`RetryPolicy`) or reported by name.

Workers are started with the `spawn` method (as the project's pools today), ignore SIGINT (Ctrl-C is the
driver's: it stops them) and start with `WORKER_ENV` in their environment (one BLAS thread per process). A worker
keeps its module state between units, so a unit may cache per-process set-up (as `dribble.validate` caches its
SceneRunner). The processes live until `close()` (or an interrupted map), so several maps share them.
"""

from __future__ import annotations

import contextlib
import itertools
import multiprocessing as mp
import os
import signal
from collections import deque
from multiprocessing.connection import wait
from typing import Any, Iterator

from .base import (
    FAIL,
    OK,
    RETRY,
    Executor,
    ExecutorError,
    Failure,
    RetryPolicy,
    TaskFailed,
    TaskProgress,
    describe_exception,
    run_unit,
    worker_environment,
)

_POLL_S = 0.5   # the longest the driver waits before redrawing the progress line
_READY = ("ready",)   # a worker's first message: it started and imported what it needs


def _worker_main(conn) -> None:
    """Loop of one worker process: (call, index) header, then the payload; one reply per unit."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _reply(conn, _READY)
    current: tuple[int, Any, RetryPolicy] | None = None
    while True:
        try:
            header = conn.recv()
        except (EOFError, OSError):
            return  # the driver went away
        if header is None:
            return
        call, idx, has_fn = header
        try:
            payload = conn.recv()
        except (EOFError, OSError):
            return
        except Exception as exc:  # noqa: BLE001 - e.g. the unit's module does not import in the worker
            reason, detail = describe_exception(exc)
            _reply(conn, (idx, FAIL, (f"could not load the task in the worker: {reason}", detail)))
            continue
        if has_fn:
            fn, policy, item = payload
            current = (call, fn, policy)
        else:
            (item,) = payload
        if current is None or current[0] != call:
            _reply(conn, (idx, FAIL, ("internal: the worker has no function for this task", "")))
            continue
        _reply(conn, (idx, *run_unit(current[1], item, current[2])))


def _reply(conn, msg) -> None:
    try:
        conn.send(msg)
    except (EOFError, OSError, BrokenPipeError):
        raise SystemExit(0)  # the driver went away
    except Exception as exc:  # noqa: BLE001 - the result does not pickle
        reason, detail = describe_exception(exc)
        conn.send((msg[0], FAIL, (f"the result could not be sent back to the driver: {reason}", detail)))


@contextlib.contextmanager
def _environment(env: dict[str, str]):
    """`env` in os.environ while worker processes start (a spawned child inherits the environment at start)."""
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class _Worker:
    def __init__(self, ctx):
        parent, child = ctx.Pipe(duplex=True)
        self.proc = ctx.Process(target=_worker_main, args=(child,), daemon=True, name="dribble-worker")
        self.proc.start()
        child.close()
        self.conn = parent
        self.ready = False               # sent _READY
        self.task: int | None = None     # index of the unit it runs
        self.call: int | None = None     # map call whose function it holds

    def stop(self, timeout_s: float = 2.0) -> None:
        if self.proc.is_alive():
            self.proc.terminate()
            self.proc.join(timeout_s)
            if self.proc.is_alive():
                self.proc.kill()
        self.proc.join(timeout_s)
        self.conn.close()


def exit_text(code: int | None) -> str:
    if code is None:
        return "exit status unknown"
    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit code {code}"


class LocalExecutor(Executor):
    name = "local"

    def __init__(self, workers: int, policy: RetryPolicy | None = None, progress: bool = True, stream=None):
        super().__init__(workers, policy, progress, stream)
        self._ctx = mp.get_context("spawn")
        self._workers: list[_Worker] = []
        self._calls = itertools.count(1)

    # -- pool -------------------------------------------------------------------------------------------------

    def _start(self, n: int) -> None:
        missing = n - len(self._workers)
        if missing > 0:
            with _environment(worker_environment()):
                self._workers.extend(_Worker(self._ctx) for _ in range(missing))

    def _replace(self, w: _Worker) -> _Worker:
        w.stop(0.5)
        with _environment(worker_environment()):
            new = _Worker(self._ctx)
        self._workers[self._workers.index(w)] = new
        return new

    def close(self) -> None:
        workers, self._workers = self._workers, []
        for w in workers:
            if w.task is None and w.proc.is_alive():
                with contextlib.suppress(OSError):
                    w.conn.send(None)   # idle: let it leave on its own
        for w in workers:
            w.stop()

    def _dispatch(self, w: _Worker, call: int, fn, idx: int, item) -> _Worker:
        """Send unit idx to worker w (a new worker if w has died since); returns the worker that took it."""
        for _ in range(2):
            if not w.proc.is_alive():
                w = self._replace(w)
            try:
                first = w.call != call
                w.conn.send((call, idx, first))
                w.conn.send((fn, self.policy, item) if first else (item,))
                w.call, w.task = call, idx
                return w
            except (BrokenPipeError, EOFError, OSError):
                w = self._replace(w)
            except Exception as exc:  # noqa: BLE001 - fn or item does not pickle: the caller's mistake
                self.close()
                raise ExecutorError(f"cannot send a task to a worker process (function {fn!r}): "
                                    f"{describe_exception(exc)[0]}") from None
        raise ExecutorError("could not start a worker process that takes tasks")

    def _receive(self, w: _Worker):
        """The worker's reply to its unit, None while it has none (or died: see w.proc)."""
        try:
            while w.conn.poll():
                msg = w.conn.recv()
                if msg == _READY:
                    w.ready = True
                    continue
                return msg
        except (EOFError, OSError):
            pass
        return None

    # -- the loop ---------------------------------------------------------------------------------------------

    def _run(self, fn, items: list, names: list[str], label: str, fail_fast: bool,
             progress: TaskProgress) -> Iterator[tuple[int, Any]]:
        call = next(self._calls)
        n = len(items)
        attempts = [0] * n
        queue = deque(range(n))
        failures: list[Failure] = []
        finished = 0
        limit = self.policy.retries + 1
        self._start(min(self.workers, n))
        workers = self._workers[:min(self.workers, n)]
        completed = False
        try:
            while queue or any(w.task is not None for w in workers):
                for k, w in enumerate(workers):
                    if w.task is None and queue:
                        idx = queue.popleft()
                        attempts[idx] += 1
                        workers[k] = self._dispatch(w, call, fn, idx, items[idx])
                busy = [w for w in workers if w.task is not None]
                ready = set(wait([w.conn for w in busy] + [w.proc.sentinel for w in busy], timeout=_POLL_S))
                for k, w in enumerate(workers):
                    if w.task is None or (w.conn not in ready and w.proc.sentinel not in ready):
                        continue
                    idx = w.task
                    msg = self._receive(w)
                    if msg is None and w.proc.sentinel not in ready and w.proc.is_alive():
                        continue  # spurious wake-up
                    w.task = None
                    if msg is None:
                        w.proc.join(1.0)
                        if not w.ready:
                            raise ExecutorError(
                                f"a worker process exited while starting ({exit_text(w.proc.exitcode)}); its error "
                                "is printed above (a script that uses the executor needs an "
                                "`if __name__ == '__main__':` guard: spawned workers import it)")
                        status, payload = RETRY, (f"worker process died ({exit_text(w.proc.exitcode)})", "")
                        workers[k] = self._replace(w)
                    else:
                        _, status, payload = msg
                    if status == OK:
                        finished += 1
                        progress.task_done(names[idx], payload)
                        yield idx, payload
                    elif status == RETRY and attempts[idx] < limit:
                        progress.retry(names[idx], attempts[idx] + 1, limit, payload[0])
                        queue.appendleft(idx)
                    else:
                        failures.append(Failure(names[idx], attempts[idx], payload[0], payload[1]))
                        progress.failure(names[idx])
                        if fail_fast:
                            raise TaskFailed(label, failures, n, finished)
                progress.draw()
            completed = True
        finally:
            progress.close()
            if not completed:
                # interrupted (Ctrl-C), closed early by the caller or stopped at a failure: stop every unit still
                # running so no stale reply reaches a later map; the pool starts again on the next map.
                self.close()
        if failures:
            raise TaskFailed(label, failures, n, finished)
