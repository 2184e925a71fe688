"""Configuration of the cognition (section `cognition`): which cognition provides the motion requests, and where
its percepts come from — chosen by configuration, as B-Human chooses a representation's provider module."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from dribble.core.configloader import param


@dataclass(frozen=True)
class LookAroundSettings:
    """The stand-and-look-around cognition (behaviour/look_around.py)."""

    amplitude_deg: float = param(lo=0.0, hi=119.0, unit="deg", doc="head yaw sweep amplitude")
    period_s: float = param(gt=0.0, hi=600.0, unit="s", doc="head yaw sweep period")
    pitch_deg: float = param(lo=-38.0, hi=29.0, unit="deg", doc="fixed head pitch")


@dataclass(frozen=True)
class CognitionSettings:
    provider: Literal["dribbling", "look_around", "match"] = param(
        doc="dribbling: the paper's dribbling behaviour; look_around: stand and sweep the head (link checks); "
            "match: the dribbling behaviour obeying the SPL GameController (section match; the composition root "
            "adds the GameController client)")
    percepts: Literal["backend", "socket", "none"] = param(
        doc="backend: the backend's own (simulated camera); socket: the perception socket "
            "(backend.percept_socket); none")
    look_around: LookAroundSettings
