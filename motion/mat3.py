"""3x3 rotations and 3-vectors as plain float tuples, for the per-frame kinematics hot path.

numpy pays about a microsecond of call overhead per operation, which dominates for 3x3 matrices; the same products
written out on tuples cost a fraction of that. A matrix is a row-major 9-tuple (m00, m01, m02, m10, ..., m22), a
vector a 3-tuple. Every function computes the textbook formula term by term (sums in index order), so results agree
with the numpy versions in motion.kinematics to floating-point rounding.
"""

from __future__ import annotations

import math

Mat3 = tuple[float, float, float, float, float, float, float, float, float]
Vec3 = tuple[float, float, float]


def rot_x(a: float) -> Mat3:
    c, s = math.cos(a), math.sin(a)
    return (1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)


def rot_y(a: float) -> Mat3:
    c, s = math.cos(a), math.sin(a)
    return (c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)


def rot_z(a: float) -> Mat3:
    c, s = math.cos(a), math.sin(a)
    return (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)


def rot_axis(axis: Vec3, a: float) -> Mat3:
    """Rotation by `a` about the unit vector `axis` (Rodrigues: I + sin(a) K + (1 - cos(a)) K^2)."""
    x, y, z = axis
    c, s = math.cos(a), math.sin(a)
    v = 1.0 - c
    return (c + x * x * v, x * y * v - z * s, x * z * v + y * s,
            y * x * v + z * s, c + y * y * v, y * z * v - x * s,
            z * x * v - y * s, z * y * v + x * s, c + z * z * v)


def mul(a: Mat3, b: Mat3) -> Mat3:
    """The matrix product a b."""
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = a
    b00, b01, b02, b10, b11, b12, b20, b21, b22 = b
    return (a00 * b00 + a01 * b10 + a02 * b20, a00 * b01 + a01 * b11 + a02 * b21, a00 * b02 + a01 * b12 + a02 * b22,
            a10 * b00 + a11 * b10 + a12 * b20, a10 * b01 + a11 * b11 + a12 * b21, a10 * b02 + a11 * b12 + a12 * b22,
            a20 * b00 + a21 * b10 + a22 * b20, a20 * b01 + a21 * b11 + a22 * b21, a20 * b02 + a21 * b12 + a22 * b22)


def mul_rot_x(a: Mat3, angle: float) -> Mat3:
    """a Rx(angle): Rx keeps the x axis, so column 0 stays and columns 1, 2 turn into c col1 + s col2 and
    c col2 - s col1 (c, s the cosine and sine of the angle)."""
    c, s = math.cos(angle), math.sin(angle)
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = a
    return (a00, a01 * c + a02 * s, a02 * c - a01 * s,
            a10, a11 * c + a12 * s, a12 * c - a11 * s,
            a20, a21 * c + a22 * s, a22 * c - a21 * s)


def mul_rot_y(a: Mat3, angle: float) -> Mat3:
    """a Ry(angle): Ry keeps the y axis, so column 1 stays and columns 0, 2 turn into c col0 - s col2 and
    s col0 + c col2."""
    c, s = math.cos(angle), math.sin(angle)
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = a
    return (a00 * c - a02 * s, a01, a00 * s + a02 * c,
            a10 * c - a12 * s, a11, a10 * s + a12 * c,
            a20 * c - a22 * s, a21, a20 * s + a22 * c)


def column_dot(a: Mat3, i: int, b: Mat3, j: int) -> float:
    """Column i of a dotted with column j of b: the entry (i, j) of a^T b."""
    return a[i] * b[j] + a[i + 3] * b[j + 3] + a[i + 6] * b[j + 6]


def apply(a: Mat3, v: Vec3) -> Vec3:
    """The matrix-vector product a v."""
    x, y, z = v
    return (a[0] * x + a[1] * y + a[2] * z, a[3] * x + a[4] * y + a[5] * z, a[6] * x + a[7] * y + a[8] * z)


def apply_t(a: Mat3, v: Vec3) -> Vec3:
    """a^T v: a vector given in the parent frame, expressed in the frame whose axes are a's columns."""
    x, y, z = v
    return (a[0] * x + a[3] * y + a[6] * z, a[1] * x + a[4] * y + a[7] * z, a[2] * x + a[5] * y + a[8] * z)


def trace_of_product_t(a: Mat3, b: Mat3) -> float:
    """trace(a^T b) = sum of the element-wise products (for the angle between two orientations)."""
    return (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
            + a[6] * b[6] + a[7] * b[7] + a[8] * b[8])


def angle_from_trace(trace: float) -> float:
    """The rotation angle of a rotation matrix with this trace: cos(angle) = (trace - 1) / 2 (clipped)."""
    return math.acos(max(-1.0, min(1.0, (trace - 1.0) * 0.5)))
