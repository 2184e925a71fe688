"""Provenance written beside every result: code revision and package versions (reproducibility)."""

from __future__ import annotations

import platform
import subprocess
from importlib import metadata

from dribble.core.paths import PROJECT_ROOT as REPO_ROOT


def git_revision() -> str:
    """`git describe --always` of the source tree, with '-dirty' when a tracked file outside results/ differs from
    it (measured results being written are not a change of the code), or 'none' outside a git checkout."""
    def git(*args: str) -> str:
        out = subprocess.run(["git", *args], cwd=REPO_ROOT, capture_output=True, text=True, timeout=10)
        return out.stdout.strip() if out.returncode == 0 else ""
    try:
        rev = git("describe", "--always")
        dirty = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)results")
    except (OSError, subprocess.SubprocessError):
        return "none"
    return (rev + ("-dirty" if dirty else "")) if rev else "none"


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for pkg in ("nao-dribble", "numpy", "pybullet", "scipy", "mcap", "gymnasium", "matplotlib"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    out["git"] = git_revision()
    return out
