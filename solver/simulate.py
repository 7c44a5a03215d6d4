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

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .gimbals import smnb
from .rotations import rotation_about, rotation_from_vector
from .units import CDU_COUNT, DEG

FloatArray = npt.NDArray[np.float64]

_X = np.array([1.0, 0.0, 0.0])
_Y = np.array([0.0, 1.0, 0.0])
_HALF_TURN_Y = rotation_about(_Y, np.pi)


def nominal_docking(docking_index: npt.ArrayLike = 0.0) -> FloatArray:
    """CSM NB to LM NB for nominal docking, ``(..., 3, 3)``.

    Built physically: a half turn about Y puts LM +X antiparallel to CSM +X
    (nose to nose), then a roll about X by ``-(300 deg + docking_index)``, the
    index as the crew read it in the tunnel.  With a common REFSMMAT this gives
    the flown relations ``IGA_LM = IGA_CSM + 180``, ``MGA_LM = -MGA_CSM``,
    ``OGA_LM = 300 + index - OGA_CSM`` (degrees; Apollo 13 and 17 coarse aligns).
    The 1968 memo 68-PA-T-134A writes ``300 - ring``: its ring angle is ``-index``.
    """
    roll = -(300.0 * DEG + np.asarray(docking_index, dtype=np.float64))
    return rotation_about(_X, roll) @ _HALF_TURN_Y


def gimbal_angles(smnb_matrix: npt.ArrayLike) -> FloatArray:
    """Gimbal angles ``(..., 3)`` of SM-to-NB matrices, independently of eqs 13-16.

    From ``SMNB = Q3(o) Q2(m) Q1(i)``: ``m = atan2(S12, hypot(S11, S13))``,
    ``i = atan2(-S13, S11)``, ``o = atan2(-S32, S22)``.  IGA and OGA in [0, 2 pi).
    """
    m = np.asarray(smnb_matrix, dtype=np.float64)
    mga = np.arctan2(m[..., 0, 1], np.hypot(m[..., 0, 0], m[..., 0, 2]))
    iga = np.arctan2(-m[..., 0, 2], m[..., 0, 0])
    oga = np.arctan2(-m[..., 2, 1], m[..., 1, 1])
    return np.stack([np.mod(iga, 2 * np.pi), mga, np.mod(oga, 2 * np.pi)], axis=-1)


def true_torquing_angles(refsmmat: npt.ArrayLike, refsmmat_desired: npt.ArrayLike) -> FloatArray:
    """The exact torquing angles (x, y, z) that take ``refsmmat`` onto ``refsmmat_desired``.

    ``T = REFSMMAT_desired REFSMMAT^T = Q3(x) Q2(z) Q1(y)``, read like a gimbal triple.
    """
    t = np.asarray(refsmmat_desired) @ np.swapaxes(np.asarray(refsmmat), -1, -2)
    iga, mga, oga = np.moveaxis(gimbal_angles(t), -1, 0)
    wrap = np.mod(np.stack([oga, iga, mga], axis=-1) + np.pi, 2 * np.pi) - np.pi
    return wrap


def nav_base_attitudes(gimbals: npt.ArrayLike, refsmmat: npt.ArrayLike) -> FloatArray:
    """Inertial-to-NB attitude ``B = SMNB(gimbals) REFSMMAT`` of a vehicle, ``(..., 3, 3)``."""
    return smnb(gimbals) @ np.asarray(refsmmat, dtype=np.float64)


def maneuver(start: npt.ArrayLike, axes: npt.ArrayLike, angles: npt.ArrayLike) -> FloatArray:
    """Attitudes of a stack that starts at ``start`` and turns about inertial axes in turn.

    Parameters
    ----------
    start : (..., 3, 3)
        Inertial-to-NB attitude at attitude 1.
    axes : (..., m, 3)
        Inertial unit axes of the m rotations (right-handed).
    angles : (..., m)
        Their angles, radians.

    Returns
    -------
    (..., m + 1, 3, 3)
        Attitudes 1 to m + 1: ``B_{j+1} = B_j Rot(axis_j, angle_j)^T``.
    """
    b = np.asarray(start, dtype=np.float64)
    rots = rotation_about(np.asarray(axes, dtype=np.float64), angles)
    out = [b]
    for j in range(rots.shape[-3]):
        b = b @ np.swapaxes(rots[..., j, :, :], -1, -2)
        out.append(b)
    return np.stack(out, axis=-3)


def axes_at_angle(
    rng: np.random.Generator, theta: npt.ArrayLike, shape: tuple[int, ...] = ()
) -> FloatArray:
    """Random pairs of inertial unit axes ``(*shape, 2, 3)`` that are ``theta`` apart."""
    theta = np.broadcast_to(np.asarray(theta, dtype=np.float64), shape)
    a = rng.standard_normal((*shape, 3))
    a /= np.linalg.norm(a, axis=-1, keepdims=True)
    p = rng.standard_normal((*shape, 3))
    p -= np.sum(p * a, axis=-1, keepdims=True) * a
    p /= np.linalg.norm(p, axis=-1, keepdims=True)
    b = np.cos(theta)[..., None] * a + np.sin(theta)[..., None] * p
    return np.stack([a, b], axis=-2)


def quantize(angles: npt.ArrayLike) -> FloatArray:
    """Round angles to whole Apollo CDU counts (2^-15 revolution)."""
    return np.round(np.asarray(angles, dtype=np.float64) / CDU_COUNT) * CDU_COUNT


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
    csm_attitudes : (..., k, 3, 3)
        Inertial-to-CSM-NB attitudes (see :func:`maneuver`).
    refsmmat_csm, refsmmat_lm : (..., 3, 3)
        The actual platform orientations (inertial to SM).
    refsmmat_lm_desired : (..., 3, 3), optional
        Where the LM platform should go; default the CSM platform.
    misalignment : (..., 3)
        Navigation-base misalignment: the LM NB is turned from its nominal
        docked orientation by this rotation vector, in LM NB axes (radians).
    docking_index : (...)
        Docking index of the nominal docking as the crew read it (flown sign),
        radians.
    flex : (..., k, 3), optional
        Tunnel flex: a further rotation vector of the LM NB at each attitude.
    noise_sigma : float
        Gaussian noise added to every gimbal reading, radians.
    quantize_readings : bool
        Round every reading to a whole CDU count (after the noise).
    rng : numpy Generator
        Needed when ``noise_sigma > 0``.

    Plain matrix products over batch-first arrays, one line per physical step; the
    batch broadcasts as the products do.  The CSM readings have the batch of the
    attitudes and the CSM platform, the LM's that of everything.
    """
    b_csm = np.asarray(csm_attitudes, dtype=np.float64)
    r_csm = np.asarray(refsmmat_csm, dtype=np.float64)
    r_lm = np.asarray(refsmmat_lm, dtype=np.float64)
    r_des = r_csm if refsmmat_lm_desired is None else np.asarray(refsmmat_lm_desired, float)
    if noise_sigma > 0.0 and rng is None:
        raise ValueError("Expected `rng` (a numpy Generator) with noise_sigma > 0, got None")
    # The LM NB: nominal docking, turned by the misalignment (in LM NB axes), then the flex.
    mis = rotation_from_vector(misalignment)
    docking = np.swapaxes(mis, -1, -2) @ nominal_docking(docking_index)  # CSM NB to LM NB
    b_lm = docking[..., None, :, :] @ b_csm
    if flex is not None:
        b_lm = np.swapaxes(rotation_from_vector(flex), -1, -2) @ b_lm
    readings = []
    for b, r in ((b_csm, r_csm), (b_lm, r_lm)):  # CSM first, then LM: the noise's order
        g = gimbal_angles(b @ np.swapaxes(r, -1, -2)[..., None, :, :])  # SMNB = B REFSMMAT^T
        if noise_sigma > 0.0:
            assert rng is not None
            g = g + rng.normal(0.0, noise_sigma, g.shape)
        if quantize_readings:
            g = quantize(g)
        g[..., 0] = np.mod(g[..., 0], 2 * np.pi)
        g[..., 2] = np.mod(g[..., 2], 2 * np.pi)
        readings.append(g)
    lm_batch = readings[1].shape[:-2]
    return DockedReadings(
        csm_gimbals=readings[0],
        lm_gimbals=readings[1],
        csm_attitudes=b_csm,
        lm_attitudes=np.broadcast_to(b_lm, (*lm_batch, *b_lm.shape[-3:])).copy(),
        refsmmat_csm=r_csm,
        refsmmat_lm=r_lm,
        refsmmat_lm_desired=r_des,
        true_torquing=true_torquing_angles(r_lm, r_des),
    )


def simulate_stars(
    stars_reference: npt.ArrayLike,
    refsmmat_present: npt.ArrayLike,
    *,
    sigma: float = 0.0,
    rng: np.random.Generator | None = None,
) -> FloatArray:
    """Star sightings in present stable-member coordinates, ``(..., 2, 3)``.

    ``stars_reference`` (..., 2, 3) are reference-frame unit vectors and
    ``refsmmat_present`` (..., 3, 3) the true present platform (reference to
    SM).  ``sigma`` adds Gaussian pointing noise (radians per axis across the
    line of sight).
    """
    s = np.asarray(stars_reference, dtype=np.float64)
    m = np.asarray(refsmmat_present, dtype=np.float64)
    v = np.einsum("...ij,...kj->...ki", m, s)
    if sigma > 0.0:
        if rng is None:
            raise ValueError("Expected `rng` (a numpy Generator) with sigma > 0, got None")
        d = rng.normal(0.0, sigma, v.shape)
        d -= np.sum(d * v, axis=-1, keepdims=True) * v  # across the line of sight only
        v = v + d
        v /= np.linalg.norm(v, axis=-1, keepdims=True)
    return v
