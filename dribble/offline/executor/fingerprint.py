"""What the code of a machine is, so a Ray cluster node with other code is refused before it computes anything.

A unit's result depends on the project's sources and data files (behaviour, motion, simulator, scenes, rule bases,
policies), on Python and on the numerical packages. Every node of a cluster must have the same: the ray executor
compares `code_fingerprint()` of the driver with that of every node when it joins a cluster. The digest is over the
installed files themselves (not the git revision: a node installed from a wheel or a copied tree has no git).
"""

from __future__ import annotations

import functools
import hashlib
import platform
from importlib import metadata
from pathlib import Path

from dribble.core.paths import PROJECT_ROOT

#: the folder the project's packages are imported from on this machine
CODE_ROOT = PROJECT_ROOT
PACKAGES = ("dribble", "behaviour", "hal", "motion", "sim_backend", "calibration")
SUFFIXES = (".py", ".yaml", ".yml", ".json", ".npz", ".dbc")
NUMERICAL = ("numpy", "scipy", "pybullet", "gymnasium")


def source_digest(root: Path = CODE_ROOT) -> str:
    """sha256 (16 hex digits) over the relative path and bytes of every source and data file of the packages."""
    h = hashlib.sha256()
    for pkg in PACKAGES:
        base = root / pkg
        if not base.is_dir():
            continue
        for f in sorted(p for p in base.rglob("*") if p.suffix in SUFFIXES and p.is_file()
                        and "__pycache__" not in p.parts):
            h.update(f.relative_to(root).as_posix().encode())
            h.update(b"\0")
            h.update(f.read_bytes())
            h.update(b"\0")
    return h.hexdigest()[:16]


@functools.lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """Python, the numerical packages and the digest of the project's files, in one line."""
    parts = [f"python {platform.python_version()}"]
    for pkg in NUMERICAL:
        try:
            parts.append(f"{pkg} {metadata.version(pkg)}")
        except metadata.PackageNotFoundError:
            parts.append(f"{pkg} not installed")
    parts.append(f"sources {source_digest()}")
    return ", ".join(parts)
