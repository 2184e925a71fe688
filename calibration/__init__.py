"""Reality-gap calibration files (YAML), one per robot and one per simulator profile.

The files sit beside this module and load with the project's configuration loader (same strict checks).
"""

from __future__ import annotations

from pathlib import Path

from dribble.errors import ConfigError

CALIBRATION_DIR = Path(__file__).resolve().parent


def calibration_path(name_or_path: str) -> Path:
    """A calibration file given by name (`sim_default`) or by path; a clear error when it does not exist."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.parent != Path("."):
        if not p.is_file():
            raise ConfigError(f"{p}: calibration file not found")
        return p
    candidate = CALIBRATION_DIR / f"{name_or_path}.yaml"
    if not candidate.is_file():
        known = sorted(x.stem for x in CALIBRATION_DIR.glob("*.yaml"))
        raise ConfigError(f"no calibration named '{name_or_path}' in {CALIBRATION_DIR} (known: "
                          f"{', '.join(known) or 'none'})")
    return candidate
