"""Rotations as the scene sends them: viser's scalar-first quaternions of matrices, in plain
floats (the scene converts a dozen matrices per update; numpy's per-call cost on a 3x3 is
most of the work).  No viser here."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


def eigen_frame(rv1: FloatArray, rv2: FloatArray) -> FloatArray:
    """Columns X along ``rv1``, Y along ``rv1 x rv2``, Z = X x Y (eqs 8-11), in plain floats."""
    ux, uy, uz = rv1.tolist()
    vx, vy, vz = rv2.tolist()
    yx, yy, yz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    n = math.sqrt(yx * yx + yy * yy + yz * yz)
    yx, yy, yz = yx / n, yy / n, yz / n
    zx, zy, zz = uy * yz - uz * yy, uz * yx - ux * yz, ux * yy - uy * yx
    return np.array([[ux, yx, zx], [uy, yy, zy], [uz, yz, zz]])


def matrix_of(q: tuple[float, float, float, float]) -> FloatArray:
    """The rotation matrix (local to world) of viser's scalar-first quaternion."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def wxyz_of(m: FloatArray) -> tuple[float, float, float, float]:
    """viser's scalar-first quaternion of a rotation matrix (local to world).

    Shepperd's method in plain floats: the scene converts a dozen matrices per
    update, and this is a fiftieth of the cost of a general-purpose converter.
    """
    (a, b, c), (d, e, f), (g, h, i) = m.tolist()
    tr = a + e + i
    if tr > 0.0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = (0.25 * s, (h - f) / s, (c - g) / s, (d - b) / s)
    elif a > e and a > i:
        s = 2.0 * math.sqrt(1.0 + a - e - i)
        q = ((h - f) / s, 0.25 * s, (b + d) / s, (c + g) / s)
    elif e > i:
        s = 2.0 * math.sqrt(1.0 + e - a - i)
        q = ((c - g) / s, (b + d) / s, 0.25 * s, (f + h) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + i - a - e)
        q = ((d - b) / s, (c + g) / s, (f + h) / s, 0.25 * s)
    n = math.sqrt(sum(x * x for x in q))
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def wxyz_along(u: FloatArray) -> tuple[float, float, float, float]:
    """A rotation taking local +X onto the direction of ``u``."""
    x, y, z = (float(t) for t in u)
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    hx, hy, hz = (0.0, 0.0, 1.0) if abs(z) < 0.9 else (1.0, 0.0, 0.0)
    vx, vy, vz = hy * z - hz * y, hz * x - hx * z, hx * y - hy * x  # helper x u
    m = math.sqrt(vx * vx + vy * vy + vz * vz)
    vx, vy, vz = vx / m, vy / m, vz / m
    w = (y * vz - z * vy, z * vx - x * vz, x * vy - y * vx)  # u x v
    return wxyz_of(np.array([[x, vx, w[0]], [y, vy, w[1]], [z, vz, w[2]]]))
