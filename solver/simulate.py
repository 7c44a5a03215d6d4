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
    ORTHONORMAL_TOL,
    as_float_array,
    batch_shape,
    nonfinite_cases,
    rotation_matrices,
    shown,
)
from .rotations import rotation_from_vector
from .truth import ANGLE_LIMIT as ANGLE_LIMIT
from .truth import SIGMA_LIMIT as SIGMA_LIMIT
from .truth import axes_at_angle as axes_at_angle
from .truth import (
    checked_angles,
    checked_rng,
    checked_sigma,
    docking_of,
    gimbals_of_matrix,
    true_torquing_of,
)
from .truth import gimbal_angles as gimbal_angles
from .truth import maneuver as maneuver
from .truth import nav_base_attitudes as nav_base_attitudes
from .truth import nominal_docking as nominal_docking
from .truth import true_torquing_angles as true_torquing_angles
from .units import CDU_COUNT

FloatArray = npt.NDArray[np.float64]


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
    return _quantize(checked_angles("angles", angles, (), "angles in radians"))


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
    mis = checked_angles("misalignment", misalignment, (3,), "a rotation vector in radians")
    index = checked_angles("docking_index", docking_index, (), "the docking index in radians")
    k = b_csm.shape[-3]
    fl = (
        None
        if flex is None
        else checked_angles("flex", flex, (k, 3), f"{k} rotation vectors in radians")
    )
    noise_sigma = checked_sigma("noise_sigma", noise_sigma)
    if not isinstance(quantize_readings, bool | np.bool_):
        raise ValueError(
            f"Expected `quantize_readings` to be True or False, got {shown(quantize_readings)}"
        )
    if noise_sigma > 0.0:
        rng = checked_rng(rng, "with noise_sigma > 0")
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
    docking = np.swapaxes(rotation_from_vector(mis), -1, -2) @ docking_of(index)  # CSM to LM NB
    b_lm = docking[..., None, :, :] @ b_csm
    if fl is not None:
        b_lm = np.swapaxes(rotation_from_vector(fl), -1, -2) @ b_lm
    readings = []
    for b, r in ((b_csm, r_csm), (b_lm, r_lm)):  # CSM first, then LM: the noise's order
        g = gimbals_of_matrix(b @ np.swapaxes(r, -1, -2)[..., None, :, :])  # SMNB = B REFSMMAT^T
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
        true_torquing=true_torquing_of(r_lm, r_des),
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
    sigma = checked_sigma("sigma", sigma)
    v = np.einsum("...ij,...kj->...ki", m, s)
    if sigma > 0.0:
        rng = checked_rng(rng, "with sigma > 0")
        d = rng.normal(0.0, sigma, v.shape)
        d -= np.sum(d * v, axis=-1, keepdims=True) * v  # across the line of sight only
        v = v + d
        v /= np.linalg.norm(v, axis=-1, keepdims=True)
    return v
