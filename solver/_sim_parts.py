"""The pieces of the fast, component-major simulation the studies draw their cases with
(:mod:`solver._pipeline`): rotations of quaternions and vectors, the docking, the
maneuvers between attitudes, and gimbal readings of both vehicles.  :mod:`solver.simulate`
stays the plain, independent ground truth the tests hold these to."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import _components as c
from .units import CDU_COUNT, DEG

FloatArray = npt.NDArray[np.float64]


TWO_PI = 2.0 * np.pi
OGA_OFFSET = 300.0 * DEG


def quaternion_rotations(q: FloatArray) -> FloatArray:
    """Rotation matrices ``(3, 3, m)`` of Gaussian quaternions ``(4, m)`` (w, x, y, z), as
    :func:`solver.rotations.random_rotations` builds them (normalized first)."""
    norm = np.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    w, x, y, z = q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm
    out = np.empty((3, 3, q.shape[-1]))
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    out[0, 0] = 1.0 - 2.0 * (yy + zz)
    out[0, 1] = 2.0 * (xy - wz)
    out[0, 2] = 2.0 * (xz + wy)
    out[1, 0] = 2.0 * (xy + wz)
    out[1, 1] = 1.0 - 2.0 * (xx + zz)
    out[1, 2] = 2.0 * (yz - wx)
    out[2, 0] = 2.0 * (xz - wy)
    out[2, 1] = 2.0 * (yz + wx)
    out[2, 2] = 1.0 - 2.0 * (xx + yy)
    return out


def unit_rows(v: FloatArray) -> FloatArray:
    """``v / |v|`` for ``(3, m)`` vectors."""
    return v * (1.0 / np.sqrt(c.dot(v, v)))


def turn(
    v: FloatArray, u: FloatArray, cos: FloatArray | float, sin: FloatArray | float
) -> FloatArray:
    """Vectors ``v`` (3, m) turned about unit axes ``u`` (3, m) by the angle of (cos, sin),
    right-handed (Rodrigues): ``cos v + sin u x v + (1 - cos)(u . v) u``."""
    k = (1.0 - cos) * c.dot(u, v)
    out = c.cross(u, v)
    out *= sin
    out += cos * v
    out += k * u
    return out


def rotation_matrices(v: FloatArray) -> FloatArray:
    """Active rotation matrices ``(3, 3, m)`` of rotation vectors ``(3, m)`` (Rodrigues, with
    the series of :func:`solver.rotations.rotation_from_vector` for tiny angles)."""
    sq = c.dot(v, v)
    angle = np.sqrt(sq)
    small = angle < 1e-8
    safe = np.where(small, 1.0, angle)
    a = np.where(small, 1.0 - sq / 6.0, np.sin(angle) / safe)
    b = np.where(small, 0.5 - sq / 24.0, (1.0 - np.cos(angle)) / (safe * safe))
    x, y, z = v
    out = np.empty((3, 3, v.shape[-1]))
    out[0, 0] = 1.0 - b * (y * y + z * z)
    out[1, 1] = 1.0 - b * (x * x + z * z)
    out[2, 2] = 1.0 - b * (x * x + y * y)
    bxy, bxz, byz = b * x * y, b * x * z, b * y * z
    ax, ay, az = a * x, a * y, a * z
    out[0, 1], out[1, 0] = bxy - az, bxy + az
    out[0, 2], out[2, 0] = bxz + ay, bxz - ay
    out[1, 2], out[2, 1] = byz - ax, byz + ax
    return out


def docking_matrices(mis: FloatArray | None, index: FloatArray) -> FloatArray:
    """CSM NB to LM NB, ``Mis^T N`` ``(3, 3, m)``: the nominal docking
    ``N = Q_X(roll) diag(-1, 1, -1)``, ``roll = -(300 deg + index)``, turned by the
    misalignment rotation vector ``mis`` (3, m) in LM NB axes (None: no misalignment)."""
    roll = -(OGA_OFFSET + index)
    cr, sr = np.cos(roll), np.sin(roll)
    # N = [[-1, 0, 0], [0, cr, sr], [0, sr, -cr]].
    m = index.shape[-1]
    out = np.empty((3, 3, m))
    if mis is None:
        out[0] = 0.0
        out[0, 0] = -1.0
        out[1, 0] = out[2, 0] = 0.0
        out[1, 1], out[1, 2], out[2, 1], out[2, 2] = cr, sr, sr, -cr
        return out
    t = rotation_matrices(mis)  # D[i, j] = sum_k Mis[k, i] N[k, j]
    for i in range(3):
        out[i, 0] = -t[0, i]
        out[i, 1] = cr * t[1, i] + sr * t[2, i]
        out[i, 2] = sr * t[1, i] - cr * t[2, i]
    return out


def wrap_turn(x: FloatArray, checked: bool = True) -> None:
    """``x = np.mod(x, 2 pi)`` in place, the same numbers, without np.mod's cost.

    For -2 pi < x < 4 pi, np.mod gives ``x + 2 pi`` below 0 (fmod returns x, then the
    divisor is added), ``x - 2 pi`` from 2 pi on (exact, by Sterbenz) and ``x`` between,
    with -0 made +0; so does this.  ``checked=False`` asserts the range (atan2's output,
    or that rounded to whole counts).
    """
    if checked and x.size and not (-TWO_PI < x.min() and x.max() < 2 * TWO_PI):
        np.mod(x, TWO_PI, out=x)
        return
    high = x >= TWO_PI  # before the low end moves: x + 2 pi may round to 2 pi itself
    x += (x < 0.0) * TWO_PI
    x -= high * TWO_PI


def read_gimbals(
    pairs: list[tuple[FloatArray, FloatArray]],
    noise: FloatArray | None,
    quantize: bool,
) -> FloatArray:
    """Gimbal readings ``(3, L, m)`` (IGA, MGA, OGA) of L (attitude, REFSMMAT) pairs, each
    ``(3, 3, m)``: ``SMNB = B REFSMMAT^T``, read back as the simulator does,
    ``MGA = atan2(S12, |(S11, S13)|)``, ``IGA = atan2(-S13, S11)``, ``OGA = atan2(-S32, S22)``;
    IGA, OGA in [0, 2 pi); then the noise ``(3, L, m)`` added, rounding to whole CDU counts,
    and IGA, OGA in [0, 2 pi) again.
    """
    m = pairs[0][0].shape[-1]
    e = np.empty((5, len(pairs), m))
    # S[i, q] = B[i] . R[q] for (i, q) = (1, 1), (1, 2), (1, 3), (2, 2), (3, 2): row 1 and
    # S22, S32.  The five of a reading in one pass each (long passes share two cores
    # better: every numpy call holds the GIL for its overhead).
    rows_b, rows_r = [0, 0, 0, 1, 2], [0, 1, 2, 1, 1]
    picked: dict[int, FloatArray] = {}
    tmp = np.empty((5, m))
    for j, (b, r) in enumerate(pairs):
        bs = b[rows_b]
        rs = picked.get(id(r))
        if rs is None:
            rs = picked[id(r)] = r[rows_r]
        o = e[:, j]
        np.multiply(bs[:, 0], rs[:, 0], out=o)
        o += np.multiply(bs[:, 1], rs[:, 1], out=tmp)
        o += np.multiply(bs[:, 2], rs[:, 2], out=tmp)
    g = np.empty((3, len(pairs), m))
    h = np.multiply(e[0], e[0])
    h += e[2] * e[2]
    np.sqrt(h, out=h)
    np.arctan2(e[1], h, out=g[1])
    np.negative(e[2], out=e[2])
    np.arctan2(e[2], e[0], out=g[0])
    np.negative(e[4], out=e[4])
    np.arctan2(e[4], e[3], out=g[2])
    # IGA and OGA in [0, 2 pi) before the noise and the rounding too, as the simulator's
    # gimbal_angles reads them: a count is rounded from the same number.
    wrap_turn(g[0], checked=False)
    wrap_turn(g[2], checked=False)
    if noise is not None:
        g += noise
    if quantize:
        g /= CDU_COUNT
        np.round(g, out=g)
        g *= CDU_COUNT
    wrap_turn(g[0], checked=noise is not None)
    wrap_turn(g[2], checked=noise is not None)
    return g


def attitudes_along(
    start: FloatArray, turns: list[tuple[FloatArray, float, float]]
) -> list[FloatArray]:
    """Attitudes of the maneuver ``B_{j+1} = B_j Rot(u_j, phi_j)^T``: each row of B (a body
    axis in inertial space) turned actively about the inertial axis."""
    out = [start]
    for u, cos, sin in turns:
        b = out[-1]
        nxt = np.empty_like(b)
        for i in range(3):
            nxt[i] = turn(b[i], u, cos, sin)
        out.append(nxt)
    return out


def read_docked(
    csm_attitudes: list[FloatArray],
    dock: FloatArray,
    refsmmat_csm: FloatArray,
    refsmmat_lm: FloatArray,
    noise: FloatArray | None,
    quantize: bool,
    flex: list[FloatArray] | None = None,
) -> FloatArray:
    """Both vehicles' gimbal readings ``(3, 2k, m)`` (the CSM's k, then the LM's) at the
    CSM navigation-base attitudes ``B_j`` ``(3, 3, m)``: the one docked simulation the
    accuracy study and the dispersion study draw their cases through.

    The LM's navigation base is ``N B_j`` (``dock`` is N ``(3, 3, m)``), turned further by
    the tunnel flex rotation vector ``flex[j]`` ``(3, m)`` if given (``Rot(flex)^T N B_j``);
    each vehicle reads its own platform (``refsmmat_csm``, ``refsmmat_lm``, ``(3, 3, m)``),
    with the reading noise ``(3, 2k, m)`` and CDU rounding of :func:`read_gimbals`.
    """
    lm_attitudes = [c.times(dock, b) for b in csm_attitudes]
    if flex is not None:
        lm_attitudes = [
            c.transpose_times(rotation_matrices(f), b)
            for f, b in zip(flex, lm_attitudes, strict=True)
        ]
    pairs = [(b, refsmmat_csm) for b in csm_attitudes] + [(b, refsmmat_lm) for b in lm_attitudes]
    return read_gimbals(pairs, noise, quantize)
