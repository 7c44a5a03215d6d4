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
section-4 A1 line, the mode-2 footnote) are listed in docs/errata.md and pinned by
``tests/test_errata.py``.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _components as c
from ._batch import IntArray, run_chunked
from ._cases import Cases, prepare_refsmmat_option
from ._results import EigenChunk, EigenDetails
from .checks import angle_array, check_mode, check_nonnegative, check_on_invalid
from .eigen_messages import consistency_tolerances as consistency_tolerances
from .eigen_messages import degenerate_message, warning_flags, warning_message
from .frames import (
    both_vehicles,
    eigen_axis,
    frame_to_frame,
    torquing_from_a1,
    two_vector_frame,
    x_axis,
)
from .gimbals import count_sin_cos, sin_cos, smnb_from_trig
from .policy import (
    DEGENERATE_SIN,
    READING_ERROR_CAP,
    Reason,
    Warn,
    mga_message,
    mga_where,
)
from .units import CDU_COUNT

FloatArray = npt.NDArray[np.float64]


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
    rv1_csm, rv2_csm, rv1_lm, rv2_lm : (..., 3) or None
        The eigen axes in CSM and LM stable-member coordinates (in mode 2, RV2
        is the docked X axis); with ``details=True`` only.
    a1 : (..., 3, 3) or None
        ``A1``: rows are the desired SM axes in present LM SM coordinates; with
        ``details=True`` only.
    mode : int
        1 or 2.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> from solver.rotations import rotation_from_vector
    >>> # The docked stack at three attitudes: turned 60 deg about inertial Z, then 70 about X.
    >>> attitudes = sim.maneuver(np.eye(3), [[0, 0, 1], [1, 0, 0]], np.radians([60.0, 70.0]))
    >>> lm_platform = rotation_from_vector(np.radians([1.0, -2.0, 0.5]))
    >>> truth = sim.simulate_docked(attitudes, refsmmat_csm=np.eye(3), refsmmat_lm=lm_platform)
    >>> sol = solver.docked_torquing_angles(truth.csm_gimbals, truth.lm_gimbals, details=True)
    >>> sol.mode, bool(sol.valid), int(sol.warning_flags)
    (1, True, 0)
    >>> print(sol.rv1_csm.round(6) + 0.0, sol.rv1_lm.shape, sol.a1.shape)
    [0. 0. 1.] (3,) (3, 3)
    >>> # Without details=True the eigen axes are not kept (a large batch stays lean).
    >>> solver.docked_torquing_angles(truth.csm_gimbals, truth.lm_gimbals).rv1_csm is None
    True
    """

    torquing: FloatArray
    phi1: FloatArray
    phi2: FloatArray | None
    theta: FloatArray
    warnings: tuple[str, ...]
    warning_flags: npt.NDArray[np.int64]
    valid: npt.NDArray[np.bool_]
    reason: npt.NDArray[np.int64]
    rv1_csm: FloatArray | None
    rv2_csm: FloatArray | None
    rv1_lm: FloatArray | None
    rv2_lm: FloatArray | None
    a1: FloatArray | None
    mode: int


def kernel(
    csm: FloatArray,
    lm: FloatArray,
    g: FloatArray | None,
    *,
    mode: int,
    x_axis_attitude: int,
    reading_error: float,
) -> EigenChunk:
    """The method's answers on batch-first readings ``(n, k, 3)``: :func:`kernel_details`
    without the details, which a large batch need not copy out of every chunk."""
    return kernel_details(
        csm, lm, g, mode=mode, x_axis_attitude=x_axis_attitude, reading_error=reading_error
    ).lean()


def kernel_details(
    csm: FloatArray,
    lm: FloatArray,
    g: FloatArray | None,
    *,
    mode: int,
    x_axis_attitude: int,
    reading_error: float,
) -> EigenDetails:
    """The whole method on batch-first readings ``(n, k, 3)``; ``g`` is the option's
    ``REFSMMAT_LM,desired REFSMMAT_CSM^T`` as ``(n or 1, 3, 3)`` or None.

    Eqs 2-4 (CSM) and 5-7 (LM), and eqs 8-9 and 10-11, are the same formulas
    on each vehicle's readings, so both vehicles go through them together: the
    CSM cases in columns ``:n`` and the LM cases in ``n:``.  The refusal
    reasons and warning flags of each case are worked out here too, so that
    they run chunk by chunk on every core.
    """
    n = csm.shape[0]
    k = csm.shape[1]
    # Every reading in one component-major array (angle, attitude, case), CSM cases then
    # LM cases, so that eq 1 and eqs 2-7 are each a few long passes (long passes are what
    # two threads share); the one copy here is the transposition from batch-first.
    both = both_vehicles(csm, lm)
    flat = both.reshape(3, k * 2 * n)
    # CDU readings are whole counts: their sines and cosines from the table (which tells
    # that they are finite too); otherwise computed, the same numbers.
    trig = count_sin_cos(flat)
    if trig is not None:
        nonfinite = np.zeros(n, dtype=bool)
    else:
        # NaN or inf in a reading: report the case, and zero it so that no formula warns.
        finite = np.isfinite(flat)
        nonfinite = np.asarray(~finite.all(axis=0).reshape(k, 2, n).all(axis=0).all(axis=0))
        if nonfinite.any():
            flat[~finite] = 0.0
        trig = sin_cos(flat)
    s_all = smnb_from_trig(*trig)  # eq 1: (3, 3, k * 2n)
    w = 2 * n
    phi2 = cos_phi2 = cos_phi2_lm = sin_phi2_csm = sin_phi2 = None
    if mode == 1:
        # R1 = SMNB1^T SMNB2 and R2 = SMNB2^T SMNB3 for both vehicles, in one pass.
        rv, sin_phi, cos_phi = eigen_axis(s_all[..., : 2 * w], s_all[..., w:])
        rv1, rv2 = rv[:, :w], rv[:, w:]
        sin1, cos1 = sin_phi[:w], cos_phi[:w]
        phi2 = np.arccos(cos_phi[w : w + n])  # eq 17 (CSM, as section 4 says)
        cos_phi2 = cos_phi[w : w + n]
        cos_phi2_lm = cos_phi[w + n :]
        sin_phi2_csm = sin_phi[w : w + n]
        sin_phi2 = np.minimum(sin_phi[w : w + n], sin_phi[w + n :])
    else:
        rv1, sin1, cos1 = eigen_axis(s_all[..., :w], s_all[..., w:])
        # Eqs 20a/20b and 22a/22b: -row 1 of the CSM SMNB, +row 1 of the LM's (LM +X is CSM -X).
        j = x_axis_attitude - 1
        rv2, _ = x_axis(s_all[0, :, j * w : (j + 1) * w], np.repeat([-1.0, 1.0], n))
    frames, sin_t = two_vector_frame(rv1, rv2)  # eqs 8-9 (N) and 10-11 (M)
    a = frame_to_frame(frames[..., :n], frames[..., n:])  # eq 12: A = N^T M
    a1 = a if g is None else c.times(np.ascontiguousarray(g.transpose(1, 2, 0)), a)  # section 4
    torquing, cos_z = torquing_from_a1(a1)  # eqs 13-16
    cos_theta = np.clip(c.dot(rv1, rv2), -1.0, 1.0)  # both vehicles
    # |sin MGA| = |SMNB(1,2)|, the largest over all the readings of a case.
    sin_mga = np.abs(s_all[0, 1]).reshape(k, 2, n).max(axis=(0, 1))
    no_bits = np.zeros(n, dtype=np.int64)  # the refusals and warnings, filled in below
    res = EigenDetails(
        torquing=torquing,
        phi1=np.arccos(cos1[:n]),  # eq 17
        phi2=phi2,
        theta=np.arccos(cos_theta[:n]),  # eq 18 (a dot product)
        reason=no_bits,
        flags=no_bits,
        nonfinite=nonfinite,
        cos_phi1=cos1[:n],
        cos_phi1_lm=cos1[n:],
        sin_phi1_csm=sin1[:n],
        sin_phi1=np.minimum(sin1[:n], sin1[n:]),
        cos_phi2=cos_phi2,
        cos_phi2_lm=cos_phi2_lm,
        sin_phi2_csm=sin_phi2_csm,
        sin_phi2=sin_phi2,
        cos_theta=cos_theta[:n],
        cos_theta_lm=cos_theta[n:],
        sin_theta=np.minimum(sin_t[:n], sin_t[n:]),
        sin_theta_csm=sin_t[:n],
        sin_theta_lm=sin_t[n:],
        cos_z=cos_z,
        sin_mga_max=sin_mga,
        rv1_csm=rv1[:, :n],
        rv2_csm=rv2[:, :n],
        rv1_lm=rv1[:, n:],
        rv2_lm=rv2[:, n:],
        a1=a1,
    )
    return dataclasses.replace(
        res, reason=_refusals(res, mode), flags=warning_flags(res, mode, reading_error)
    )


def _refusals(res: EigenDetails, mode: int) -> IntArray:
    """Reason bits of the cases the formulas cannot serve (0/0 in a unit vector)."""
    reason = np.where(res.sin_phi1 < DEGENERATE_SIN, int(Reason.PHI1_DEGENERATE), 0)
    if mode == 1:
        reason |= np.where(res.sin_phi(2) < DEGENERATE_SIN, int(Reason.PHI2_DEGENERATE), 0)
    reason |= np.where(res.sin_theta < DEGENERATE_SIN, int(Reason.AXES_PARALLEL), 0)
    reason |= np.where(res.cos_z < DEGENERATE_SIN, int(Reason.THETA_Z_NEAR_90), 0)
    return reason.astype(np.int64)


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
    details: bool = False,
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
        Any finite value >= 0: from pi / 12 on nothing can be flagged.
    on_invalid : {"raise", "nan"}
        "raise" (default): the first refused case raises.  "nan": refused cases
        come back as NaN with ``valid`` False and their ``reason`` bits.
    details : bool
        Also return the eigen axes (``rv1_csm`` ... ``rv2_lm``) and ``a1``; they
        are None otherwise, which keeps large batches lean.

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

    See Also
    --------
    docked_least_squares : The same observations at any number of attitudes, weighted.
    predicted_docked_error : The 1-sigma platform error of this solution.
    plan_docked_maneuvers : The attitudes to fly for the smallest predicted error.
    transfer_torquing_angles : The conventional transfer, which assumes nominal docking.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> from solver.rotations import rotation_from_vector
    >>> # The docked stack at three attitudes: turned 60 deg about inertial Z, then 70 about X.
    >>> attitudes = sim.maneuver(np.eye(3), [[0, 0, 1], [1, 0, 0]], np.radians([60.0, 70.0]))
    >>> lm_platform = rotation_from_vector(np.radians([1.0, -2.0, 0.5]))
    >>> truth = sim.simulate_docked(attitudes, refsmmat_csm=np.eye(3), refsmmat_lm=lm_platform)
    >>> sol = solver.docked_torquing_angles(truth.csm_gimbals, truth.lm_gimbals)
    >>> print(np.degrees(sol.torquing).round(6))  # (x, y, z): torque Y, then Z, then X
    [ 1.008547 -2.004309  0.482421]
    >>> print(np.degrees(truth.true_torquing).round(6))  # the simulator's truth
    [ 1.008547 -2.004309  0.482421]
    >>> print(np.degrees([sol.phi1, sol.phi2, sol.theta]).round(3), sol.warnings)
    [60. 70. 90.] ()
    >>> # A batch: leading dimensions are cases, here two LM platforms.
    >>> platforms = np.stack([lm_platform, np.eye(3)])
    >>> batch = sim.simulate_docked(attitudes, refsmmat_csm=np.eye(3), refsmmat_lm=platforms)
    >>> both = solver.docked_torquing_angles(batch.csm_gimbals, batch.lm_gimbals)
    >>> print(np.degrees(both.torquing).round(6) + 0.0)
    [[ 1.008547 -2.004309  0.482421]
     [ 0.        0.        0.      ]]
    """
    on_inv = check_on_invalid(on_invalid)
    mode, xatt = check_mode(mode, x_axis_attitude)
    err = min(check_nonnegative("reading_error", reading_error), READING_ERROR_CAP)
    k = 3 if mode == 1 else 2
    form = f"{k} attitudes x (IGA, MGA, OGA) in radians for mode {mode}"
    csm = angle_array("csm_gimbals", csm_gimbals, (k, 3), form)
    lm = angle_array("lm_gimbals", lm_gimbals, (k, 3), form)

    cases = Cases(on_inv)
    cases.add("csm_gimbals", csm, kernel_checks=True)
    cases.add("lm_gimbals", lm, kernel_checks=True)
    g = prepare_refsmmat_option(cases, refsmmat_csm, refsmmat_lm_desired)
    cases.freeze()
    csm_rows, lm_rows = cases.rows(csm), cases.rows(lm)
    assert csm_rows is not None and lm_rows is not None
    inputs = [csm_rows, lm_rows, cases.rows(g)]
    lean = functools.partial(kernel, mode=mode, x_axis_attitude=xatt, reading_error=err)
    full = functools.partial(kernel_details, mode=mode, x_axis_attitude=xatt, reading_error=err)
    res: EigenChunk = run_chunked(
        full if details else lean,
        inputs,
        cases.n,
        sanitize=cases.sanitize,
        transpose=False,
    )

    @functools.cache
    def detail(i: int) -> tuple[int, EigenDetails]:
        """Flat case i's index and every kernel output there: the messages need more
        than a lean result keeps, so the case is run again on its own."""
        if isinstance(res, EigenDetails):
            return i, res
        one = [None if x is None else x[i : i + 1] if x.shape[0] > 1 else x for x in inputs]
        return 0, run_chunked(full, one, 1, sanitize=cases.sanitize, transpose=False)

    cases.nonfinite(res.nonfinite)
    cases.merge(res.reason)
    cases.raise_first(lambda reason, i: degenerate_message(reason, *detail(i), mode))

    flags = res.flags

    def where(i: int) -> str:
        """Which reading of flat case i has the largest |MGA|: "LM at attitude 2"."""
        one = [x[i] if x.shape[0] > 1 else x[0] for x in (csm_rows, lm_rows)]
        return mga_where(*one)

    def message(w: Warn, i: int) -> str:
        j, full = detail(i)
        if w is Warn.MGA_HIGH:
            return mga_message(float(full.sin_mga_max[j]), where(i))
        return warning_message(w, j, full, mode, err)

    msgs = cases.describe_warnings(flags, message)
    extra = res if isinstance(res, EigenDetails) else None
    return DockedSolution(
        torquing=cases.output(res.torquing),
        phi1=cases.output(res.phi1),
        phi2=None if res.phi2 is None else cases.output(res.phi2),
        theta=cases.output(res.theta),
        warnings=msgs,
        warning_flags=cases.shaped(flags),
        valid=cases.valid(),
        reason=cases.reasons(),
        rv1_csm=None if extra is None else cases.output(extra.rv1_csm),
        rv2_csm=None if extra is None else cases.output(extra.rv2_csm),
        rv1_lm=None if extra is None else cases.output(extra.rv1_lm),
        rv2_lm=None if extra is None else cases.output(extra.rv2_lm),
        a1=None if extra is None else cases.output(extra.a1),
        mode=mode,
    )
