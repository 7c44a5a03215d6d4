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
from .gimbals import smnb
from .rotations import rotation_angle

FloatArray = npt.NDArray[np.float64]


def torquing_matrix(torquing: npt.ArrayLike) -> FloatArray:
    """``Q3(x) Q2(z) Q1(y)`` of torquing angles ``(..., 3)`` in the order (x, y, z), radians.

    Rows are the torqued platform's axes in the old platform's coordinates.
    """
    t = as_float_array("torquing", torquing, (3,), "(theta_X, theta_Y, theta_Z) in radians")
    return smnb(t[..., [1, 2, 0]])  # the gimbal order (inner Y, middle Z, outer X)


def torque_platform(refsmmat: npt.ArrayLike, torquing: npt.ArrayLike) -> FloatArray:
    """The REFSMMAT after torquing: ``torquing_matrix(torquing) @ refsmmat``, ``(..., 3, 3)``."""
    r = rotation_input("refsmmat", refsmmat, "a rotation matrix, inertial to SM")
    t = torquing_matrix(torquing)
    batch_shape([("refsmmat", r, 2), ("torquing", t, 2)])
    with np.errstate(invalid="ignore"):  # NaN of refused cases (inf * 0 is NaN too)
        return t @ r


def platform_error(refsmmat: npt.ArrayLike, refsmmat_desired: npt.ArrayLike) -> FloatArray:
    """Angle in radians ``(...)`` of the rotation between two platform orientations."""
    a = rotation_input("refsmmat", refsmmat, "a rotation matrix, inertial to SM")
    b = rotation_input("refsmmat_desired", refsmmat_desired, "a rotation matrix")
    batch_shape([("refsmmat", a, 2), ("refsmmat_desired", b, 2)])
    with np.errstate(invalid="ignore"):  # NaN of refused cases (inf * 0 is NaN too)
        return rotation_angle(a @ np.swapaxes(b, -1, -2))
