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

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ._cases import Cases, prepare_refsmmat_option
from .checks import (
    as_float_array,
    check_mode,
    check_nonnegative,
    first_index,
    index_text,
    unit_vectors,
)
from .gimbals import smnb
from .policy import DEGENERATE_SIN, SIGMA_MAX, DegenerateGeometryError, Reason
from .rotations import skew
from .stars import zero_stars
from .units import CDU_SIGMA, DEG

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class PredictedError:
    """1-sigma platform error after torquing, radians; batch shape ``(...)``.

    Attributes
    ----------
    total : (...)
        RMS of the error angle, ``sqrt(trace(covariance))``.
    per_axis : (..., 3)
        About the desired platform's X, Y and Z axes.
    covariance : (..., 3, 3)
        Of the small error rotation vector.
    jacobian : (..., 3, P)
        Error rotation per radian of each input error: for the docked method
        the CSM readings then the LM readings, attitude by attitude, (IGA,
        MGA, OGA) within each; for the stars, star 1 then star 2, two
        directions across each line of sight.
    """

    total: FloatArray
    per_axis: FloatArray
    covariance: FloatArray
    jacobian: FloatArray


def _vex(m: FloatArray) -> FloatArray:
    """``[M32, M13, M21]`` of ``(..., 3, 3)`` matrices."""
    return np.stack([m[..., 2, 1], m[..., 0, 2], m[..., 1, 0]], axis=-1)


def _unit_tangent(v: FloatArray, dv: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``u = v/|v|`` of ``(..., 3)``, its tangents for ``dv`` ``(..., P, 3)``, and ``|v|``.

    Where ``|v| = 0`` the results are NaN without a warning: the callers refuse those
    cases by the norm, as the solvers do.
    """
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = v / norm
        du = (dv - u[..., None, :] * np.sum(u[..., None, :] * dv, -1, keepdims=True)) / norm[
            ..., None, :
        ]
    return u, du, norm[..., 0]


def _frame_tangent(
    v1: FloatArray, dv1: FloatArray, v2: FloatArray, dv2: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Eqs 8-11 (1972 eqs 6-7): the frame of rows UX, UY, UZ ``(..., 3, 3)``, its tangents
    ``(..., P, 3, 3)``, and sin of the angle between the vectors ``(...)`` (0: undefined)."""
    ux, dux, _ = _unit_tangent(v1, dv1)
    u2, du2, _ = _unit_tangent(v2, dv2)
    uy, duy, sin_between = _unit_tangent(
        np.cross(ux, u2), np.cross(dux, u2[..., None, :]) + np.cross(ux[..., None, :], du2)
    )
    uz = np.cross(ux, uy)
    duz = np.cross(dux, uy[..., None, :]) + np.cross(ux[..., None, :], duy)
    return np.stack([ux, uy, uz], -2), np.stack([dux, duy, duz], -2), sin_between


def gimbal_axes(gimbals: FloatArray) -> FloatArray:
    """NB-frame axes of the inner, middle and outer gimbals, ``(..., 3, 3)`` (rows).

    A reading error ``dg`` turns the navigation base relative to the platform
    by ``w = sum_i dg_i axes[i]``: ``SMNB -> (I - [w]x) SMNB``.
    """
    mga, oga = gimbals[..., 1], gimbals[..., 2]
    sm, cm, so, co = np.sin(mga), np.cos(mga), np.sin(oga), np.cos(oga)
    z, o = np.zeros_like(sm), np.ones_like(sm)
    return np.stack(
        [np.stack([sm, co * cm, -so * cm], -1), np.stack([z, so, co], -1), np.stack([o, z, z], -1)],
        -2,
    )


def _vehicle_frame(
    g: FloatArray, mode: int, x_axis_attitude: int, x_sign: FloatArray
) -> tuple[FloatArray, FloatArray, list[tuple[str, Reason, FloatArray, FloatArray]]]:
    """Each vehicle's eigen-axis frame ``(..., 3, 3)`` and its tangents ``(..., 3k, 3, 3)`` for
    its 3k readings (eqs 1-11).  ``x_sign`` (broadcast against ``g[..., 0, 0]``) is the sign
    of row 1 of SMNB in mode 2: -1 for the CSM, +1 for the LM.

    The third output lists the quantities the solver refuses on, as (name, reason,
    sine, angle): sin(phi) of each rotation and sin(theta) of the frame, each ``(...)``.
    """
    k = g.shape[-2]
    s = smnb(g)  # (..., k, 3, 3)
    axes = gimbal_axes(g)  # (..., k, 3, 3): [j, i] is reading (j, i)'s NB axis
    p = 3 * k
    # w[..., q, j, :]: the NB turn of attitude j per unit error of reading q.
    w = np.zeros((*g.shape[:-2], p, k, 3))
    for j in range(k):
        w[..., 3 * j : 3 * j + 3, j, :] = axes[..., j, :, :]

    checks: list[tuple[str, Reason, FloatArray, FloatArray]] = []

    def eigen(a: int, b: int) -> tuple[FloatArray, FloatArray]:
        r = np.swapaxes(s[..., a, :, :], -1, -2) @ s[..., b, :, :]
        sv = _vex(np.swapaxes(r, -1, -2) - r)
        eps = np.einsum("...ji,...qj->...qi", s[..., a, :, :], w[..., a, :] - w[..., b, :])
        dr = skew(eps) @ r[..., None, :, :]
        u, du, norm = _unit_tangent(sv, _vex(np.swapaxes(dr, -1, -2) - dr))
        cos_phi = 0.5 * (np.trace(r, axis1=-2, axis2=-1) - 1.0)
        reason = Reason.PHI1_DEGENERATE if a == 0 else Reason.PHI2_DEGENERATE
        checks.append((f"phi{a + 1}", reason, 0.5 * norm, np.arctan2(0.5 * norm, cos_phi)))
        return u, du

    rv1, d1 = eigen(0, 1)
    if mode == 1:
        rv2, d2 = eigen(1, 2)
    else:
        j = x_axis_attitude - 1
        row = s[..., j, 0, :]
        # Row 1 of (I - [w]x) SMNB changes by -([w]x SMNB)[0].
        drow = -(skew(w[..., j, :]) @ s[..., j, None, :, :])[..., 0, :]
        sign = x_sign[..., None]
        rv2, d2, _ = _unit_tangent(sign * row, sign[..., None] * drow)
    frame, dframe, sin_theta = _frame_tangent(rv1, d1, rv2, d2)
    with np.errstate(invalid="ignore"):  # NaN axes of a degenerate rotation: refused below
        theta = np.arctan2(sin_theta, np.sum(rv1 * rv2, -1))
    checks.append(("theta", Reason.AXES_PARALLEL, sin_theta, theta))
    return frame, dframe, checks


def _refuse_degenerate(
    checks: list[tuple[str, Reason, FloatArray, FloatArray]],
    sources: tuple[str, str] = ("CSM readings", "LM readings"),
) -> None:
    """Raise DegenerateGeometryError where the solver would refuse the case for a 0/0 in a
    unit vector (sin < 1e-3, CSM or LM): the prediction is of a solution that does not exist.

    Each entry's arrays have the two sources (vehicles, or sighted and catalogued stars)
    first.
    """
    for quantity, reason, sine, angle in checks:
        with np.errstate(invalid="ignore"):
            bad = ~(sine.min(axis=0) >= DEGENERATE_SIN)
        if bad.any():
            idx = first_index(bad)
            pair = [float(x[idx]) for x in sine]
            vehicle = int(np.argmin(pair))
            value = float(angle[vehicle][idx]) / DEG
            raise DegenerateGeometryError(
                f"{quantity} = {value:.4f} deg (sin {quantity} = "
                f"{pair[vehicle]:.2e} < {DEGENERATE_SIN:g}, "
                f"{sources[vehicle]}): the solver refuses this geometry, so "
                f"there is no solution to predict the error of{index_text(idx)}",
                quantity=quantity,
                value=value,
                index=idx,
                reason=int(reason),
            )


def _sigma(noise: object, name: str = "noise", cdu: bool = True) -> float:
    """The noise sigma in radians: ``"cdu"`` (if ``cdu``) or a number in [0, SIGMA_MAX]."""
    if cdu and isinstance(noise, str) and noise == "cdu":
        return CDU_SIGMA
    what = f"a sigma >= 0 in radians (at most {SIGMA_MAX:g})"
    return check_nonnegative(name, noise, f"'cdu' or {what}" if cdu else what, SIGMA_MAX)


def _predicted(jac: FloatArray, sigma: float) -> PredictedError:
    cov = sigma**2 * jac @ np.swapaxes(jac, -1, -2)
    diag = np.diagonal(cov, axis1=-2, axis2=-1)
    return PredictedError(
        total=np.sqrt(diag.sum(-1))[()],
        per_axis=np.sqrt(diag),
        covariance=cov,
        jacobian=jac,
    )


def _error_rotation(a1: FloatArray, da1: FloatArray) -> FloatArray:
    """``e`` of ``A1' A1^T = I + [e]x`` per tangent: ``(..., P, 3, 3) -> (..., 3, P)``."""
    return np.swapaxes(_vex(da1 @ np.swapaxes(a1, -1, -2)[..., None, :, :]), -1, -2)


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
    mode, x_axis_attitude = check_mode(mode, x_axis_attitude)
    k = 3 if mode == 1 else 2
    form = f"{k} attitudes x (IGA, MGA, OGA) in radians for mode {mode}"
    csm = as_float_array("csm_gimbals", csm_gimbals, (k, 3), form)
    lm = as_float_array("lm_gimbals", lm_gimbals, (k, 3), form)
    cases = Cases("raise")
    cases.add("csm_gimbals", csm)
    cases.add("lm_gimbals", lm)
    g = prepare_refsmmat_option(cases, refsmmat_csm, refsmmat_lm_desired)
    cases.freeze()  # the batch dimensions broadcast, or a ValueError says which do not
    # Both vehicles through eqs 1-11 at once (the same formulas): N and M, eqs 8-9 and 10-11.
    both = np.stack(np.broadcast_arrays(csm, lm))
    signs = np.array([-1.0, 1.0]).reshape((2,) + (1,) * (both.ndim - 3))
    frames, dframes, checks = _vehicle_frame(both, mode, x_axis_attitude, signs)
    _refuse_degenerate(checks)
    n_frame, m_frame, dn, dm = frames[0], frames[1], dframes[0], dframes[1]
    n_t = np.swapaxes(n_frame, -1, -2)
    a = n_t @ m_frame  # eq 12
    da = np.concatenate(
        [np.swapaxes(dn, -1, -2) @ m_frame[..., None, :, :], n_t[..., None, :, :] @ dm], axis=-3
    )
    if g is not None:
        a, da = g @ a, g[..., None, :, :] @ da
    return _error_rotation(a, da)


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
    """
    sigma = _sigma(noise)
    jac = docked_jacobian(
        csm_gimbals,
        lm_gimbals,
        mode=mode,
        x_axis_attitude=x_axis_attitude,
        refsmmat_csm=refsmmat_csm,
        refsmmat_lm_desired=refsmmat_lm_desired,
    )
    return _predicted(jac, sigma)


def across(v: FloatArray) -> FloatArray:
    """Two unit directions ``(..., 2, 3)`` across each unit vector ``v`` (..., 3)."""
    helper = np.where(np.abs(v[..., 2:3]) < 0.9, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    p1 = np.cross(helper, v)
    p1 /= np.linalg.norm(p1, axis=-1, keepdims=True)
    return np.stack([p1, np.cross(v, p1)], -2)


def star_jacobian(
    stars_present: npt.ArrayLike, stars_reference: npt.ArrayLike, m_r_ds: npt.ArrayLike
) -> FloatArray:
    """Analytic Jacobian ``(..., 3, 4)`` of the platform error after torquing with respect to
    the sighting errors: star 1 then star 2, along :func:`across` each line of sight."""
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
    sp, sr = unit_vectors(sp), unit_vectors(sr)  # any length, without overflow
    d = np.einsum("...ij,...kj->...ki", m, sr)  # eq 5
    dirs = across(sp)  # (..., 2, 2, 3)
    zero = np.zeros_like(dirs[..., 0, :, :])
    dv1 = np.concatenate([dirs[..., 0, :, :], zero], -2)  # (..., 4, 3)
    dv2 = np.concatenate([zero, dirs[..., 1, :, :]], -2)
    u, du, sin_s = _frame_tangent(sp[..., 0, :], dv1, sp[..., 1, :], dv2)  # eq 6
    u_d, _, sin_d = _frame_tangent(
        d[..., 0, :], np.zeros_like(dv1), d[..., 1, :], np.zeros_like(dv1)
    )
    sines = np.stack(np.broadcast_arrays(sin_s, sin_d))
    with np.errstate(invalid="ignore"):  # NaN frames of parallel stars: refused here
        apart = np.arctan2(sines, np.sum(sp[..., 0, :] * sp[..., 1, :], -1))
    _refuse_degenerate(
        [("star_separation", Reason.AXES_PARALLEL, sines, apart)],
        ("sighted stars", "catalogued stars"),
    )
    u_d_t = np.swapaxes(u_d, -1, -2)
    return _error_rotation(u_d_t @ u, u_d_t[..., None, :, :] @ du)  # eq 10


def predicted_star_error(
    stars_present: npt.ArrayLike,
    stars_reference: npt.ArrayLike,
    m_r_ds: npt.ArrayLike,
    *,
    sigma: float,
) -> PredictedError:
    """Predicted 1-sigma platform error of the two-star solution for sighting noise ``sigma``
    (radians per axis across each line of sight)."""
    s = _sigma(sigma, "sigma", cdu=False)
    return _predicted(star_jacobian(stars_present, stars_reference, m_r_ds), s)
