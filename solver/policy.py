"""What the methods refuse and what they warn about: the thresholds, the flags, the error type,
and the messages every method shares.

Every number a message quotes is taken from the constant it names, so a threshold is
changed in one place.  The methods import their policy from here; nothing here imports
a method.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from .checks import check_nonnegative, vector_length
from .errors import DegenerateGeometryError
from .flags import Reason, Warn, reason_names, warn_names
from .units import CDU_SIGMA, DEG

FloatArray = npt.NDArray[np.float64]

__all__ = [
    "DEGENERATE_SIN",
    "EDGE",
    "GIMBAL_LOCK_WARN",
    "POOR_PHI",
    "POOR_THETA",
    "READING_ERROR_CAP",
    "ROUNDING_FLOOR",
    "SIGMA_MAX",
    "SIN_GIMBAL_LOCK_WARN",
    "STAR_ANGLE_TOL",
    "ZERO_NORM",
    "DegenerateGeometryError",
    "Reason",
    "Warn",
    "deg_text",
    "mga_message",
    "mga_where",
    "noise_sigma",
    "phi_degenerate_message",
    "poor_theta_range",
    "reason_names",
    "theta_z_message",
    "warn_names",
    "zero_stars",
]

DEGENERATE_SIN = 1e-3
"""sin(phi), sin(theta) or cos(theta_Z) below which the formulas are 0/0 and a case is refused."""
POOR_PHI = 30.0 * DEG
"""phi below this gets a warning."""
POOR_THETA = 30.0 * DEG
"""theta below this, or above 180 deg minus this, gets a warning."""
GIMBAL_LOCK_WARN = 70.0 * DEG
"""|MGA| above this gets a warning (the Apollo computer's GIMBAL LOCK light)."""
COARSE_ALIGN_MGA = 85.0 * DEG
"""|MGA| above which the Apollo computer forced a coarse align (shown, never refused here)."""
SIN_GIMBAL_LOCK_WARN = float(np.sin(GIMBAL_LOCK_WARN + 1e-9))
"""The same test on |sin MGA| = |SMNB(1,2)|, which every MGA representation shares."""
ROUNDING_FLOOR = 1e-7
"""Added to the consistency tolerances: the float64 rounding of ARCOS near 0 (radians)."""
EDGE = 1e-9
"""Radians of slack at the warning thresholds, so that a geometry set exactly at 30 deg
is not flagged for the rounding of its own computation."""
READING_ERROR_CAP = math.pi
"""``reading_error`` is used up to this: from pi / 12 on, every consistency tolerance
exceeds pi (no difference of angles in [0, pi] can exceed it, nothing is flagged), so
capping changes no result and keeps 1e308 from overflowing the tolerances."""
STAR_ANGLE_TOL = 0.05 * DEG
"""Default tolerance of the star angle difference check (radians); not from the document."""
ZERO_NORM = 1e-9
"""A star vector shorter than this is treated as zero."""
SIGMA_MAX = 1.0
"""Largest noise sigma accepted, radians: a linear propagation of errors says nothing
about errors of a radian, and beyond it the covariance could overflow."""


def deg_text(angle: float) -> str:
    """A threshold in degrees as the messages quote it: ``30``, ``0.05``."""
    return f"{angle / DEG:g}"


def poor_theta_range() -> str:
    """``"30-150"``: where theta (or a star separation) draws no warning, in degrees."""
    return f"{deg_text(POOR_THETA)}-{deg_text(math.pi - POOR_THETA)}"


def phi_degenerate_message(j: int, phi: float, sin_phi: float) -> tuple[str, str, float]:
    """The refusal of rotation ``j`` (phi in radians): message, quantity and value in degrees."""
    phi_deg = phi / DEG
    return (
        f"phi{j} = {phi_deg:.4f} deg (sin phi{j} = {sin_phi:.2e} < {DEGENERATE_SIN:g}): the "
        f"stack {'barely turned' if phi_deg < 90 else 'turned nearly 180 deg'} between "
        f"attitudes {j} and {j + 1}, so R^T - R vanishes and eigen axis {j} is 0/0; maneuver "
        f"between {deg_text(POOR_PHI)} and {deg_text(math.pi - POOR_PHI)} deg",
        f"phi{j}",
        phi_deg,
    )


def theta_z_message(torquing_z: float, cos_z: float) -> tuple[str, str, float]:
    """The refusal of a required theta_Z (radians) at +-90 deg: message, quantity, degrees."""
    tz = torquing_z / DEG
    return (
        f"theta_Z = {tz:.4f} deg (cos theta_Z = {cos_z:.2e} < {DEGENERATE_SIN:g}): the required "
        "middle torquing angle is at +-90 deg, where Z'_D (1969 eq 13; i_Z in 1972 eq 12) is "
        "0/0 and only theta_Y +- theta_X is determined; torque in two steps through an "
        "intermediate REFSMMAT",
        "theta_z",
        tz,
    )


def mga_where(csm_gimbals: FloatArray, lm_gimbals: FloatArray) -> str:
    """The vehicle and attitude of the reading with the largest |sin MGA| of one case.

    ``csm_gimbals``, ``lm_gimbals``: ``(k, 3)`` (IGA, MGA, OGA) in radians, attitude 1 first.
    """
    sin_mga = np.abs(np.sin(np.stack([csm_gimbals[:, 1], lm_gimbals[:, 1]])))  # (2, k)
    vehicle, attitude = np.unravel_index(int(np.argmax(sin_mga)), sin_mga.shape)
    return f"{('CSM', 'LM')[vehicle]} at attitude {attitude + 1}"


def mga_message(sin_mga_max: float, where: str | None = None) -> str:
    """The gimbal-lock warning from the largest |sin MGA| of a case's readings; ``where``
    names that reading ("LM at attitude 2")."""
    mga = float(np.arcsin(min(sin_mga_max, 1.0))) / DEG
    return (
        f"{where or 'a reading'}: |MGA| = {mga:.2f} deg, above {deg_text(GIMBAL_LOCK_WARN)} deg: "
        "the Apollo computer lit GIMBAL LOCK there, so the reading is not trustworthy"
    )


def noise_sigma(noise: object, name: str = "noise", cdu: bool = True) -> float:
    """The noise sigma in radians: ``"cdu"`` (if ``cdu``) or a number in [0, SIGMA_MAX]."""
    if cdu and isinstance(noise, str) and noise == "cdu":
        return CDU_SIGMA
    what = f"a sigma >= 0 in radians (at most {SIGMA_MAX:g})"
    return check_nonnegative(name, noise, f"'cdu' or {what}" if cdu else what, SIGMA_MAX)


def zero_stars(name: str, arr: FloatArray, on_invalid: str) -> npt.NDArray[np.bool_]:
    """Per-case mask of star pairs with a zero vector; raises at the first one if asked."""
    with np.errstate(invalid="ignore"):  # NaN stars are the finiteness check's business
        length = vector_length(arr)
    zero = length < ZERO_NORM
    if on_invalid == "raise" and zero.any():
        idx = tuple(int(i) for i in np.argwhere(zero)[0])
        raise ValueError(
            f"Expected `{name}` to hold nonzero star direction vectors (length >= "
            f"{ZERO_NORM:g}), got {arr[idx].tolist()} (length {float(length[idx]):.3g}) for star "
            f"{idx[-1] + 1}" + (f" at index {idx[:-1]}" if idx[:-1] else "")
        )
    return np.asarray(zero.any(axis=-1))
