"""How the scenes draw an error larger than it is: turned ``factor`` times as far, capped.

In plain floats: the scenes call these each draw, and numpy's per-call overhead on a
3x3 matrix or a 3-vector is most of their cost.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

EXAGGERATION_CAP_DEG = 60.0
"""An exaggerated error is never drawn larger than this (a larger turn would wrap around)."""


def _rotation_vector(m: FloatArray) -> tuple[float, float, float]:
    """:func:`solver.rotations.rotation_vector` of one matrix in plain floats (the scene
    calls it each draw; numpy's per-call overhead on a 3x3 is most of its cost)."""
    (a, b, c), (d, e, f), (g, h, i) = m.tolist()
    v = (h - f, c - g, d - b)
    sin2 = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    scale = math.atan2(sin2, a + e + i - 1.0) / sin2 if sin2 > 0.0 else 0.5
    return (v[0] * scale, v[1] * scale, v[2] * scale)


def _rotation_from_vector(x: float, y: float, z: float) -> FloatArray:
    """:func:`solver.rotations.rotation_from_vector` of one vector in plain floats."""
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-8:
        p, q = 1.0 - angle**2 / 6.0, 0.5 - angle**2 / 24.0
    else:
        p, q = math.sin(angle) / angle, (1.0 - math.cos(angle)) / angle**2
    xx, yy, zz, xy, xz, yz = x * x, y * y, z * z, x * y, x * z, y * z
    return np.array(
        [
            [1.0 - q * (yy + zz), -p * z + q * xy, p * y + q * xz],
            [p * z + q * xy, 1.0 - q * (xx + zz), -p * x + q * yz],
            [-p * y + q * xz, p * x + q * yz, 1.0 - q * (xx + yy)],
        ]
    )


def exaggerated(m: FloatArray, reference: FloatArray, factor: float) -> tuple[FloatArray, float]:
    """``m`` turned away from ``reference`` ``factor`` times as far (capped): the drawn matrix
    and the factor actually used.  Both are inertial-to-frame matrices."""
    x, y, z = _rotation_vector(m @ reference.T)
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-15:
        return m, factor
    used = min(factor, max(1.0, EXAGGERATION_CAP_DEG * math.pi / 180.0 / angle))
    return _rotation_from_vector(used * x, used * y, used * z) @ reference, used


Vec = tuple[float, float, float]


def _turn(
    a: FloatArray, b: FloatArray, factor: float
) -> tuple[Vec, Vec, tuple[float, float, float, float], float, float]:
    """For unit ``a`` and ``b``: ``a``, ``b``, ``a x b``, the angle from ``a`` to ``b`` and the
    angle drawn, ``factor`` times it capped (in plain floats: numpy's per-call cost on
    3-vectors is most of the work)."""
    ax, ay, az = a.tolist()
    bx, by, bz = b.tolist()
    na, nb = math.sqrt(ax * ax + ay * ay + az * az), math.sqrt(bx * bx + by * by + bz * bz)
    ax, ay, az, bx, by, bz = ax / na, ay / na, az / na, bx / nb, by / nb, bz / nb
    cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    s = math.sqrt(cx * cx + cy * cy + cz * cz)
    angle = math.atan2(s, ax * bx + ay * by + az * bz)
    used = min(factor * angle, max(angle, EXAGGERATION_CAP_DEG * math.pi / 180.0))
    return (ax, ay, az), (bx, by, bz), (cx, cy, cz, s), angle, used


def exaggerated_axis(a: FloatArray, b: FloatArray, factor: float) -> FloatArray:
    """Unit vector ``b`` turned away from ``a`` ``factor`` times as far (capped)."""
    ua, ub, (cx, cy, cz, s), _angle, used = _turn(a, b, factor)
    if s < 1e-15:
        return np.array(ub)
    k = used / s
    return _rotation_from_vector(cx * k, cy * k, cz * k) @ np.array(ua)


def axis_factor(a: FloatArray, b: FloatArray, factor: float) -> float:
    """The factor :func:`exaggerated_axis` really turns ``b`` away from ``a`` by (capped)."""
    *_, angle, used = _turn(a, b, factor)
    return factor if angle < 1e-15 else used / angle
