"""Reason codes for refused cases and warning codes for poor geometry.

Both are bit flags so one integer per case can carry several of them; a batch
result holds an integer array of them, and ``0`` means none.
"""

from __future__ import annotations

import enum


class Reason(enum.IntFlag):
    """Why a case has no solution (``valid`` is False and its outputs are NaN).

    Attributes
    ----------
    NONFINITE_INPUT : Reason
        A gimbal angle, star component or matrix element is NaN or infinite.
    NOT_ORTHONORMAL : Reason
        A REFSMMAT or M_R-DS is not a proper rotation matrix to 1e-6.
    ZERO_VECTOR : Reason
        A star vector has zero length.
    PHI1_DEGENERATE : Reason
        Rotation 1 (attitude 1 to 2) is within sin(phi) < 1e-3 of 0 or 180 deg.
    PHI2_DEGENERATE : Reason
        Rotation 2 (attitude 2 to 3) is within sin(phi) < 1e-3 of 0 or 180 deg.
    AXES_PARALLEL : Reason
        The two eigen axes (or the two stars) are parallel to sin(theta) < 1e-3.
    THETA_Z_NEAR_90 : Reason
        The required middle torquing angle is within cos(theta_Z) < 1e-3 of +-90 deg.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> g = np.radians([[20.0, 10.0, 30.0]] * 3)
    >>> sol = solver.docked_torquing_angles(g, g + [np.pi, 0.0, 0.0], on_invalid="nan")
    >>> bool(sol.valid), bool(sol.reason & solver.Reason.PHI1_DEGENERATE)
    (False, True)
    >>> print(sol.torquing)
    [nan nan nan]
    """

    NONFINITE_INPUT = enum.auto()
    """A gimbal angle, star component or matrix element is NaN or infinite."""
    NOT_ORTHONORMAL = enum.auto()
    """A REFSMMAT or M_R-DS is not a proper rotation matrix to 1e-6."""
    ZERO_VECTOR = enum.auto()
    """A star vector has zero length."""
    PHI1_DEGENERATE = enum.auto()
    """Rotation 1 (attitude 1 to 2) is within sin(phi) < 1e-3 of 0 or 180 deg."""
    PHI2_DEGENERATE = enum.auto()
    """Rotation 2 (attitude 2 to 3) is within sin(phi) < 1e-3 of 0 or 180 deg."""
    AXES_PARALLEL = enum.auto()
    """The two eigen axes (or the two stars) are parallel to sin(theta) < 1e-3."""
    THETA_Z_NEAR_90 = enum.auto()
    """The required middle torquing angle is within cos(theta_Z) < 1e-3 of +-90 deg."""


class Warn(enum.IntFlag):
    """Usable but poor geometry; the solution is returned with these set.

    Attributes
    ----------
    PHI1_SMALL : Warn
        phi1 below 30 deg: eigen axis 1 is sensitive to reading noise.
    PHI2_SMALL : Warn
        phi2 below 30 deg: eigen axis 2 is sensitive to reading noise.
    THETA_POOR : Warn
        theta below 30 or above 150 deg: the second axis of the frame is poorly defined.
    MGA_HIGH : Warn
        A reading has ``|MGA|`` above 70 deg (the Apollo computer lit GIMBAL LOCK there).
    PHI_DISAGREE : Warn
        CSM and LM disagree on a rotation angle by more than reading errors explain.
    THETA_DISAGREE : Warn
        CSM and LM disagree on theta by more than reading errors explain.
    STAR_ANGLE_DIFFERENCE : Warn
        The sighted star separation differs from the catalogued one beyond the tolerance.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> # Rotations of 20 and 70 deg: usable, but the first is small.
    >>> attitudes = sim.maneuver(np.eye(3), [[0, 0, 1], [1, 0, 0]], np.radians([20.0, 70.0]))
    >>> truth = sim.simulate_docked(attitudes, refsmmat_csm=np.eye(3), refsmmat_lm=np.eye(3))
    >>> sol = solver.docked_torquing_angles(truth.csm_gimbals, truth.lm_gimbals)
    >>> solver.Warn(int(sol.warning_flags))
    <Warn.PHI1_SMALL: 1>
    >>> print(sol.warnings[0].split(":")[0])
    phi1 = 20.0000 deg is below 30 deg
    """

    PHI1_SMALL = enum.auto()
    """phi1 below 30 deg: eigen axis 1 is sensitive to reading noise."""
    PHI2_SMALL = enum.auto()
    """phi2 below 30 deg: eigen axis 2 is sensitive to reading noise."""
    THETA_POOR = enum.auto()
    """theta below 30 or above 150 deg: the second axis of the frame is poorly defined."""
    MGA_HIGH = enum.auto()
    """A reading has ``|MGA|`` above 70 deg (the Apollo computer lit GIMBAL LOCK there)."""
    PHI_DISAGREE = enum.auto()
    """CSM and LM disagree on a rotation angle by more than reading errors explain."""
    THETA_DISAGREE = enum.auto()
    """CSM and LM disagree on theta by more than reading errors explain."""
    STAR_ANGLE_DIFFERENCE = enum.auto()
    """The sighted star separation differs from the catalogued one beyond the tolerance."""


def reason_names(code: int) -> list[str]:
    """Names of the :class:`Reason` flags set in ``code``, lower case, in bit order."""
    return [r.name.lower() for r in Reason if r.name and code & r]


def warn_names(code: int) -> list[str]:
    """Names of the :class:`Warn` flags set in ``code``, lower case, in bit order."""
    return [w.name.lower() for w in Warn if w.name and code & w]
