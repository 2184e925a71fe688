"""`--executor NAME`: the executor a command asked for (the ray backend, and Ray, imported only when chosen)."""

from __future__ import annotations

from typing import TextIO

from .base import EXECUTORS, Executor, ExecutorError, RetryPolicy


def make_executor(name: str, workers: int, *, address: str | None = None, policy: RetryPolicy | None = None,
                  progress: bool = True, stream: TextIO | None = None, **ray_options) -> Executor:
    """`--executor NAME` (local | ray) with `--workers N` and, for ray, `--ray-address ADDRESS`."""
    if name == "local":
        if address is not None:
            raise ExecutorError("--ray-address is only for --executor ray")
        if ray_options:
            raise ExecutorError(f"options {sorted(ray_options)} are only for --executor ray")
        from .local import LocalExecutor
        return LocalExecutor(workers, policy=policy, progress=progress, stream=stream)
    if name == "ray":
        from .ray_backend import RayExecutor
        return RayExecutor(workers, address=address, policy=policy, progress=progress, stream=stream,
                           **ray_options)
    raise ExecutorError(f"--executor {name!r}: expected one of {', '.join(EXECUTORS)}")
