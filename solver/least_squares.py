"""Least squares over any number of docked attitudes: beyond the 1969 note's three.

The note builds its frames from exactly two vector observations (two eigen
axes, or one and the docked X axis) and treats the first as exact.  With k
attitudes there are k - 1 eigen axes, one per consecutive pair of readings
(eqs 2-7 of the note), each seen in both platforms, and optionally the docked X
axis at chosen attitudes (mode 2's eqs 19-22: ``-row 1`` of SMNB_CSM and
``+row 1`` of SMNB_LM).  Every observation is a unit vector ``u_i`` in CSM SM
coordinates and ``v_i`` in LM SM coordinates of one inertial direction, so
``u_i = A v_i`` with the note's ``A = N^T M = REFSMMAT_CSM REFSMMAT_LM^T``.

A is the solution of the weighted Wahba problem
``min sum_i w_i |u_i - A v_i|^2`` over rotations, solved exactly from the SVD of
``B = sum_i w_i u_i v_i^T`` with the determinant correction
(``A = U diag(1, 1, det U det V) V^T``).  The weight of each observation is the
inverse of its predicted variance: the first-order propagation of independent
reading errors (sigma per gimbal) through eq 1 and eqs 2-7 (or row 1 of SMNB)
into ``u_i`` and ``v_i`` (the same small-rotation model as :mod:`solver.accuracy`),
``var_i = sigma^2 (|du_i/dg|^2 + |dv_i/dg|^2)``.  It grows as 1/sin^2(phi_i / 2),
the square of the bound ``6 e / (2 sin(phi / 2))`` the consistency test uses.

The torquing angles follow mode 1: ``A1 = A`` or, with the REFSMMAT option,
``A1 = REFSMMAT_LM,desired REFSMMAT_CSM^T A``, then eqs 13-16.

The predicted error is the same linear propagation carried through the fit: a
small error ``r_i = du_i - A dv_i`` of the observations turns the fitted A by
``delta = (sum_i w_i (I - u_i u_i^T))^-1 sum_i w_i u_i x r_i`` (the normal
equations of the linearized problem), and the torqued platform by ``G delta``.
Observations that share an attitude share its reading errors, and the
Jacobian carries that correlation exactly.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _components as c
from . import tangents
from ._batch import CHUNK, IntArray, run_chunked
from ._cases import Cases, prepare_refsmmat_option
from ._results import LeastSquaresChunk
from .checks import angle_array, attitude_numbers, check_on_invalid
from .echo import shown
from .frames import both_vehicles, torquing_from_a1
from .least_squares_algebra import cross_add, inverse_sym, outer_sum, total_in_order
from .least_squares_messages import degenerate_message, warning_flags, warning_message
from .policy import (
    DEGENERATE_SIN,
    ROUNDING_FLOOR,
    Reason,
    noise_sigma,
)
from .units import CDU_COUNT

FloatArray = npt.NDArray[np.float64]

CHUNK_ATTITUDES = 6 * 4096
"""Most attitudes (cases times k) in one chunk: a chunk's memory is linear in this, so a
case of many attitudes is solved in a chunk of fewer cases (at least one)."""


def chunk_cases(attitudes: int) -> int:
    """Cases per chunk for ``attitudes`` attitudes a case: :data:`CHUNK_ATTITUDES` at most."""
    return max(1, min(CHUNK, CHUNK_ATTITUDES // attitudes))


MAX_ATTITUDES = 10_000
"""Most attitudes of one case.  Memory is linear in k (about 10 kB per attitude), but a
crew takes a handful of readings: thousands are a generated file, refused beyond this."""


@dataclass(frozen=True)
class LeastSquaresSolution:
    """Result of :func:`docked_least_squares`.  Angles in radians; batch shape ``(...)``.

    Attributes
    ----------
    torquing : (..., 3)
        Gyro torquing angles (theta_X, theta_Y, theta_Z) = (OT, IN, MI), torqued
        Y, then Z, then X, as in mode 1.
    predicted_error : (...)
        Predicted 1-sigma platform error after torquing, ``sqrt(trace(covariance))``.
    covariance : (..., 3, 3)
        Of the small error rotation vector of the torqued platform, about the
        desired platform's X, Y, Z axes (radians^2).
    phi : (..., k - 1)
        Rotation angles of the stack between consecutive attitudes, from the CSM
        readings (eq 17).
    theta : (...)
        The spread of the observations, in [0, 90] deg:
        ``2 atan(sqrt(lambda_2 / lambda_1))`` of the weighted scatter
        ``sum_i w_i u_i u_i^T``.  For two equally weighted axes it is the angle
        between them (or 180 deg minus it); it is small when the observations are
        nearly parallel or all but one are weak.
    warnings, warning_flags, valid, reason : tuple of str, and ndarrays of shape (...)
        As in :class:`solver.DockedSolution`.  ``Warn.PHI2_SMALL`` and
        ``Reason.PHI2_DEGENERATE`` stand for any rotation after the first;
        ``Warn.THETA_DISAGREE`` means the fitted observations disagree between the
        vehicles by more than reading errors explain.
    weights : (..., m)
        The normalized weight of each observation: the k - 1 eigen axes, then
        the X axes in the order of ``x_axis_attitudes``.
    x_axis_attitudes : tuple of int
        As given (1-based).
    observations_csm, observations_lm : (..., m, 3)
        The observations ``u_i`` (CSM SM coordinates) and ``v_i`` (LM SM
        coordinates), in the order of ``weights``; with ``details=True`` only.
    b : (..., 3, 3)
        ``B = sum_i w_i u_i v_i^T``, whose SVD gives the fit; ``details=True`` only.
    a : (..., 3, 3)
        The fitted ``A = U diag(1, 1, det U det V) V^T`` (before the REFSMMAT
        option); ``details=True`` only.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> axes = [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    >>> attitudes = sim.maneuver(np.eye(3), axes, np.radians([60.0, 70.0, 10.0]))
    >>> truth = sim.simulate_docked(attitudes, refsmmat_csm=np.eye(3), refsmmat_lm=np.eye(3))
    >>> sol = solver.docked_least_squares(truth.csm_gimbals, truth.lm_gimbals)
    >>> print(np.degrees(sol.phi).round(3))
    [60. 70. 10.]
    >>> # The 10 deg rotation's eigen axis is the least certain: it weighs least.
    >>> print(sol.weights.round(3), sol.covariance.shape)
    [0.469 0.517 0.015] (3, 3)
    >>> solver.Warn(int(sol.warning_flags))  # phi3 is small: PHI2_SMALL stands for any after phi1
    <Warn.PHI2_SMALL: 2>
    """

    torquing: FloatArray
    predicted_error: FloatArray
    covariance: FloatArray
    phi: FloatArray
    theta: FloatArray
    warnings: tuple[str, ...]
    warning_flags: npt.NDArray[np.int64]
    valid: npt.NDArray[np.bool_]
    reason: npt.NDArray[np.int64]
    weights: FloatArray
    x_axis_attitudes: tuple[int, ...]
    observations_csm: FloatArray | None = None
    observations_lm: FloatArray | None = None
    b: FloatArray | None = None
    a: FloatArray | None = None


def kernel(
    csm: FloatArray,
    lm: FloatArray,
    g: FloatArray | None,
    *,
    x_axis_attitudes: tuple[int, ...],
    reading_error: float,
    details: bool = False,
) -> LeastSquaresChunk:
    """The method on batch-first readings ``(n, k, 3)`` and option ``g`` ``(n or 1, 3, 3)``,
    component-major inside: both vehicles' observations through :mod:`solver.tangents` at
    once, each with the tangents of only the readings it uses.  Outputs batch-last; with
    ``details`` also the observations, ``B`` and ``A`` (the fit step by step)."""
    n, k = csm.shape[0], csm.shape[1]
    pairs = k - 1
    both = both_vehicles(csm, lm)
    rd = tangents.Readings.of(both)
    sign = np.repeat([-1.0, 1.0], n)
    obs = [tangents.eigen_axis_tangents(rd, a, a + 1) for a in range(pairs)]
    obs += [tangents.x_axis_tangents(rd, j - 1, sign) for j in x_axis_attitudes]
    m = len(obs)
    u_all = np.stack([o.u for o in obs])  # (m, 3, 2n)
    u, v = u_all[..., :n], u_all[..., n:]
    var = np.zeros((m, 2 * n))
    for i, o in enumerate(obs):
        for d in o.d.values():
            var[i] += total_in_order((d * d).reshape(9, -1))
    var = var[:, :n] + var[:, n:]
    weights = 1.0 / np.maximum(var, 1e-300)
    sin_phi = np.stack([o.sin_phi for o in obs[:pairs] if o.sin_phi is not None])  # (pairs, 2n)
    cos_phi = np.stack([o.cos_phi for o in obs[:pairs] if o.cos_phi is not None])
    sin_pair = np.minimum(sin_phi[:, :n], sin_phi[:, n:])
    weights[:pairs] = np.where(sin_pair >= DEGENERATE_SIN, weights[:pairs], 0.0)
    weights /= np.maximum(total_in_order(weights), 1e-300)
    # Weighted Wahba: B = sum w u v^T, A = U diag(1, 1, det U det V) V^T.
    b = outer_sum(weights, u, v)
    uu, _, vt = np.linalg.svd(np.moveaxis(b, -1, 0))
    dd = np.linalg.det(uu) * np.linalg.det(vt)
    a_bf = uu @ (np.stack([np.ones_like(dd), np.ones_like(dd), dd], -1)[..., None] * vt)
    a = np.ascontiguousarray(np.moveaxis(a_bf, 0, -1))  # (3, 3, n)
    gc = None if g is None else np.ascontiguousarray(g.transpose(1, 2, 0))
    a1 = a if gc is None else c.times(gc, a)
    torquing, cos_z = torquing_from_a1(a1)
    scatter = outer_sum(weights, u, u)
    lam = np.linalg.eigvalsh(np.moveaxis(scatter, -1, 0))
    theta = 2.0 * np.arctan(np.sqrt(np.maximum(lam[:, 1], 0.0) / np.maximum(lam[:, 2], 1e-300)))
    # Linearized fit: delta_q = P^-1 sum_i w_i u_i x r_iq, r = du (CSM readings), -A dv (LM's).
    per = np.zeros((2, k, 3, 3, n))  # (vehicle, attitude, gimbal, component, case)
    for i, o in enumerate(obs):
        for j, d in o.d.items():
            cross_add(per[0, j], u[i], d[..., :n], weights[i])
            cross_add(per[1, j], u[i], c.matvecs(a, d[..., n:]), -weights[i])
    rhs = per.reshape(6 * k, 3, n)
    info = -scatter
    wsum = total_in_order(weights)
    for i in range(3):
        info[i, i] += wsum
    adj, det = inverse_sym(info)
    ok_info = np.abs(det) > 1e-12
    inv = adj * (1.0 / np.where(ok_info, det, 1.0))
    # cov = G P^-1 (sum_q rhs_q rhs_q^T) P^-1 G^T
    s = np.empty((3, 3, n))
    for i in range(3):
        for j in range(i, 3):
            s[i, j] = s[j, i] = total_in_order(rhs[:, i] * rhs[:, j])
    cov = c.times(inv, c.times(s, inv))
    if gc is not None:  # the torqued platform turns by G delta
        cov = c.times(c.times(gc, cov), np.ascontiguousarray(gc.transpose(1, 0, 2)))
    # Fit residuals against what reading errors can explain.
    av = np.stack([c.matvec(a, v[i]) for i in range(m)])
    res = u - av
    res_w = total_in_order(weights * (res[:, 0] ** 2 + res[:, 1] ** 2 + res[:, 2] ** 2))
    bound = np.empty((m, n))
    half = np.sqrt(np.maximum(0.5 * (1.0 - cos_phi[:, :n]), 1e-24))
    bound[:pairs] = 3.0 * reading_error / half
    bound[pairs:] = 3.0 * reading_error
    tol_w = total_in_order(weights * (4.0 * bound) ** 2) + ROUNDING_FLOOR**2
    phi_c = np.arccos(cos_phi[:, :n])
    phi_l = np.arccos(cos_phi[:, n:])
    phi_tol = 12.0 * reading_error + ROUNDING_FLOOR
    sin_mga = np.abs(rd.s[0, 1]).reshape(k, 2, n).max(axis=(0, 1))
    return LeastSquaresChunk(
        torquing=torquing,
        cos_z=cos_z,
        cov=cov,
        phi=phi_c,
        phi_lm=phi_l,
        phi_disagree=np.abs(phi_c - phi_l) > phi_tol,
        sin_phi=sin_pair,
        theta=theta,
        sin_theta=np.sin(theta),
        res_w=res_w,
        tol_w=tol_w,
        weights=weights,
        sin_mga_max=sin_mga,
        info_ok=ok_info,
        obs_csm=u if details else None,  # (m, 3, n)
        obs_lm=v if details else None,
        b=b if details else None,  # (3, 3, n)
        a=a if details else None,
    )


def refusals(res: LeastSquaresChunk) -> IntArray:
    """Reason bits of the cases the fit cannot serve, from the kernel's outputs
    (``sin_phi`` ``(k - 1, n)``, ``sin_theta``, ``info_ok``, ``cos_z`` ``(n,)``)."""
    degenerate = res.sin_phi < DEGENERATE_SIN
    reason = np.where(degenerate[0], int(Reason.PHI1_DEGENERATE), 0)
    if degenerate.shape[0] > 1:
        reason |= np.where(degenerate[1:].any(0), int(Reason.PHI2_DEGENERATE), 0)
    spread_bad = (res.sin_theta < DEGENERATE_SIN) | ~res.info_ok
    reason |= np.where(spread_bad, int(Reason.AXES_PARALLEL), 0)
    reason |= np.where(res.cos_z < DEGENERATE_SIN, int(Reason.THETA_Z_NEAR_90), 0)
    return reason.astype(np.int64)


def fewest_attitudes(x_axes: bool) -> int:
    """The attitudes least squares needs: three (two rotations, as mode 1), or two where a
    docked X axis stands in for the second rotation (as mode 2)."""
    return 2 if x_axes else 3


def _check_x_axes(value: object, k: int) -> tuple[int, ...]:
    out = attitude_numbers(value, k)
    if out is None:
        form = f"a sequence of distinct attitude numbers 1 to {k} (1-based)"
        what = (
            list(value)
            if isinstance(value, Sequence | np.ndarray) and not isinstance(value, str | bytes)
            else value
        )
        raise ValueError(f"Expected `x_axis_attitudes` to be {form}, got {shown(what)}")
    return out


def docked_least_squares(
    csm_gimbals: npt.ArrayLike,
    lm_gimbals: npt.ArrayLike,
    *,
    x_axis_attitudes: Sequence[int] = (),
    refsmmat_csm: npt.ArrayLike | None = None,
    refsmmat_lm_desired: npt.ArrayLike | None = None,
    noise: float | str = "cdu",
    on_invalid: str = "raise",
    details: bool = False,
) -> LeastSquaresSolution:
    """LM gyro torquing angles from docked readings at any number of attitudes (weighted Wahba).

    Parameters
    ----------
    csm_gimbals, lm_gimbals : array_like, shape (..., k, 3)
        Gimbal angles (IGA, MGA, OGA) in radians, read at the same moment from
        both IMUs at k attitudes, attitude 1 first; k >= 3, or k >= 2 with
        ``x_axis_attitudes``.  Leading dimensions are a batch and broadcast.
    x_axis_attitudes : sequence of int
        1-based attitudes whose docked X axis is also an observation, as in mode
        2 (assumes the LM and CSM X axes antiparallel: no navigation-base tilt).
    refsmmat_csm, refsmmat_lm_desired : array_like, shape (..., 3, 3), optional
        Both or neither: the REFSMMAT option, as in :func:`solver.docked_torquing_angles`.
    noise : "cdu" or float
        Reading noise of the prediction: CDU quantization (sigma = count /
        sqrt(12)) or a Gaussian sigma in radians.  The weights are relative and
        do not depend on it.
    on_invalid : {"raise", "nan"}
        As in :func:`solver.docked_torquing_angles`.
    details : bool
        Also return the observations, ``B`` and ``A`` (the fit step by step).

    Returns
    -------
    LeastSquaresSolution

    Raises
    ------
    ValueError
        Malformed input (shape, NaN or inf, a REFSMMAT that is not a rotation,
        too few attitudes, bad ``x_axis_attitudes``).
    solver.DegenerateGeometryError
        A rotation within sin(phi) < 1e-3 of 0 or 180 deg, observations that do
        not fix the attitude (spread with sin(theta) < 1e-3), or theta_Z at +-90 deg.

    See Also
    --------
    docked_torquing_angles : The 1969 method on three attitudes (or two and the X axis).
    plan_docked_maneuvers : The attitudes to fly for the smallest predicted error.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> from solver import simulate as sim
    >>> from solver.rotations import rotation_from_vector
    >>> # Five attitudes, four rotations of 60-90 deg; readings quantized to whole CDU counts.
    >>> axes = [[0, 0, 1], [1, 0, 0], [0, 1, 0], [0.6, 0.0, 0.8]]
    >>> attitudes = sim.maneuver(np.eye(3), axes, np.radians([60.0, 70.0, 80.0, 90.0]))
    >>> lm_platform = rotation_from_vector(np.radians([1.0, -2.0, 0.5]))
    >>> truth = sim.simulate_docked(
    ...     attitudes, refsmmat_csm=np.eye(3), refsmmat_lm=lm_platform, quantize_readings=True
    ... )
    >>> sol = solver.docked_least_squares(truth.csm_gimbals, truth.lm_gimbals)
    >>> torqued = solver.torque_platform(lm_platform, sol.torquing)
    >>> error = solver.platform_error(torqued, truth.refsmmat_lm_desired)
    >>> print(f"residual {error / solver.ARCSEC:.1f} arcsec")
    residual 24.0 arcsec
    >>> print(f"predicted 1-sigma {sol.predicted_error / solver.ARCSEC:.1f} arcsec")
    predicted 1-sigma 22.9 arcsec
    """
    on_inv = check_on_invalid(on_invalid)
    sigma = noise_sigma(noise)
    form = "k attitudes x (IGA, MGA, OGA) in radians"
    csm = angle_array("csm_gimbals", csm_gimbals, (None, 3), form)
    lm = angle_array("lm_gimbals", lm_gimbals, (None, 3), form)
    k = csm.shape[-2]
    if lm.shape[-2] != k:
        raise ValueError(
            f"Expected `lm_gimbals` to have as many attitudes as `csm_gimbals` ({k}), "
            f"got {lm.shape[-2]}"
        )
    x_axes = _check_x_axes(x_axis_attitudes, k)
    need = fewest_attitudes(bool(x_axes))
    if k < need:
        raise ValueError(
            f"Expected at least {need} attitudes in `csm_gimbals` and `lm_gimbals`"
            f"{' with x_axis_attitudes' if x_axes else ' (or 2 with x_axis_attitudes)'}, got {k}"
        )
    if k > MAX_ATTITUDES:
        raise ValueError(
            f"Expected at most {MAX_ATTITUDES} attitudes in `csm_gimbals` and `lm_gimbals`, got {k}"
        )
    err = CDU_COUNT / 2  # the consistency bound of one reading, as in mode 1

    cases = Cases(on_inv)
    cases.add("csm_gimbals", csm)
    cases.add("lm_gimbals", lm)
    g = prepare_refsmmat_option(cases, refsmmat_csm, refsmmat_lm_desired)
    cases.freeze()
    rows = [cases.rows(csm), cases.rows(lm), cases.rows(g)]
    res = run_chunked(
        kernel,
        rows,
        cases.n,
        sanitize=cases.sanitize,
        transpose=False,
        chunk=chunk_cases(k),
        x_axis_attitudes=x_axes,
        reading_error=err,
        details=details,
    )

    pairs = k - 1
    cases.merge(refusals(res))
    cases.raise_first(lambda why, i: degenerate_message(why, i, res))

    flags = warning_flags(res, pairs)
    msgs = cases.describe_warnings(flags, lambda w, i: warning_message(w, i, res))

    def shown(val: FloatArray | None) -> FloatArray | None:
        return None if val is None else cases.output(val)

    cov = cases.output(res.cov * sigma**2)
    return LeastSquaresSolution(
        torquing=cases.output(res.torquing),
        predicted_error=np.sqrt(np.trace(cov, axis1=-2, axis2=-1))[()],
        covariance=cov,
        phi=cases.output(res.phi),
        theta=cases.output(res.theta),
        warnings=msgs,
        warning_flags=cases.shaped(flags),
        valid=cases.valid(),
        reason=cases.reasons(),
        weights=cases.output(res.weights),
        x_axis_attitudes=x_axes,
        observations_csm=shown(res.obs_csm),
        observations_lm=shown(res.obs_lm),
        b=shown(res.b),
        a=shown(res.a),
    )
