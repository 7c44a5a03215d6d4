"""Shuttle fine-alignment gyro torquing angles from two star sightings (GN&C Eq. Doc. 20, 1972).

Equation numbers are the document's:

- eqs 5a/5b: the stars in desired stable-member (SM) coordinates,
  ``i_jDS = M_R-DS i_jR``;
- eqs 6-7: the triads ``i_XU = i_1S``, ``i_YU = unit(i_1S x i_2S)``,
  ``i_ZU = i_XU x i_YU`` and the same from ``i_1DS, i_2DS`` (the text's minus
  signs are OCR renderings of vector underbars, and 6c's ``i_XY`` is ``i_YU``);
- eqs 8-11: the desired SM axes in present SM coordinates, rows
  ``x_D, y_D, z_D`` of ``U_D^T U``;
- eqs 12-15: the torquing angles, the same extraction as the 1969 note's
  eqs 13-16 (Figure 2c swaps sin and cos of theta_X; eq 15 is right).

The star angle difference check compares the angle between the two sighted
stars with the catalogued angle between the same stars.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _components as c
from ._batch import run_chunked
from ._cases import Cases
from ._results import StarsChunk
from .checks import as_float_array, check_nonnegative, check_on_invalid
from .frames import frame_to_frame, torquing_from_a1, two_vector_frame
from .policy import (
    DEGENERATE_SIN,
    EDGE,
    POOR_THETA,
    STAR_ANGLE_TOL,
    Reason,
    Warn,
    deg_text,
    poor_theta_range,
    theta_z_message,
    zero_stars,
)
from .units import DEG

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class StarSolution:
    """Result of :func:`star_torquing_angles`.  Angles in radians; batch shape ``(...)``.

    Attributes
    ----------
    torquing : (..., 3)
        Gyro torquing angles (theta_X, theta_Y, theta_Z), applied Y, Z, X.
    star_angle_present, star_angle_reference : (...)
        Angle between the two stars as sighted and as catalogued.
    warnings, warning_flags, valid, reason : tuple of str, and ndarrays of shape (...)
        As in :class:`solver.DockedSolution`.
    desired_in_present : (..., 3, 3)
        Rows ``x_D, y_D, z_D``: the desired SM axes in present SM coordinates.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> stars = np.array([[1.0, 0.0, 0.0], [0.0, 0.6, 0.8]])
    >>> # Star 2 sighted 0.2 deg from where it should be: the star angle check fails.
    >>> sighted = np.array([[1.0, 0.0, 0.0], [np.sin(np.radians(0.2)), 0.6, 0.8]])
    >>> sol = solver.star_torquing_angles(sighted, stars, np.eye(3))
    >>> solver.Warn(int(sol.warning_flags)), sol.desired_in_present.shape
    (<Warn.STAR_ANGLE_DIFFERENCE: 64>, (3, 3))
    >>> print(sol.warnings[0].split(" (")[0])
    star angle difference -0.2000 deg
    """

    torquing: FloatArray
    star_angle_present: FloatArray
    star_angle_reference: FloatArray
    warnings: tuple[str, ...]
    warning_flags: npt.NDArray[np.int64]
    valid: npt.NDArray[np.bool_]
    reason: npt.NDArray[np.int64]
    desired_in_present: FloatArray


def _angle(a: FloatArray, b: FloatArray) -> FloatArray:
    """Angle between (3, n) unit vectors, accurate at every separation."""
    return np.arctan2(np.sqrt(c.dot(x := c.cross(a, b), x)), c.dot(a, b))


def kernel(
    present: FloatArray, reference: FloatArray, m: FloatArray, *, star_angle_tol: float
) -> StarsChunk:
    """Eqs 5-15 on component-major stars ``(2, 3, n)`` and ``M_R-DS`` ``(3, 3, n or 1)``,
    with each case's refusal reasons and warning flags.  The stars may have any length."""
    s1 = c.unit_any(present[0])
    s2 = c.unit_any(present[1])
    r1 = c.unit_any(reference[0])
    r2 = c.unit_any(reference[1])
    d1, _ = c.unit(c.matvec(m, r1))  # eq 5a (M_R-DS is a rotation only to 1e-6: keep them unit)
    d2, _ = c.unit(c.matvec(m, r2))  # eq 5b
    u, sin_s = two_vector_frame(s1, s2)  # eq 6
    u_d, sin_d = two_vector_frame(d1, d2)  # eq 7
    xd = frame_to_frame(u_d, u)  # eq 10: rows x_D, y_D, z_D
    torquing, cos_z = torquing_from_a1(xd)  # eqs 12-15
    ap, ar = _angle(s1, s2), _angle(r1, r2)
    sin_between = np.minimum(sin_s, sin_d)
    reason = np.where(sin_between < DEGENERATE_SIN, int(Reason.AXES_PARALLEL), 0)
    reason |= np.where(cos_z < DEGENERATE_SIN, int(Reason.THETA_Z_NEAR_90), 0)
    poor = (ar < POOR_THETA - EDGE) | (ar > np.pi - POOR_THETA + EDGE)
    flags = np.where(poor, int(Warn.THETA_POOR), 0)
    flags |= np.where(np.abs(ap - ar) > star_angle_tol, int(Warn.STAR_ANGLE_DIFFERENCE), 0)
    return StarsChunk(
        torquing=torquing,
        desired_in_present=xd,
        angle_present=ap,
        angle_reference=ar,
        sin_between=sin_between,
        sin_present=sin_s,
        sin_reference=sin_d,
        cos_z=cos_z,
        reason=reason.astype(np.int64),
        flags=flags.astype(np.int64),
    )


def star_torquing_angles(
    stars_present: npt.ArrayLike,
    stars_reference: npt.ArrayLike,
    m_r_ds: npt.ArrayLike,
    *,
    star_angle_tol: float = STAR_ANGLE_TOL,
    on_invalid: str = "raise",
) -> StarSolution:
    """Gyro torquing angles from two stars sighted in the present platform (1972 method).

    Parameters
    ----------
    stars_present : array_like, shape (..., 2, 3)
        The two star directions in present stable-member coordinates (unit
        vectors; other lengths are normalized, zero is refused).
    stars_reference : array_like, shape (..., 2, 3)
        The same stars in reference coordinates (the star catalog).
    m_r_ds : array_like, shape (..., 3, 3)
        Reference to desired stable member (a REFSMMAT).
    star_angle_tol : float
        Radians; a sighted star separation further than this from the
        catalogued one gets a warning.
    on_invalid : {"raise", "nan"}
        As in :func:`solver.docked_torquing_angles`.

    Returns
    -------
    StarSolution
        The torquing angles in radians, the star angles sighted and catalogued, and the
        warnings, with the batch shape of the inputs.

    Raises
    ------
    ValueError
        Malformed input: shape, NaN or inf, a zero star vector, an M_R-DS that
        is not a rotation.
    solver.DegenerateGeometryError
        The stars are parallel (sin of their separation < 1e-3) or the
        required theta_Z is within cos < 1e-3 of +-90 deg.

    See Also
    --------
    predicted_star_error : The 1-sigma error of this solution for a sighting noise.
    torque_platform : The platform these angles leave.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> from solver.rotations import rotation_from_vector
    >>> # Two catalogue stars, sighted on a platform 0.1 deg off the desired one about each axis.
    >>> stars = np.array([[1.0, 0.0, 0.0], [0.0, 0.6, 0.8]])
    >>> present = rotation_from_vector(np.radians([0.1, 0.1, 0.1]))
    >>> sol = solver.star_torquing_angles(sim.simulate_stars(stars, present), stars, np.eye(3))
    >>> print(np.degrees(sol.torquing).round(5))
    [0.09991 0.09991 0.10009]
    >>> print(np.degrees(sim.true_torquing_angles(present, np.eye(3))).round(5))
    [0.09991 0.09991 0.10009]
    >>> # The star angle check: the sighted and catalogue separations agree.
    >>> print(f"{np.degrees(sol.star_angle_present):.4f} {np.degrees(sol.star_angle_reference):.4f}")
    90.0000 90.0000
    """
    on_inv = check_on_invalid(on_invalid)
    tol = check_nonnegative("star_angle_tol", star_angle_tol)
    form = "two star unit vectors"
    present = as_float_array("stars_present", stars_present, (2, 3), form)
    reference = as_float_array("stars_reference", stars_reference, (2, 3), form)
    m = as_float_array("m_r_ds", m_r_ds, (3, 3), "a rotation matrix, reference to desired SM")
    cases = Cases(on_inv)
    for name, arr in (("stars_present", present), ("stars_reference", reference)):
        cases.add(name, arr)
        cases.mark(zero_stars(name, arr, on_inv), Reason.ZERO_VECTOR)
    m = cases.add("m_r_ds", m, rotation=True)
    cases.freeze()
    res = run_chunked(
        kernel,
        [cases.rows(present), cases.rows(reference), cases.rows(m)],
        cases.n,
        sanitize=cases.sanitize,
        star_angle_tol=tol,
    )
    cases.merge(res.reason)
    cases.raise_first(lambda reason, i: _degenerate_message(reason, i, res))
    ap, ar, flags = res.angle_present, res.angle_reference, res.flags

    def message(w: Warn, i: int) -> str:
        if w is Warn.THETA_POOR:
            return (
                f"the stars are {float(ar[i]) / DEG:.4f} deg apart, outside {poor_theta_range()} deg: the "
                "second axis of the star frame is poorly defined; pick stars further apart"
            )
        return (
            f"star angle difference {float(ap[i] - ar[i]) / DEG:+.4f} deg (sighted "
            f"{float(ap[i]) / DEG:.4f} deg, catalogued {float(ar[i]) / DEG:.4f} deg) exceeds "
            f"{tol / DEG:.4f} deg: a mark is bad or a star was misidentified"
        )

    msgs = cases.describe_warnings(flags, message)
    return StarSolution(
        torquing=cases.output(res.torquing),
        star_angle_present=cases.output(res.angle_present),
        star_angle_reference=cases.output(res.angle_reference),
        warnings=msgs,
        warning_flags=cases.shaped(flags),
        valid=cases.valid(),
        reason=cases.reasons(),
        desired_in_present=cases.output(res.desired_in_present),
    )


def _degenerate_message(reason: Reason, i: int, res: StarsChunk) -> tuple[str, str, float]:
    if reason is Reason.AXES_PARALLEL:
        # Name the pair that is degenerate, with its own angle and sine: the sighted pair
        # (eq 6, i_1S x i_2S) or the catalogued one (eq 7, the desired-SM stars).
        sighted = float(res.sin_present[i]) < DEGENERATE_SIN
        which, angle, sin, eq = (
            ("sighted", res.angle_present, res.sin_present, "i_1S x i_2S")
            if sighted
            else ("catalogued", res.angle_reference, res.sin_reference, "i_1DS x i_2DS")
        )
        sep = float(angle[i]) / DEG
        return (
            f"the {which} stars are {sep:.4f} deg apart (sin = "
            f"{float(sin[i]):.2e} < {DEGENERATE_SIN:g}): unit({eq}) is 0/0; "
            f"pick two stars at least {deg_text(POOR_THETA)} deg apart",
            "star_separation",
            sep,
        )
    return theta_z_message(float(res.torquing[2, i]), float(res.cos_z[i]))
