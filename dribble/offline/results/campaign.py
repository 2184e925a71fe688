"""`dribble results`: re-make results targets in dependency order, resumably, with a progress bar.

State: `runs/results/state.json` records, per target, the code revision it was made at. A second call skips the
targets already made at the current revision (an interrupted campaign resumes with the target it was in, whose
commands keep their finished runs in `runs/results/<name>/`); a target's work folder made at another revision is
wiped first, so nothing stale is reused. `--force` re-makes regardless.
"""

from __future__ import annotations

import json
import shutil
import sys
import time
from pathlib import Path
from typing import Iterable, Optional

from dribble.core.errors import DribbleError
from dribble.offline.results.headline import read_headlines, write_headlines
from dribble.offline.results.registry import (
    HEADLINE_FILE,
    RESULTS_DIR,
    WORK_DIR,
    Context,
    Target,
    code_revision,
    utc_now,
)


def load_targets() -> dict[str, Target]:
    """The registry with the built-in targets registered (dribble/offline/results/targets.py)."""
    from dribble.offline.results import registry, targets  # noqa: F401  (importing targets registers them)
    return registry.TARGETS


def ordered(targets: dict[str, Target], names: Iterable[str]) -> list[Target]:
    """`names` in an order where every target comes after those it depends on (among the chosen)."""
    chosen = list(dict.fromkeys(names))
    unknown = [n for n in chosen if n not in targets]
    if unknown:
        raise DribbleError(f"unknown results target(s) {', '.join(unknown)} (known: {', '.join(targets)})")
    out: list[Target] = []
    seen: set[str] = set()

    def visit(n: str, stack: tuple[str, ...]) -> None:
        if n in seen:
            return
        if n in stack:
            raise DribbleError(f"results targets depend on each other in a cycle: {' -> '.join(stack + (n,))}")
        for d in targets[n].depends:
            if d in chosen:
                visit(d, stack + (n,))
        seen.add(n)
        out.append(targets[n])

    for n in chosen:
        visit(n, ())
    return out


class State:
    def __init__(self, path: Path):
        self.path = path
        self.data = json.loads(path.read_text()) if path.is_file() else {}

    def made_at(self, name: str) -> Optional[str]:
        return self.data.get(name, {}).get("revision")

    def record(self, name: str, entry: dict) -> None:
        self.data[name] = entry
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self.path.with_name(self.path.name + ".partial")
        tmp.write_text(json.dumps(self.data, indent=1))
        tmp.replace(self.path)


def _fmt_min(m: float) -> str:
    return f"{m:.0f} min" if m >= 1 else f"{60 * m:.0f} s"


def run(names: list[str], workers: int, force: bool = False, invocation: str = "dribble results",
        results: Path = RESULTS_DIR, work_root: Path = WORK_DIR, executor: tuple[str, ...] = ()) -> list[dict]:
    """Make the targets `names` (and nothing they depend on that is not among them) in dependency order.

    executor: options passed on to every sweep command (`--executor ray --ray-address HOST:PORT --retries N`)."""
    targets = load_targets()
    plan = ordered(targets, names)
    revision = code_revision()
    if revision.endswith("-dirty"):
        sys.stderr.write(f"results: warning: the code differs from its commit ({revision}); the files will say so\n")
    state = State(work_root / "state.json")
    todo = [t for t in plan if force or state.made_at(t.name) != revision or not _outputs_exist(t, results)]
    skipped = [t.name for t in plan if t not in todo]
    if skipped:
        sys.stderr.write(f"results: already made at {revision}: {', '.join(skipped)} (--force to re-make)\n")
    total = sum(t.minutes for t in todo)
    t0 = time.perf_counter()
    done_min = 0.0
    report = []
    for i, t in enumerate(todo):
        el = (time.perf_counter() - t0) / 60.0
        bar = "#" * int(30 * done_min / total) if total else ""
        sys.stderr.write(f"results [{bar:<30s}] target {i + 1}/{len(todo)} {t.name} (expected {_fmt_min(t.minutes)}"
                         f"); {_fmt_min(el)} elapsed, ~{_fmt_min(total - done_min)} of expected work left\n")
        sys.stderr.flush()
        work = work_root / t.name
        stamp = work / "REVISION"
        if work.exists() and (not stamp.is_file() or stamp.read_text().strip() != revision):
            shutil.rmtree(work)            # made at another revision: nothing of it may be reused
        work.mkdir(parents=True, exist_ok=True)
        stamp.write_text(revision + "\n")
        ctx = Context(target=t, revision=revision, date=utc_now(), workers=workers, results=results,
                      work_root=work_root, invocation=invocation, executor=tuple(executor))
        w0 = time.perf_counter()
        t.make(ctx)
        minutes = (time.perf_counter() - w0) / 60.0
        hl_path = results / HEADLINE_FILE
        entries = {k: v for k, v in read_headlines(hl_path).items() if v.get("target") != t.name}
        entries.update(ctx.headlines)
        if entries:
            write_headlines(hl_path, entries)
        entry = {"revision": revision, "date": ctx.date, "minutes": round(minutes, 2), "published": ctx.published,
                 "commands": ctx.commands, "headlines": sorted(ctx.headlines)}
        state.record(t.name, entry)
        report.append({"target": t.name, **entry})
        done_min += t.minutes
    sys.stderr.write(f"results: {len(todo)} target(s) made in {_fmt_min((time.perf_counter() - t0) / 60.0)}\n")
    return report


def _outputs_exist(t: Target, results: Path) -> bool:
    return all((results / o).exists() for o in t.outputs)


def listing(results: Path = RESULTS_DIR, work_root: Path = WORK_DIR) -> dict:
    """Targets with their outputs, expected time and state; results files no target makes."""
    targets = load_targets()
    state = State(work_root / "state.json")
    revision = code_revision()
    rows = []
    covered: set[str] = set()
    for t in targets.values():
        made = state.made_at(t.name)
        rows.append({"name": t.name, "minutes": t.minutes, "pybullet": t.pybullet, "outputs": list(t.outputs),
                     "depends": list(t.depends), "doc": t.doc,
                     "state": ("missing" if not _outputs_exist(t, results) else
                               "made at this revision" if made == revision else
                               f"made at {made}" if made else "made elsewhere (not by this checkout's state)")})
        for o in t.outputs:
            covered.add(o.rstrip("/"))
    uncovered = []
    if results.is_dir():
        for p in sorted(results.rglob("*")):
            if not p.is_file():
                continue
            rel = p.relative_to(results)
            if str(rel) == HEADLINE_FILE or str(rel).endswith(".partial"):
                continue
            if not any(str(rel) == c or str(rel).startswith(c + "/") for c in covered):
                uncovered.append(str(rel))
    return {"revision": revision, "targets": rows, "not_made_by_any_target": uncovered}
