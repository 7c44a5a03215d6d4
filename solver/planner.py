"""Maneuver planner: which docked attitudes to ask the crew for.

The 1969 note says nothing about how to choose the attitudes, yet the error of
the eigen vector method grows as 1/sin(phi/2) and 1/sin(theta) (docs/accuracy.md,
"Where it does not").  The planner starts from the stack's current attitude (attitude
1) and chooses the next ones, each reached from the last by a single-axis
rotation (the shortest rotation between the two attitudes, what an automatic
attitude maneuver flies), so as to make the predicted error after torquing as
small as it can, while the middle gimbal of both IMUs stays within ``max_mga``
all along every maneuver.

Why the constraint has a closed form: ``sin MGA = SMNB(1,2) = x . y``, the NB
X axis dotted with the platform's Y axis (both in inertial coordinates).  During
a rotation by t about the inertial unit axis a, a body-fixed vector r turns as
``r(t) = (a.r) a + cos t (r - (a.r) a) + sin t (a x r)``, so
``x(t) . y = p + q cos t + s sin t``: its largest magnitude over [0, phi] is at
an end or at one of the two stationary points ``atan2(s, q)`` and ``+ pi``.  The
planner checks exactly that, for the CSM (``x . Y_CSM``) and for the LM, whose
X axis follows from the nominal docking (``row 1 of D B``) and whose platform is
the given estimate (``Y_LM``): no sampling, nothing missed between samples.

The search: random maneuvers (axes uniform on the sphere, angles 60-150 deg),
then rounds of perturbations of the best ones at shrinking scales, each round
one batch through the predicted-error propagation of :mod:`solver.accuracy`
(modes 1 and 2) or :func:`solver.docked_least_squares` (least squares).  The
seed is fixed, so a plan is reproducible.  Rotations are kept within 30-150 deg,
where the solvers neither warn nor come near the refusal at 180 deg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import tangents
from .accuracy import predicted_docked_error
from .checks import (
    MAX_ANGLE,
    MAX_ANGLE_DEG,
    angle_array,
    check_real,
    rotation_matrices,
)
from .echo import shown
from .frames import both_vehicles
from .gimbals import gimbals_from_smnb, gimbals_of, smnb
from .least_squares import docked_least_squares
from .methods import PlanMode as PlanMode
from .policy import DEGENERATE_SIN, GIMBAL_LOCK_WARN
from .rotations import random_unit_vectors, rotation_about
from .transfer import nominal_docking_matrix
from .units import CDU_SIGMA, DEG

FloatArray = npt.NDArray[np.float64]

PHI_MIN = 30.0 * DEG
"""Smallest rotation planned (below it the solvers warn)."""
PHI_MAX = 150.0 * DEG
"""Largest rotation planned: the accuracy study's best row, far from the refusal at 180 deg."""
MGA_MARGIN = 1e-6
"""Radians kept inside ``max_mga``, so that rounding never puts the path on the wrong side."""
MGA_SOFT = 15.0 * DEG
"""Within this of ``max_mga`` a plan's score carries a small penalty (see :func:`_evaluate`)."""
MGA_PENALTY = 0.03
"""The largest such penalty, a fraction of the predicted error."""
SEED = 1969
INITIAL = 768
"""Random plans drawn first."""
PARENTS = 8
"""Best plans kept from round to round."""
CHILDREN = 40
"""Perturbations of each kept plan per round."""
SCALES = (0.35, 0.18, 0.09, 0.045, 0.02)
"""Perturbation scales of the rounds (radians of axis direction and of angle)."""


ATTITUDES = {PlanMode.MODE_1: (3, 3), PlanMode.MODE_2: (2, 2), PlanMode.LSQ: (3, 6)}
"""Smallest and largest number of attitudes of each mode (attitude 1 included)."""


@dataclass(frozen=True)
class ManeuverPlan:
    """A planned sequence of docked attitudes.  Radians.

    Attributes
    ----------
    mode : PlanMode
    csm_gimbals : (k, 3)
        CSM (IGA, MGA, OGA) of each attitude, attitude 1 the start.
    lm_gimbals : (k, 3)
        The LM gimbal angles expected there (nominal docking, the LM platform estimate).
    axes : (k - 1, 3)
        Each maneuver's rotation axis in CSM stable-member coordinates (right-handed).
    phi : (k - 1,)
        Each maneuver's rotation angle.
    theta : float
        Mode 1: the angle between the two eigen axes.  Mode 2: between the rotation
        axis and the docked X axis.  Least squares: the spread of the observations
        (:attr:`solver.LeastSquaresSolution.theta`).
    predicted_error : float
        Predicted 1-sigma platform error after torquing, CDU-quantized readings.
    max_mga : float
        Largest ``|MGA|`` of either IMU anywhere along the maneuvers.
    max_mga_limit : float
        The limit the plan was made for.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> plan = solver.plan_docked_maneuvers(np.radians([12.0, 8.0, 35.0]), mode="lsq", attitudes=4)
    >>> plan.mode, plan.csm_gimbals.shape, plan.lm_gimbals.shape, plan.axes.shape
    (<Method.LSQ: 'lsq'>, (4, 3), (4, 3), (3, 3))
    >>> print(np.degrees(plan.phi).round(1), f"{np.degrees(plan.max_mga_limit):.0f}")
    [149.8 150.  149.7] 70
    """

    mode: PlanMode
    csm_gimbals: FloatArray
    lm_gimbals: FloatArray
    axes: FloatArray
    phi: FloatArray
    theta: float
    predicted_error: float
    max_mga: float
    max_mga_limit: float


def path_max_sin(r: FloatArray, y: FloatArray, axis: FloatArray, phi: FloatArray) -> FloatArray:
    """Largest ``|r(t) . y|`` for ``t`` in ``[0, phi]`` while ``r`` turns about unit ``axis``.

    ``r``, ``y``, ``axis`` ``(..., 3)``, ``phi`` ``(...)`` in [0, 2 pi); exact (see the
    module docstring).
    """
    ar = np.sum(axis * r, -1)
    p = ar * np.sum(axis * y, -1)
    q = np.sum(r * y, -1) - p
    s = np.sum(np.cross(axis, r) * y, -1)
    t1 = np.mod(np.arctan2(s, q), 2 * np.pi)
    t2 = np.mod(t1 + np.pi, 2 * np.pi)

    def f(t: FloatArray) -> FloatArray:
        return np.abs(p + q * np.cos(t) + s * np.sin(t))

    inner = np.maximum(np.where(t1 <= phi, f(t1), 0.0), np.where(t2 <= phi, f(t2), 0.0))
    start = np.abs(p + q)  # f(0), exactly: cos 0 = 1 and sin 0 = 0
    return np.maximum(np.maximum(start, f(phi)), inner)


@dataclass(frozen=True)
class _Setup:
    b1: FloatArray  # (3, 3) inertial to CSM NB at attitude 1
    rc: FloatArray  # REFSMMAT_CSM
    rl: FloatArray  # REFSMMAT_LM (the estimate)
    d: FloatArray  # nominal docking, CSM NB to LM NB
    sin_limit: float
    limit: float
    mode: PlanMode


def _fly(
    setup: _Setup, axes: FloatArray, phi: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Attitudes ``(n, k, 3, 3)`` of candidate plans (inertial axes ``(n, m, 3)``, angles
    ``(n, m)``), the largest |sin MGA| along each plan ``(n,)``, and the CSM and LM
    readings expected ``(n, k, 3)`` each (returned stacked as ``(2, n, k, 3)``)."""
    n, m = phi.shape
    b = np.broadcast_to(setup.b1, (n, 3, 3))
    out = [b]
    worst = np.zeros(n)
    y = np.stack([setup.rc[1], setup.rl[1]])[:, None]  # the CSM's platform Y, the LM's
    for j in range(m):
        a, ang = axes[:, j], phi[:, j]
        x_csm = b[:, 0]
        x_lm = np.einsum("i,nij->nj", setup.d[0], b)  # row 1 of D B: the LM NB X axis
        both = path_max_sin(np.stack([x_csm, x_lm]), y, a, ang)  # the two IMUs in one pass
        worst = np.maximum(worst, both.max(axis=0))
        b = b @ np.swapaxes(rotation_about(a, ang), -1, -2)  # B_{j+1} = B_j Rot^T
        out.append(b)
    att = np.stack(out, 1)
    csm = gimbals_of(att @ setup.rc.T)  # rotations built here: no checks needed
    lm = gimbals_of(setup.d @ att @ setup.rl.T)
    return att, worst, np.stack([csm, lm])


def _score(setup: _Setup, readings: FloatArray) -> FloatArray:
    """Predicted 1-sigma error of each candidate's readings ``(2, n, k, 3)`` (CDU noise)."""
    csm, lm = readings
    with np.errstate(invalid="ignore", divide="ignore"):
        if setup.mode is PlanMode.LSQ:
            total = docked_least_squares(csm, lm, on_invalid="nan").predicted_error
        else:
            sq, least_sin = tangents.docked_error_sq(both_vehicles(csm, lm), setup.mode.mode, 1)
            # predicted_docked_error's total; inf where the solver would refuse the geometry.
            total = np.where(least_sin >= DEGENERATE_SIN, np.sqrt(CDU_SIGMA**2 * sq), np.inf)
    return np.where(np.isfinite(total), total, np.inf)


def _evaluate(setup: _Setup, axes: FloatArray, phi: FloatArray) -> FloatArray:
    """Scores of candidates: the predicted error, inf where |MGA| would pass the limit.

    Within ``MGA_SOFT`` of the limit the score grows by up to ``MGA_PENALTY``: among plans
    of nearly the same error, the one with margin from gimbal lock is the one to fly.
    """
    _, worst, readings = _fly(setup, axes, phi)
    score = np.full(phi.shape[0], np.inf)
    ok = worst <= setup.sin_limit
    if ok.any():
        mga = np.arcsin(np.minimum(worst[ok], 1.0))
        near = np.clip((mga - (setup.limit - MGA_SOFT)) / MGA_SOFT, 0.0, 1.0)
        score[ok] = _score(setup, readings[:, ok]) * (1.0 + MGA_PENALTY * near)
    return score


def _check_count(value: object, mode: PlanMode) -> int:
    lo, hi = ATTITUDES[mode]
    if value is None:
        return lo
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or not lo <= value <= hi:
        want = f"{lo}" if lo == hi else f"{lo} to {hi}"
        raise ValueError(
            f"Expected `attitudes` to be {want} for mode {mode.code} (attitude 1 included), "
            f"got {shown(value)}"
        )
    return int(value)


def _check_rotation(name: str, value: npt.ArrayLike | None, default: FloatArray) -> FloatArray:
    """One rotation matrix, checked as every solver checks one (:mod:`solver.checks`)."""
    if value is None:
        return default
    m = rotation_matrices(name, value, "a rotation matrix, inertial to stable member")
    if m.shape != (3, 3):
        raise ValueError(f"Expected `{name}` to have shape (3, 3) (one plan), got {m.shape}")
    return m


def plan_docked_maneuvers(
    csm_gimbals_start: npt.ArrayLike,
    *,
    attitudes: int | None = None,
    mode: PlanMode | int | str = PlanMode.MODE_1,
    max_mga: float = GIMBAL_LOCK_WARN,
    docking_index: float = 0.0,
    refsmmat_csm: npt.ArrayLike | None = None,
    refsmmat_lm: npt.ArrayLike | None = None,
) -> ManeuverPlan:
    """Plan the docked attitudes that make the predicted error smallest.

    Parameters
    ----------
    csm_gimbals_start : array_like, shape (3,)
        CSM (IGA, MGA, OGA) at the current attitude (attitude 1), radians.  One plan
        per call (the search is itself a batch).
    attitudes : int, optional
        Attitudes in all, attitude 1 included: 3 in mode 1, 2 in mode 2, 3 to 6 for
        least squares (default the smallest).
    mode : PlanMode, or 1, 2, "lsq"
        The method the readings are for.
    max_mga : float
        Largest ``|MGA|`` allowed for either IMU anywhere along the maneuvers, radians
        (default 70 deg, where the Apollo computer lit GIMBAL LOCK), in (0, 90) deg.
    docking_index : float
        Docking index (flown sign), radians: with the LM platform estimate it gives
        the LM's gimbal angles through the nominal docking.
    refsmmat_csm, refsmmat_lm : array_like (3, 3), optional
        The CSM platform and the estimate of the LM's (default: the identity, and the
        CSM's).

    Returns
    -------
    ManeuverPlan

    Raises
    ------
    ValueError
        Malformed input, a start already beyond ``max_mga``, or no plan found within it.

    See Also
    --------
    docked_torquing_angles, docked_least_squares : The solutions at the planned attitudes.
    predicted_docked_error : The error the plan minimizes.
    dispersion : The Monte Carlo check of a plan over what it does not control.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> # The stack at CSM gimbals (IGA, MGA, OGA) = (12, 8, 35) deg: which two attitudes next?
    >>> plan = solver.plan_docked_maneuvers(np.radians([12.0, 8.0, 35.0]))
    >>> print(np.degrees(plan.csm_gimbals).round(2))
    [[ 12.     8.    35.  ]
     [261.57 -30.07 237.36]
     [149.5  -56.02 285.37]]
    >>> print(f"{plan.predicted_error / solver.ARCSEC:.1f} arcsec")
    19.1 arcsec
    >>> print(f"|MGA| at most {np.degrees(plan.max_mga):.2f} deg along the maneuvers")
    |MGA| at most 56.35 deg along the maneuvers
    """
    plan_mode = PlanMode.parse(mode)
    k = _check_count(attitudes, plan_mode)
    g0 = angle_array("csm_gimbals_start", csm_gimbals_start, (3,), "(IGA, MGA, OGA) radians")
    if g0.shape != (3,) or not np.isfinite(g0).all():
        raise ValueError(
            f"Expected `csm_gimbals_start` to be one finite (IGA, MGA, OGA) triple in radians, "
            f"got {g0.tolist()}"
        )
    what = "an angle in (0, 90) deg, in radians"
    limit = check_real("max_mga", max_mga, what, 0.0, 90.0 * DEG)
    if not 0.0 < limit < 90.0 * DEG:
        raise ValueError(f"Expected `max_mga` to be {what}, got {shown(max_mga)}")
    index = check_real(
        "docking_index",
        docking_index,
        f"finite radians within +-{MAX_ANGLE:,.1f} (+-{MAX_ANGLE_DEG:,.0f} degrees)",
        -MAX_ANGLE,
        MAX_ANGLE,
    )
    rc = _check_rotation("refsmmat_csm", refsmmat_csm, np.eye(3))
    rl = _check_rotation("refsmmat_lm", refsmmat_lm, rc)
    setup = _Setup(
        b1=smnb(g0) @ rc,
        rc=rc,
        rl=rl,
        d=nominal_docking_matrix(index),
        sin_limit=float(np.sin(limit - MGA_MARGIN)),
        limit=limit,
        mode=plan_mode,
    )
    start_lm = gimbals_from_smnb(setup.d @ setup.b1 @ rl.T)
    start_sin = max(abs(float(np.sin(g0[1]))), abs(float(np.sin(start_lm[1]))))
    if start_sin > setup.sin_limit:
        raise ValueError(
            f"Expected the start attitude within `max_mga` = {limit / DEG:.2f} deg, got |MGA| = "
            f"{np.degrees(np.arcsin(min(start_sin, 1.0))):.2f} deg (CSM {g0[1] / DEG:.2f}, LM "
            f"{start_lm[1] / DEG:.2f}); maneuver towards a smaller MGA first"
        )
    m = k - 1
    rng = np.random.default_rng(SEED)
    axes = random_unit_vectors(rng, (INITIAL, m))
    phi = rng.uniform(60.0 * DEG, PHI_MAX, (INITIAL, m))
    score = _evaluate(setup, axes, phi)
    for scale in SCALES:
        keep = np.argsort(score)[:PARENTS]
        pa, pp = axes[keep], phi[keep]
        ca = np.repeat(pa, CHILDREN, 0) + scale * rng.standard_normal((PARENTS * CHILDREN, m, 3))
        ca /= np.linalg.norm(ca, axis=-1, keepdims=True)
        cp = np.repeat(pp, CHILDREN, 0) + scale * rng.standard_normal((PARENTS * CHILDREN, m))
        cp = np.clip(cp, PHI_MIN, PHI_MAX)
        cs = _evaluate(setup, ca, cp)
        axes = np.concatenate([pa, ca])
        phi = np.concatenate([pp, cp])
        score = np.concatenate([score[keep], cs])
    best = int(np.argmin(score))
    if not np.isfinite(score[best]):
        raise ValueError(
            f"Expected a plan within `max_mga` = {limit / DEG:.2f} deg from this start, got "
            "none: every maneuver searched passes the limit; raise it or start elsewhere"
        )
    return _plan(setup, axes[best : best + 1], phi[best : best + 1], limit)


def _plan(setup: _Setup, axes: FloatArray, phi: FloatArray, limit: float) -> ManeuverPlan:
    att, worst, readings = _fly(setup, axes, phi)
    csm, lm = readings[0, 0], readings[1, 0]
    ax = axes[0]
    if setup.mode is PlanMode.LSQ:
        sol = docked_least_squares(csm, lm)
        theta, predicted = float(sol.theta), float(sol.predicted_error)
    else:
        predicted = float(predicted_docked_error(csm, lm, mode=setup.mode.mode).total)
        if setup.mode is PlanMode.MODE_1:
            theta = float(np.arccos(np.clip(np.dot(ax[0], ax[1]), -1.0, 1.0)))
        else:  # the docked X axis at attitude 1 as mode 2 takes it: CSM -X
            theta = float(np.arccos(np.clip(np.dot(ax[0], -att[0, 0, 0]), -1.0, 1.0)))
    return ManeuverPlan(
        mode=setup.mode,
        csm_gimbals=csm,
        lm_gimbals=lm,
        axes=ax @ setup.rc.T,  # inertial to CSM SM coordinates
        phi=phi[0].copy(),
        theta=theta,
        predicted_error=predicted,
        max_mga=float(np.arcsin(min(float(worst[0]), 1.0))),
        max_mga_limit=limit,
    )
