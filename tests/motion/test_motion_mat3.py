"""The tuple-based 3x3 math (motion.mat3) and IK core (motion.leg_ik) against numpy and the Pose API."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from motion import kinematics as k
from motion import leg_ik, mat3

_angle = st.floats(-math.pi, math.pi)
_entries = st.lists(st.floats(-2.0, 2.0), min_size=9, max_size=9)


def _np(a) -> np.ndarray:
    return np.array(a).reshape(3, 3)


@settings(max_examples=100, deadline=None)
@given(_entries, _entries, _angle, st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5)))
def test_products_match_numpy(a, b, angle, v):
    a, b = tuple(a), tuple(b)
    assert np.allclose(_np(mat3.mul(a, b)), _np(a) @ _np(b), atol=1e-12)
    assert np.allclose(mat3.apply(a, v), _np(a) @ np.array(v), atol=1e-12)
    assert np.allclose(mat3.apply_t(a, v), _np(a).T @ np.array(v), atol=1e-12)
    assert np.allclose(_np(mat3.mul_rot_x(a, angle)), _np(a) @ k.rot_x(angle), atol=1e-12)
    assert np.allclose(_np(mat3.mul_rot_y(a, angle)), _np(a) @ k.rot_y(angle), atol=1e-12)
    assert math.isclose(mat3.trace_of_product_t(a, b), float(np.trace(_np(a).T @ _np(b))), abs_tol=1e-12)
    for i in range(3):
        for j in range(3):
            assert math.isclose(mat3.column_dot(a, i, b, j), (_np(a).T @ _np(b))[i, j], abs_tol=1e-12)


@settings(max_examples=50, deadline=None)
@given(_angle, st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(
    lambda v: sum(x * x for x in v) > 1e-3))
def test_rotations_match_numpy(angle, axis):
    n = math.sqrt(sum(x * x for x in axis))
    axis = tuple(x / n for x in axis)
    assert np.allclose(_np(mat3.rot_x(angle)), k.rot_x(angle))
    assert np.allclose(_np(mat3.rot_y(angle)), k.rot_y(angle))
    assert np.allclose(_np(mat3.rot_z(angle)), k.rot_z(angle))
    assert np.allclose(_np(mat3.rot_axis(axis, angle)), k.rot_axis(axis, angle))
    assert math.isclose(mat3.angle_from_trace(float(np.trace(k.rot_axis(axis, angle)))), abs(angle), abs_tol=1e-6)


@settings(max_examples=100, deadline=None)
@given(st.floats(-80, 80), st.floats(-80, 80), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-1.0, 1.0))
def test_turned_matches_the_rotated_pose(x, y, yaw_foot, pitch_foot, yaw):
    pose = k.Pose.from_xyz_rpy(x, y, -300.0, 0.1, pitch_foot, yaw_foot)
    got = k.Pose.from_sole_target(leg_ik.turned(pose.to_sole_target(), yaw))
    rz_t = k.rot_z(yaw).T
    assert np.allclose(got.rotation, rz_t @ pose.rotation, atol=1e-12)
    assert np.allclose(got.position, rz_t @ pose.position, atol=1e-9)


def test_clamp_reports_only_real_clamping():
    limits = ((-1.0, 1.0), (0.0, 2.0))
    assert leg_ik.clamp_to_limits((0.5, 1.0), limits) == ((0.5, 1.0), False)
    assert leg_ik.clamp_to_limits((1.0 + 1e-12, 1.0), limits) == ((1.0, 1.0), False)  # within CLAMP_EPS_RAD
    assert leg_ik.clamp_to_limits((-3.0, 2.5), limits) == ((-1.0, 2.0), True)
    angles, clamped = leg_ik.clamp_to_limits((math.nan, 1.0), limits)
    assert math.isnan(angles[0]) and not clamped  # NaN passes through as with numpy's minimum/maximum


def test_balanced_turning_targets_are_solved_exactly_by_the_core():
    left = k.Pose.from_xyz_rpy(20.0, 60.0, -300.0, yaw=0.3).to_sole_target()
    right = k.Pose.from_xyz_rpy(-10.0, -55.0, -310.0, yaw=-0.1).to_sole_target()
    yaw = leg_ik.balance_torso_yaw(left, right)
    assert yaw != 0.0
    left, right = leg_ik.turned(left, yaw), leg_ik.turned(right, yaw)
    assert abs(leg_ik.hip_yaw_pitch_wish(left, True) - leg_ik.hip_yaw_pitch_wish(right, False)) <= 1e-7
    fit_l, fit_r = leg_ik.solve_two_legs(left, right)
    assert fit_l.reachable and fit_r.reachable
    assert fit_l.angles[0] == fit_r.angles[0]  # one shared HipYawPitch motor
    for fit, target, is_left in ((fit_l, left, True), (fit_r, right, False)):
        got = leg_ik.leg_fk(fit.angles, is_left)
        assert np.allclose(got.position, target.position, atol=1e-6)
        assert np.allclose(got.rotation, target.rotation, atol=1e-9)
