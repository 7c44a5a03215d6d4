"""A simulated docked scenario, computed: simulate, solve both ways, measure.  No viser.

:func:`docked_view` runs the ground-truth simulator on the scenario, solves the readings
with the eigen vector method (and least squares, when it is the method) and with the
conventional transfer, and measures each answer against the truth: one call of each
solver function per scenario, whatever the page then shows of it.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import numpy.typing as npt

import solver
from solver import ARCSEC, CDU_COUNT, DEG, DegenerateGeometryError, problems
from solver import simulate as sim
from solver.problems import DockedProblem, LeastSquaresProblem

from .params import Noise, Params
from .view import REFSMMAT_CSM, DockedView, solved, view_of

FloatArray = npt.NDArray[np.float64]

FLEX_AXES = np.array(
    [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0, 1.0, 0], [0, 0, 1.0], [0, 1.0, 0]]
)
"""Tunnel flex direction at attitudes 1-6 (LM NB axes): none, then about Y, then about Z,
and on alternately (attitudes 4-6 are only flown for least squares)."""


def _frozen(a: FloatArray) -> FloatArray:
    a.flags.writeable = False  # shared by the caches below: nobody may change it
    return a


# A slider moves one parameter at a time, so most of a scenario's inputs are the same as
# at the last update: these are cached by their inputs (a few entries suffice).
@functools.lru_cache(maxsize=8)
def _platform(angles_deg: tuple[float, float, float]) -> FloatArray:
    """REFSMMAT of a platform torqued by ``angles_deg`` (x, y, z) from the CSM's."""
    return _frozen(solver.torquing_matrix(np.array(angles_deg) * DEG) @ REFSMMAT_CSM)


@functools.lru_cache(maxsize=8)
def _nav_base(gimbals_deg: bytes) -> FloatArray:
    """The navigation base's attitudes for the CSM gimbal angles (deg, ``(k, 3)`` float64s)."""
    g = np.frombuffer(gimbals_deg).reshape(-1, 3)
    return _frozen(sim.nav_base_attitudes(g * DEG, REFSMMAT_CSM))


@functools.lru_cache(maxsize=8)
def cached_transfer(pair: bytes, index: float, option: bytes) -> solver.TransferSolution:
    """The conventional transfer of one pair of readings (``pair``: CSM then LM gimbals as
    six float64s), ``option``: the REFSMMAT option's two matrices (empty: none); the cache
    behind :func:`conventional_of` (public for its ``cache_info``)."""
    g = np.frombuffer(pair).reshape(2, 3)
    m = np.frombuffer(option).reshape(2, 3, 3) if option else None
    sol = problems.TransferProblem(
        g[0],
        index,
        refsmmat_csm=None if m is None else m[0],
        refsmmat_lm=None if m is None else m[1],
        lm_gimbals=g[1],
    ).solve()
    _frozen(sol.torquing), _frozen(sol.a1)
    return sol


def conventional_of(problem: DockedProblem, index: float) -> solver.TransferSolution:
    """:func:`solver.problems.conventional`, cached by its inputs: it reads attitude 1 only,
    which a slider on attitude 2 or 3 (or the flex, none at attitude 1) leaves as it was."""
    pair = np.stack([problem.csm_gimbals[0], problem.lm_gimbals[0]]).astype(np.float64)
    option = b""
    if problem.refsmmat_csm is not None and problem.refsmmat_lm_desired is not None:
        matrices = (problem.refsmmat_csm, problem.refsmmat_lm_desired)
        option = np.stack(matrices).astype(np.float64).tobytes()
    return cached_transfer(pair.tobytes(), float(index), option)


def _platforms(p: Params) -> tuple[FloatArray, FloatArray]:
    """(REFSMMAT_LM actual, REFSMMAT_LM desired)."""
    lm = _platform((p.lmp_x, p.lmp_y, p.lmp_z))
    if not p.desired_on:
        return lm, REFSMMAT_CSM
    return lm, _platform((p.des_x, p.des_y, p.des_z))


def simulate(p: Params) -> sim.DockedReadings:
    """The readings both IMUs would show for scenario ``p``."""
    r_lm, r_des = _platforms(p)
    k = p.attitude_count()
    attitudes = _nav_base(np.ascontiguousarray(p.csm_gimbals_deg(k)).tobytes())
    # Unchecked: every matrix here is a rotation by construction, and the controls have
    # checked the angles (the public simulate_docked's checks were a fifth of an update).
    return sim.docked_readings(
        attitudes,
        refsmmat_csm=REFSMMAT_CSM,
        refsmmat_lm=r_lm,
        refsmmat_lm_desired=r_des,
        misalignment=np.array([p.mis_x, p.mis_y, p.mis_z]) * DEG,
        docking_index=p.docking_index * DEG,
        flex=FLEX_AXES[:k] * p.flex * DEG if p.flex else None,
        noise_sigma=p.sigma * ARCSEC if p.noise is Noise.GAUSSIAN else 0.0,
        quantize_readings=p.noise is Noise.CDU,
        rng=np.random.default_rng(p.seed),
    )


def refsmmat_option(p: Params, r: sim.DockedReadings) -> dict[str, Any]:
    """The REFSMMAT option's two matrices, when the scenario uses it."""
    if not p.desired_on:
        return {}
    return {"refsmmat_csm": r.refsmmat_csm, "refsmmat_lm_desired": r.refsmmat_lm_desired}


def eigen_readings(p: Params, r: sim.DockedReadings) -> tuple[FloatArray, FloatArray]:
    """The readings the selected mode uses: three attitudes, or the first two."""
    k = 3 if p.mode() == 1 else 2
    return r.csm_gimbals[:k], r.lm_gimbals[:k]


def docked_problem(p: Params, r: sim.DockedReadings) -> DockedProblem:
    """The eigen vector method's problem of this scenario: the selected mode's readings,
    X-axis attitude and REFSMMAT option."""
    mode = p.mode()
    return DockedProblem(
        *eigen_readings(p, r),
        mode=mode,
        x_axis_attitude=p.x_axis_attitude if mode == 2 else 1,
        **refsmmat_option(p, r),
        docking_index=p.docking_index * DEG,
    )


def lsq_problem(p: Params, r: sim.DockedReadings) -> LeastSquaresProblem:
    """The least-squares problem of this scenario: every attitude, the REFSMMAT option."""
    return LeastSquaresProblem(r.csm_gimbals, r.lm_gimbals, **refsmmat_option(p, r))


def reading_error(p: Params) -> float:
    """Largest plausible reading error for the consistency warnings, radians."""
    if p.noise is Noise.GAUSSIAN:
        return max(4.0 * p.sigma * ARCSEC, CDU_COUNT / 2)
    return CDU_COUNT / 2


def noise_of(p: Params) -> Noise:
    """The reading noise a prediction is for: the scenario's, or CDU quantization when its
    readings are exact (they then have no error to propagate)."""
    return Noise.GAUSSIAN if p.noise is Noise.GAUSSIAN and p.sigma > 0 else Noise.CDU


def solver_noise(p: Params) -> float | str:
    """:func:`noise_of` as the solver takes it: a Gaussian sigma (radians) or ``"cdu"``."""
    return p.sigma * ARCSEC if noise_of(p) is Noise.GAUSSIAN else "cdu"


def docked_view(p: Params) -> DockedView:
    """Simulate, solve both ways, and measure both answers against the truth."""
    r = simulate(p)
    problem = docked_problem(p, r)
    eigen = eigen_error = None
    try:
        eigen = problem.solve(reading_error=reading_error(p), details=True)
    except DegenerateGeometryError as exc:
        eigen_error = str(exc)
    conventional = conventional_error = None
    try:
        conventional = conventional_of(problem, p.docking_index * DEG)
    except DegenerateGeometryError as exc:
        conventional_error = str(exc)
    lsq = lsq_error = None
    if p.lsq:
        try:  # its predicted error for the scenario's noise comes with it
            lsq = lsq_problem(p, r).solve(details=True, noise=solver_noise(p))
        except DegenerateGeometryError as exc:
            lsq_error = str(exc)
    s = solved(
        r,
        problem,
        (eigen, eigen_error),
        (conventional, conventional_error),
        (lsq, lsq_error),
        lsq_selected=p.lsq,
    )
    return view_of(p, p.mode(), s)
