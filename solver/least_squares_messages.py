"""The warnings and refusal messages of the least-squares docked method
(:mod:`solver.least_squares`): when a solution is flagged, and the words that say why,
each naming the case and its angles in degrees."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from ._batch import IntArray
from ._results import LeastSquaresChunk
from .policy import (
    DEGENERATE_SIN,
    EDGE,
    POOR_PHI,
    POOR_THETA,
    ROUNDING_FLOOR,
    SIN_GIMBAL_LOCK_WARN,
    Reason,
    Warn,
    deg_text,
    mga_message,
    phi_degenerate_message,
    theta_z_message,
)
from .units import CDU_COUNT, DEG

FloatArray = npt.NDArray[np.float64]


def warning_flags(res: LeastSquaresChunk, pairs: int) -> IntArray:
    small = res.phi < POOR_PHI - EDGE
    flags = small[0] * int(Warn.PHI1_SMALL)
    if pairs > 1:
        flags |= small[1:].any(0) * int(Warn.PHI2_SMALL)
    flags |= (res.theta < POOR_THETA - EDGE) * int(Warn.THETA_POOR)
    flags |= (res.sin_mga_max > SIN_GIMBAL_LOCK_WARN) * int(Warn.MGA_HIGH)
    flags |= res.phi_disagree.any(0) * int(Warn.PHI_DISAGREE)
    flags |= (res.res_w > res.tol_w) * int(Warn.THETA_DISAGREE)
    return np.asarray(flags, dtype=np.int64)


def first_of(mask: npt.NDArray[np.bool_], offset: int) -> int:
    """1-based number of the first True of a per-rotation mask row."""
    return int(np.argmax(mask)) + offset


def warning_message(w: Warn, i: int, res: LeastSquaresChunk) -> str:
    phi = res.phi[:, i]
    if w in (Warn.PHI1_SMALL, Warn.PHI2_SMALL):
        j = 1 if w is Warn.PHI1_SMALL else first_of(phi[1:] < POOR_PHI - EDGE, 2)
        return (
            f"phi{j} = {phi[j - 1] / DEG:.4f} deg is below {deg_text(POOR_PHI)} deg: eigen axis {j} is sensitive "
            f"to reading noise and weighs little; rotate the stack further between attitudes "
            f"{j} and {j + 1}"
        )
    if w is Warn.THETA_POOR:
        return (
            f"theta = {res.theta[i] / DEG:.4f} deg (the spread of the weighted observations) "
            f"is below {deg_text(POOR_THETA)} deg: the axes are nearly parallel, so the rotation about them is "
            "poorly defined; rotate about axes further apart"
        )
    if w is Warn.MGA_HIGH:
        return mga_message(float(res.sin_mga_max[i]))
    if w is Warn.PHI_DISAGREE:
        j = first_of(res.phi_disagree[:, i], 1)
        return (
            f"CSM and LM disagree on phi{j}: {phi[j - 1] / DEG:.4f} deg vs "
            f"{res.phi_lm[j - 1, i] / DEG:.4f} deg, more than reading errors explain "
            f"({(12.0 * CDU_COUNT / 2 + ROUNDING_FLOOR) / DEG:.4f} deg); the readings were not "
            "simultaneous or the tunnel flexed"
        )
    rms = math.sqrt(float(res.res_w[i]))
    tol = math.sqrt(float(res.tol_w[i]))
    return (
        f"the fitted CSM and LM observations disagree by {rms / DEG:.4f} deg (weighted RMS), "
        f"more than reading errors explain ({tol / DEG:.4f} deg); the readings were not "
        "simultaneous, the tunnel flexed, or (with X axes) the X axes are not antiparallel"
    )


def degenerate_message(reason: Reason, i: int, res: LeastSquaresChunk) -> tuple[str, str, float]:
    if reason in (Reason.PHI1_DEGENERATE, Reason.PHI2_DEGENERATE):
        bad = res.sin_phi[:, i] < DEGENERATE_SIN
        j = first_of(bad, 1)
        return phi_degenerate_message(j, float(res.phi[j - 1, i]), float(res.sin_phi[j - 1, i]))
    if reason is Reason.AXES_PARALLEL:
        theta = float(res.theta[i]) / DEG
        return (
            f"theta = {theta:.4f} deg (sin theta = {float(res.sin_theta[i]):.2e} < "
            f"{DEGENERATE_SIN:g}): the observations are all parallel, so the rotation about "
            f"them is undetermined; rotate about axes at least {deg_text(POOR_THETA)} deg apart",
            "theta",
            theta,
        )
    return theta_z_message(float(res.torquing[2, i]), float(res.cos_z[i]))
