import math

import numpy as np
import pytest

from behaviour.geometry import dribble_geometry, field_to_robot, robot_to_field, wrap_angle


def test_wrap_angle_range_and_identity():
    for a in np.linspace(-20.0, 20.0, 401):
        w = wrap_angle(float(a))
        assert -math.pi <= w < math.pi
        assert math.isclose(math.cos(w), math.cos(a), abs_tol=1e-12)
        assert math.isclose(math.sin(w), math.sin(a), abs_tol=1e-12)
    assert wrap_angle(math.pi) == -math.pi
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)


def test_collinear_ball_between_robot_and_target_is_zero():
    g = dribble_geometry(1000.0, 0.0, 3000.0, 0.0)
    assert (g.rho, g.gamma, g.alpha, g.phi, g.beta) == (1000.0, 0.0, 0.0, 0.0, 0.0)
    assert g.psi == 2000.0


def test_hand_computed_example_target_left_of_ball_line():
    # ball (1000, 0), target (2000, 500): alpha = atan2(500, 2000) = 14.036 deg, gamma = 0,
    # beta = acos(<T, T-B>/(|T||T-B|)) = acos((2000*1000 + 500*500)/(2061.55*1118.03)) = 12.529 deg, negative
    # because the ball (bearing 0) is clockwise of the target (bearing 14.04); phi = alpha - beta - gamma = 26.565.
    g = dribble_geometry(1000.0, 0.0, 2000.0, 500.0)
    assert math.degrees(g.alpha) == pytest.approx(14.036, abs=1e-3)
    assert math.degrees(g.beta) == pytest.approx(-12.529, abs=1e-3)
    assert math.degrees(g.phi) == pytest.approx(26.565, abs=1e-3)
    assert g.psi == pytest.approx(math.hypot(1000.0, 500.0))


def test_wrapping_when_ball_and_target_are_behind_the_robot():
    # bearings straddle +-180 deg: ball at 179.43 deg, target at -179.71 deg; all three nearly collinear with the
    # ball in between, so phi must be small (not ~360 deg) and gamma - alpha must wrap.
    g = dribble_geometry(-1000.0, 10.0, -2000.0, -10.0)
    assert abs(g.phi) < math.radians(2.0)
    assert math.degrees(g.gamma) == pytest.approx(179.427, abs=1e-3)
    # same configuration mirrored must give the opposite phi
    m = dribble_geometry(-1000.0, -10.0, -2000.0, 10.0)
    assert m.phi == pytest.approx(-g.phi, abs=1e-12)


def test_phi_is_complement_of_angle_rbt_on_random_points():
    rng = np.random.default_rng(3)
    for _ in range(2000):
        bx, by, tx, ty = rng.uniform(-4000, 4000, 4)
        g = dribble_geometry(bx, by, tx, ty)
        br = np.array([-bx, -by])
        bt = np.array([tx - bx, ty - by])
        rbt = math.acos(np.clip(br @ bt / (np.linalg.norm(br) * np.linalg.norm(bt)), -1, 1))
        assert abs(g.phi) == pytest.approx(math.pi - rbt, abs=1e-7)
        assert -math.pi <= g.phi < math.pi
        # sign: phi > 0 when the target is to the left of the robot->ball line
        side = bx * ty - by * tx
        if abs(side) > 1e-3 and abs(g.phi) > 1e-6 and abs(abs(g.phi) - math.pi) > 1e-6:
            assert (g.phi > 0) == (side > 0)


def test_field_robot_round_trip():
    x, y = field_to_robot(1200.0, -300.0, 100.0, 200.0, 2.5)
    assert robot_to_field(x, y, 100.0, 200.0, 2.5) == pytest.approx((1200.0, -300.0))
    # robot facing +y: a point 1 m further along +y is straight ahead
    assert field_to_robot(0.0, 1000.0, 0.0, 0.0, math.pi / 2) == pytest.approx((1000.0, 0.0))
