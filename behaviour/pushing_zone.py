"""The switch between alignment (FLC) and ball pushing (RL), with hysteresis (paper §3.2)."""

from __future__ import annotations

import math

from behaviour.dribbling_settings import PushingZoneSettings
from behaviour.geometry import DribbleGeometry


class PushingZone:
    """Inside while |φ|, |γ| and ρ stay small; entered only when all are below the (tighter) enter thresholds."""

    def __init__(self, s: PushingZoneSettings):
        r = math.radians
        self.enter = (r(s.enter_phi_deg), r(s.enter_gamma_deg), s.enter_rho_mm)
        self.exit = (r(s.exit_phi_deg), r(s.exit_gamma_deg), s.exit_rho_mm)
        self.inside = False

    def reset(self) -> None:
        self.inside = False

    def update(self, g: DribbleGeometry) -> bool:
        phi, gamma, rho = self.exit if self.inside else self.enter
        within = abs(g.phi) <= phi and abs(g.gamma) <= gamma and g.rho <= rho
        self.inside = within
        return within
