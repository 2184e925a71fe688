"""Reality-gap calibration files (YAML), one per robot and one per simulator profile.

The files sit beside this module and load with the project's configuration loader (same strict checks).
"""

from __future__ import annotations

from pathlib import Path

CALIBRATION_DIR = Path(__file__).resolve().parent
