"""The conventional docked transfer, which assumes the vehicles are docked nominally.

Before the eigen vector method, the LM platform was aligned while docked by
predicting the LM gimbal angles from the CSM's through the nominal docking
relation (LM +X antiparallel to CSM +X, the docking index around it), and
simulators such as NASSP still do.  Any navigation-base misalignment goes
straight into the result: the torquing angles it gives leave the LM platform
off by exactly the misalignment.  This module is that method, for comparison.

Nominal docking, CSM NB to LM NB: ``D = Q3(300 deg + index) diag(-1, 1, -1)``,
with the docking index as the crews read it in the tunnel (the flown sign: Apollo
13 at 058:02 GET, Apollo 17 at 109:09).  The 1968 memo 68-PA-T-134A writes
``OGA_LM = 300 - ring - OGA_CSM``: its ring angle is minus the index.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _components as c
from ._batch import run_chunked
from ._cases import Cases, prepare_refsmmat_option
from ._results import TransferChunk
from .checks import (
    angle_array,
    as_float_array,
    batch_shape,
    check_both_or_neither,
    check_on_invalid,
    nonfinite_cases,
)
from .frames import torquing_from_a1
from .gimbals import gimbals_from_smnb, q3, smnb, smnb_components
from .policy import (
    DEGENERATE_SIN,
    SIN_GIMBAL_LOCK_WARN,
    Reason,
    Warn,
    mga_message,
    mga_where,
    theta_z_message,
)
from .units import DEG

FloatArray = npt.NDArray[np.float64]

OGA_OFFSET = 300.0 * DEG
"""The 300 deg of ``OGA_LM = 300 + index - OGA_CSM`` (Tindall, 68-PA-T-134A)."""


@dataclass(frozen=True)
class TransferSolution:
    """Result of :func:`transfer_torquing_angles`.  Radians; batch shape ``(...)``.

    Attributes
    ----------
    torquing : ndarray of float64, shape (..., 3)
        Gyro torquing angles (theta_X, theta_Y, theta_Z) in radians, applied Y, Z, X.
    a1 : ndarray of float64, shape (..., 3, 3)
        ``A1``: rows are the desired SM axes in present LM SM coordinates, as the
        conventional transfer estimates them.
    warnings : tuple of str
        Poor-geometry messages (for a batch: counts and the first index).
    warning_flags : ndarray of int64, shape (...)
        :class:`solver.Warn` bits per case.
    valid : ndarray of bool, shape (...)
        False where a case was refused (only with ``on_invalid="nan"``; its outputs are then
        NaN).
    reason : ndarray of int64, shape (...)
        The :class:`solver.Reason` bits of a refused case, 0 elsewhere.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> csm = np.radians([20.0, 10.0, 30.0])
    >>> lm = solver.transfer_lm_gimbals(csm)  # what the LM reads when docked exactly as designed
    >>> sol = solver.transfer_torquing_angles(csm, lm)
    >>> print(np.degrees(sol.torquing).round(9) + 0.0, sol.a1.shape, sol.warnings)
    [0. 0. 0.] (3, 3) ()
    """

    torquing: FloatArray
    a1: FloatArray
    warnings: tuple[str, ...]
    warning_flags: npt.NDArray[np.int64]
    valid: npt.NDArray[np.bool_]
    reason: npt.NDArray[np.int64]


def nominal_docking_matrix(docking_index: npt.ArrayLike = 0.0) -> FloatArray:
    """``D = Q3(300 deg + docking_index) diag(-1, 1, -1)``, CSM NB to LM NB, ``(..., 3, 3)``.

    Parameters
    ----------
    docking_index : array_like of float, shape (...), default 0.0
        The docking index as the crew read it in the tunnel (the flown sign), radians.

    Returns
    -------
    ndarray of float64, shape (..., 3, 3)
        ``D``, CSM navigation base to LM navigation base, for a docking exactly as designed.

    Raises
    ------
    ValueError
        ``docking_index`` is not an array of finite real numbers.

    See Also
    --------
    transfer_lm_gimbals : The LM gimbal angles this ``D`` predicts.
    solver.simulate.nominal_docking : The simulator's own, written independently.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> print(solver.nominal_docking_matrix(0.0).round(3) + 0.0)
    [[-1.     0.     0.   ]
     [ 0.     0.5    0.866]
     [ 0.     0.866 -0.5  ]]
    >>> # LM +X is antiparallel to CSM +X, whatever the docking index.
    >>> print(solver.nominal_docking_matrix(np.radians(-3.5))[0].round(3) + 0.0)
    [-1.  0.  0.]
    """
    return _docking(_index(docking_index, check_finite=True))


def _docking(index: FloatArray) -> FloatArray:
    return q3(OGA_OFFSET + index) * np.array([-1.0, 1.0, -1.0])


def _index(docking_index: object, *, check_finite: bool) -> FloatArray:
    """The docking index as a float array ``(...)``; NaN and inf raise if ``check_finite``."""
    r = angle_array("docking_index", docking_index, (), "the docking index in radians")
    if check_finite:
        nonfinite_cases("docking_index", r[..., None], 1, "raise")
    return r


def _platform_ratio(
    refsmmat_csm: npt.ArrayLike | None, refsmmat_lm: npt.ArrayLike | None, names: tuple[str, str]
) -> FloatArray | None:
    """``REFSMMAT_CSM REFSMMAT_LM^T`` (checked), or None when both are absent."""
    if not check_both_or_neither(
        names, (refsmmat_csm, refsmmat_lm), "neither means a common REFSMMAT"
    ):
        return None
    form = "a rotation matrix, inertial to stable member"
    cases = Cases("raise")
    rc = cases.add(names[0], as_float_array(names[0], refsmmat_csm, (3, 3), form), rotation=True)
    rl = cases.add(names[1], as_float_array(names[1], refsmmat_lm, (3, 3), form), rotation=True)
    cases.freeze()  # the two broadcast, or a ValueError says they do not
    return rc @ np.swapaxes(rl, -1, -2)


def kernel(
    csm: FloatArray, lm: FloatArray, index: FloatArray, g: FloatArray | None
) -> TransferChunk:
    """Component-major readings ``(1, 3, n)``, docking index ``(1, 1, n or 1)``, option ``g``."""
    s_csm = smnb_components(*csm[0])  # (3, 3, n)
    s_lm = smnb_components(*lm[0])
    d = np.moveaxis(_docking(index[0, 0]), 0, -1)
    a1 = c.transpose_times(s_csm, c.transpose_times(d, s_lm))  # SMNB_CSM^T D^T SMNB_LM
    if g is not None:
        a1 = c.times(g, a1)
    torquing, cos_z = torquing_from_a1(a1)
    sin_mga = np.maximum(np.abs(s_csm[0, 1]), np.abs(s_lm[0, 1]))
    return TransferChunk(
        torquing=torquing,
        a1=a1,
        cos_z=cos_z,
        sin_mga=sin_mga,
        reason=np.where(cos_z < DEGENERATE_SIN, int(Reason.THETA_Z_NEAR_90), 0).astype(np.int64),
        flags=np.where(sin_mga > SIN_GIMBAL_LOCK_WARN, int(Warn.MGA_HIGH), 0).astype(np.int64),
    )


def transfer_lm_gimbals(
    csm_gimbals: npt.ArrayLike,
    *,
    docking_index: npt.ArrayLike = 0.0,
    refsmmat_csm: npt.ArrayLike | None = None,
    refsmmat_lm: npt.ArrayLike | None = None,
) -> FloatArray:
    """LM gimbal angles predicted from CSM gimbal angles, assuming nominal docking.

    Parameters
    ----------
    csm_gimbals : array_like, shape (..., 3)
        CSM (IGA, MGA, OGA), radians.
    docking_index : array_like, shape (...)
        Docking index as the crew read it (flown sign), radians.
    refsmmat_csm, refsmmat_lm : array_like, shape (..., 3, 3), optional
        Both or neither; absent means a common REFSMMAT.

    Returns
    -------
    ndarray, shape (..., 3)
        LM (IGA, MGA, OGA) in radians (IGA, OGA in [0, 2 pi)):
        ``SMNB_LM = D SMNB_CSM REFSMMAT_CSM REFSMMAT_LM^T``.  With a common
        REFSMMAT this is ``(IGA + 180, -MGA, 300 + index - OGA)`` degrees.

    Raises
    ------
    ValueError
        A shape that is not ``(..., 3)`` or ``(..., 3, 3)``, a NaN or inf, a REFSMMAT that is
        not a rotation, or one REFSMMAT given without the other.

    See Also
    --------
    transfer_torquing_angles : The torquing angles the same assumption gives.
    nominal_docking_matrix : The ``D`` it assumes.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> # Apollo 13 at 058:02 GET: CSM roll, pitch, yaw 355.57, 167.78, 351.87 (OGA, IGA, MGA)
    >>> # and the docking index read in the tunnel as "minus 2.0".
    >>> csm = np.radians([167.78, 351.87, 355.57])  # (IGA, MGA, OGA)
    >>> lm = solver.transfer_lm_gimbals(csm, docking_index=np.radians(-2.0))
    >>> # The crew entered roll, pitch, yaw 302.43, 347.78, 008.13.
    >>> print(np.degrees(lm).round(2))  # (IGA, MGA, OGA)
    [347.78   8.13 302.43]
    """
    g = angle_array("csm_gimbals", csm_gimbals, (3,), "(IGA, MGA, OGA) in radians")
    Cases("raise").add("csm_gimbals", g[..., None, :])
    index = _index(docking_index, check_finite=True)
    ratio = _platform_ratio(refsmmat_csm, refsmmat_lm, ("refsmmat_csm", "refsmmat_lm"))
    batch = [("csm_gimbals", g, 1), ("docking_index", index, 0)]
    batch_shape(batch + ([] if ratio is None else [("refsmmat_csm, refsmmat_lm", ratio, 2)]))
    m = _docking(index) @ smnb(g)
    if ratio is not None:
        m = m @ ratio
    return gimbals_from_smnb(m)


def transfer_torquing_angles(
    csm_gimbals: npt.ArrayLike,
    lm_gimbals: npt.ArrayLike,
    *,
    docking_index: npt.ArrayLike = 0.0,
    refsmmat_csm: npt.ArrayLike | None = None,
    refsmmat_lm_desired: npt.ArrayLike | None = None,
    on_invalid: str = "raise",
) -> TransferSolution:
    """Single-attitude LM torquing angles of the conventional docked transfer.

    The LM platform is inferred from one simultaneous pair of readings as
    ``REFSMMAT_LM = SMNB_LM^T D SMNB_CSM REFSMMAT_CSM`` (nominal docking ``D``),
    so ``A1 = REFSMMAT_desired REFSMMAT_LM^T
    = [REFSMMAT_desired REFSMMAT_CSM^T] SMNB_CSM^T D^T SMNB_LM``, and the
    angles are extracted as in the 1969 note's eqs 13-16.

    Parameters
    ----------
    csm_gimbals, lm_gimbals : array_like, shape (..., 3)
        One simultaneous pair of (IGA, MGA, OGA) readings, radians.
    docking_index : array_like, shape (...)
        Docking index assumed (as the crew read it), radians.
    refsmmat_csm, refsmmat_lm_desired : optional (..., 3, 3)
        Both or neither, as in :func:`solver.docked_torquing_angles`.
    on_invalid : {"raise", "nan"}
        As in :func:`solver.docked_torquing_angles`.

    Returns
    -------
    TransferSolution
        The torquing angles, ``A1`` and the warnings, with the batch shape of the inputs.

    Raises
    ------
    ValueError
        Malformed input (shape, NaN or inf, a REFSMMAT that is not a rotation, one REFSMMAT
        without the other, an unknown ``on_invalid``).
    solver.DegenerateGeometryError
        With ``on_invalid="raise"``, where the required theta_Z is within cos < 1e-3 of
        +-90 deg.

    See Also
    --------
    transfer_lm_gimbals : The LM gimbal angles the transfer predicts.
    docked_torquing_angles : The eigen vector method, which does not assume nominal docking.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> from solver.rotations import rotation_from_vector
    >>> # One attitude; the LM navigation base 0.3 deg off its nominal docked orientation.
    >>> attitude = sim.maneuver(np.eye(3), np.zeros((0, 3)), np.zeros(0))
    >>> lm_platform = rotation_from_vector(np.radians([1.0, -2.0, 0.5]))
    >>> truth = sim.simulate_docked(
    ...     attitude,
    ...     refsmmat_csm=np.eye(3),
    ...     refsmmat_lm=lm_platform,
    ...     misalignment=np.radians([0.3, 0.0, 0.0]),
    ... )
    >>> sol = solver.transfer_torquing_angles(truth.csm_gimbals[0], truth.lm_gimbals[0])
    >>> error = solver.platform_error(solver.torque_platform(lm_platform, sol.torquing), np.eye(3))
    >>> # The conventional transfer is off by the misalignment it assumes away.
    >>> print(f"{np.degrees(error):.3f} deg")
    0.300 deg
    """
    on_inv = check_on_invalid(on_invalid)
    form = "(IGA, MGA, OGA) in radians"
    csm = angle_array("csm_gimbals", csm_gimbals, (3,), form)[..., None, :]
    lm = angle_array("lm_gimbals", lm_gimbals, (3,), form)[..., None, :]
    index = _index(docking_index, check_finite=False)  # the cases check it, as on_invalid says
    cases = Cases(on_inv)
    cases.add("csm_gimbals", csm)
    cases.add("lm_gimbals", lm)
    g = prepare_refsmmat_option(cases, refsmmat_csm, refsmmat_lm_desired)
    cases.add("docking_index", index[..., None, None])
    cases.freeze()
    res = run_chunked(
        kernel,
        [cases.rows(csm), cases.rows(lm), cases.rows(index[..., None, None]), cases.rows(g)],
        cases.n,
        sanitize=cases.sanitize,
    )
    cases.merge(res.reason)
    cases.raise_first(
        lambda reason, i: theta_z_message(float(res.torquing[2, i]), float(res.cos_z[i]))
    )
    flags = res.flags

    def where(i: int) -> str:
        rows = (cases.rows(csm), cases.rows(lm))
        one = [x[i] if x.shape[0] > 1 else x[0] for x in rows if x is not None]
        return mga_where(*one).replace(" at attitude 1", "")  # one attitude: the vehicle

    msgs = cases.describe_warnings(flags, lambda w, i: mga_message(float(res.sin_mga[i]), where(i)))
    return TransferSolution(
        torquing=cases.output(res.torquing),
        a1=cases.output(res.a1),
        warnings=msgs,
        warning_flags=cases.shaped(flags),
        valid=cases.valid(),
        reason=cases.reasons(),
    )
