"""The registry of results targets behind `dribble results`: name → how to make its files in results/.

A target is a function of a `Context`, registered with `@target(...)` (dribble/offline/results/targets.py):

    @target("kick_test", minutes=5, pybullet=True, outputs=("kick_test.md",),
            doc="the ball's roll-out after a kick in pybullet")
    def kick_test(ctx):
        ctx.dribble("sim", "kick-test", "--out", ctx.work / "kick_test.md")   # any dribble command, a subprocess
        ctx.publish(ctx.work / "kick_test.md")                                # into results/, with provenance

`ctx.dribble(...)` runs a `dribble` command (recorded for the provenance), in the target's own work folder
`runs/results/<name>/` (kept between calls, so the commands resume; wiped when the code revision changed);
`ctx.publish(file, as_name)` copies a file into results/ stamped with the git revision, the exact commands and
the date (Markdown: a first paragraph; CSV: `#` comment lines; JSON: a "provenance" key; PNG: text chunks);
`ctx.headline(name, entry)` adds a machine-readable headline figure to results/headline.json (the CI slice check
compares re-runs with it: dribble/offline/results/headline.py).
"""

from __future__ import annotations

import datetime
import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

from dribble.core.errors import DribbleError
from dribble.core.paths import PROJECT_ROOT
from dribble.offline.executor import without_executor_options

RESULTS_DIR = PROJECT_ROOT / "results"
WORK_DIR = Path("runs") / "results"
HEADLINE_FILE = "headline.json"
#: how long an interrupted command may take to cancel its sweep before it is killed (s)
INTERRUPT_GRACE_S = 60.0


@dataclass(frozen=True)
class Target:
    name: str
    make: Callable[["Context"], None]
    outputs: tuple[str, ...]          # files (or folders, ending in /) under results/ it writes
    minutes: float                    # expected run time on this project's machine (2 cores, 2 workers, otherwise idle)
    pybullet: bool                    # needs the pybullet simulator (re-made after physics changes)
    doc: str
    depends: tuple[str, ...] = ()     # targets whose published results it reads (made first)


TARGETS: dict[str, Target] = {}


def target(name: str, *, outputs: tuple[str, ...], minutes: float, pybullet: bool, doc: str,
           depends: tuple[str, ...] = ()):
    """Register a results target (see the module docstring)."""
    def register(fn: Callable[["Context"], None]) -> Callable[["Context"], None]:
        if name in TARGETS:
            raise ValueError(f"results target {name!r} registered twice")
        TARGETS[name] = Target(name, fn, tuple(outputs), float(minutes), pybullet, doc, tuple(depends))
        return fn
    return register


def code_revision() -> str:
    """The git revision of the code: HEAD, with '-dirty' when a tracked file outside results/ differs from it."""
    def git(*args: str) -> str:
        try:
            out = subprocess.run(["git", *args], cwd=PROJECT_ROOT, capture_output=True, text=True, timeout=20)
        except (OSError, subprocess.SubprocessError):
            return ""
        return out.stdout.strip() if out.returncode == 0 else ""
    head = git("rev-parse", "--short=12", "HEAD")
    if not head:
        return "none"
    dirty = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)results")
    return head + ("-dirty" if dirty else "")


def utc_now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0).isoformat()


@dataclass
class Context:
    target: Target
    revision: str
    date: str
    workers: int
    results: Path = RESULTS_DIR
    work_root: Path = WORK_DIR
    invocation: str = "dribble results"
    #: the executor options the sweeps run with (--executor, --ray-address, --retries); they do not change a
    #: result, so they are not recorded in `commands`
    executor: tuple[str, ...] = ()
    commands: list[str] = field(default_factory=list)
    headlines: dict = field(default_factory=dict)
    published: list[str] = field(default_factory=list)

    @property
    def work(self) -> Path:
        return self.work_root / self.target.name

    def sweep_options(self) -> list[str]:
        """The options of a sweep command (validate, train): --workers and the executor of this campaign."""
        return ["--workers", str(self.workers), *self.executor]

    def dribble(self, *argv, check: bool = True) -> subprocess.CompletedProcess:
        """Run `dribble ARGV...` as a subprocess in the project root (progress on stderr passes through)."""
        args = [str(a) for a in argv]
        cmd = "dribble " + " ".join(shlex.quote(a) for a in without_executor_options(args))
        self.commands.append(cmd)
        sys.stderr.write(f"results[{self.target.name}]: {cmd}\n")
        sys.stderr.flush()
        env = dict(os.environ)
        env["PYTHONPATH"] = str(PROJECT_ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        proc = subprocess.Popen([sys.executable, "-m", "dribble.cli", *args], cwd=PROJECT_ROOT, env=env,
                                stdout=subprocess.PIPE, text=True)
        try:
            stdout, _ = proc.communicate()
        except BaseException:
            # Ctrl-C or SIGTERM of the campaign: the command gets Ctrl-C too, so its executor cancels and stops its
            # worker processes and keeps the finished runs (a killed command would leave its workers computing)
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=INTERRUPT_GRACE_S)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            raise
        proc = subprocess.CompletedProcess(proc.args, proc.returncode, stdout)
        if check and proc.returncode != 0:
            raise DribbleError(f"results target {self.target.name}: `{cmd}` failed with exit code {proc.returncode}")
        return proc

    def provenance(self) -> dict:
        return {"made_by": self.invocation, "target": self.target.name, "revision": self.revision,
                "date": self.date, "commands": list(self.commands)}

    def publish(self, src: Path, as_name: Optional[str] = None) -> Path:
        """Copy `src` into results/ (as `as_name`, a path relative to results/) with the provenance stamped in."""
        src = Path(src)
        if not src.is_file():
            raise DribbleError(f"results target {self.target.name}: {src} was not made")
        dest = self.results / (as_name or src.name)
        dest.parent.mkdir(parents=True, exist_ok=True)
        stamp(src, dest, self.provenance())
        self.published.append(str(dest.relative_to(self.results)))
        return dest

    def write(self, as_name: str, text: str) -> Path:
        """Write a generated Markdown/CSV/JSON text into results/ with the provenance stamped in."""
        tmp = self.work / ("generated-" + Path(as_name).name)
        tmp.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text(text, encoding="utf-8")
        return self.publish(tmp, as_name)

    def headline(self, name: str, entry: dict) -> None:
        self.headlines[name] = {**entry, "target": self.target.name, "revision": self.revision, "date": self.date,
                                "commands": list(self.commands)}


def provenance_line(prov: dict) -> str:
    cmds = "; ".join(f"`{c}`" for c in prov["commands"]) or "(no command: generated from other results)"
    return (f"> Made by `{prov['made_by']}` (target `{prov['target']}`) at git revision `{prov['revision']}` on "
            f"{prov['date']}. Commands: {cmds}.")


def stamp(src: Path, dest: Path, prov: dict) -> None:
    """Copy src to dest with the provenance in the file itself (by file type)."""
    suffix = dest.suffix.lower()
    tmp = dest.with_name(dest.name + ".partial")
    if suffix == ".md":
        tmp.write_text(provenance_line(prov) + "\n\n" + src.read_text(encoding="utf-8"), encoding="utf-8")
    elif suffix == ".csv":
        lines = [f"# {k}: {v}" for k, v in prov.items() if k != "commands"]
        lines += [f"# command: {c}" for c in prov["commands"]]
        tmp.write_text("\n".join(lines) + "\n" + src.read_text(encoding="utf-8"), encoding="utf-8")
    elif suffix == ".json":
        data = json.loads(src.read_text(encoding="utf-8"))
        if isinstance(data, dict):
            data = {"provenance": prov, **{k: v for k, v in data.items() if k != "provenance"}}
        tmp.write_text(json.dumps(data, indent=1, allow_nan=False) + "\n", encoding="utf-8")
    elif suffix == ".png":
        from PIL import Image
        from PIL.PngImagePlugin import PngInfo
        info = PngInfo()
        for k, v in prov.items():
            info.add_text(k, v if isinstance(v, str) else json.dumps(v))
        with Image.open(src) as im:
            im.save(tmp, format="PNG", pnginfo=info)
    else:
        shutil.copyfile(src, tmp)
    os.replace(tmp, dest)


def read_png_provenance(path: Path) -> dict:
    from PIL import Image
    with Image.open(path) as im:
        return dict(im.text)
