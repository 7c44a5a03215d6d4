"""The geometry of the ground truth (:mod:`solver.simulate`): the nominal docking, the gimbal
angles of a matrix, the true torquing angles, and the maneuvers between attitudes, each
written from the documents' equations independently of the methods."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .checks import (
    MAX_ANGLE,
    as_float_array,
    batch_shape,
    check_angle_range,
    check_nonnegative,
    nonfinite_cases,
    rotation_matrices,
    shown,
)
from .gimbals import smnb
from .rotations import rotation_about
from .units import DEG

FloatArray = npt.NDArray[np.float64]


X_AXIS = np.array([1.0, 0.0, 0.0])
Y_AXIS = np.array([0.0, 1.0, 0.0])
HALF_TURN_Y = rotation_about(Y_AXIS, np.pi)

ANGLE_LIMIT = MAX_ANGLE
"""Largest |angle| (radians) the simulator takes: :data:`solver.checks.MAX_ANGLE`, the bound
on every angle of the library and the commands (1,000,000 deg)."""
SIGMA_LIMIT = 1.0
"""Largest noise sigma (radians): a reading error of a radian is not noise."""


def checked_angles(name: str, value: object, tail: tuple[int | None, ...], form: str) -> FloatArray:
    """Finite angles in radians, |x| <= ANGLE_LIMIT, of trailing shape ``tail``."""
    arr = as_float_array(name, value, tail, form)
    nonfinite_cases(name, arr, len(tail), "raise")
    check_angle_range(name, arr)
    return arr


def checked_sigma(name: str, value: object) -> float:
    return check_nonnegative(
        name, value, f"a finite sigma >= 0 in radians (at most {SIGMA_LIMIT:g})", SIGMA_LIMIT
    )


def checked_rng(rng: object, why: str) -> np.random.Generator:
    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"Expected `rng` (a numpy Generator) {why}, got {shown(rng)}")
    return rng


def nominal_docking(docking_index: npt.ArrayLike = 0.0) -> FloatArray:
    """CSM NB to LM NB for nominal docking, ``(..., 3, 3)``.

    Built physically: a half turn about Y puts LM +X antiparallel to CSM +X
    (nose to nose), then a roll about X by ``-(300 deg + docking_index)``, the
    index as the crew read it in the tunnel.  With a common REFSMMAT this gives
    the flown relations ``IGA_LM = IGA_CSM + 180``, ``MGA_LM = -MGA_CSM``,
    ``OGA_LM = 300 + index - OGA_CSM`` (degrees; Apollo 13 and 17 coarse aligns).
    The 1968 memo 68-PA-T-134A writes ``300 - ring``: its ring angle is ``-index``.

    Parameters
    ----------
    docking_index : array_like of float, shape (...), default 0.0
        The docking index as the crew read it in the tunnel (the flown sign), radians.

    Returns
    -------
    ndarray of float64, shape (..., 3, 3)
        CSM navigation base to LM navigation base.

    Raises
    ------
    ValueError
        ``docking_index`` is not an array of finite real numbers.

    See Also
    --------
    solver.nominal_docking_matrix : The method's own ``D``, written independently.

    Examples
    --------
    >>> from solver import simulate as sim
    >>> d = sim.nominal_docking(0.0)  # CSM NB to LM NB
    >>> print((d @ [1.0, 0.0, 0.0]).round(12) + 0.0)  # CSM +X in LM axes: nose to nose
    [-1.  0.  0.]
    """
    return docking_of(
        checked_angles("docking_index", docking_index, (), "the docking index in radians")
    )


def docking_of(index: FloatArray) -> FloatArray:
    """:func:`nominal_docking` of a checked index."""
    roll = -(300.0 * DEG + index)
    return rotation_about(X_AXIS, roll) @ HALF_TURN_Y


def gimbal_angles(smnb_matrix: npt.ArrayLike) -> FloatArray:
    """Gimbal angles ``(..., 3)`` of SM-to-NB matrices, independently of eqs 13-16.

    From ``SMNB = Q3(o) Q2(m) Q1(i)``: ``m = atan2(S12, hypot(S11, S13))``,
    ``i = atan2(-S13, S11)``, ``o = atan2(-S32, S22)``.  IGA and OGA in [0, 2 pi).
    """
    return gimbals_of_matrix(
        rotation_matrices("smnb_matrix", smnb_matrix, "SM-to-NB rotation matrices")
    )


def gimbals_of_matrix(m: FloatArray) -> FloatArray:
    """:func:`gimbal_angles` of matrices built here from checked rotations (a product of
    rotations each orthonormal to 1e-6 may not be to 1e-6 itself: no second check)."""
    mga = np.arctan2(m[..., 0, 1], np.hypot(m[..., 0, 0], m[..., 0, 2]))
    iga = np.arctan2(-m[..., 0, 2], m[..., 0, 0])
    oga = np.arctan2(-m[..., 2, 1], m[..., 1, 1])
    return np.stack([np.mod(iga, 2 * np.pi), mga, np.mod(oga, 2 * np.pi)], axis=-1)


def true_torquing_angles(refsmmat: npt.ArrayLike, refsmmat_desired: npt.ArrayLike) -> FloatArray:
    """The exact torquing angles (x, y, z) that take ``refsmmat`` onto ``refsmmat_desired``.

    ``T = REFSMMAT_desired REFSMMAT^T = Q3(x) Q2(z) Q1(y)``, read like a gimbal triple.

    Parameters
    ----------
    refsmmat, refsmmat_desired : array_like of float, shape (..., 3, 3)
        The present and the desired platforms (inertial to SM rotations).

    Returns
    -------
    ndarray of float64, shape (..., 3)
        (theta_X, theta_Y, theta_Z) in radians, applied Y, then Z, then X.

    Raises
    ------
    ValueError
        A shape that is not ``(..., 3, 3)``, or a matrix that is not a rotation.

    See Also
    --------
    solver.torque_platform : Applies torquing angles to a platform.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> t = np.radians([0.5, -1.0, 2.0])  # (x, y, z)
    >>> print(np.degrees(sim.true_torquing_angles(np.eye(3), solver.torquing_matrix(t))).round(9))
    [ 0.5 -1.   2. ]
    """
    form = "inertial-to-SM rotation matrices"
    r = rotation_matrices("refsmmat", refsmmat, form)
    r_des = rotation_matrices("refsmmat_desired", refsmmat_desired, form)
    batch_shape([("refsmmat", r, 2), ("refsmmat_desired", r_des, 2)])
    return true_torquing_of(r, r_des)


def true_torquing_of(r: FloatArray, r_des: FloatArray) -> FloatArray:
    """:func:`true_torquing_angles` of checked rotations (their product is not checked
    again, as in :func:`gimbals_of_matrix`)."""
    t = r_des @ np.swapaxes(r, -1, -2)
    iga, mga, oga = np.moveaxis(gimbals_of_matrix(t), -1, 0)
    wrap = np.mod(np.stack([oga, iga, mga], axis=-1) + np.pi, 2 * np.pi) - np.pi
    return wrap


def nav_base_attitudes(gimbals: npt.ArrayLike, refsmmat: npt.ArrayLike) -> FloatArray:
    """Inertial-to-NB attitude ``B = SMNB(gimbals) REFSMMAT`` of a vehicle, ``(..., 3, 3)``."""
    g = checked_angles("gimbals", gimbals, (3,), "(IGA, MGA, OGA) in radians")
    r = rotation_matrices("refsmmat", refsmmat, "inertial-to-SM rotation matrices")
    batch_shape([("gimbals", g, 1), ("refsmmat", r, 2)])
    return smnb(g) @ r


def maneuver(start: npt.ArrayLike, axes: npt.ArrayLike, angles: npt.ArrayLike) -> FloatArray:
    """Attitudes of a stack that starts at ``start`` and turns about inertial axes in turn.

    Parameters
    ----------
    start : array_like of float, shape (..., 3, 3)
        Inertial-to-NB attitude at attitude 1.
    axes : array_like of float, shape (..., m, 3)
        Inertial axes of the m rotations (right-handed; only their direction counts).
    angles : array_like of float, shape (..., m)
        Their angles, radians.

    Returns
    -------
    ndarray of float64, shape (..., m + 1, 3, 3)
        Attitudes 1 to m + 1: ``B_{j+1} = B_j Rot(axis_j, angle_j)^T``.

    Raises
    ------
    ValueError
        A shape that is not the one named above, a zero axis, or not one angle per axis.

    See Also
    --------
    simulate_docked : The readings at these attitudes.
    axes_at_angle : Random axis pairs at a chosen angle.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> att = sim.maneuver(np.eye(3), [[0.0, 0.0, 1.0]], [np.radians(90.0)])
    >>> print(att.shape, f"{np.degrees(solver.platform_error(att[0], att[1])):.1f} deg apart")
    (2, 3, 3) 90.0 deg apart
    """
    b = rotation_matrices("start", start, "an inertial-to-NB rotation matrix")
    ax = as_float_array("axes", axes, (None, 3), "the inertial unit axes of the m rotations")
    nonfinite_cases("axes", ax, 2, "raise")
    with np.errstate(all="ignore"):  # huge or tiny axes: only their direction counts
        length = np.linalg.norm(ax / np.abs(ax).max(axis=-1, keepdims=True), axis=-1)
    if ax.size and not (length > 0).all():
        raise ValueError(
            "Expected `axes` to be nonzero vectors (only their direction counts), got a zero axis"
        )
    ang = checked_angles("angles", angles, (None,), "the m rotation angles in radians")
    if ang.shape[-1] != ax.shape[-2]:
        raise ValueError(
            f"Expected `angles` to have one angle per axis ({ax.shape[-2]}), got {ang.shape[-1]}"
        )
    batch = batch_shape([("start", b, 2), ("axes", ax, 2), ("angles", ang, 1)])
    b = np.broadcast_to(b, (*batch, 3, 3))  # attitude 1 has the batch of the others
    with np.errstate(all="ignore"):
        unit = ax / np.abs(ax).max(axis=-1, keepdims=True) if ax.size else ax
    rots = rotation_about(unit, ang)
    out = [b]
    for j in range(rots.shape[-3]):
        b = b @ np.swapaxes(rots[..., j, :, :], -1, -2)
        out.append(b)
    return np.stack(out, axis=-3)


def axes_at_angle(
    rng: np.random.Generator, theta: npt.ArrayLike, shape: tuple[int, ...] = ()
) -> FloatArray:
    """Random pairs of inertial unit axes ``(*shape, 2, 3)`` that are ``theta`` apart.

    Parameters
    ----------
    rng : Generator
        The random numbers.
    theta : array_like of float, shape (...)
        The angle between the two axes of each pair, radians (finite).
    shape : tuple of int, default ()
        The batch shape of the pairs, broadcast with ``theta``'s.

    Returns
    -------
    ndarray of float64, shape ``(*shape, 2, 3)``
        Unit axes, uniformly oriented, ``theta`` apart.

    Raises
    ------
    ValueError
        ``theta`` is not an array of finite real numbers.

    See Also
    --------
    maneuver : Turns a stack about such axes.

    Examples
    --------
    >>> import numpy as np
    >>> from solver import simulate as sim
    >>> pair = sim.axes_at_angle(np.random.default_rng(0), np.radians(60.0))
    >>> print(pair.shape, f"{np.degrees(np.arccos(pair[0] @ pair[1])):.6f}")
    (2, 3) 60.000000
    """
    rng = checked_rng(rng, "to draw the axes")
    if not isinstance(shape, tuple) or not all(
        isinstance(n, int | np.integer) and not isinstance(n, bool) and 0 <= n <= 2**31
        for n in shape
    ):
        raise ValueError(f"Expected `shape` to be a tuple of sizes >= 0, got {shown(shape)}")
    t = checked_angles("theta", theta, (), "the angle between the axes in radians")
    try:
        theta = np.broadcast_to(t, shape)
    except ValueError:
        raise ValueError(
            f"Expected `theta` to broadcast to `shape` {shape}, got shape {t.shape}"
        ) from None
    a = rng.standard_normal((*shape, 3))
    a /= np.linalg.norm(a, axis=-1, keepdims=True)
    p = rng.standard_normal((*shape, 3))
    p -= np.sum(p * a, axis=-1, keepdims=True) * a
    p /= np.linalg.norm(p, axis=-1, keepdims=True)
    b = np.cos(theta)[..., None] * a + np.sin(theta)[..., None] * p
    return np.stack([a, b], axis=-2)
