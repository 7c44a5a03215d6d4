"""The warnings and refusal messages of the docked eigen vector method (:mod:`solver.eigen`):
when a solution is flagged, and the words that say why, each naming the case and its angles
in degrees."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from ._batch import IntArray
from ._results import EigenDetails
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
    poor_theta_range,
    theta_z_message,
)
from .units import DEG

FloatArray = npt.NDArray[np.float64]


def consistency_tolerances(
    cos_phi1: FloatArray, cos_phi2: FloatArray | None, reading_error: float
) -> tuple[float, FloatArray]:
    """Largest CSM-minus-LM differences of phi and theta that reading errors explain.

    Each SMNB is off by a rotation of at most ``3 e`` (three gimbal angles, each
    off by at most ``e``), so each phi is off by at most ``6 e`` (the angle of a
    rotation is a metric) and each eigen axis, to first order, by at most
    ``6 e / (2 sin(phi / 2))``; the mode-2 X axis by at most ``3 e``.  A
    CSM-minus-LM difference doubles each bound.  Returns (phi_tol, theta_tol)
    in radians.  Arguments are cos(phi) of the CSM's rotations (None for mode 2);
    ``sin(phi / 2) = sqrt((1 - cos phi) / 2)``.
    """
    e = reading_error
    phi_tol = 12.0 * e + ROUNDING_FLOOR

    def axis(cos_phi: FloatArray) -> FloatArray:
        return 3.0 * e / np.maximum(np.sqrt(0.5 * (1.0 - cos_phi)), 1e-12)

    axis1 = axis(cos_phi1)
    axis2 = axis(cos_phi2) if cos_phi2 is not None else 3.0 * e
    return phi_tol, 2.0 * (axis1 + axis2) + ROUNDING_FLOOR


def phi_disagree(
    cos_csm: FloatArray, sin_csm: FloatArray, cos_lm: FloatArray, tol: float
) -> npt.NDArray[np.bool_]:
    """``|phi_LM - phi_CSM| > tol`` without ARCOS (phi in [0, pi], cos decreasing on it):
    phi_LM beyond phi_CSM + tol means cos phi_LM < cos(phi_CSM + tol), and so on."""
    # Beyond pi the test is empty (and cos would wrap round and flag every case).
    ct, st = math.cos(min(tol, math.pi)), math.sin(min(tol, math.pi))
    above = (cos_csm > -ct) & (cos_lm < cos_csm * ct - sin_csm * st)
    below = (cos_csm < ct) & (cos_lm > cos_csm * ct + sin_csm * st)
    return above | below


def warning_flags(res: EigenDetails, mode: int, err: float) -> IntArray:
    flags = (res.phi1 < POOR_PHI - EDGE) * int(Warn.PHI1_SMALL)
    theta = res.theta
    poor = (theta < POOR_THETA - EDGE) | (theta > np.pi - POOR_THETA + EDGE)
    flags |= poor * int(Warn.THETA_POOR)
    flags |= (res.sin_mga_max > SIN_GIMBAL_LOCK_WARN) * int(Warn.MGA_HIGH)
    phi_tol, theta_tol = consistency_tolerances(res.cos_phi1, res.cos_phi2, err)
    dphi = phi_disagree(res.cos_phi1, res.sin_phi1_csm, res.cos_phi1_lm, phi_tol)
    if res.phi2 is not None:
        assert res.cos_phi2 is not None and res.sin_phi2_csm is not None
        flags |= (res.phi2 < POOR_PHI - EDGE) * int(Warn.PHI2_SMALL)
        dphi |= phi_disagree(res.cos_phi2, res.sin_phi2_csm, res.cos_phi_lm(2), phi_tol)
    flags |= dphi * int(Warn.PHI_DISAGREE)
    # |theta_LM - theta_CSM| > tol  <=>  cos(theta_LM - theta_CSM) < cos(tol), without ARCOS;
    # cos(tol) to its t^6 term, which is monotonic on [0, pi] and below -1 at pi (never flags).
    cos_diff = res.cos_theta_lm * res.cos_theta + res.sin_theta_lm * res.sin_theta_csm
    t2 = np.minimum(theta_tol, np.pi) ** 2
    cos_tol = 1.0 - t2 * (0.5 - t2 * (1.0 / 24.0 - t2 / 720.0))
    flags |= (cos_diff < cos_tol) * int(Warn.THETA_DISAGREE)
    return flags.astype(np.int64)


def deg_at(x: FloatArray, i: int) -> str:
    return f"{float(x[i]) / DEG:.4f} deg"


def warning_message(w: Warn, i: int, res: EigenDetails, mode: int, err: float) -> str:
    if w is Warn.PHI1_SMALL:
        return (
            f"phi1 = {deg_at(res.phi1, i)} is below {deg_text(POOR_PHI)} deg: eigen axis 1 is sensitive to "
            "reading noise; rotate the stack further between attitudes 1 and 2"
        )
    if w is Warn.PHI2_SMALL:
        return (
            f"phi2 = {deg_at(res.phi(2), i)} is below {deg_text(POOR_PHI)} deg: eigen axis 2 is sensitive to "
            "reading noise; rotate the stack further between attitudes 2 and 3"
        )
    if w is Warn.THETA_POOR:
        return (
            f"theta = {deg_at(res.theta, i)} is outside {poor_theta_range()} deg: the axes are nearly "
            "parallel, so the frame's second axis is poorly defined"
        )
    if w is Warn.MGA_HIGH:
        return mga_message(float(res.sin_mga_max[i]))
    cos2 = res.cos_phi2
    phi_tol, theta_tol = consistency_tolerances(
        res.cos_phi1[i : i + 1], None if cos2 is None else cos2[i : i + 1], err
    )
    if w is Warn.PHI_DISAGREE:
        lm_phi = {
            j: np.arccos(res.cos_phi_lm(j)[i : i + 1])
            for j in ((1, 2) if res.phi2 is not None else (1,))
        }
        j = max(lm_phi, key=lambda p: abs(float(res.phi(p)[i] - lm_phi[p][0])))
        return (
            f"CSM and LM disagree on phi{j}: {deg_at(res.phi(j), i)} vs {deg_at(lm_phi[j], 0)}, more "
            f"than reading errors explain ({phi_tol / DEG:.4f} deg); the readings were not "
            "simultaneous or the tunnel flexed"
        )
    return (
        f"CSM and LM disagree on theta: {deg_at(res.theta, i)} vs "
        f"{deg_at(np.arccos(res.cos_theta_lm), i)}, "
        f"more than reading errors explain ({float(theta_tol[0]) / DEG:.4f} deg); the readings "
        "were not simultaneous, the tunnel flexed"
        + (", or the X axes are not antiparallel" if mode == 2 else "")
    )


def degenerate_message(
    reason: Reason, i: int, res: EigenDetails, mode: int
) -> tuple[str, str, float]:
    """(message, quantity, value in degrees) for a refused case at flat index ``i``."""
    if reason in (Reason.PHI1_DEGENERATE, Reason.PHI2_DEGENERATE):
        j = 1 if reason is Reason.PHI1_DEGENERATE else 2
        return phi_degenerate_message(j, float(res.phi(j)[i]), float(res.sin_phi(j)[i]))
    if reason is Reason.AXES_PARALLEL:
        theta = float(res.theta[i]) / DEG
        what = "the rotation axis and the docked X axis" if mode == 2 else "the two eigen axes"
        return (
            f"theta = {theta:.4f} deg (sin theta = {float(res.sin_theta[i]):.2e} < "
            f"{DEGENERATE_SIN:g}): {what} are parallel, so UY = Unit[RV1 x RV2] is 0/0; "
            f"rotate about axes at least {deg_text(POOR_THETA)} deg apart",
            "theta",
            theta,
        )
    return theta_z_message(float(res.torquing[2, i]), float(res.cos_z[i]))
