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

from .cdu_trig import COUNTS as COUNTS
from .cdu_trig import TWO_PI_PARTS as TWO_PI_PARTS
from .cdu_trig import count_sin_cos as count_sin_cos
from .cdu_trig import count_table as count_table
from .cdu_trig import sin_cos as sin_cos
from .checks import as_float_array, batch_shape, rotation_input

FloatArray = npt.NDArray[np.float64]

ARCTRIG_SWITCH = 0.7072
"""|S| at which ARCTRIG switches from ARSIN to ARCOS (a shade above sqrt(2)/2)."""


def _trig(name: str, angle: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
    """``cos``, ``sin`` of an angle array for Q1-Q3: NaN for NaN or inf, without a warning."""
    a = as_float_array(name, angle, (), "an angle in radians")
    with np.errstate(invalid="ignore"):
        return np.cos(a), np.sin(a)


def q1(iga: npt.ArrayLike) -> FloatArray:
    """Eq 1a: rotation of the inner gimbal about SM Y, shape ``(..., 3, 3)``.

    Parameters
    ----------
    iga : array_like of float, shape (...)
        The IGA in radians; any real dtype, NaN or inf gives NaN (no warning).

    Returns
    -------
    ndarray of float64, shape (..., 3, 3)
        The rotation about SM Y (the inner gimbal's axis) by ``iga`` (eq 1a).

    Raises
    ------
    ValueError
        ``iga`` is not an array of real numbers (a string or a complex number, say).

    See Also
    --------
    q2, q3 : The other two gimbals' rotations.
    smnb : Their product, the SM-to-NB matrix (eq 1).

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> print(solver.q1(np.radians(90.0)).round(6) + 0.0)  # about SM Y
    [[ 0.  0. -1.]
     [ 0.  1.  0.]
     [ 1.  0.  0.]]
    >>> solver.q1(np.zeros(5)).shape
    (5, 3, 3)
    """
    c, s = _trig("iga", iga)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([c, z, -s], -1), np.stack([z, o, z], -1), np.stack([s, z, c], -1)], -2
    )


def q2(mga: npt.ArrayLike) -> FloatArray:
    """Eq 1b: rotation of the middle gimbal about Z, shape ``(..., 3, 3)``.

    Parameters
    ----------
    mga : array_like of float, shape (...)
        The MGA in radians; any real dtype, NaN or inf gives NaN (no warning).

    Returns
    -------
    ndarray of float64, shape (..., 3, 3)
        The rotation about Z (the middle gimbal's axis) by ``mga`` (eq 1b).

    Raises
    ------
    ValueError
        ``mga`` is not an array of real numbers (a string or a complex number, say).

    See Also
    --------
    q1, q3 : The other two gimbals' rotations.
    smnb : Their product, the SM-to-NB matrix (eq 1).

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> print(solver.q2(np.radians(90.0)).round(6) + 0.0)  # about Z
    [[ 0.  1.  0.]
     [-1.  0.  0.]
     [ 0.  0.  1.]]
    """
    c, s = _trig("mga", mga)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([c, s, z], -1), np.stack([-s, c, z], -1), np.stack([z, z, o], -1)], -2
    )


def q3(oga: npt.ArrayLike) -> FloatArray:
    """Eq 1c: rotation of the outer gimbal about X, shape ``(..., 3, 3)``.

    Parameters
    ----------
    oga : array_like of float, shape (...)
        The OGA in radians; any real dtype, NaN or inf gives NaN (no warning).

    Returns
    -------
    ndarray of float64, shape (..., 3, 3)
        The rotation about X (the outer gimbal's axis) by ``oga`` (eq 1c).

    Raises
    ------
    ValueError
        ``oga`` is not an array of real numbers (a string or a complex number, say).

    See Also
    --------
    q1, q2 : The other two gimbals' rotations.
    smnb : Their product, the SM-to-NB matrix (eq 1).

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> print(solver.q3(np.radians(90.0)).round(6) + 0.0)  # about X
    [[ 1.  0.  0.]
     [ 0.  0.  1.]
     [ 0. -1.  0.]]
    """
    c, s = _trig("oga", oga)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack(
        [np.stack([o, z, z], -1), np.stack([z, c, s], -1), np.stack([z, -s, c], -1)], -2
    )


def smnb_components(iga: FloatArray, mga: FloatArray, oga: FloatArray) -> FloatArray:
    """Eq 1d, ``Q3 Q2 Q1`` multiplied out, component-major: shape ``(3, 3, *iga.shape)``.

    ``out[i, j]`` is element (i+1, j+1) of SMNB.  Multiplying out saves the
    zero products of the three sparse factors; tests pin it to ``q3 @ q2 @ q1``.
    """
    return smnb_from_trig(*sin_cos(np.stack([iga, mga, oga])))


def smnb_from_trig(sin: FloatArray, cos: FloatArray) -> FloatArray:
    """Eq 1d from the sines and cosines of (IGA, MGA, OGA), each of shape ``(3, ...)``.

    The kernels take the sine and cosine of every reading in one call each.
    """
    si, sm, so = sin
    ci, cm, co = cos
    # Q2 Q1 = [[cm ci, sm, -cm si], [-sm ci, cm, sm si], [si, 0, ci]]; Q3 mixes rows 2 and 3.
    # Written into the output in place: each element is one or two passes over the batch.
    out = np.empty((3, 3, *np.shape(si)))
    smci, smsi = sm * ci, sm * si
    tmp = np.empty(np.shape(si))
    np.multiply(cm, ci, out=out[0, 0])
    out[0, 1] = sm
    np.multiply(cm, si, out=out[0, 2])
    np.negative(out[0, 2], out=out[0, 2])
    np.multiply(so, si, out=out[1, 0])
    np.subtract(out[1, 0], np.multiply(co, smci, out=tmp), out=out[1, 0])
    np.multiply(co, cm, out=out[1, 1])
    np.multiply(co, smsi, out=out[1, 2])
    np.add(out[1, 2], np.multiply(so, ci, out=tmp), out=out[1, 2])
    np.multiply(so, smci, out=out[2, 0])
    np.add(out[2, 0], np.multiply(co, si, out=tmp), out=out[2, 0])
    np.multiply(so, cm, out=out[2, 1])
    np.negative(out[2, 1], out=out[2, 1])
    np.multiply(co, ci, out=out[2, 2])
    np.subtract(out[2, 2], np.multiply(so, smsi, out=tmp), out=out[2, 2])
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
        ``Rotation.from_euler('YZX', [IGA, MGA, OGA]).as_matrix().T``.  NaN or inf
        angles give NaN (no warning): a refused case's NaN carries through.

    Raises
    ------
    ValueError
        ``gimbals`` is not a real array of shape ``(..., 3)``.

    See Also
    --------
    gimbals_from_smnb : Its inverse.
    q1, q2, q3 : The three gimbals' rotations it multiplies.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> g = np.radians([30.0, 20.0, 10.0])  # (IGA, MGA, OGA)
    >>> m = solver.smnb(g)
    >>> bool(np.allclose(m, solver.q3(g[2]) @ solver.q2(g[1]) @ solver.q1(g[0])))
    True
    >>> print(m.round(4) + 0.0)
    [[ 0.8138  0.342  -0.4698]
     [-0.2049  0.9254  0.3188]
     [ 0.5438 -0.1632  0.8232]]
    """
    g = as_float_array("gimbals", gimbals, (3,), "(IGA, MGA, OGA) in radians")
    with np.errstate(invalid="ignore", over="ignore"):  # NaN or inf in, NaN out
        return smnb_of(g)


def smnb_of(g: FloatArray) -> FloatArray:
    """:func:`smnb` without the check, for finite float64 angles ``(..., 3)`` the caller
    made itself (NaN or inf would warn here)."""
    flat = g.reshape(-1, 3)
    m = smnb_components(flat[:, 0], flat[:, 1], flat[:, 2])
    return np.moveaxis(m, -1, 0).reshape((*g.shape[:-1], 3, 3))


def arctrig(s: npt.ArrayLike, c: npt.ArrayLike) -> FloatArray:
    """:func:`_arctrig` for any input: NaN or inf give NaN without a warning.

    Parameters
    ----------
    s, c : array_like of float, shape (...)
        A sine and a cosine (or any two numbers proportional to them: only their ratio and
        signs count), broadcast together.

    Returns
    -------
    ndarray of float64, shape (...)
        The angle in radians in (-pi, pi] whose sine and cosine have the signs and ratio of
        ``s`` and ``c``; NaN where either is NaN or inf.

    Raises
    ------
    ValueError
        ``s`` or ``c`` is not an array of real numbers, or their shapes do not broadcast.

    See Also
    --------
    gimbals_from_smnb : Uses it to read the gimbal angles off a matrix.
    numpy.arctan2 : The same angle, with a RuntimeWarning on invalid input.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> a = np.radians([30.0, 150.0, -120.0])
    >>> print(np.degrees(solver.arctrig(np.sin(a), np.cos(a))).round(6))
    [  30.  150. -120.]
    >>> print(solver.arctrig(np.nan, 1.0))  # NaN in, NaN out, no warning
    nan
    """
    s_arr = as_float_array("s", s, (), "a sine")
    c_arr = as_float_array("c", c, (), "a cosine")
    batch_shape([("s", s_arr, 0), ("c", c_arr, 0)])
    with np.errstate(invalid="ignore"):
        return _arctrig(s_arr, c_arr)


def _arctrig(s: FloatArray, c: FloatArray) -> FloatArray:
    """The 1969 note's FUNCTION ARCTRIG [S, C], branch for branch.

    For ``|S| >= 0.7072`` it returns ``SIGN(1, S) * ARCOS(C)``; otherwise
    ``ARSIN(S)``, moved to the far side (``SIGN(1, S) * pi - ARSIN(S)``) when
    C < 0.  Each branch uses the inverse function that is well conditioned
    there.  On the ARCOS branch |C| < 0.7072, where ``ARCOS(C) = pi/2 - ARSIN(C)``
    holds to rounding (no cancellation), so one inverse-sine pass over the
    batch serves both branches; ``tests/test_gimbals.py`` checks this against a
    literal transcription with ARCOS.  Wherever ``S^2 + C^2 = 1`` the result is
    ``atan2(S, C)``, except that S = -0 gives +pi where atan2 gives -pi
    (Fortran's SIGN(1, -0.) is +1).  Output in [-pi, pi] radians (the ends by
    rounding only), broadcast shape of the inputs.
    """
    # Branch choices as 0/1 factors: x * 1 and x * 0 are exact, and this is several
    # times faster than np.where on a batch.
    acos = (np.abs(s) >= ARCTRIG_SWITCH).astype(np.float64)  # IF (SP - 0.7072) 1, 2, 2
    asin = 1.0 - acos
    r = np.arcsin(np.clip(acos * c + asin * s, -1.0, 1.0))
    sign = 2.0 * (s >= 0.0) - 1.0  # Fortran SIGN(1, S); +1 for S = 0
    far = asin * (c < 0.0)  # IF (C) 4, 3, 3 on the ARSIN branch
    # 2: X * ARCOS[C] = X (pi/2 - ARSIN[C]);  1: ARSIN[S];  4: X * pi - ARSIN[S].
    out = acos * (sign * (0.5 * np.pi - r)) + (asin - far) * r + far * (sign * np.pi - r)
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
    cos_z = np.sqrt(a13 * a13 + a11 * a11)  # |[-A13, 0, A11]|; hypot is ten times slower
    # Eq 13: Z'_D = Unit[-A(1,3), 0, A(1,1)].  At exactly cos_z = 0 only y + x (or y - x)
    # is defined; Z'_D = (0, 0, 1) then puts all of it in x.  Near 0 is the caller's error.
    inv = 1.0 / np.maximum(cos_z, 1e-300)
    zd1 = -a13 * inv
    zd3 = a11 * inv + (cos_z == 0.0)  # at cos_z = 0, a11 = 0 and Z'_D = (0, 0, 1)
    # The sine and cosine arguments of eqs 14, 15 and 16, side by side, through one ARCTRIG.
    shape = np.broadcast_shapes(np.shape(a11), np.shape(a12), np.shape(a21), np.shape(a31))
    sc = np.empty((2, 3, *shape))
    sc[0, 0], sc[1, 0] = zd1, zd3  # eq 14
    sc[0, 1] = a12  # eq 15
    np.subtract(zd3 * a11, zd1 * a13, out=sc[1, 1])
    np.add(zd1 * a21, zd3 * a23, out=sc[0, 2])  # eq 16
    np.add(zd1 * a31, zd3 * a33, out=sc[1, 2])
    y, z, x = _arctrig(sc[0], sc[1])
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
        determined; OGA is then reported as the whole of it.  A NaN matrix gives NaN;
        a finite one that is not a rotation to 1e-6 is refused.

    Raises
    ------
    ValueError
        ``m`` is not a real array of shape ``(..., 3, 3)``, or a finite matrix is not a
        rotation to 1e-6.

    See Also
    --------
    smnb : Its inverse: the matrix of the gimbal angles.
    arctrig : How each angle is read off two of the matrix's elements.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> g = np.radians([[30.0, 20.0, 10.0], [350.0, -45.0, 200.0]])  # a batch of two
    >>> print(np.degrees(solver.gimbals_from_smnb(solver.smnb(g))).round(6))
    [[ 30.  20.  10.]
     [350. -45. 200.]]
    """
    a = rotation_input("m", m, "a rotation matrix")
    with np.errstate(invalid="ignore", over="ignore"):  # NaN or inf in, NaN out
        return gimbals_of(a)


def gimbals_of(m: FloatArray) -> FloatArray:
    """:func:`gimbals_from_smnb` without the checks, for rotations the caller built itself:
    ``(..., 3, 3)`` to ``(..., 3)``."""
    f = m.reshape(-1, 3, 3)
    i, mid, o, _ = extract_yzx(
        f[:, 0, 0], f[:, 0, 1], f[:, 0, 2], f[:, 1, 0], f[:, 1, 2], f[:, 2, 0], f[:, 2, 2]
    )
    out = np.stack([np.mod(i, 2 * np.pi), mid, np.mod(o, 2 * np.pi)], axis=-1)
    return out.reshape((*m.shape[:-2], 3))
