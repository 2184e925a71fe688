"""Forward and inverse kinematics of the NAO legs, and the head/camera forward kinematics.

Frames (see motion.nao_model): the torso frame has its origin at the torso point (85 mm above the hip joints,
126.5 mm below HeadYaw), x forward, y left, z up. A foot pose is the pose of its *sole frame* (on the sole plane,
FOOT_HEIGHT below the ankle joints, axes parallel to the foot) in the torso frame, as a 3x3 rotation and a position
in mm.

Leg chain (torso -> sole), all link frames parallel at zero angles:
    T = Trans(0, +-HIP_OFFSET_Y, -HIP_OFFSET_Z) Rot(a, q0) Rx(q1) Ry(q2) Trans(0, 0, -THIGH) Ry(q3)
        Trans(0, 0, -TIBIA) Ry(q4) Rx(q5) Trans(0, 0, -FOOT_HEIGHT)
with q = (HipYawPitch, HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll) and a the 45 deg HipYawPitch axis
(left (0, s, -s), right (0, s, s), s = sqrt(1/2)). Both legs share q0 (one motor).

Inverse kinematics (the SPL way, cf. B-Human InverseKinematic, nao-facts.md section 4.4):
1. Each leg alone (6 DOF): knee from the hip-ankle distance (law of cosines), ankle roll/pitch from the hip
   position seen from the foot, then the hip rotation R_hip = Rot(a, q0) Rx(q1) Ry(q2). Turning R_hip by -+45 deg
   about x makes the yaw-pitch axis the y axis: Rx(+-pi/4) R_hip = Ry(q0) Rx(q1 +- pi/4) Ry(q2), a Y-X-Y Euler
   decomposition whose first angle is the HipYawPitch this leg wants.
2. The two wishes are blended, q0 = ratio * q0_left + (1 - ratio) * q0_right, and clamped to the joint limits.
3. Each leg is solved again with q0 fixed (5 DOF): hip roll and pitch from the hip-ankle vector in the frame after
   HipYawPitch, knee as before, ankle pitch/roll from the remaining foot rotation. The ankle position is exact; the
   foot rotation is exact when the two legs' wishes agree (e.g. mirror-symmetric feet), otherwise the residual is
   reported.
The result is clamped to the joint limits and checked by forward kinematics; `reachable` is False (and the errors say
by how much) when the leg was too long or too short, a joint (the shared HipYawPitch included) had to be clamped, or
the sole pose misses by more than the tolerance (0.1 mm, 0.1 deg). `balance_torso_yaw` finds the torso heading for
which both legs want the same HipYawPitch, so that asymmetric (turning) foot poses are reached exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from motion import nao_model as m

LEG_JOINTS = ("HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll")
_LEFT_NAMES = tuple(f"L{j}" for j in LEG_JOINTS)
_RIGHT_NAMES = ("LHipYawPitch",) + tuple(f"R{j}" for j in LEG_JOINTS[1:])  # RHipYawPitch = LHipYawPitch
LEFT_LEG_INDICES: tuple[int, ...] = tuple(m.JOINT_INDEX[n] for n in _LEFT_NAMES)
RIGHT_LEG_INDICES: tuple[int, ...] = tuple(m.JOINT_INDEX[n] for n in _RIGHT_NAMES)
_LEFT_LO = np.array([m.JOINT_LIMITS[n][0] for n in _LEFT_NAMES])
_LEFT_HI = np.array([m.JOINT_LIMITS[n][1] for n in _LEFT_NAMES])
_RIGHT_LO = np.array([m.JOINT_LIMITS[n][0] for n in _RIGHT_NAMES])
_RIGHT_HI = np.array([m.JOINT_LIMITS[n][1] for n in _RIGHT_NAMES])
_HYP_LO, _HYP_HI = m.JOINT_LIMITS["LHipYawPitch"]

_T = m.THIGH_LENGTH
_TB = m.TIBIA_LENGTH
_SQRT_HALF = math.sqrt(0.5)


# ---------------------------------------------------------------------------------------------------------------
# Rotations


def rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array(((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c)))


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array(((c, 0.0, s), (0.0, 1.0, 0.0), (-s, 0.0, c)))


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array(((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0)))


def rot_axis(axis: tuple[float, float, float], a: float) -> np.ndarray:
    """Rotation by `a` about the unit vector `axis` (Rodrigues: I + sin(a) K + (1 - cos(a)) K^2)."""
    x, y, z = axis
    c, s = math.cos(a), math.sin(a)
    v = 1.0 - c
    return np.array(((c + x * x * v, x * y * v - z * s, x * z * v + y * s),
                     (y * x * v + z * s, c + y * y * v, y * z * v - x * s),
                     (z * x * v - y * s, z * y * v + x * s, c + z * z * v)))


def rotation_angle(r: np.ndarray) -> float:
    """The angle (rad) of a rotation matrix, e.g. of R_a^T R_b for the angle between two orientations."""
    c = (float(np.trace(r)) - 1.0) * 0.5
    return math.acos(max(-1.0, min(1.0, c)))


@dataclass(frozen=True)
class Pose:
    """A rigid transform: rotation (3x3) and translation (mm)."""

    rotation: np.ndarray
    position: np.ndarray

    @staticmethod
    def from_xyz_rpy(x: float, y: float, z: float, roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0) -> Pose:
        """Pose with rotation Rz(yaw) Ry(pitch) Rx(roll)."""
        return Pose(rot_z(yaw) @ rot_y(pitch) @ rot_x(roll), np.array((x, y, z), dtype=float))

    def compose(self, other: Pose) -> Pose:
        return Pose(self.rotation @ other.rotation, self.rotation @ other.position + self.position)

    def inverse(self) -> Pose:
        rt = self.rotation.T
        return Pose(rt, -(rt @ self.position))


# ---------------------------------------------------------------------------------------------------------------
# Forward kinematics


_HIP_ORIGIN = {True: np.array((0.0, m.HIP_OFFSET_Y, -m.HIP_OFFSET_Z)),
               False: np.array((0.0, -m.HIP_OFFSET_Y, -m.HIP_OFFSET_Z))}
_FOOT_VEC = np.array((0.0, 0.0, -m.FOOT_HEIGHT))


def _hyp_axis(left: bool) -> tuple[float, float, float]:
    return m.L_HIP_YAW_PITCH_AXIS if left else m.R_HIP_YAW_PITCH_AXIS


def leg_fk(q: np.ndarray | tuple[float, ...], left: bool) -> Pose:
    """Sole pose in the torso frame for leg angles q = (HipYawPitch, HipRoll, HipPitch, Knee, AnklePitch, AnkleRoll).

    The chain of the module docstring, with the three pitch joints merged (Ry(a) Ry(b) = Ry(a + b)): with
    A = Rot(axis, q0) Rx(q1), the sole is hip + A (-T s2 - Tb s23 - F s234 c5, F s5, -T c2 - Tb c23 - F c234 c5)
    and its rotation A Ry(q2 + q3 + q4) Rx(q5) (s23 = sin(q2 + q3) etc., T thigh, Tb tibia, F foot height).
    """
    q0, q1, q2, q3, q4, q5 = (float(v) for v in q)
    a = rot_axis(_hyp_axis(left), q0) @ rot_x(q1)
    q23 = q2 + q3
    q234 = q23 + q4
    s234, c234 = math.sin(q234), math.cos(q234)
    s5, c5 = math.sin(q5), math.cos(q5)
    local = np.array((-_T * math.sin(q2) - _TB * math.sin(q23) - m.FOOT_HEIGHT * s234 * c5,
                      m.FOOT_HEIGHT * s5,
                      -_T * math.cos(q2) - _TB * math.cos(q23) - m.FOOT_HEIGHT * c234 * c5))
    ry_rx = np.array(((c234, s234 * s5, s234 * c5), (0.0, c5, -s5), (-s234, c234 * s5, c234 * c5)))
    return Pose(a @ ry_rx, _HIP_ORIGIN[left] + a @ local)


def legs_fk(angles: tuple[float, ...] | np.ndarray) -> tuple[Pose, Pose]:
    """(left sole, right sole) poses in the torso frame from a 25-joint LoLA-order angle vector."""
    a = np.asarray(angles, dtype=float)
    return leg_fk(a[list(LEFT_LEG_INDICES)], True), leg_fk(a[list(RIGHT_LEG_INDICES)], False)


def head_fk(head_yaw: float, head_pitch: float) -> Pose:
    """Pose of the Head link frame (at the HeadPitch joint) in the torso frame."""
    return Pose(rot_z(head_yaw) @ rot_y(head_pitch), np.array((0.0, 0.0, m.NECK_OFFSET_Z)))


def camera_pose(head_yaw: float, head_pitch: float, camera: m.CameraMount = m.CAMERA_LOWER) -> Pose:
    """Pose of a camera in the torso frame: x along the optical axis, y left, z up in the image."""
    head = head_fk(head_yaw, head_pitch)
    return head.compose(Pose(rot_y(camera.pitch), np.array(camera.offset_mm, dtype=float)))


# ---------------------------------------------------------------------------------------------------------------
# Inverse kinematics


@dataclass(frozen=True)
class LegSolution:
    """Angles (HipYawPitch, HipRoll, HipPitch, Knee, AnklePitch, AnkleRoll) for one leg and how well they fit."""

    angles: np.ndarray
    reachable: bool
    position_error_mm: float
    rotation_error_rad: float
    clamped: bool
    length_ok: bool


@dataclass(frozen=True)
class LegsSolution:
    left: LegSolution
    right: LegSolution

    @property
    def reachable(self) -> bool:
        """Both sole poses reached within tolerance, leg lengths feasible, no joint (HipYawPitch too) clamped."""
        return self.left.reachable and self.right.reachable

    def write_into(self, angles: np.ndarray) -> None:
        """Put the leg angles into a 25-joint LoLA-order vector (HipYawPitch once, at index 7)."""
        angles[list(LEFT_LEG_INDICES)] = self.left.angles
        angles[list(RIGHT_LEG_INDICES[1:])] = self.right.angles[1:]


def _knee_angle(length: float) -> tuple[float, bool]:
    """Knee bend from the hip-ankle distance: L^2 = T^2 + Tb^2 + 2 T Tb cos(q3) (law of cosines)."""
    c = (length * length - _T * _T - _TB * _TB) / (2.0 * _T * _TB)
    ok = -1.0 <= c <= 1.0
    return math.acos(max(-1.0, min(1.0, c))), ok


def _ankle_to_hip(target: Pose, left: bool) -> tuple[np.ndarray, np.ndarray]:
    """(ankle position in the torso frame, hip-to-ankle vector in the torso frame)."""
    ankle = target.position - target.rotation @ _FOOT_VEC
    return ankle, ankle - _HIP_ORIGIN[left]


def hip_yaw_pitch_wish(target: Pose, left: bool) -> float:
    """The HipYawPitch one leg needs to reach `target` exactly on its own (step 1 of the IK).

    With n = Rx(+-pi/4) R_hip = Ry(q0) Rx(b) Ry(q2): q0 = atan2(n01, n21) (left; negated arguments for the right,
    where b < 0). Column 1 of R_hip = R_foot Rx(-q5) Ry(-(q3 + q4)) is R_foot (0, cos q5, -sin q5) because Ry keeps
    the y axis, so only the ankle roll q5 = atan2(v_y, v_z) is needed (v: hip seen from the ankle, foot frame).
    """
    r = target.rotation
    _, d = _ankle_to_hip(target, left)
    v = r.T @ (-d)
    q5 = math.atan2(v[1], v[2])
    c5, s5 = math.cos(q5), math.sin(q5)
    (r01, r02), (r11, r12), (r21, r22) = r[:, 1:].tolist()
    cx, cy, cz = r01 * c5 - r02 * s5, r11 * c5 - r12 * s5, r21 * c5 - r22 * s5
    if left:   # Rx(+pi/4); b = q1 + 45 deg > 0 over the whole hip-roll range
        return math.atan2(cx, _SQRT_HALF * (cy + cz))
    return math.atan2(-cx, -_SQRT_HALF * (cz - cy))  # Rx(-pi/4); b = q1 - 45 deg < 0


def _solve_with_hyp(target: Pose, left: bool, q0: float) -> tuple[np.ndarray, bool]:
    """Step 3: the five remaining angles with HipYawPitch fixed at q0. Returns (6 angles, length_ok)."""
    _, d = _ankle_to_hip(target, left)
    p = rot_axis(_hyp_axis(left), q0)
    dp = p.T @ d  # hip-to-ankle in the frame after HipYawPitch
    q3, ok = _knee_angle(math.sqrt(float(dp @ dp)))
    q1 = math.atan2(dp[1], -dp[2])
    r = math.hypot(dp[1], dp[2])
    e_x = -_TB * math.sin(q3)
    e_z = -_T - _TB * math.cos(q3)
    q2 = math.atan2(-dp[0], r) - math.atan2(-e_x, -e_z)
    q = (p @ rot_x(q1) @ rot_y(q2 + q3)).T @ target.rotation  # = Ry(q4) Rx(q5) when reachable
    q4 = math.atan2(-q[2, 0], q[0, 0])
    q5 = math.atan2(-q[1, 2], q[1, 1])
    return np.array((q0, q1, q2, q3, q4, q5)), ok


def _finish(target: Pose, left: bool, raw: np.ndarray, length_ok: bool, tol_mm: float, tol_rad: float,
            hyp_clamped: bool) -> LegSolution:
    lo, hi = (_LEFT_LO, _LEFT_HI) if left else (_RIGHT_LO, _RIGHT_HI)
    angles = np.minimum(np.maximum(raw, lo), hi)
    clamped = hyp_clamped or bool(np.any(np.abs(angles - raw) > 1e-9))
    got = leg_fk(angles, left)
    e = got.position - target.position
    pos_err = math.sqrt(float(e @ e))
    # angle of got^T target from its trace, trace(A^T B) = sum(A * B)
    rot_err = math.acos(max(-1.0, min(1.0, (float(np.vdot(got.rotation, target.rotation)) - 1.0) * 0.5)))
    reachable = length_ok and not clamped and pos_err <= tol_mm and rot_err <= tol_rad
    return LegSolution(angles, reachable, pos_err, rot_err, clamped, length_ok)


def solve_legs(left: Pose, right: Pose, ratio: float = 0.5, tol_mm: float = 0.1,
               tol_rad: float = math.radians(0.1)) -> LegsSolution:
    """Both legs' angles for sole targets in the torso frame (shared HipYawPitch blended with `ratio`:
    0.5 = mean, 1 = the left leg's wish, 0 = the right leg's). Angles are always within the joint limits."""
    q0 = ratio * hip_yaw_pitch_wish(left, True) + (1.0 - ratio) * hip_yaw_pitch_wish(right, False)
    wanted = q0
    q0 = min(max(q0, _HYP_LO), _HYP_HI)
    ql, okl = _solve_with_hyp(left, True, q0)
    qr, okr = _solve_with_hyp(right, False, q0)
    hyp_clamped = q0 != wanted
    return LegsSolution(_finish(left, True, ql, okl, tol_mm, tol_rad, hyp_clamped),
                        _finish(right, False, qr, okr, tol_mm, tol_rad, hyp_clamped))


def _turned(target: Pose, rz_t: np.ndarray) -> Pose:
    return Pose(rz_t @ target.rotation, rz_t @ target.position)


def _wish_difference(left: Pose, right: Pose, yaw: float) -> float:
    rz_t = rot_z(-yaw)
    return hip_yaw_pitch_wish(_turned(left, rz_t), True) - hip_yaw_pitch_wish(_turned(right, rz_t), False)


def balance_torso_yaw(left: Pose, right: Pose, max_yaw: float = 0.5, iterations: int = 6,
                      tol_rad: float = 1e-7) -> float:
    """The torso yaw offset (rad, about the torso z axis) for which both legs want the same HipYawPitch.

    With the torso turned by this angle both legs are solved exactly (the shared motor is no constraint), so a
    walking engine that may choose its torso heading freely avoids the shared-joint residual. Secant iteration on
    f(yaw) = wish_left(yaw) - wish_right(yaw), which is nearly linear (slope about 2.7); 0 for mirror-symmetric feet.
    """
    f0 = _wish_difference(left, right, 0.0)
    if abs(f0) <= tol_rad:
        return 0.0
    y0, y1 = 0.0, min(max(-f0 / 2.7, -max_yaw), max_yaw)
    f1 = _wish_difference(left, right, y1)
    for _ in range(iterations):
        if abs(f1) <= tol_rad or f1 == f0:
            break
        y2 = min(max(y1 - f1 * (y1 - y0) / (f1 - f0), -max_yaw), max_yaw)
        y0, f0, y1 = y1, f1, y2
        f1 = _wish_difference(left, right, y1)
    return y1


def turn_targets(left: Pose, right: Pose, yaw: float) -> tuple[Pose, Pose]:
    """The two sole targets seen from a torso turned by `yaw` about its z axis."""
    rz_t = rot_z(-yaw)
    return _turned(left, rz_t), _turned(right, rz_t)
