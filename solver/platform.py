"""Torquing a platform and measuring how far it is from where it should be.

``REFSMMAT_new = Q3(theta_X) Q2(theta_Z) Q1(theta_Y) REFSMMAT_old``: the platform
turns Y first, then Z, then X, each a right-handed rotation about its own gyro
axis (the 1969 note's order; the 1972 document's section 4.4).

NaN (or inf) in an input gives NaN in the output, without a warning: the NaN
torquing angles of a case refused with ``on_invalid="nan"`` carry through to a NaN
platform and a NaN error.  A finite matrix that is not a rotation is refused.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .checks import as_float_array, batch_shape, rotation_input
from .gimbals import smnb, smnb_of
from .rotations import rotation_angle

FloatArray = npt.NDArray[np.float64]


def torquing_matrix(torquing: npt.ArrayLike) -> FloatArray:
    """``Q3(x) Q2(z) Q1(y)`` of torquing angles ``(..., 3)`` in the order (x, y, z), radians.

    Rows are the torqued platform's axes in the old platform's coordinates.

    Parameters
    ----------
    torquing : array_like of float, shape (..., 3)
        The gyro torquing angles (theta_X, theta_Y, theta_Z) in radians, applied Y, then Z,
        then X.

    Returns
    -------
    ndarray of float64, shape (..., 3, 3)
        ``Q3(x) Q2(z) Q1(y)``.

    Raises
    ------
    ValueError
        ``torquing`` is not a real array of shape ``(..., 3)``.

    See Also
    --------
    torque_platform : This matrix applied to a REFSMMAT.
    platform_error : The angle of a rotation such as this one.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> t = np.radians([1.0, 2.0, 3.0])  # (x, y, z)
    >>> m = solver.torquing_matrix(t)
    >>> bool(np.allclose(m, solver.q3(t[0]) @ solver.q2(t[2]) @ solver.q1(t[1])))
    True
    >>> print(f"{np.degrees(solver.platform_error(m, np.eye(3))):.4f} deg")
    3.7555 deg
    """
    t = as_float_array("torquing", torquing, (3,), "(theta_X, theta_Y, theta_Z) in radians")
    return smnb(t[..., [1, 2, 0]])  # the gimbal order (inner Y, middle Z, outer X)


def torque_platform(refsmmat: npt.ArrayLike, torquing: npt.ArrayLike) -> FloatArray:
    """The REFSMMAT after torquing: ``torquing_matrix(torquing) @ refsmmat``, ``(..., 3, 3)``.

    Parameters
    ----------
    refsmmat : array_like of float, shape (..., 3, 3)
        The platform before torquing: a rotation matrix, inertial (reference) to stable
        member.
    torquing : array_like of float, shape (..., 3)
        The gyro torquing angles (theta_X, theta_Y, theta_Z) in radians, applied Y, Z, X.

    Returns
    -------
    ndarray of float64, shape (..., 3, 3)
        The REFSMMAT after torquing, the batch shapes broadcast together.

    Raises
    ------
    ValueError
        A shape that is not ``(..., 3, 3)`` or ``(..., 3)``, or batch shapes that do not
        broadcast.

    See Also
    --------
    torquing_matrix : The rotation it applies.
    platform_error : How far the torqued platform is from the desired one.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> from solver.rotations import rotation_from_vector
    >>> present = rotation_from_vector(np.radians([1.0, -2.0, 0.5]))
    >>> angles = sim.true_torquing_angles(present, np.eye(3))
    >>> print(solver.torque_platform(present, angles).round(12) + 0.0)
    [[1. 0. 0.]
     [0. 1. 0.]
     [0. 0. 1.]]
    """
    r = rotation_input("refsmmat", refsmmat, "a rotation matrix, inertial to SM")
    t = torquing_matrix(torquing)
    batch_shape([("refsmmat", r, 2), ("torquing", t, 2)])
    with np.errstate(invalid="ignore"):  # NaN of refused cases (inf * 0 is NaN too)
        return t @ r


def torqued(refsmmat: FloatArray, torquing: FloatArray) -> FloatArray:
    """:func:`torque_platform` without the checks, for a rotation ``(..., 3, 3)`` and finite
    float64 angles ``(..., 3)`` the caller made itself (the explorer's, each update)."""
    return smnb_of(torquing[..., [1, 2, 0]]) @ refsmmat


def platform_error(refsmmat: npt.ArrayLike, refsmmat_desired: npt.ArrayLike) -> FloatArray:
    """Angle in radians ``(...)`` of the rotation between two platform orientations.

    Parameters
    ----------
    refsmmat, refsmmat_desired : array_like of float, shape (..., 3, 3)
        Two platform orientations: rotation matrices, inertial to stable member (orthonormal
        to 1e-6, determinant +1). NaN matrices (a refused case's) give NaN.

    Returns
    -------
    ndarray of float64, shape (...)
        The angle in radians, in [0, pi], of ``refsmmat @ refsmmat_desired.T``.

    Raises
    ------
    ValueError
        A shape that is not ``(..., 3, 3)``, batch shapes that do not broadcast, or a finite
        matrix that is not a rotation.

    See Also
    --------
    torque_platform : The platform a set of torquing angles leaves.
    predicted_docked_error : The 1-sigma of this angle after the eigen vector method.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> a = solver.q3(np.radians(0.01))
    >>> print(f"{solver.platform_error(a, np.eye(3)) / solver.ARCSEC:.1f} arcsec")
    36.0 arcsec
    >>> print(solver.platform_error(np.full((3, 3), np.nan), np.eye(3)))  # a refused case's NaN
    nan
    """
    a = rotation_input("refsmmat", refsmmat, "a rotation matrix, inertial to SM")
    b = rotation_input("refsmmat_desired", refsmmat_desired, "a rotation matrix")
    batch_shape([("refsmmat", a, 2), ("refsmmat_desired", b, 2)])
    with np.errstate(invalid="ignore"):  # NaN of refused cases (inf * 0 is NaN too)
        return error_between(a, b)


def error_between(refsmmat: FloatArray, refsmmat_desired: FloatArray) -> FloatArray:
    """:func:`platform_error` without the checks, for finite rotations ``(..., 3, 3)`` the
    caller made itself."""
    return rotation_angle(refsmmat @ np.swapaxes(refsmmat_desired, -1, -2))
