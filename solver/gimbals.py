"""Gimbal geometry: SMNB from gimbal angles (1969 eq 1), its inverse, and ARCTRIG.

The IMU's inner gimbal turns about stable-member (SM) Y, the middle about Z and
the outer about X.  ``SMNB = Q3(OGA) Q2(MGA) Q1(IGA)`` maps SM coordinates to
navigation-base (NB) coordinates; its rows are the NB axes in SM coordinates.

The inverse (gimbal angles of a matrix) is the 1969 note's eqs 13-16, which
extract the torquing angles of ``A = Q3(theta_X) Q2(theta_Z) Q1(theta_Y)``: the
two are the same extraction, used once on an SMNB and once on A1.

Angles are radians; gimbal triples are ``(..., 3)`` in the order (IGA, MGA, OGA).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .checks import as_float_array

FloatArray = npt.NDArray[np.float64]

ARCTRIG_SWITCH = 0.7072
"""|S| at which ARCTRIG switches from ARSIN to ARCOS (a shade above sqrt(2)/2)."""


def q1(iga: npt.ArrayLike) -> FloatArray:
    """Eq 1a: rotation of the inner gimbal about SM Y, shape ``(..., 3, 3)``."""
    c, s = np.cos(iga), np.sin(iga)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([c, z, -s], -1), np.stack([z, o, z], -1), np.stack([s, z, c], -1)], -2
    )


def q2(mga: npt.ArrayLike) -> FloatArray:
    """Eq 1b: rotation of the middle gimbal about Z, shape ``(..., 3, 3)``."""
    c, s = np.cos(mga), np.sin(mga)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([c, s, z], -1), np.stack([-s, c, z], -1), np.stack([z, z, o], -1)], -2
    )


def q3(oga: npt.ArrayLike) -> FloatArray:
    """Eq 1c: rotation of the outer gimbal about X, shape ``(..., 3, 3)``."""
    c, s = np.cos(oga), np.sin(oga)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([o, z, z], -1), np.stack([z, c, s], -1), np.stack([z, -s, c], -1)], -2
    )


def smnb_components(iga: FloatArray, mga: FloatArray, oga: FloatArray) -> FloatArray:
    """Eq 1d, ``Q3 Q2 Q1`` multiplied out, component-major: shape ``(3, 3, *iga.shape)``.

    ``out[i, j]`` is element (i+1, j+1) of SMNB.  Multiplying out saves the
    zero products of the three sparse factors; tests pin it to ``q3 @ q2 @ q1``.
    """
    g = np.stack([iga, mga, oga])
    return smnb_from_trig(np.sin(g), np.cos(g))


def smnb_from_trig(sin: FloatArray, cos: FloatArray) -> FloatArray:
    """Eq 1d from the sines and cosines of (IGA, MGA, OGA), each of shape ``(3, ...)``.

    The kernels take the sine and cosine of every reading in one call each.
    """
    si, sm, so = sin
    ci, cm, co = cos
    # Q2 Q1 = [[cm ci, sm, -cm si], [-sm ci, cm, sm si], [si, 0, ci]]; Q3 mixes rows 2 and 3.
    smci, smsi = sm * ci, sm * si
    out = np.empty((3, 3, *np.shape(si)))
    out[0, 0] = cm * ci
    out[0, 1] = sm
    out[0, 2] = -cm * si
    out[1, 0] = so * si - co * smci
    out[1, 1] = co * cm
    out[1, 2] = co * smsi + so * ci
    out[2, 0] = so * smci + co * si
    out[2, 1] = -so * cm
    out[2, 2] = co * ci - so * smsi
    return out


def smnb(gimbals: npt.ArrayLike) -> FloatArray:
    """SM-to-NB matrix of gimbal angles (1969 eq 1).

    Parameters
    ----------
    gimbals : array_like, shape (..., 3)
        (IGA, MGA, OGA) in radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``Q3(OGA) Q2(MGA) Q1(IGA)``; equal to scipy's
        ``Rotation.from_euler('YZX', [IGA, MGA, OGA]).as_matrix().T``.
    """
    g = as_float_array("gimbals", gimbals, (3,), "(IGA, MGA, OGA) in radians")
    return np.moveaxis(smnb_components(g[..., 0], g[..., 1], g[..., 2]), (0, 1), (-2, -1))


def arctrig(s: npt.ArrayLike, c: npt.ArrayLike) -> FloatArray:
    """The 1969 note's FUNCTION ARCTRIG [S, C], transcribed branch for branch.

    For ``|S| >= 0.7072`` it returns ``SIGN(1, S) * ARCOS(C)``; otherwise
    ``ARSIN(S)``, moved to the far side (``SIGN(1,S)*pi - ARSIN(S)``) when C < 0.
    Each branch uses the inverse function that is well conditioned there.
    Wherever ``S^2 + C^2 = 1`` this is ``atan2(S, C)``, except that S = -0
    gives +pi where atan2 gives -pi (Fortran's SIGN(1, -0.) is +1).  Output in
    [-pi, pi] radians (the ends by rounding only), broadcast shape of the inputs.
    """
    s = np.asarray(s, dtype=np.float64)
    c = np.asarray(c, dtype=np.float64)
    s, c = np.broadcast_arrays(s, c)
    sign = np.where(s >= 0.0, 1.0, -1.0)  # Fortran SIGN(1, S); +1 for S = 0
    use_acos = np.abs(s) >= ARCTRIG_SWITCH
    use_asin = ~use_acos
    out = np.empty(s.shape)
    # `where=` keeps each inverse function to its own branch: no domain warnings.
    np.arccos(c, out=out, where=use_acos)
    np.multiply(sign, out, out=out, where=use_acos)
    np.arcsin(s, out=out, where=use_asin)
    np.subtract(sign * np.pi, out, out=out, where=use_asin & (c < 0.0))
    return out[()]


def extract_yzx(
    a11: FloatArray,
    a12: FloatArray,
    a13: FloatArray,
    a21: FloatArray,
    a23: FloatArray,
    a31: FloatArray,
    a33: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """1969 eqs 13-16 (= 1972 eqs 12-15) on the elements of A = Q3(x) Q2(z) Q1(y).

    Returns ``(y, z, x, cos_z)``: the inner (Y), middle (Z) and outer (X) angles
    in radians, and ``|[-A13, 0, A11]|`` = cos of the middle angle, which is the
    norm that eq 13 divides by (the caller decides when it is too small).
    Y and X are in (-pi, pi], Z in [-pi/2, pi/2].
    """
    cos_z = np.hypot(a13, a11)
    # Eq 13: Z'_D = Unit[-A(1,3), 0, A(1,1)].  At exactly cos_z = 0 only y + x (or y - x)
    # is defined; Z'_D = (0, 0, 1) then puts all of it in x.  Near 0 is the caller's error.
    lock = cos_z == 0.0
    inv = 1.0 / np.where(lock, 1.0, cos_z)
    zd1 = -a13 * inv
    zd3 = np.where(lock, 1.0, a11 * inv)
    y = arctrig(zd1, zd3)  # eq 14
    z = arctrig(a12, zd3 * a11 - zd1 * a13)  # eq 15
    x = arctrig(zd1 * a21 + zd3 * a23, zd1 * a31 + zd3 * a33)  # eq 16
    return y, z, x, cos_z


def gimbals_from_smnb(m: npt.ArrayLike) -> FloatArray:
    """Gimbal angles of an SM-to-NB matrix: the inverse of :func:`smnb`.

    Parameters
    ----------
    m : array_like, shape (..., 3, 3)
        A rotation matrix (SM to NB).

    Returns
    -------
    ndarray, shape (..., 3)
        (IGA, MGA, OGA) in radians, IGA and OGA in [0, 2 pi), MGA in
        [-pi/2, pi/2].  At MGA = +-90 deg (gimbal lock) only IGA -+ OGA is
        determined; OGA is then reported as the whole of it.
    """
    a = as_float_array("m", m, (3, 3), "a rotation matrix")
    i, mid, o, _ = extract_yzx(
        a[..., 0, 0],
        a[..., 0, 1],
        a[..., 0, 2],
        a[..., 1, 0],
        a[..., 1, 2],
        a[..., 2, 0],
        a[..., 2, 2],
    )
    return np.stack([np.mod(i, 2 * np.pi), mid, np.mod(o, 2 * np.pi)], axis=-1)
