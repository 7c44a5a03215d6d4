"""Ground-truth simulator: what the two IMUs of a docked stack would read.

The simulator knows the true REFSMMATs, the true docking (nominal, times a
navigation-base misalignment, plus tunnel flex) and the true attitudes, and
produces the gimbal readings.  It shares nothing with the methods under test
apart from the gimbal model itself (1969 eq 1, ``SMNB = B REFSMMAT^T``): it
builds rotations by Rodrigues' formula and reads gimbal angles back with atan2
of other matrix elements than eqs 13-16 use.  It is plain on purpose, batch-first
matrix products a reader can check line by line; the accuracy study's fast
component-major copy of it (:mod:`solver._pipeline`) is tested against it.

Frames: ``B`` (3x3) maps inertial to navigation-base (NB) coordinates, so its
rows are the NB axes in inertial coordinates; a REFSMMAT maps inertial to
stable-member (SM) coordinates.  Angles are radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .checks import (
    MAX_ANGLE,
    ORTHONORMAL_TOL,
    as_float_array,
    batch_shape,
    check_angle_range,
    check_nonnegative,
    nonfinite_cases,
    rotation_matrices,
    shown,
)
from .gimbals import smnb
from .rotations import rotation_about, rotation_from_vector
from .units import CDU_COUNT, DEG

FloatArray = npt.NDArray[np.float64]

_X = np.array([1.0, 0.0, 0.0])
_Y = np.array([0.0, 1.0, 0.0])
_HALF_TURN_Y = rotation_about(_Y, np.pi)

ANGLE_LIMIT = MAX_ANGLE
"""Largest |angle| (radians) the simulator takes: :data:`solver.checks.MAX_ANGLE`, the bound
on every angle of the library and the commands (1,000,000 deg)."""
SIGMA_LIMIT = 1.0
"""Largest noise sigma (radians): a reading error of a radian is not noise."""


def _angles(name: str, value: object, tail: tuple[int | None, ...], form: str) -> FloatArray:
    """Finite angles in radians, |x| <= ANGLE_LIMIT, of trailing shape ``tail``."""
    arr = as_float_array(name, value, tail, form)
    nonfinite_cases(name, arr, len(tail), "raise")
    check_angle_range(name, arr)
    return arr


def _sigma(name: str, value: object) -> float:
    return check_nonnegative(
        name, value, f"a finite sigma >= 0 in radians (at most {SIGMA_LIMIT:g})", SIGMA_LIMIT
    )


def _rng(rng: object, why: str) -> np.random.Generator:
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
    return _docking(_angles("docking_index", docking_index, (), "the docking index in radians"))


def _docking(index: FloatArray) -> FloatArray:
    """:func:`nominal_docking` of a checked index."""
    roll = -(300.0 * DEG + index)
    return rotation_about(_X, roll) @ _HALF_TURN_Y


def gimbal_angles(smnb_matrix: npt.ArrayLike) -> FloatArray:
    """Gimbal angles ``(..., 3)`` of SM-to-NB matrices, independently of eqs 13-16.

    From ``SMNB = Q3(o) Q2(m) Q1(i)``: ``m = atan2(S12, hypot(S11, S13))``,
    ``i = atan2(-S13, S11)``, ``o = atan2(-S32, S22)``.  IGA and OGA in [0, 2 pi).
    """
    return _gimbals(rotation_matrices("smnb_matrix", smnb_matrix, "SM-to-NB rotation matrices"))


def _gimbals(m: FloatArray) -> FloatArray:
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
    return _true_torquing(r, r_des)


def _true_torquing(r: FloatArray, r_des: FloatArray) -> FloatArray:
    """:func:`true_torquing_angles` of checked rotations (their product is not checked
    again, as in :func:`_gimbals`)."""
    t = r_des @ np.swapaxes(r, -1, -2)
    iga, mga, oga = np.moveaxis(_gimbals(t), -1, 0)
    wrap = np.mod(np.stack([oga, iga, mga], axis=-1) + np.pi, 2 * np.pi) - np.pi
    return wrap


def nav_base_attitudes(gimbals: npt.ArrayLike, refsmmat: npt.ArrayLike) -> FloatArray:
    """Inertial-to-NB attitude ``B = SMNB(gimbals) REFSMMAT`` of a vehicle, ``(..., 3, 3)``."""
    g = _angles("gimbals", gimbals, (3,), "(IGA, MGA, OGA) in radians")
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
    ang = _angles("angles", angles, (None,), "the m rotation angles in radians")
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
    rng = _rng(rng, "to draw the axes")
    if not isinstance(shape, tuple) or not all(
        isinstance(n, int | np.integer) and not isinstance(n, bool) and 0 <= n <= 2**31
        for n in shape
    ):
        raise ValueError(f"Expected `shape` to be a tuple of sizes >= 0, got {shown(shape)}")
    t = _angles("theta", theta, (), "the angle between the axes in radians")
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


def quantize(angles: npt.ArrayLike) -> FloatArray:
    """Round angles to whole Apollo CDU counts (2^-15 revolution).

    Parameters
    ----------
    angles : array_like of float, shape (...)
        Angles in radians.

    Returns
    -------
    ndarray of float64, shape (...)
        Each rounded to the nearest multiple of :data:`solver.CDU_COUNT`.

    Raises
    ------
    ValueError
        ``angles`` is not an array of real numbers.

    See Also
    --------
    simulate_docked : Quantizes its readings with ``quantize_readings=True``.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> q = sim.quantize(np.radians(1.0))
    >>> print(q / solver.CDU_COUNT, f"{np.degrees(q):.6f} deg")
    91.0 0.999756 deg
    """
    return _quantize(_angles("angles", angles, (), "angles in radians"))


def _quantize(a: FloatArray) -> FloatArray:
    return np.round(a / CDU_COUNT) * CDU_COUNT


@dataclass(frozen=True)
class DockedReadings:
    """What :func:`simulate_docked` produced: readings and the truth behind them.

    ``csm_gimbals`` and ``lm_gimbals`` are ``(..., k, 3)`` radians, (IGA, MGA,
    OGA) with IGA and OGA in [0, 2 pi).  ``true_torquing`` (x, y, z) takes the
    actual LM platform exactly onto the desired one.
    """

    csm_gimbals: FloatArray
    lm_gimbals: FloatArray
    csm_attitudes: FloatArray
    lm_attitudes: FloatArray
    refsmmat_csm: FloatArray
    refsmmat_lm: FloatArray
    refsmmat_lm_desired: FloatArray
    true_torquing: FloatArray


def simulate_docked(
    csm_attitudes: npt.ArrayLike,
    *,
    refsmmat_csm: npt.ArrayLike,
    refsmmat_lm: npt.ArrayLike,
    refsmmat_lm_desired: npt.ArrayLike | None = None,
    misalignment: npt.ArrayLike = (0.0, 0.0, 0.0),
    docking_index: npt.ArrayLike = 0.0,
    flex: npt.ArrayLike | None = None,
    noise_sigma: float = 0.0,
    quantize_readings: bool = False,
    rng: np.random.Generator | None = None,
) -> DockedReadings:
    """Gimbal readings of both IMUs at each attitude of the docked stack.

    Parameters
    ----------
    csm_attitudes : array_like of float, shape (..., k, 3, 3)
        Inertial-to-CSM-NB attitudes (see :func:`maneuver`).
    refsmmat_csm, refsmmat_lm : array_like of float, shape (..., 3, 3)
        The actual platform orientations (inertial to SM).
    refsmmat_lm_desired : array_like of float, shape (..., 3, 3), optional
        Where the LM platform should go; default the CSM platform.
    misalignment : array_like of float, shape (..., 3), default (0, 0, 0)
        Navigation-base misalignment: the LM NB is turned from its nominal
        docked orientation by this rotation vector, in LM NB axes (radians).
    docking_index : array_like of float, shape (...), default 0.0
        Docking index of the nominal docking as the crew read it (flown sign),
        radians.
    flex : array_like of float, shape (..., k, 3), optional
        Tunnel flex: a further rotation vector of the LM NB at each attitude.
    noise_sigma : float, default 0.0
        Gaussian noise added to every gimbal reading, radians.
    quantize_readings : bool, default False
        Round every reading to a whole CDU count (after the noise).
    rng : Generator, optional
        Needed when ``noise_sigma > 0``.

    Notes
    -----
    Plain matrix products over batch-first arrays, one line per physical step; the
    batch broadcasts as the products do.  The CSM readings have the batch of the
    attitudes and the CSM platform, the LM's that of everything.

    Returns
    -------
    DockedReadings
        ``csm_gimbals`` and ``lm_gimbals`` ``(..., k, 3)`` (IGA, MGA, OGA) in radians, and the
        truth they were made from (``refsmmat_lm``, ``refsmmat_lm_desired``, the torquing
        angles that take one onto the other).

    Raises
    ------
    ValueError
        A shape that is not the one named above, a NaN or inf, a REFSMMAT that is not a
        rotation, or ``noise_sigma > 0`` without ``rng``.

    See Also
    --------
    maneuver : The attitudes to simulate at.
    solver.docked_torquing_angles : The method the readings are for.

    Examples
    --------
    One attitude, a common REFSMMAT, nominal docking: the flown relations ``IGA_LM = IGA_CSM +
    180``, ``MGA_LM = -MGA_CSM``, ``OGA_LM = 300 + index - OGA_CSM`` (degrees).

    >>> import numpy as np
    >>> from solver import simulate as sim
    >>> r = sim.simulate_docked(np.eye(3)[None], refsmmat_csm=np.eye(3), refsmmat_lm=np.eye(3))
    >>> print(np.degrees(r.csm_gimbals[0]).round(6) + 0.0, np.degrees(r.lm_gimbals[0]).round(6) + 0.0)
    [0. 0. 0.] [180.   0. 300.]
    """
    rot = "inertial-to-SM rotation matrices"
    b_csm = rotation_matrices(
        "csm_attitudes", csm_attitudes, "inertial-to-CSM-NB attitudes", (None, 3, 3)
    )
    r_csm = rotation_matrices("refsmmat_csm", refsmmat_csm, rot)
    r_lm = rotation_matrices("refsmmat_lm", refsmmat_lm, rot)
    r_des = (
        r_csm
        if refsmmat_lm_desired is None
        else rotation_matrices("refsmmat_lm_desired", refsmmat_lm_desired, rot)
    )
    mis = _angles("misalignment", misalignment, (3,), "a rotation vector in radians")
    index = _angles("docking_index", docking_index, (), "the docking index in radians")
    k = b_csm.shape[-3]
    fl = None if flex is None else _angles("flex", flex, (k, 3), f"{k} rotation vectors in radians")
    noise_sigma = _sigma("noise_sigma", noise_sigma)
    if not isinstance(quantize_readings, bool | np.bool_):
        raise ValueError(
            f"Expected `quantize_readings` to be True or False, got {shown(quantize_readings)}"
        )
    if noise_sigma > 0.0:
        rng = _rng(rng, "with noise_sigma > 0")
    batch_shape(
        [
            ("csm_attitudes", b_csm, 3),
            ("refsmmat_csm", r_csm, 2),
            ("refsmmat_lm", r_lm, 2),
            ("refsmmat_lm_desired", r_des, 2),
            ("misalignment", mis, 1),
            ("docking_index", index, 0),
            *(() if fl is None else (("flex", fl, 2),)),
        ]
    )
    csm_batch = np.broadcast_shapes(b_csm.shape[:-3], r_csm.shape[:-2])
    lm_batch = _lm_batch(b_csm, r_lm, mis, index, fl)
    if math.prod(csm_batch) == 0 or math.prod(lm_batch) == 0:
        return _no_readings(b_csm, r_csm, r_lm, r_des, csm_batch, lm_batch)
    return docked_readings(
        b_csm,
        refsmmat_csm=r_csm,
        refsmmat_lm=r_lm,
        refsmmat_lm_desired=r_des,
        misalignment=mis,
        docking_index=index,
        flex=fl,
        noise_sigma=noise_sigma,
        quantize_readings=bool(quantize_readings),
        rng=rng,
    )


def _lm_batch(
    b_csm: FloatArray, r_lm: FloatArray, mis: FloatArray, index: FloatArray, fl: FloatArray | None
) -> tuple[int, ...]:
    """The LM readings' batch: that of everything (as the plain matrix products broadcast)."""
    return np.broadcast_shapes(
        b_csm.shape[:-3],
        r_lm.shape[:-2],
        mis.shape[:-1],
        index.shape,
        *(() if fl is None else (fl.shape[:-2],)),
    )


def _no_readings(
    b_csm: FloatArray,
    r_csm: FloatArray,
    r_lm: FloatArray,
    r_des: FloatArray,
    csm_batch: tuple[int, ...],
    lm_batch: tuple[int, ...],
) -> DockedReadings:
    """:func:`simulate_docked` of an empty batch: empty results of the right shapes."""
    k = b_csm.shape[-3]
    return DockedReadings(
        csm_gimbals=np.zeros((*csm_batch, k, 3)),
        lm_gimbals=np.zeros((*lm_batch, k, 3)),
        csm_attitudes=b_csm,
        lm_attitudes=np.zeros((*lm_batch, k, 3, 3)),
        refsmmat_csm=r_csm,
        refsmmat_lm=r_lm,
        refsmmat_lm_desired=r_des,
        true_torquing=np.zeros((*lm_batch, 3)),
    )


def docked_readings(
    csm_attitudes: FloatArray,
    *,
    refsmmat_csm: FloatArray,
    refsmmat_lm: FloatArray,
    refsmmat_lm_desired: FloatArray,
    misalignment: FloatArray,
    docking_index: FloatArray | float,
    flex: FloatArray | None,
    noise_sigma: float,
    quantize_readings: bool,
    rng: np.random.Generator | None,
) -> DockedReadings:
    """:func:`simulate_docked` without its input checks, for a caller whose inputs are valid
    by construction (the explorer's, a dozen numpy calls per update cheaper): float64 arrays
    of broadcasting batches, finite angles, proper rotations, ``rng`` given for noise.  The
    same arithmetic, so the same results bit for bit; nothing here refuses bad input.
    """
    b_csm, r_csm, r_lm, r_des = csm_attitudes, refsmmat_csm, refsmmat_lm, refsmmat_lm_desired
    mis, fl = misalignment, flex
    index = np.asarray(docking_index, dtype=np.float64)
    lm_batch = _lm_batch(b_csm, r_lm, mis, index, fl)
    # The LM NB: nominal docking, turned by the misalignment (in LM NB axes), then the flex.
    docking = np.swapaxes(rotation_from_vector(mis), -1, -2) @ _docking(index)  # CSM to LM NB
    b_lm = docking[..., None, :, :] @ b_csm
    if fl is not None:
        b_lm = np.swapaxes(rotation_from_vector(fl), -1, -2) @ b_lm
    readings = []
    for b, r in ((b_csm, r_csm), (b_lm, r_lm)):  # CSM first, then LM: the noise's order
        g = _gimbals(b @ np.swapaxes(r, -1, -2)[..., None, :, :])  # SMNB = B REFSMMAT^T
        if noise_sigma > 0.0:
            assert rng is not None
            g = g + rng.normal(0.0, noise_sigma, g.shape)
        if quantize_readings:
            g = _quantize(g)
        g[..., 0] = np.mod(g[..., 0], 2 * np.pi)
        g[..., 2] = np.mod(g[..., 2], 2 * np.pi)
        readings.append(g)
    return DockedReadings(
        csm_gimbals=readings[0],
        lm_gimbals=readings[1],
        csm_attitudes=b_csm,
        lm_attitudes=np.broadcast_to(b_lm, (*lm_batch, *b_lm.shape[-3:])).copy(),
        refsmmat_csm=r_csm,
        refsmmat_lm=r_lm,
        refsmmat_lm_desired=r_des,
        true_torquing=_true_torquing(r_lm, r_des),
    )


def simulate_stars(
    stars_reference: npt.ArrayLike,
    refsmmat_present: npt.ArrayLike,
    *,
    sigma: float = 0.0,
    rng: np.random.Generator | None = None,
) -> FloatArray:
    """Star sightings in present stable-member coordinates, ``(..., 2, 3)``.

    Parameters
    ----------
    stars_reference : array_like of float, shape (..., 2, 3)
        The two stars in the reference frame (unit vectors).
    refsmmat_present : array_like of float, shape (..., 3, 3)
        The true present platform (reference to SM).
    sigma : float, default 0.0
        Gaussian pointing noise, radians per axis across the line of sight.
    rng : Generator, optional
        Needed when ``sigma > 0``.

    Returns
    -------
    ndarray of float64, shape (..., 2, 3)
        The sighted stars in present SM coordinates (unit vectors).

    Raises
    ------
    ValueError
        A shape that is not the one named above, a NaN or inf, a matrix that is not a
        rotation, or ``sigma > 0`` without ``rng``.

    See Also
    --------
    solver.star_torquing_angles : The method the sightings are for.
    true_torquing_angles : The exact answer.

    Examples
    --------
    >>> import numpy as np
    >>> from solver import simulate as sim
    >>> from solver.rotations import rotation_from_vector
    >>> stars = np.array([[1.0, 0.0, 0.0], [0.0, 0.6, 0.8]])
    >>> platform = rotation_from_vector([0.0, 0.0, np.pi / 2])  # reference to SM
    >>> print(sim.simulate_stars(stars, platform).round(12) + 0.0)
    [[ 0.   1.   0. ]
     [-0.6  0.   0.8]]
    """
    s = as_float_array("stars_reference", stars_reference, (2, 3), "two star unit vectors")
    nonfinite_cases("stars_reference", s, 2, "raise")
    with np.errstate(all="ignore"):  # 1e308 long: inf, refused
        length = np.linalg.norm(s, axis=-1)
    if s.size and not (np.abs(length - 1.0) <= ORTHONORMAL_TOL).all():
        raise ValueError(
            f"Expected `stars_reference` to be unit vectors (to {ORTHONORMAL_TOL:g}), got "
            "another length"
        )
    m = rotation_matrices("refsmmat_present", refsmmat_present, "a reference-to-SM rotation")
    batch_shape([("stars_reference", s, 2), ("refsmmat_present", m, 2)])
    sigma = _sigma("sigma", sigma)
    v = np.einsum("...ij,...kj->...ki", m, s)
    if sigma > 0.0:
        rng = _rng(rng, "with sigma > 0")
        d = rng.normal(0.0, sigma, v.shape)
        d -= np.sum(d * v, axis=-1, keepdims=True) * v  # across the line of sight only
        v = v + d
        v /= np.linalg.norm(v, axis=-1, keepdims=True)
    return v
