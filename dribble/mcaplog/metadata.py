"""The metadata a dribble log carries: what is needed to know (and replay) how the run was made."""

from __future__ import annotations

import subprocess
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any, Mapping, Optional

_REPO = Path(__file__).resolve().parents[2]


def code_version() -> str:
    """`git describe --always --dirty` of the checkout if there is one, else the installed package version."""
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=_REPO, capture_output=True,
                             text=True, timeout=5, check=False)
        if out.returncode == 0 and out.stdout.strip():
            return "git:" + out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        pass
    try:
        return "package:" + importlib_metadata.version("nao-dribble")
    except importlib_metadata.PackageNotFoundError:
        return "unknown"


def run_metadata(config: Mapping[str, Any], *, seed: int, robot: str, cognition: str,
                 calibration: Optional[str | Path] = None, **extra: Any) -> dict[str, Any]:
    """Metadata for `Recorder`: the merged config tree (`LoadedSettings.merged.data`), seed, robot name, the
    cognition factory "module:function" that `dribble replay` calls with the Settings, the calibration file's
    text (if any) and the code version. `extra` keys (scene, backend, ...) are added as given."""
    meta: dict[str, Any] = {"config": dict(config), "seed": seed, "robot": robot, "cognition": cognition,
                            "code_version": code_version()}
    if calibration is not None:
        p = Path(calibration)
        meta["calibration"] = {"file": str(p), "text": p.read_text(encoding="utf-8") if p.is_file() else None}
    meta.update(extra)
    return meta
