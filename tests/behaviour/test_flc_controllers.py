import math
from pathlib import Path

import pytest

from behaviour.behaviour_settings import LinearGains, WalkLimits
from behaviour.controllers import FLC_DIR, LinearController, load_fuzzy_controller
from behaviour.geometry import DribbleGeometry
from behaviour.tsk import load_rule_base
from dribble.core.errors import ConfigError

LIMITS = WalkLimits(vx_min_mm_s=0.0, vx_max_mm_s=100.0, vy_max_mm_s=40.0, vtheta_max_deg_s=40.0)


def geo(rho, gamma_deg, phi_deg):
    return DribbleGeometry(rho=rho, gamma=math.radians(gamma_deg), phi=math.radians(phi_deg), alpha=0.0,
                           psi=1000.0, beta=0.0)


def gauss(x, m, s):
    return math.exp(-0.5 * (x - m) ** 2 / s ** 2)


def sigmo(x, m, d):  # the authors' sigmo: falling for d > 0
    return 1.0 / (1.0 + math.exp(d * (x - m)))


def test_linear_controller_eq1_hand_computed():
    c = LinearController(LinearGains(3.6, 10.0, 1.0, 0.4), LIMITS)
    # rho = 20 mm, gamma = 5 deg, phi = 2 deg:
    # vx = 3.6*20 = 72 mm/s; vy = -10*2 = -20 mm/s; vtheta = 1*5 - 0.4*2 = 4.2 deg/s
    cmd = c.command(geo(20.0, 5.0, 2.0))
    assert cmd.vx == pytest.approx(72.0)
    assert cmd.vy == pytest.approx(-20.0)
    assert math.degrees(cmd.vtheta) == pytest.approx(4.2)
    # saturation: vx = 3.6*1000 -> 100; vy = -10*(-10) = 100 -> 40; vtheta = 60 - 0.4*(-10) = 64 -> 40
    cmd = c.command(geo(1000.0, 60.0, -10.0))
    assert (cmd.vx, cmd.vy, math.degrees(cmd.vtheta)) == pytest.approx((100.0, 40.0, 40.0))


def test_vx_flc_table1_hand_computed():
    flc = load_fuzzy_controller(LIMITS)
    # gamma = 20 deg, phi = 0: phi Zero = 1, Neg = Pos = 0, so only the Zero column fires:
    #   -H: gauss(20, -90, 50) -> Z (0)      -L: gauss(20, -20, 10) -> H (3)
    #   +L: gauss(20,  20, 10) = 1 -> H (3)  +H: gauss(20,  90, 50) -> Z (0)
    w = [gauss(20, -90, 50), gauss(20, -20, 10), gauss(20, 20, 10), gauss(20, 90, 50)]
    k = (0 * w[0] + 3 * w[1] + 3 * w[2] + 0 * w[3]) / sum(w)          # = 3.0010 / 1.4646 = 2.0491
    assert k == pytest.approx(2.0491, abs=1e-4)
    k_rho, _, _, _ = flc.gains(geo(30.0, 20.0, 0.0))
    assert k_rho == pytest.approx(k, rel=1e-12)
    assert flc.command(geo(30.0, 20.0, 0.0)).vx == pytest.approx(30.0 * k)   # 61.5 mm/s, below saturation
    # gamma = -20 deg, phi = -10 deg: Zero = gauss(-10, 0, 5) = e^-2, Neg = 1 - e^-2, Pos = 0.
    z, n = gauss(-10, 0, 5), 1 - gauss(-10, 0, 5)
    g = [gauss(-20, -90, 50), gauss(-20, -20, 10), gauss(-20, 20, 10), gauss(-20, 90, 50)]
    # rules: (-H,Neg)=L .9 (-H,Zero)=Z  (-L,Neg)=H 3 (-L,Zero)=H 3  (+L,Neg)=Z (+L,Zero)=H 3  (+H,Neg)=Z (+H,Zero)=Z
    num = g[0] * n * 0.9 + g[1] * n * 3 + g[1] * z * 3 + g[2] * z * 3
    den = sum(gi * (n + z) for gi in g)
    assert flc.gains(geo(30.0, -20.0, -10.0))[0] == pytest.approx(num / den, rel=1e-12)


def test_vy_flc_table2a_hand_computed():
    flc = load_fuzzy_controller(LIMITS)
    # rho = 650 mm: Low = sigmo(650, 650, 0.0085) = 0.5, High = 0.5; with consequents Low = High = 1, Zero = 0
    # K_phi_y = 0.5 * (|phi| Low + |phi| High) / ((|phi| Low + |phi| High) * 1) = 0.5; vy = -0.5 * (-10) = 5 mm/s
    assert flc.gains(geo(650.0, 0.0, -10.0))[1] == pytest.approx(0.5)
    assert flc.command(geo(650.0, 0.0, -10.0)).vy == pytest.approx(5.0)
    # rho = 300 mm: K = sigmo(300, 650, 0.0085) = 1/(1 + e^(-2.975)) = 0.9514
    assert flc.gains(geo(300.0, 0.0, 20.0))[1] == pytest.approx(sigmo(300, 650, 0.0085))
    assert flc.gains(geo(300.0, 0.0, 20.0))[1] == pytest.approx(0.9514, abs=1e-4)


def test_vtheta_flc_table2b_hand_computed():
    flc = load_fuzzy_controller(LIMITS)
    # rho = 500 (>= 200): Med = sigmo(500, 500, 0.02) = 0.5, High = 0.5, Low = 0 -> K_phi_theta = 0.3 * 0.5
    _, _, kg, kp = flc.gains(geo(500.0, 10.0, 20.0))
    assert (kg, kp) == pytest.approx((1.0, 0.15))
    # vtheta = 1 * 10 - 0.15 * 20 = 7 deg/s
    assert math.degrees(flc.command(geo(500.0, 10.0, 20.0)).vtheta) == pytest.approx(7.0)
    # rho = 100 (< 200): Med = sigmo(100, 50, -0.062) = 1/(1 + e^(-3.1)) = 0.9569 -> K = 0.2871
    assert flc.gains(geo(100.0, 0.0, 0.0))[3] == pytest.approx(0.3 * sigmo(100, 50, -0.062))
    assert flc.gains(geo(100.0, 0.0, 0.0))[3] == pytest.approx(0.2871, abs=1e-4)


def test_with_parameters_changes_outputs_and_rejects_unknown_names():
    flc = load_fuzzy_controller(LIMITS)
    moved = flc.with_parameters({"vy_gain": {"rho_center_mm": 300.0}})
    # rho = 300 is now the crossover: K = 0.5
    assert moved.gains(geo(300.0, 0.0, 5.0))[1] == pytest.approx(0.5)
    assert flc.gains(geo(300.0, 0.0, 5.0))[1] != pytest.approx(0.5)
    with pytest.raises(ConfigError, match="unknown parameter"):
        flc.with_parameters({"vy_gain": {"nope": 1.0}})


def test_rule_base_errors_are_one_clear_config_error(tmp_path: Path):
    text = (FLC_DIR / "vy_gain.yaml").read_text().replace("center: rho_center_mm", "center: rho_centre_mm", 1)
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"bad\.yaml.*rho_centre_mm.*neither a constant nor a parameter"):
        load_rule_base(bad)
    bad.write_text((FLC_DIR / "vy_gain.yaml").read_text().replace("kind: gauss,", "kind: gaus,", 1))
    with pytest.raises(ConfigError, match="kind"):
        load_rule_base(bad)


def test_output_saturation_and_no_rule_firing(tmp_path: Path):
    f = tmp_path / "rb.yaml"
    f.write_text("""
name: t
doc: test
inputs: {x: {unit: mm, doc: x}}
constants: {a: 0.0, b: 10.0, c: 20.0}
parameters: {}
sets:
  x:
    low: {kind: triangle, args: {left: a, peak: b, right: c}}
outputs:
  k: {levels: {big: 7.0}, min: 0.0, max: 5.0, if_no_rule_fires: -1.0, doc: gain}
rules:
  - {when: {x: low}, then: {k: big}}
ordered: []
""")
    rb = load_rule_base(f)
    assert rb.evaluate({"x": 10.0})["k"] == 5.0      # 7 saturated to max 5
    assert rb.evaluate({"x": 30.0})["k"] == 0.0      # nothing fires -> -1, then clipped to min 0
