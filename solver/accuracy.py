"""Predicted accuracy: linear error propagation through the methods' own formulas.

For a docked solution the platform error left after torquing is, to first
order, ``e = J dg``: ``dg`` the errors of the 6k gimbal readings and ``J`` the
(3 x 6k) Jacobian of the error rotation with respect to them.  ``J`` is worked
out analytically here, step by step along the 1969 note's equations:

- eq 1: an error ``dg`` in (IGA, MGA, OGA) turns the navigation base by
  ``w = dIGA a_IGA + dMGA a_MGA + dOGA a_OGA`` (the gimbal axes in NB
  coordinates), so ``SMNB -> (I - [w]x) SMNB``;
- eqs 2-7: ``R = SMNB_a^T SMNB_b -> (I + [eps]x) R`` with
  ``eps = SMNB_a^T (w_a - w_b)``; the eigen axis is the unit skew vector of R;
- mode 2: row 1 of SMNB turns with it;
- eqs 8-12: the two-vector frames and ``A = N^T M``; ``A1 = G A``;
- the error rotation of the torqued platform is ``E = A1' A1^T = I + [e]x``.

With independent reading errors of standard deviation sigma, the covariance
of ``e`` is ``sigma^2 J J^T``; the predicted 1-sigma platform error is
``sqrt(trace)`` (the RMS of the error angle) and per axis ``sqrt(diag)``,
about the desired platform's X, Y and Z.  The default noise is the Apollo
CDU's quantization, uniform over one count: ``sigma = count / sqrt(12)``.

The two-star method is propagated the same way from sighting errors across
each line of sight (two angles per star).  ``tests/test_accuracy.py`` checks
both Jacobians against finite differences through the solvers and the
predictions against Monte Carlo runs of the simulator.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import _components as c
from . import tangents
from ._batch import run_chunked
from ._cases import Cases, prepare_refsmmat_option
from ._results import DockedJacobianChunk
from .checks import (
    angle_array,
    as_float_array,
    check_mode,
    unit_vectors,
)
from .frames import both_vehicles, frame_to_frame
from .policy import Reason, noise_sigma, zero_stars
from .predicted_error import PredictedError as PredictedError
from .predicted_error import gram, predicted_of, refuse_degenerate

FloatArray = npt.NDArray[np.float64]


def gimbal_axes(gimbals: FloatArray) -> FloatArray:
    """NB-frame axes of the inner, middle and outer gimbals, ``(..., 3, 3)`` (rows), of
    batch-first readings ``(..., 3)``: :func:`solver.tangents.gimbal_axes` in that layout.

    A reading error ``dg`` turns the navigation base relative to the platform
    by ``w = sum_i dg_i axes[i]``: ``SMNB -> (I - [w]x) SMNB``.
    """
    g = np.moveaxis(np.asarray(gimbals, dtype=np.float64), -1, 0)
    axes = tangents.gimbal_axes(np.sin(g), np.cos(g))
    return np.moveaxis(axes, (0, 1), (-2, -1))


def _docked_kernel(
    csm: FloatArray, lm: FloatArray, g: FloatArray | None, *, mode: int, x_axis_attitude: int
) -> DockedJacobianChunk:
    """The Jacobian ``(3, 6k, n)``, ``J J^T`` and the refusal quantities of batch-first
    readings ``(n, k, 3)``; ``g`` the option's ``(n or 1, 3, 3)`` or None.

    ``e = G (omega_N - A omega_M)``: the CSM readings' columns are ``G omega_N``, the LM's
    ``-A1 omega_M`` (``A1 = G A``).
    """
    n = csm.shape[0]
    vf = tangents.docked_frames(both_vehicles(csm, lm), mode, x_axis_attitude)
    turns = vf.turns()  # (3k, 3, 2n)
    frame = vf.frame.matrix()
    a1 = frame_to_frame(frame[..., :n], frame[..., n:])  # eq 12: A = N^T M
    if g is None:
        j_csm = turns[..., :n]
    else:
        gc = np.ascontiguousarray(g.transpose(1, 2, 0))
        a1 = c.times(gc, a1)  # section 4
        j_csm = c.matvecs(gc, turns[..., :n])
    j_lm = c.matvecs(a1, turns[..., n:])
    np.negative(j_lm, out=j_lm)
    jac = np.concatenate([j_csm, j_lm]).transpose(1, 0, 2)  # (3, 6k, n)
    first, second = vf.axes
    # (sin phi, phi) of each rotation, both vehicles: (2, n) each.
    phis = []
    for axis in vf.axes[: 2 if mode == 1 else 1]:
        assert axis.sin_phi is not None and axis.cos_phi is not None
        phis.append(
            (axis.sin_phi.reshape(2, n), np.arctan2(axis.sin_phi, axis.cos_phi).reshape(2, n))
        )
    sin2, phi2 = phis[1] if mode == 1 else (None, None)
    sin_t = vf.frame.sin_between
    return DockedJacobianChunk(
        jacobian=jac,
        gram=gram(jac),
        phi1=phis[0][1],
        sin_phi1=phis[0][0],
        phi2=phi2,
        sin_phi2=sin2,
        theta=np.arctan2(sin_t, c.dot(first.u, second.u)).reshape(2, n),
        sin_theta=sin_t.reshape(2, n),
    )


def _docked_cases(
    csm_gimbals: npt.ArrayLike,
    lm_gimbals: npt.ArrayLike,
    mode: object,
    x_axis_attitude: object,
    refsmmat_csm: npt.ArrayLike | None,
    refsmmat_lm_desired: npt.ArrayLike | None,
) -> tuple[Cases, list[FloatArray | None], int, int]:
    """The readings checked as :func:`solver.docked_torquing_angles` checks them: the
    cases, their batch-first rows (CSM, LM, G), the mode and the X-axis attitude."""
    mode, x_axis_attitude = check_mode(mode, x_axis_attitude)
    k = 3 if mode == 1 else 2
    form = f"{k} attitudes x (IGA, MGA, OGA) in radians for mode {mode}"
    csm = angle_array("csm_gimbals", csm_gimbals, (k, 3), form)
    lm = angle_array("lm_gimbals", lm_gimbals, (k, 3), form)
    cases = Cases("raise")
    cases.add("csm_gimbals", csm)
    cases.add("lm_gimbals", lm)
    g = prepare_refsmmat_option(cases, refsmmat_csm, refsmmat_lm_desired)
    cases.freeze()  # the batch dimensions broadcast, or a ValueError says which do not
    rows = [_spread(cases.rows(x), cases.n) for x in (csm, lm)]
    return cases, [*rows, cases.rows(g)], mode, x_axis_attitude


def _spread(rows: FloatArray | None, n: int) -> FloatArray:
    """Batch-first rows ``(n or 1, ...)`` as ``(n, ...)``: the two vehicles' cases go side by
    side in one array, so both need the whole batch."""
    assert rows is not None
    return rows if rows.shape[0] == n else np.broadcast_to(rows, (n, *rows.shape[1:]))


def _docked_run(
    csm_gimbals: npt.ArrayLike,
    lm_gimbals: npt.ArrayLike,
    mode: object,
    x_axis_attitude: object,
    refsmmat_csm: npt.ArrayLike | None,
    refsmmat_lm_desired: npt.ArrayLike | None,
) -> tuple[FloatArray, FloatArray]:
    """The Jacobian ``(..., 3, 6k)`` and ``J J^T`` ``(..., 3, 3)``, refused as the solver refuses."""
    cases, rows, mode_, xatt = _docked_cases(
        csm_gimbals, lm_gimbals, mode, x_axis_attitude, refsmmat_csm, refsmmat_lm_desired
    )
    res = run_chunked(
        _docked_kernel, rows, cases.n, transpose=False, mode=mode_, x_axis_attitude=xatt
    )
    tested = [("phi1", Reason.PHI1_DEGENERATE, res.sin_phi1, res.phi1)]
    if res.sin_phi2 is not None and res.phi2 is not None:
        tested.append(("phi2", Reason.PHI2_DEGENERATE, res.sin_phi2, res.phi2))
    tested.append(("theta", Reason.AXES_PARALLEL, res.sin_theta, res.theta))
    shape = (2, *cases.shape)
    refuse_degenerate(
        [(name, why, sin.reshape(shape), angle.reshape(shape)) for name, why, sin, angle in tested]
    )
    return cases.output(res.jacobian), cases.output(res.gram)


def docked_jacobian(
    csm_gimbals: npt.ArrayLike,
    lm_gimbals: npt.ArrayLike,
    *,
    mode: int = 1,
    x_axis_attitude: int = 1,
    refsmmat_csm: npt.ArrayLike | None = None,
    refsmmat_lm_desired: npt.ArrayLike | None = None,
) -> FloatArray:
    """Analytic Jacobian ``(..., 3, 6k)`` of the platform error after torquing with respect to
    every reading (radians per radian); readings as for :func:`solver.docked_torquing_angles`,
    and refused as it refuses them (ValueError), or where it refuses the geometry for a
    0/0 in an eigen axis or a frame (DegenerateGeometryError)."""
    return _docked_run(
        csm_gimbals, lm_gimbals, mode, x_axis_attitude, refsmmat_csm, refsmmat_lm_desired
    )[0]


def predicted_docked_error(
    csm_gimbals: npt.ArrayLike,
    lm_gimbals: npt.ArrayLike,
    *,
    mode: int = 1,
    x_axis_attitude: int = 1,
    refsmmat_csm: npt.ArrayLike | None = None,
    refsmmat_lm_desired: npt.ArrayLike | None = None,
    noise: float | str = "cdu",
) -> PredictedError:
    """Predicted 1-sigma platform error of the eigen vector method's solution.

    ``noise`` is ``"cdu"`` (quantization to whole CDU counts, sigma =
    count/sqrt(12)) or the standard deviation of Gaussian reading noise in
    radians, at most :data:`SIGMA_MAX`.  Other arguments as for
    :func:`solver.docked_torquing_angles`, refused as it refuses them.

    Parameters
    ----------
    csm_gimbals, lm_gimbals : array_like of float, shape (..., k, 3)
        The simultaneous (IGA, MGA, OGA) readings of both IMUs in radians, at k = 3
        attitudes (mode 1) or 2 (mode 2), as for :func:`solver.docked_torquing_angles`.
    mode : {1, 2}, default 1
        The method's mode.
    x_axis_attitude : {1, 2}, default 1
        Mode 2's attitude at which the docked X axis is used.
    refsmmat_csm, refsmmat_lm_desired : array_like of float, shape (..., 3, 3), optional
        Both or neither (the REFSMMAT option).
    noise : "cdu" or float, default "cdu"
        ``"cdu"``, or the 1-sigma of Gaussian reading noise in radians (0 to
        :data:`SIGMA_MAX`).

    Returns
    -------
    PredictedError
        The first-order 1-sigma platform error in radians, in all and per axis.

    Raises
    ------
    ValueError
        Malformed input, as :func:`solver.docked_torquing_angles` says it.
    solver.DegenerateGeometryError
        Where the solver refuses the geometry for a 0/0 in an eigen axis or in
        a frame (sin phi or sin theta below 1e-3): there is no solution whose
        error could be predicted.  A required theta_Z near 90 deg is not
        refused here: the error of the platform does not depend on how the
        angles are read off.

    See Also
    --------
    docked_torquing_angles : The solution whose error this predicts.
    dispersion : The Monte Carlo check of the prediction over a plan's uncertainties.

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
    >>> pred = solver.predicted_docked_error(truth.csm_gimbals, truth.lm_gimbals)
    >>> print(f"{pred.total / solver.ARCSEC:.1f} arcsec 1-sigma for CDU-quantized readings")
    39.9 arcsec 1-sigma for CDU-quantized readings
    >>> print((pred.per_axis / solver.ARCSEC).round(1))
    [22.8 22.8 23.4]
    >>> # Gaussian reading errors of 10 arcsec instead; the error scales with the noise.
    >>> noise = 10 * solver.ARCSEC
    >>> pred10 = solver.predicted_docked_error(truth.csm_gimbals, truth.lm_gimbals, noise=noise)
    >>> print(f"{pred10.total / solver.ARCSEC:.1f} arcsec")
    34.9 arcsec
    """
    sigma = noise_sigma(noise)
    jac, gram = _docked_run(
        csm_gimbals, lm_gimbals, mode, x_axis_attitude, refsmmat_csm, refsmmat_lm_desired
    )
    return predicted_of(jac, gram, sigma)


def across(v: FloatArray) -> FloatArray:
    """Two unit directions ``(..., 2, 3)`` across each unit vector ``v`` (..., 3)."""
    helper = np.where(np.abs(v[..., 2:3]) < 0.9, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    p1 = np.cross(helper, v)
    p1 /= np.linalg.norm(p1, axis=-1, keepdims=True)
    return np.stack([p1, np.cross(v, p1)], -2)


def _star_run(
    stars_present: npt.ArrayLike, stars_reference: npt.ArrayLike, m_r_ds: npt.ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """The two-star Jacobian ``(..., 3, 4)`` and ``J J^T`` ``(..., 3, 3)``.

    The star frame turns by ``omega`` (:class:`solver.tangents.Frame`) and the platform error
    of ``X_D = U_D^T U`` (eq 10) is ``e = -X_D omega``.
    """
    form = "two star unit vectors"
    sp = as_float_array("stars_present", stars_present, (2, 3), form)
    sr = as_float_array("stars_reference", stars_reference, (2, 3), form)
    m = as_float_array("m_r_ds", m_r_ds, (3, 3), "a rotation matrix, reference to desired SM")
    cases = Cases("raise")  # refused as star_torquing_angles refuses them
    for name, arr in (("stars_present", sp), ("stars_reference", sr)):
        cases.add(name, arr)
        zero_stars(name, arr, "raise")
    cases.add("m_r_ds", m, rotation=True)
    cases.freeze()
    n = cases.n
    sp_r, sr_r, m_r = (_spread(cases.rows(x), n) for x in (sp, sr, m))
    sp_c = np.ascontiguousarray(unit_vectors(sp_r).transpose(1, 2, 0))  # any length, (2, 3, n)
    sr_c = unit_vectors(sr_r).transpose(1, 2, 0)
    mc = np.ascontiguousarray(m_r.transpose(1, 2, 0))
    d1, _ = c.unit(c.matvec(mc, sr_c[0]))  # eq 5
    d2, _ = c.unit(c.matvec(mc, sr_c[1]))
    sighted = tangents.Frame.of(sp_c[0], sp_c[1])  # eq 6
    desired = tangents.Frame.of(d1, d2)  # eq 7
    sines = np.stack([sighted.sin_between, desired.sin_between])
    cosines = np.stack([c.dot(sp_c[0], sp_c[1]), c.dot(d1, d2)])
    apart = np.arctan2(sines, cosines)  # each pair's own angle
    refuse_degenerate(
        [
            (
                "star_separation",
                Reason.AXES_PARALLEL,
                sines.reshape(2, *cases.shape),
                apart.reshape(2, *cases.shape),
            )
        ],
        ("sighted stars", "catalogued stars"),
    )
    dirs = np.moveaxis(across(unit_vectors(sp_r)), 0, -1)  # (star, direction, 3, n)
    omega = np.concatenate([sighted.turn(dirs[0], None), sighted.turn(None, dirs[1])])
    xd = frame_to_frame(desired.matrix(), sighted.matrix())  # eq 10
    jac = c.matvecs(xd, omega)
    np.negative(jac, out=jac)
    jac_cm = np.ascontiguousarray(jac.transpose(1, 0, 2))  # (3, 4, n)
    return cases.output(jac_cm), cases.output(gram(jac_cm))


def star_jacobian(
    stars_present: npt.ArrayLike, stars_reference: npt.ArrayLike, m_r_ds: npt.ArrayLike
) -> FloatArray:
    """Analytic Jacobian ``(..., 3, 4)`` of the platform error after torquing with respect to
    the sighting errors: star 1 then star 2, along :func:`across` each line of sight."""
    return _star_run(stars_present, stars_reference, m_r_ds)[0]


def predicted_star_error(
    stars_present: npt.ArrayLike,
    stars_reference: npt.ArrayLike,
    m_r_ds: npt.ArrayLike,
    *,
    sigma: float,
) -> PredictedError:
    """Predicted 1-sigma platform error of the two-star solution for sighting noise ``sigma``
    (radians per axis across each line of sight).

    Parameters
    ----------
    stars_present, stars_reference : array_like of float, shape (..., 2, 3)
        The two stars as sighted (present SM) and catalogued (reference), as for
        :func:`solver.star_torquing_angles`.
    m_r_ds : array_like of float, shape (..., 3, 3)
        Reference to desired stable member (a REFSMMAT).
    sigma : float
        The sighting noise in radians, per axis across each line of sight (0 to 1).

    Returns
    -------
    PredictedError
        The first-order 1-sigma platform error in radians, in all and per axis.

    Raises
    ------
    ValueError
        Malformed input, as :func:`solver.star_torquing_angles` says it, or a ``sigma``
        outside 0 to 1 rad.
    solver.DegenerateGeometryError
        The stars are parallel, as the solver refuses them.

    See Also
    --------
    star_torquing_angles : The solution whose error this predicts.
    predicted_docked_error : The same for the eigen vector method.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> # Two stars 90 deg apart, sighted with 10 arcsec of noise per axis: sqrt(3) times that.
    >>> stars = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    >>> pred = solver.predicted_star_error(stars, stars, np.eye(3), sigma=10 * solver.ARCSEC)
    >>> print(f"{pred.total / solver.ARCSEC:.2f} arcsec, sqrt(3) x 10 = {np.sqrt(3) * 10:.2f}")
    17.32 arcsec, sqrt(3) x 10 = 17.32
    """
    s = noise_sigma(sigma, "sigma", cdu=False)
    return predicted_of(*_star_run(stars_present, stars_reference, m_r_ds), s)
