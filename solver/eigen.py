"""The eigen vector method: LM IMU torquing angles while docked (MSC IN 69-FM-239, 1969).

Gimbal angles read at the same moment from the CSM and LM IMUs at several
attitudes of the docked stack give the stack's rotation axes ("eigen vectors")
in both stable members.  A two-vector frame built from them in each platform
locates the LM platform relative to the CSM platform without any knowledge of
how the two navigation bases are mounted relative to each other.

Equation numbers are the note's:

- eq 1: SMNB for each reading (:mod:`solver.gimbals`);
- eqs 2-7: ``R = SMNB_a^T SMNB_b``, ``S = R^T - R``, ``RV = Unit[S32, S13, S21]``;
- eqs 19-22 (mode 2): the docked X axis, ``-row 1`` of the CSM SMNB and
  ``+row 1`` of the LM SMNB at one attitude, replaces RV2;
- eqs 8-11: the frames N (CSM) and M (LM); eq 12: ``A = N^T M``;
- section 4: ``A1 = REFSMMAT_LM,desired REFSMMAT_CSM,actual^T A`` (option);
- eqs 13-16 with ARCTRIG: the torquing angles (inner Y, middle Z, outer X);
- eq 17: phi from the trace; eq 18: ``theta = ARCOS[RV1_CSM . RV2_CSM]``.

Corrections to the OCR text (eq 5b's lost transpose, eq 18's dot product, the
section-4 A1 line, the mode-2 footnote) are listed in the README and pinned by
``tests/test_errata.py``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _components as c
from ._batch import Outputs, run_chunked
from ._cases import Cases, finish, prepare_refsmmat_option
from .checks import as_float_array, check_on_invalid
from .flags import Reason, Warn
from .gimbals import extract_yzx, smnb_from_trig
from .units import CDU_COUNT, DEG

FloatArray = npt.NDArray[np.float64]

DEGENERATE_SIN = 1e-3
"""sin(phi), sin(theta) or cos(theta_Z) below which the formulas are 0/0 and a case is refused."""
POOR_PHI = 30.0 * DEG
"""phi below this gets a warning."""
POOR_THETA = 30.0 * DEG
"""theta below this, or above 180 deg minus this, gets a warning."""
GIMBAL_LOCK_WARN = 70.0 * DEG
"""|MGA| above this gets a warning (the Apollo computer's GIMBAL LOCK light)."""
SIN_GIMBAL_LOCK_WARN = float(np.sin(GIMBAL_LOCK_WARN + 1e-9))
"""The same test on |sin MGA| = |SMNB(1,2)|, which every MGA representation shares."""
ROUNDING_FLOOR = 1e-7
"""Added to the consistency tolerances: the float64 rounding of ARCOS near 0 (radians)."""
EDGE = 1e-9
"""Radians of slack at the warning thresholds, so that a geometry set exactly at 30 deg
is not flagged for the rounding of its own computation."""


@dataclass(frozen=True)
class DockedSolution:
    """Result of :func:`docked_torquing_angles`.  Angles in radians; batch shape ``(...)``.

    Attributes
    ----------
    torquing : (..., 3)
        Gyro torquing angles (theta_X, theta_Y, theta_Z) = (OT, IN, MI).  Torque
        Y first, then Z, then X: ``REFSMMAT_new = Q3(x) Q2(z) Q1(y) REFSMMAT_old``.
    phi1, phi2 : (...)
        Rotation angles of the stack from attitude 1 to 2 and 2 to 3, from the
        CSM readings (eq 17); ``phi2`` is None in mode 2.
    theta : (...)
        Angle between the two eigen axes from the CSM readings (eq 18).
    warnings : tuple of str
        Poor-geometry messages (for a batch: counts and the first index).
    warning_flags : (...) int
        :class:`solver.flags.Warn` bits per case.
    valid, reason : (...) bool and int
        False and the :class:`solver.flags.Reason` bits where a case was refused
        (only with ``on_invalid="nan"``; its outputs are then NaN).
    phi1_lm, phi2_lm, theta_lm : (...)
        The same angles from the LM readings; they agree with the CSM's up to
        reading errors when the readings are consistent.
    rv1_csm, rv2_csm, rv1_lm, rv2_lm : (..., 3)
        The eigen axes in CSM and LM stable-member coordinates (in mode 2, RV2
        is the docked X axis).
    a1 : (..., 3, 3)
        ``A1``: rows are the desired SM axes in present LM SM coordinates.
    mode : int
        1 or 2.
    """

    torquing: FloatArray
    phi1: FloatArray
    phi2: FloatArray | None
    theta: FloatArray
    warnings: tuple[str, ...]
    warning_flags: npt.NDArray[np.int64]
    valid: npt.NDArray[np.bool_]
    reason: npt.NDArray[np.int64]
    phi1_lm: FloatArray
    phi2_lm: FloatArray | None
    theta_lm: FloatArray
    rv1_csm: FloatArray
    rv2_csm: FloatArray
    rv1_lm: FloatArray
    rv2_lm: FloatArray
    a1: FloatArray
    mode: int


def eigen_axis(
    a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Eqs 2-4 and 17 for component-major SMNBs ``a``, ``b`` of shape ``(3, 3, n)``.

    ``R = a^T b``, ``S = R^T - R``, ``RV = Unit[S32, S13, S21]``,
    ``phi = ARCOS[(trace R - 1) / 2]``.

    Returns ``(RV, sin_phi, phi, sin_half_phi)``: the unit eigen axis ``(3, n)``,
    ``|[S32, S13, S21]| / 2 = sin(phi)``, phi, and ``sin(phi / 2)`` (for the
    consistency tolerances).
    """
    r = c.transpose_times(a, b)  # eqs 2a/2b, 5a/5b
    v = c.alloc((3,), r[0, 0])
    np.subtract(r[1, 2], r[2, 1], out=v[0])  # S32 = R23 - R32
    np.subtract(r[2, 0], r[0, 2], out=v[1])  # S13 = R31 - R13
    np.subtract(r[0, 1], r[1, 0], out=v[2])  # S21 = R12 - R21
    rv, norm = c.unit(v)  # eqs 3, 4, 6, 7
    cos_phi = np.clip(0.5 * (r[0, 0] + r[1, 1] + r[2, 2] - 1.0), -1.0, 1.0)
    return rv, 0.5 * norm, np.arccos(cos_phi), np.sqrt(0.5 * (1.0 - cos_phi))


def two_vector_frame(v1: FloatArray, v2: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Eqs 8-11 (1972 eqs 6-7): rows ``UX, UY, UZ`` as a ``(3, 3, n)`` matrix, and ``|UX x U2|``.

    ``UX = Unit[v1]``, ``UY = Unit[Unit[v1] x Unit[v2]]``, ``UZ = UX x UY``.
    The second output is sin of the angle between the vectors; where it is 0
    the frame is undefined (UY is then 0) and the caller refuses the case.
    """
    ux, _ = c.unit(v1)
    u2, _ = c.unit(v2)
    uy, sin_between = c.unit(c.cross(ux, u2))
    frame = c.alloc((3, 3), ux[0])
    frame[0], frame[1], frame[2] = ux, uy, c.cross(ux, uy)
    return frame, sin_between


def torquing_from_a1(a1: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Eqs 13-16 on a component-major ``A1`` (3, 3, n): ``((x, y, z) as (3, n), cos theta_Z)``."""
    y, z, x, cos_z = extract_yzx(
        a1[0, 0], a1[0, 1], a1[0, 2], a1[1, 0], a1[1, 2], a1[2, 0], a1[2, 2]
    )
    out = c.alloc((3,), x)
    out[0], out[1], out[2] = x, y, z
    return out, cos_z


def _kernel(
    csm: FloatArray,
    lm: FloatArray,
    g: FloatArray | None,
    *,
    mode: int,
    x_axis_attitude: int,
    reading_error: float,
) -> Outputs:
    """The whole method on component-major readings ``(k, 3, n)``; ``g`` is the option's
    ``REFSMMAT_LM,desired REFSMMAT_CSM^T`` as ``(3, 3, n or 1)`` or None.

    Eqs 2-4 (CSM) and 5-7 (LM), and eqs 8-9 and 10-11, are the same formulas
    on each vehicle's readings, so both vehicles go through them together: the
    CSM cases in columns ``:n`` and the LM cases in ``n:``.  The refusal
    reasons and warning flags of each case are worked out here too, so that
    they run chunk by chunk on every core.
    """
    n = csm.shape[-1]
    k = csm.shape[0]
    # Every reading in one array (angle, attitude, case), CSM cases then LM cases, so that
    # eq 1 and eqs 2-7 are each a few long passes (long passes are what two threads share).
    both = np.empty((3, k, 2 * n))
    both[..., :n] = csm.transpose(1, 0, 2)
    both[..., n:] = lm.transpose(1, 0, 2)
    flat = both.reshape(3, k * 2 * n)
    s_all = smnb_from_trig(np.sin(flat), np.cos(flat))  # eq 1: (3, 3, k * 2n)
    w = 2 * n
    out: Outputs = {}
    if mode == 1:
        # R1 = SMNB1^T SMNB2 and R2 = SMNB2^T SMNB3 for both vehicles, in one pass.
        rv, sin_phi, phi, half = eigen_axis(s_all[..., : 2 * w], s_all[..., w:])
        rv1, rv2 = rv[:, :w], rv[:, w:]
        sin1, phi1, half1 = sin_phi[:w], phi[:w], half[:w]
        out.update(
            phi2=phi[w + 0 : w + n],
            phi2_lm=phi[w + n :],
            sin_phi2=np.minimum(sin_phi[w : w + n], sin_phi[w + n :]),
            sin_half_phi2=half[w : w + n],
        )
    else:
        rv1, sin1, phi1, half1 = eigen_axis(s_all[..., :w], s_all[..., w:])
        # Eqs 20a/20b and 22a/22b: -row 1 of the CSM SMNB, +row 1 of the LM's (LM +X is CSM -X).
        j = x_axis_attitude - 1
        rv2, _ = c.unit(s_all[0, :, j * w : (j + 1) * w] * np.repeat([-1.0, 1.0], n))
    frames, sin_t = two_vector_frame(rv1, rv2)  # eqs 8-9 (N) and 10-11 (M)
    a = c.transpose_times(frames[..., :n], frames[..., n:])  # eq 12: A = N^T M
    a1 = a if g is None else c.times(g, a)  # section 4 option
    torquing, cos_z = torquing_from_a1(a1)  # eqs 13-16
    theta = c.arccos_clipped(c.dot(rv1, rv2))  # eq 18 (a dot product)
    # |sin MGA| = |SMNB(1,2)|, the largest over all the readings of a case.
    sin_mga = np.abs(s_all[0, 1]).reshape(k, 2, n).max(axis=(0, 1))
    out.update(
        torquing=torquing,
        phi1=phi1[:n],
        phi1_lm=phi1[n:],
        theta=theta[:n],
        theta_lm=theta[n:],
        rv1_csm=rv1[:, :n],
        rv2_csm=rv2[:, :n],
        rv1_lm=rv1[:, n:],
        rv2_lm=rv2[:, n:],
        a1=a1,
        sin_phi1=np.minimum(sin1[:n], sin1[n:]),
        sin_theta=np.minimum(sin_t[:n], sin_t[n:]),
        cos_z=cos_z,
        sin_mga_max=sin_mga,
        sin_half_phi1=half1[:n],
    )
    out["reason"] = _refusals(out, mode)
    out["flags"] = _warnings(out, mode, reading_error)
    return out


def _refusals(res: Outputs, mode: int) -> npt.NDArray[np.int64]:
    """Reason bits of the cases the formulas cannot serve (0/0 in a unit vector)."""
    reason = np.where(res["sin_phi1"] < DEGENERATE_SIN, int(Reason.PHI1_DEGENERATE), 0)
    if mode == 1:
        reason |= np.where(res["sin_phi2"] < DEGENERATE_SIN, int(Reason.PHI2_DEGENERATE), 0)
    reason |= np.where(res["sin_theta"] < DEGENERATE_SIN, int(Reason.AXES_PARALLEL), 0)
    reason |= np.where(res["cos_z"] < DEGENERATE_SIN, int(Reason.THETA_Z_NEAR_90), 0)
    return reason.astype(np.int64)


def _check_int(name: str, value: object, allowed: tuple[int, ...]) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value not in allowed:
        raise ValueError(
            f"Expected `{name}` to be one of {', '.join(map(str, allowed))}, got {value!r}"
        )
    return int(value)


def _check_reading_error(value: object) -> float:
    try:
        e = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        e = float("nan")
    if not (np.isfinite(e) and e >= 0.0):
        raise ValueError(
            f"Expected `reading_error` to be a finite angle >= 0 in radians, got {value!r}"
        )
    return e


def docked_torquing_angles(
    csm_gimbals: npt.ArrayLike,
    lm_gimbals: npt.ArrayLike,
    *,
    mode: int = 1,
    x_axis_attitude: int = 1,
    refsmmat_csm: npt.ArrayLike | None = None,
    refsmmat_lm_desired: npt.ArrayLike | None = None,
    reading_error: float = CDU_COUNT / 2,
    on_invalid: str = "raise",
) -> DockedSolution:
    """LM gyro torquing angles from simultaneous CSM and LM gimbal readings (eigen vector method).

    Parameters
    ----------
    csm_gimbals, lm_gimbals : array_like, shape (..., k, 3)
        Gimbal angles (IGA, MGA, OGA) in radians at k docked attitudes, read at
        the same moment from both IMUs, attitude 1 first.  k = 3 in mode 1 and
        k = 2 in mode 2.  Leading dimensions are a batch and broadcast.
    mode : {1, 2}
        1: three attitudes, two eigen axes.  2: two attitudes and the docked X
        axis (assumes the LM and CSM X axes are antiparallel).
    x_axis_attitude : {1, 2}
        Mode 2 only: the attitude whose readings give the X axis (eqs 20a/22a
        or 20b/22b).
    refsmmat_csm, refsmmat_lm_desired : array_like, shape (..., 3, 3), optional
        Both or neither.  Given, the LM is torqued to ``refsmmat_lm_desired``
        instead of to the CSM platform (the note's REFSMMAT option).
    reading_error : float
        Largest error of one gimbal reading, radians (default half a CDU
        count, the quantization bound).  It sets the CSM/LM consistency test.
    on_invalid : {"raise", "nan"}
        "raise" (default): the first refused case raises.  "nan": refused cases
        come back as NaN with ``valid`` False and their ``reason`` bits.

    Returns
    -------
    DockedSolution

    Raises
    ------
    ValueError
        Malformed input: shape, NaN or inf, a REFSMMAT that is not a rotation,
        an attitude count that does not fit the mode.
    solver.DegenerateGeometryError
        phi within sin(phi) < 1e-3 of 0 or 180 deg, eigen axes parallel to
        sin(theta) < 1e-3, or a required theta_Z within cos < 1e-3 of +-90 deg.
    """
    on_inv = check_on_invalid(on_invalid)
    mode = _check_int("mode", mode, (1, 2))
    xatt = _check_int("x_axis_attitude", x_axis_attitude, (1, 2))
    if mode == 1 and xatt != 1:
        raise ValueError(
            f"Expected `x_axis_attitude` only with mode 2, got x_axis_attitude={xatt} with mode 1"
        )
    err = _check_reading_error(reading_error)
    k = 3 if mode == 1 else 2
    form = f"{k} attitudes x (IGA, MGA, OGA) in radians for mode {mode}"
    csm = as_float_array("csm_gimbals", csm_gimbals, (k, 3), form)
    lm = as_float_array("lm_gimbals", lm_gimbals, (k, 3), form)

    cases = Cases(on_inv)
    cases.add("csm_gimbals", csm)
    cases.add("lm_gimbals", lm)
    g = prepare_refsmmat_option(cases, refsmmat_csm, refsmmat_lm_desired)
    cases.freeze()
    res = run_chunked(
        _kernel,
        [cases.rows(csm), cases.rows(lm), cases.rows(g)],
        cases.n,
        sanitize=cases.sanitize,
        mode=mode,
        x_axis_attitude=xatt,
        reading_error=err,
    )
    cases.merge(res["reason"])
    cases.raise_first(lambda reason, i: _degenerate_message(reason, i, res, mode))

    flags = res["flags"]
    msgs = cases.describe_warnings(flags, lambda w, i: _warning_message(w, i, res, mode, err))
    f = finish(cases, res)
    return DockedSolution(
        torquing=f("torquing", 1),
        phi1=f("phi1"),
        phi2=f("phi2") if mode == 1 else None,
        theta=f("theta"),
        warnings=msgs,
        warning_flags=cases.shaped(flags),
        valid=cases.valid(),
        reason=cases.reasons(),
        phi1_lm=f("phi1_lm"),
        phi2_lm=f("phi2_lm") if mode == 1 else None,
        theta_lm=f("theta_lm"),
        rv1_csm=f("rv1_csm", 1),
        rv2_csm=f("rv2_csm", 1),
        rv1_lm=f("rv1_lm", 1),
        rv2_lm=f("rv2_lm", 1),
        a1=f("a1", 2),
        mode=mode,
    )


def consistency_tolerances(
    sin_half_phi1: FloatArray, sin_half_phi2: FloatArray | None, reading_error: float
) -> tuple[float, FloatArray]:
    """Largest CSM-minus-LM differences of phi and theta that reading errors explain.

    Each SMNB is off by a rotation of at most ``3 e`` (three gimbal angles, each
    off by at most ``e``), so each phi is off by at most ``6 e`` (the angle of a
    rotation is a metric) and each eigen axis, to first order, by at most
    ``6 e / (2 sin(phi / 2))``; the mode-2 X axis by at most ``3 e``.  A
    CSM-minus-LM difference doubles each bound.  Returns (phi_tol, theta_tol)
    in radians.  Arguments are sin(phi / 2) of the CSM's rotations (None for mode 2).
    """
    e = reading_error
    phi_tol = 12.0 * e + ROUNDING_FLOOR
    axis1 = 3.0 * e / np.maximum(sin_half_phi1, 1e-12)
    axis2 = 3.0 * e / np.maximum(sin_half_phi2, 1e-12) if sin_half_phi2 is not None else 3.0 * e
    return phi_tol, 2.0 * (axis1 + axis2) + ROUNDING_FLOOR


def _warnings(res: Outputs, mode: int, err: float) -> npt.NDArray[np.int64]:
    phi2 = res.get("phi2")
    flags = np.zeros(res["phi1"].shape, dtype=np.int64)
    flags |= np.where(res["phi1"] < POOR_PHI - EDGE, int(Warn.PHI1_SMALL), 0)
    theta = res["theta"]
    poor = (theta < POOR_THETA - EDGE) | (theta > np.pi - POOR_THETA + EDGE)
    flags |= np.where(poor, int(Warn.THETA_POOR), 0)
    flags |= np.where(res["sin_mga_max"] > SIN_GIMBAL_LOCK_WARN, int(Warn.MGA_HIGH), 0)
    phi_tol, theta_tol = consistency_tolerances(res["sin_half_phi1"], res.get("sin_half_phi2"), err)
    dphi = np.abs(res["phi1"] - res["phi1_lm"])
    if phi2 is not None:
        flags |= np.where(phi2 < POOR_PHI - EDGE, int(Warn.PHI2_SMALL), 0)
        dphi = np.maximum(dphi, np.abs(phi2 - res["phi2_lm"]))
    flags |= np.where(dphi > phi_tol, int(Warn.PHI_DISAGREE), 0)
    dtheta = np.abs(theta - res["theta_lm"])
    flags |= np.where(dtheta > theta_tol, int(Warn.THETA_DISAGREE), 0)
    return flags


def _deg(x: FloatArray, i: int) -> str:
    return f"{float(x[i]) / DEG:.4f} deg"


def _warning_message(w: Warn, i: int, res: Outputs, mode: int, err: float) -> str:
    if w is Warn.PHI1_SMALL:
        return (
            f"phi1 = {_deg(res['phi1'], i)} is below 30 deg: eigen axis 1 is sensitive to "
            "reading noise; rotate the stack further between attitudes 1 and 2"
        )
    if w is Warn.PHI2_SMALL:
        return (
            f"phi2 = {_deg(res['phi2'], i)} is below 30 deg: eigen axis 2 is sensitive to "
            "reading noise; rotate the stack further between attitudes 2 and 3"
        )
    if w is Warn.THETA_POOR:
        return (
            f"theta = {_deg(res['theta'], i)} is outside 30-150 deg: the axes are nearly "
            "parallel, so the frame's second axis is poorly defined"
        )
    if w is Warn.MGA_HIGH:
        return mga_message(res["sin_mga_max"], i)
    half2 = res.get("sin_half_phi2")
    phi_tol, theta_tol = consistency_tolerances(
        res["sin_half_phi1"][i : i + 1], None if half2 is None else half2[i : i + 1], err
    )
    if w is Warn.PHI_DISAGREE:
        pairs = [("phi1", "phi1_lm")] + ([("phi2", "phi2_lm")] if mode == 1 else [])
        name, lm = max(pairs, key=lambda p: abs(float(res[p[0]][i] - res[p[1]][i])))
        return (
            f"CSM and LM disagree on {name}: {_deg(res[name], i)} vs {_deg(res[lm], i)}, more "
            f"than reading errors explain ({phi_tol / DEG:.4f} deg); the readings were not "
            "simultaneous or the tunnel flexed"
        )
    return (
        f"CSM and LM disagree on theta: {_deg(res['theta'], i)} vs {_deg(res['theta_lm'], i)}, "
        f"more than reading errors explain ({float(theta_tol[0]) / DEG:.4f} deg); the readings "
        "were not simultaneous, the tunnel flexed"
        + (", or the X axes are not antiparallel" if mode == 2 else "")
    )


def _degenerate_message(reason: Reason, i: int, res: Outputs, mode: int) -> tuple[str, str, float]:
    """(message, quantity, value in degrees) for a refused case at flat index ``i``."""
    if reason in (Reason.PHI1_DEGENERATE, Reason.PHI2_DEGENERATE):
        j = 1 if reason is Reason.PHI1_DEGENERATE else 2
        phi = float(res[f"phi{j}"][i]) / DEG
        s = float(res[f"sin_phi{j}"][i])
        return (
            f"phi{j} = {phi:.4f} deg (sin phi{j} = {s:.2e} < {DEGENERATE_SIN:g}): the stack "
            f"{'barely turned' if phi < 90 else 'turned nearly 180 deg'} between attitudes "
            f"{j} and {j + 1}, so R^T - R vanishes and eigen axis {j} is 0/0; maneuver "
            "between 30 and 150 deg",
            f"phi{j}",
            phi,
        )
    if reason is Reason.AXES_PARALLEL:
        theta = float(res["theta"][i]) / DEG
        what = "the rotation axis and the docked X axis" if mode == 2 else "the two eigen axes"
        return (
            f"theta = {theta:.4f} deg (sin theta = {float(res['sin_theta'][i]):.2e} < "
            f"{DEGENERATE_SIN:g}): {what} are parallel, so UY = Unit[RV1 x RV2] is 0/0; "
            "rotate about axes at least 30 deg apart",
            "theta",
            theta,
        )
    return theta_z_message(res, i)


def theta_z_message(res: Outputs, i: int) -> tuple[str, str, float]:
    """The refusal of a required theta_Z at +-90 deg, from kernel outputs torquing and cos_z."""
    tz = float(res["torquing"][2, i]) / DEG
    cos_z = float(res["cos_z"][i])
    return (
        f"theta_Z = {tz:.4f} deg (cos theta_Z = {cos_z:.2e} < {DEGENERATE_SIN:g}): the required "
        "middle torquing angle is at +-90 deg, where Z'_D (1969 eq 13; i_Z in 1972 eq 12) is "
        "0/0 and only theta_Y +- theta_X is determined; torque in two steps through an "
        "intermediate REFSMMAT",
        "theta_z",
        tz,
    )


def mga_message(sin_mga_max: FloatArray, i: int) -> str:
    """The gimbal-lock warning for case ``i`` from the largest |sin MGA| of its readings."""
    mga = float(np.arcsin(min(float(sin_mga_max[i]), 1.0))) / DEG
    return (
        f"a reading has |MGA| = {mga:.2f} deg, above 70 deg: the Apollo computer lit "
        "GIMBAL LOCK there, so the reading is not trustworthy"
    )
