"""Units of work for the executor tests (tests/offline/test_executor.py): deterministic numpy work, units that
fail or die on purpose.

Every function is module-level (workers import it by name) and takes one item."""

from __future__ import annotations

import json
import os
import signal
import time
from pathlib import Path

from dribble.core.errors import DribbleError


def simulate(item: dict) -> dict:
    """A seeded 'run': random walk + a matrix product (BLAS) + reductions; floats kept at full precision."""
    import numpy as np
    rng = np.random.default_rng(item["seed"])
    n = item.get("n", 120)
    a = rng.standard_normal((n, n))
    b = rng.standard_normal((n, n))
    c = a @ b
    x = np.linalg.solve(a, b)                   # LAPACK/BLAS: its result bits depend on the BLAS thread count
    walk = np.cumsum(rng.normal(0.0, 1.0, size=(200, 2)), axis=0)
    if item.get("sleep_s"):
        _busy(item["sleep_s"])
    return {"name": item["name"], "seed": item["seed"], "trace": float(np.trace(c)),
            "norm": float(np.linalg.norm(c)), "solve": x[::17, ::17].ravel().tolist(),
            "eig_max": float(np.max(np.abs(np.linalg.eigvals(a[:40, :40])))),
            "path": walk[::20].tolist(), "success": bool(walk[-1, 0] > 0)}


def _busy(seconds: float) -> None:
    """CPU work for about `seconds` (a real load, not a sleep)."""
    t = time.perf_counter()
    x = 0.0
    while time.perf_counter() - t < seconds:
        for i in range(10000):
            x += i * 1e-9


def busy(item: dict) -> dict:
    _busy(item["seconds"])
    return {"name": item["name"]}


def run_path(out: Path, name: str) -> Path:
    return out / "runs" / f"{name}.json"


def sweep(executor, out: Path, items: list[dict]) -> int:
    """What the project's commands do: skip finished units, run the rest, the driver writes each result as it
    comes (atomically). Returns how many units ran now."""
    (out / "runs").mkdir(parents=True, exist_ok=True)
    todo = [it for it in items if not run_path(out, it["name"]).is_file()]
    for i, r in executor.map_unordered(simulate, todo, names=[it["name"] for it in todo], label="toy sweep"):
        p = run_path(out, todo[i]["name"])
        tmp = p.with_suffix(".partial")
        tmp.write_text(json.dumps(r, indent=1))
        tmp.replace(p)
    return len(todo)


def _attempt(item: dict) -> int:
    """Record one attempt of this unit (a file per attempt); returns the attempt number (1-based)."""
    d = Path(item["dir"]) / item["name"]
    d.mkdir(parents=True, exist_ok=True)
    k = len(list(d.glob("attempt-*"))) + 1
    (d / f"attempt-{k}").write_text(str(os.getpid()))
    return k


def flaky(item: dict) -> dict:
    """Fails on its first attempt (marker file), in the way `item['mode']` says; succeeds after."""
    k = _attempt(item)
    if k == 1:
        if item["mode"] == "raise":
            raise RuntimeError(f"first attempt of {item['name']} fails")
        if item["mode"] == "kill":
            os.kill(os.getpid(), signal.SIGKILL)
            time.sleep(10)
    return {"name": item["name"], "attempt": k}


class BadInput(DribbleError):
    """A user error: retrying cannot help (the commands never retry a DribbleError)."""


def always_fails(item: dict) -> dict:
    _attempt(item)
    if item["mode"] == "raise":
        raise ValueError(f"seed {item['seed']} is cursed")
    if item["mode"] == "bad-input":
        raise BadInput(f"scene {item['name']} does not exist")
    if item["mode"] == "kill":
        os.kill(os.getpid(), signal.SIGKILL)
        time.sleep(10)
    return {"name": item["name"]}


def ok_or_fail(item: dict) -> dict:
    if item.get("fail"):
        return always_fails(item)
    return {"name": item["name"], "value": item["seed"] * 2}


class Rastrigin:
    """A picklable objective for differential_evolution (like dribble.offline.flc_tuning.de_tuning.Fitness)."""

    def __init__(self, shift: float):
        self.shift = shift

    def __call__(self, x) -> float:
        import numpy as np
        z = np.asarray(x) - self.shift
        m = np.outer(z, z)                       # a little linear algebra in the objective
        return float(10 * z.size + np.sum(z ** 2 - 10 * np.cos(2 * np.pi * z)) + 1e-3 * np.linalg.norm(m))


def slow_unit(item: dict) -> dict:
    """For the cancellation test: records its pid when it starts, then works for item['seconds']."""
    d = Path(item["dir"]) / "started"
    d.mkdir(parents=True, exist_ok=True)
    (d / f"{item['name']}-{os.getpid()}").write_text("")
    _busy(item["seconds"])
    return {"name": item["name"]}


def pid_fingerprint() -> int:
    """A code fingerprint that differs between the driver and every worker process (for the refusal test)."""
    return os.getpid()
