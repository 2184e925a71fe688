"""The `ray` executor: each unit is a Ray task, on a Ray started here or on an existing cluster.

Ray is imported only here, and only when a map first runs (`ray` is the optional `[cluster]` extra; the robot
install never has it).

- address None: a Ray of `workers` CPUs is started on this machine and stopped by `close()`. It listens on loopback
  only: Ray 2.x binds its gRPC servers (GCS, raylet, every worker) to all interfaces and maps a node IP of
  127.0.0.1 to the machine's outward address, unless it runs in single-machine mode
  (RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0, set here before Ray is imported); after start-up the node's IP is checked
  and the start is refused if it is not loopback. No dashboard, no usage statistics (RAY_USAGE_STATS_ENABLED=0
  unless set).
- address "HOST:PORT" (or "auto"): the driver joins that cluster; `close()` only disconnects. Results still come
  back to this process, which writes the files.

Retries: the unit runs inside `run_unit`; an exception the RetryPolicy retries is raised again as `_RetryUnit`, so
Ray's own `retry_exceptions=[_RetryUnit]` re-runs it; a worker or node that dies is retried by Ray's `max_retries`
(one budget for both, as locally). Interrupted or closed early: every unit still pending or running is cancelled
with `ray.cancel(force=True)`; on Ctrl-C the driver also leaves Ray (a Ray started here stops, a cluster
stays up).
"""

from __future__ import annotations

import ipaddress
import logging
import os
import signal
import sys
import threading
import time
from typing import Any, Callable, Iterator

from .base import (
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
from .fingerprint import CODE_ROOT, code_fingerprint

_log = logging.getLogger(__name__)
RAY_MISSING = "Ray is not installed: pip install 'nao-dribble[cluster]' (Python 3.11: Ray 2.61 has no 3.10 wheels)"
_SINGLE_MACHINE_FLAG = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"   # "0": Ray's single-machine mode, loopback only
_POLL_S = 0.5


def check_ray_installed() -> None:
    """ExecutorError(RAY_MISSING) unless Ray can be imported here (without importing it)."""
    import importlib.util
    if importlib.util.find_spec("ray") is None:
        raise ExecutorError(RAY_MISSING)


def import_ray():
    """The ray module, or one clear error naming the extra that installs it."""
    try:
        import ray
    except ImportError:
        raise ExecutorError(RAY_MISSING) from None
    return ray


class _RetryUnit(Exception):
    """A unit's exception that the RetryPolicy retries: raised in the Ray worker so Ray runs the task again."""

    def __init__(self, reason: str, detail: str):
        super().__init__(reason)
        self.reason, self.detail = reason, detail

    def __reduce__(self):
        return (_RetryUnit, (self.reason, self.detail))


def _ray_unit(fn: Callable[[Any], Any], item: Any, policy: RetryPolicy) -> tuple[str, Any]:
    status, payload = run_unit(fn, item, policy)
    if status == RETRY:
        raise _RetryUnit(*payload)
    return status, payload


def _fingerprint_task(fn: Callable[[], Any]) -> tuple[str, Any]:
    import socket
    return socket.gethostname(), fn()


def _check_reachable(address: str, timeout_s: float = 5.0) -> None:
    """A TCP connection to HOST:PORT, so a wrong address is one clear error at once (ray.init would retry it for
    minutes). "auto" and ray:// addresses are left to Ray."""
    import socket
    if address == "auto" or "://" in address:
        return
    host, sep, port = address.rpartition(":")
    if not sep or not host or not port.isdigit():
        raise ExecutorError(f"--ray-address {address}: expected HOST:PORT of the Ray head (e.g. 10.0.0.5:6379) "
                            "or 'auto'")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s).close()
    except OSError as exc:
        raise ExecutorError(f"--ray-address {address}: cannot reach it ({exc.strerror or exc}); is the Ray head "
                            "running (`ray start --head --port=PORT`) and its port open to this machine?") from None


def _restore_sigterm(previous) -> None:
    """ray.init replaces the driver's SIGTERM handler (with one that exits); a handler the command installed
    itself (e.g. SIGTERM handled like Ctrl-C) is put back. With none (the default action), Ray's stays: it exits
    through the normal clean-up, which stops the tasks."""
    if previous in (signal.SIG_DFL, None) or threading.current_thread() is not threading.main_thread():
        return
    if signal.getsignal(signal.SIGTERM) is not previous:
        signal.signal(signal.SIGTERM, previous)


def _host_of(address: str) -> str:
    host = address.rpartition(":")[0] if ":" in address and "://" not in address else ""
    return host.strip("[]")


def _is_loopback(ip: str) -> bool:
    try:
        return ipaddress.ip_address(ip).is_loopback
    except ValueError:
        return ip == "localhost"


class RayExecutor(Executor):
    name = "ray"

    def __init__(self, workers: int, *, address: str | None = None, policy: RetryPolicy | None = None,
                 progress: bool = True, stream=None, runtime_env: dict | None = None,
                 fingerprint: Callable[[], Any] | None = None, task_cpus: float = 1.0,
                 object_store_memory: int | None = None):
        """fingerprint: a module-level function whose value (e.g. code revision and package versions) must be the
        same on the driver and on every node of the cluster: checked once at start-up, so a node with another
        revision of the project is refused before it computes anything."""
        super().__init__(workers, policy, progress, stream)
        if address is not None and not str(address).strip():
            raise ExecutorError("--ray-address: empty address (give HOST:PORT of the Ray head, or 'auto')")
        if runtime_env is not None and not isinstance(runtime_env, dict):
            raise ExecutorError(f"runtime_env must be a dict, got {type(runtime_env).__name__}")
        self.address = address
        self.runtime_env = runtime_env
        self.fingerprint = fingerprint
        self.task_cpus = task_cpus
        self.object_store_memory = object_store_memory
        self._ray = None
        self._connected = False
        self._remote = None
        self.startup_s: float | None = None

    # -- Ray start / stop -------------------------------------------------------------------------------------

    @property
    def on_this_machine(self) -> bool:
        """A Ray started here, or one joined at a loopback address (`ray start --head` on this machine)."""
        return self.address is None or _is_loopback(_host_of(self.address))

    def _runtime_env(self) -> dict:
        env = dict(self.runtime_env or {})
        env_vars = {**worker_environment(), **(env.get("env_vars") or {})}
        if self.on_this_machine and "PYTHONPATH" not in env_vars:
            # workers import the project from where this driver imports it (a checkout run without installing
            # it, too); a cluster's nodes use their own install (checked by the fingerprint)
            paths = [str(CODE_ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
            env_vars["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))
        env["env_vars"] = env_vars
        return env

    def start(self):
        """Start or join Ray now (otherwise the first map does); returns the ray module."""
        if self._ray is not None:
            return self._ray
        t0 = time.perf_counter()        # start-up: importing Ray, starting or joining it, the code check
        local = self.address is None
        single = self.on_this_machine   # loopback only: Ray's single-machine mode
        if not local:
            _check_reachable(self.address)
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        saved_env = os.environ.get(_SINGLE_MACHINE_FLAG)
        if single:
            # Ray reads the flag when its constants are imported (so: before `import ray`); it is put back
            # after start-up, so processes this driver starts later do not inherit it.
            os.environ[_SINGLE_MACHINE_FLAG] = "0"
        try:
            ray = import_ray()
            from ray._private import ray_constants
            if ray.is_initialized():
                raise ExecutorError("Ray is already initialised in this process; the ray executor starts or joins "
                                    "Ray itself (call ray.shutdown() first)")
            # what Ray's flag is without us (multi-node allowed on Linux), put back after start-up so a later
            # executor of this process can still join a cluster
            normal = (saved_env.lower() in ("1", "true")) if saved_env is not None \
                else not ray_constants.IS_WINDOWS_OR_OSX
            kw: dict[str, Any] = dict(logging_level=logging.WARNING, log_to_driver=True,
                                      runtime_env=self._runtime_env())
            if local:
                # "local": always a new Ray of our own, never one that happens to run on this machine already
                kw.update(address="local", num_cpus=self.workers, include_dashboard=False)
                if self.object_store_memory is not None:
                    kw["object_store_memory"] = self.object_store_memory
            else:
                kw["address"] = self.address
            # also when ray was imported before the flag was set
            ray_constants.ENABLE_RAY_CLUSTER = False if single else normal
            term = signal.getsignal(signal.SIGTERM)
            try:
                ray.init(**kw)
            except ConnectionError as exc:
                raise ExecutorError(f"--ray-address {self.address}: no Ray cluster answers there "
                                    f"({_first_line(exc)}); start one with `ray start --head` and give its "
                                    "address") from None
            except ExecutorError:
                raise
            except Exception as exc:  # noqa: BLE001 - Ray raises many kinds (auth, version mismatch, ...)
                where = f"--ray-address {self.address}" if self.address else "starting a local Ray"
                raise ExecutorError(f"{where}: {type(exc).__name__}: {_first_line(exc)}") from None
            finally:
                ray_constants.ENABLE_RAY_CLUSTER = normal
                _restore_sigterm(term)
        finally:
            if single:
                if saved_env is None:
                    os.environ.pop(_SINGLE_MACHINE_FLAG, None)
                else:
                    os.environ[_SINGLE_MACHINE_FLAG] = saved_env
        self._ray, self._connected = ray, True
        try:
            if single:
                ip = ray.util.get_node_ip_address()
                if not _is_loopback(ip):
                    raise ExecutorError(f"the Ray on this machine listens on {ip}, not on loopback only; refusing "
                                        "to run (was ray imported before the executor started it?)")
            self._remote = ray.remote(_ray_unit)
            fingerprint = self.fingerprint if self.fingerprint is not None or single else code_fingerprint
            if fingerprint is not None:
                self._check_fingerprint(fingerprint)
        except BaseException:
            self.close()
            raise
        self.startup_s = time.perf_counter() - t0
        stream = self.stream if self.stream is not None else sys.stderr
        stream.write(f"{self.describe()}; ready in {self.startup_s:.1f} s\n")   # where the tasks go, always said
        stream.flush()
        return ray

    def _check_fingerprint(self, fingerprint: Callable[[], Any]) -> None:
        ray = self._ray
        from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy
        mine = fingerprint()
        probe = ray.remote(_fingerprint_task)
        nodes = [n for n in ray.nodes() if n.get("Alive")]
        refs = {probe.options(num_cpus=0, max_retries=0, scheduling_strategy=NodeAffinitySchedulingStrategy(
            n["NodeID"], soft=False)).remote(fingerprint): n.get("NodeManagerAddress", n["NodeID"])
                for n in nodes}
        bad = []
        try:
            for ref, ip in refs.items():
                host, theirs = ray.get(ref, timeout=120)
                if theirs != mine:
                    bad.append(f"{host} ({ip}): {theirs!r}")
        except ray.exceptions.GetTimeoutError:
            raise ExecutorError("a Ray node did not answer the code check within 120 s") from None
        except ray.exceptions.RayError as exc:
            raise ExecutorError(f"the code check on a Ray node failed: {_first_line(exc)} (is the project "
                                "installed on every node?)") from None
        if bad:
            raise ExecutorError(f"Ray nodes run other code than this machine ({mine!r}): " + "; ".join(bad) +
                                ". Install the same revision of the project on every node.")

    def close(self) -> None:
        ray, self._ray, self._remote = self._ray, None, None
        if ray is not None and self._connected:
            self._connected = False
            t0 = time.perf_counter()
            ray.shutdown()  # a Ray started here stops; on a cluster only this driver disconnects
            _log.info("ray executor: %s in %.2f s", "stopped the local Ray" if self.address is None else
                      "left the cluster", time.perf_counter() - t0)

    def describe(self) -> str:
        if self._ray is None:
            where = f"cluster at {self.address}" if self.address else f"local Ray of {self.workers} CPUs"
            return f"ray executor ({where}, not started)"
        cpus = self._ray.cluster_resources().get("CPU", 0)
        where = f"cluster at {self.address}" if self.address else "local Ray (loopback only)"
        return f"ray executor, {where}, {cpus:g} CPUs on {len(self._ray.nodes())} node(s)"

    # -- the loop ---------------------------------------------------------------------------------------------

    def _run(self, fn, items: list, names: list[str], label: str, fail_fast: bool,
             progress: TaskProgress) -> Iterator[tuple[int, Any]]:
        ray = self.start()
        progress.t0 = time.perf_counter()  # the bar times the tasks, not Ray's start-up
        n = len(items)
        policy = self.policy
        limit = policy.retries + 1
        try:
            fn_ref = ray.put(fn)
        except Exception as exc:  # noqa: BLE001
            raise ExecutorError(f"cannot send the task function {fn!r} to Ray: {describe_exception(exc)[0]}") \
                from None
        opts = dict(max_retries=policy.retries, retry_exceptions=[_RetryUnit], num_cpus=self.task_cpus)
        refs: dict[Any, int] = {}
        failures: list[Failure] = []
        finished = 0
        completed = False
        try:
            for i, item in enumerate(items):
                refs[self._remote.options(name=names[i], **opts).remote(fn_ref, item, policy)] = i
            pending = list(refs)
            while pending:
                ready, pending = ray.wait(pending, num_returns=1, timeout=_POLL_S)
                for ref in ready:
                    idx = refs.pop(ref)
                    failure = None
                    try:
                        status, payload = ray.get(ref)
                    except ray.exceptions.RayTaskError as exc:
                        cause = getattr(exc, "cause", None)
                        if isinstance(cause, _RetryUnit):
                            failure = Failure(names[idx], limit, cause.reason, cause.detail)
                        else:
                            failure = Failure(names[idx], 1, f"{type(cause or exc).__name__}: "
                                              f"{_first_line(cause or exc)}", str(exc))
                    except ray.exceptions.RayError as exc:  # worker/node died, out of memory, ...
                        failure = Failure(names[idx], limit, f"Ray task lost: {type(exc).__name__}: "
                                          f"{_first_line(exc)}", str(exc))
                    else:
                        if status == OK:
                            finished += 1
                            progress.task_done(names[idx], payload)
                            yield idx, payload
                            continue
                        failure = Failure(names[idx], 1, payload[0], payload[1])  # FAIL: not retried
                    failures.append(failure)
                    progress.failure(names[idx])
                    if fail_fast:
                        raise TaskFailed(label, failures, n, finished)
                progress.draw()
            completed = True
        except KeyboardInterrupt:
            self._cancel(refs)
            self.close()
            raise
        finally:
            progress.close()
            if not completed and self._ray is not None:
                self._cancel(refs)
        if failures:
            raise TaskFailed(label, failures, n, finished)

    def _cancel(self, refs: dict) -> None:
        ray = self._ray
        if ray is None:
            return
        for ref in list(refs):
            try:
                ray.cancel(ref, force=True)
            except Exception:  # noqa: BLE001 - already finished or already gone
                pass
        refs.clear()


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


if __name__ == "__main__":  # pragma: no cover - `python -m executor.ray_backend`: is Ray usable here?
    ex = RayExecutor(2)
    ex.start()
    print(ex.describe(), f"(started in {ex.startup_s:.1f} s)", file=sys.stderr)
    ex.close()
