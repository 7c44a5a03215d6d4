"""Dispersion study of a planned docked alignment: how good will the LM platform be?

Given the attitudes to fly (``imu-solve plan`` writes them), every case draws what the plan
does not control, simulates both IMUs' readings as the ground-truth simulator does
(:func:`solver.simulate.simulate_docked`, here written component-major with the study
pipeline's blocks, :func:`simulate`), solves them with each method's kernel as its public
function runs it (:func:`solve`; a refusal is counted by its reason, not raised) and measures
the torqued LM platform against the desired one, as :func:`solver.platform_error` does.
``tests/test_dispersion.py`` checks each step against the plain simulator and the public
functions on the same draws.

A case draws, in this order:

- the CSM's true gimbal angles at each attitude: the plan's, missed by a uniform draw within
  +- half a CDU count per gimbal (the stack holds an attitude far less tightly than a count,
  so where a reading falls within its count is uniform, as the CDU noise model assumes);
- the LM platform's offset from the CSM's (the desired one), a rotation vector uniform
  within +- ``lm_platform_offset`` per axis;
- the navigation-base misalignment, Gaussian per LM NB axis;
- the tunnel flex at each attitude (if its sigma is not 0), Gaussian per axis;
- the error of the docking index's reading (if its sigma is not 0), Gaussian;
- then the simulator's reading noise (Gaussian noise only; CDU readings are rounded).

The CSM platform is the inertial frame (REFSMMAT_CSM = I: only relative orientations count).

Cases run in blocks of :data:`BLOCK`.  Block ``i`` draws its numbers from
``SeedSequence(seed).spawn(blocks)[i]``, made in the worker as
``SeedSequence(seed, spawn_key=(i,))`` (the same sequence), so a task is a few numbers and a
block's cases do not depend on where it runs.  A block returns its :class:`solver.tally.Tally`
per method; the calling process merges them in block order, holding at most ``in_flight``
blocks' tallies, so the result is the same to the last bit on one thread, on worker
processes or on a cluster, and its memory does not grow with the number of cases.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from concurrent.futures import Executor, Future
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _pipeline, eigen, least_squares, transfer
from ._batch import CHUNK, block_pool, block_seed, blocks, chunks, workers
from ._workers import keep_freed_memory
from .accuracy import predicted_docked_error
from .dispersion_result import PERCENTILES as PERCENTILES
from .dispersion_result import Dispersion as Dispersion
from .dispersion_result import Exceedance as Exceedance
from .dispersion_result import MethodDispersion as MethodDispersion
from .dispersion_result import to_json as to_json
from .echo import shown
from .errors import DegenerateGeometryError
from .flags import Reason, reason_names
from .gimbals import sin_cos, smnb, smnb_from_trig
from .least_squares import docked_least_squares
from .noise import Noise
from .problems import DispersionProblem, Method
from .simulate import simulate_docked
from .tally import Tally, wilson
from .units import ARCSEC, CDU_COUNT

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

BLOCK = 32_768
"""Cases per block: it fixes which random numbers each case gets, so a seed's cases."""
PROCESS_CASES = 400_000
"""From this many cases on, without an executor, the blocks run in worker processes (one
per core) rather than threads: the per-case Python work holds the interpreter lock."""


# --- one block of cases, in a worker ----------------------------------------------------------


@dataclass(frozen=True)
class Draws:
    """A chunk's random numbers (batch-first, radians), in the order they are drawn."""

    truth: FloatArray
    """(m, k, 3) the CSM's true gimbal angles."""
    offset: FloatArray
    """(m, 3) the LM platform's offset, a rotation vector."""
    misalignment: FloatArray
    flex: FloatArray | None
    index_error: FloatArray | None
    noise_csm: FloatArray | None
    noise_lm: FloatArray | None


def draw(p: DispersionProblem, rng: np.random.Generator, m: int) -> Draws:
    """``m`` cases' numbers in the order of the module's docstring (the noise last, CSM
    then LM, as :func:`solver.simulate.simulate_docked` draws it)."""
    k = p.attitudes
    truth = p.csm_gimbals + rng.uniform(-0.5, 0.5, (m, k, 3)) * CDU_COUNT
    offset = rng.uniform(-p.lm_platform_offset, p.lm_platform_offset, (m, 3))
    mis = rng.standard_normal((m, 3)) * p.misalignment_sigma
    flex = rng.standard_normal((m, k, 3)) * p.flex_sigma if p.flex_sigma > 0 else None
    index_err = (
        rng.standard_normal(m) * p.docking_index_sigma if p.docking_index_sigma > 0 else None
    )
    noise_csm = noise_lm = None
    noise = Noise.of(p.noise)
    if noise.kind == "gauss" and noise.sigma > 0:
        noise_csm = rng.normal(0.0, noise.sigma, (m, k, 3))
        noise_lm = rng.normal(0.0, noise.sigma, (m, k, 3))
    return Draws(truth, offset, mis, flex, index_err, noise_csm, noise_lm)


@dataclass(frozen=True)
class Readings:
    """A chunk's simulated readings, component-major ``(3, k, m)``, the true LM platform
    ``(3, 3, m)`` and the docking index as read ``(m,)``."""

    csm: FloatArray
    lm: FloatArray
    refsmmat_lm: FloatArray
    index_read: FloatArray


def simulate(p: DispersionProblem, d: Draws) -> Readings:
    """The readings of drawn cases: :func:`solver.simulate.simulate_docked` with
    REFSMMAT_CSM = I (only relative orientations count), written component-major through
    the docked simulation the accuracy study draws its cases with too
    (:func:`solver._pipeline.read_docked`, tested against the plain simulator;
    ``tests/test_dispersion.py`` checks this against it too)."""
    m, k = d.truth.shape[0], p.attitudes
    truth = np.ascontiguousarray(d.truth.transpose(2, 1, 0))  # (3, k, m)
    csm_att = [smnb_from_trig(*sin_cos(truth[:, j])) for j in range(k)]  # B = SMNB with R = I
    dock = _pipeline.docking_matrices(
        np.ascontiguousarray(d.misalignment.T), np.full(m, float(p.docking_index))
    )
    flex = None
    if d.flex is not None:  # LM NB turned further by the flex: Rot(flex)^T N B
        flex = [np.ascontiguousarray(d.flex[:, j].T) for j in range(k)]
    r_lm = _pipeline.rotation_matrices(np.ascontiguousarray(d.offset.T))
    eye = np.broadcast_to(np.eye(3)[..., None], (3, 3, m))
    noise = None
    if d.noise_csm is not None and d.noise_lm is not None:
        noise = np.concatenate([d.noise_csm.transpose(2, 1, 0), d.noise_lm.transpose(2, 1, 0)], 1)
    g = _pipeline.read_docked(
        csm_att, dock, eye, r_lm, noise, Noise.of(p.noise).kind == "cdu", flex
    )
    index = np.full(m, float(p.docking_index))
    if d.index_error is not None:
        index = index + d.index_error
    return Readings(g[:, :k], g[:, k:], r_lm, index)


def solve(method: Method, p: DispersionProblem, r: Readings) -> tuple[FloatArray, IntArray]:
    """The method's kernel on the readings, as its public function runs it: torquing angles
    ``(3, m)`` and the reason bits ``(m,)`` of the cases it refuses."""
    csm = r.csm.transpose(2, 1, 0)  # batch-first views (m, k, 3)
    lm = r.lm.transpose(2, 1, 0)
    if method is Method.MODE1 or method is Method.MODE2:
        mode = 1 if method is Method.MODE1 else 2
        res = eigen.kernel(
            csm, lm, None, mode=mode, x_axis_attitude=p.x_axis_attitude, reading_error=CDU_COUNT / 2
        )
        reason = np.where(res.nonfinite, int(Reason.NONFINITE_INPUT), res.reason)
        return res.torquing, reason.astype(np.int64)
    if method is Method.LSQ:
        xa = () if p.attitudes >= 3 else (p.x_axis_attitude,)
        lsq = least_squares.kernel(csm, lm, None, x_axis_attitudes=xa, reading_error=CDU_COUNT / 2)
        return lsq.torquing, least_squares.refusals(lsq)
    conv = transfer.kernel(r.csm[None, :, 0], r.lm[None, :, 0], r.index_read[None, None], None)
    return conv.torquing, conv.reason


def _refusals(reason: npt.NDArray[np.int64]) -> dict[str, int]:
    """Refused cases by their reasons (a case refused for two counts once, under both names
    joined by ``+``)."""
    codes, counts = np.unique(reason[reason != 0], return_counts=True)
    return {"+".join(reason_names(int(c))): int(n) for c, n in zip(codes, counts, strict=True)}


@dataclass(frozen=True)
class BlockTallies:
    """What a block sends back: its index and one tally per method, in the problem's order."""

    index: int
    tallies: tuple[Tally, ...]


def run_block(problem: DispersionProblem, seed: int, index: int, n: int) -> BlockTallies:
    """Block ``index`` of a study (``n`` cases): draw, simulate, solve, tally; in a worker."""
    keep_freed_memory()
    rng = np.random.default_rng(block_seed(seed, index))
    methods = problem.chosen_methods()
    thresholds = tuple(t / ARCSEC for t in problem.thresholds)
    tallies = tuple(Tally(thresholds) for _ in methods)
    eye = np.broadcast_to(np.eye(3)[..., None], (3, 3, CHUNK))
    size = least_squares.chunk_cases(problem.attitudes)
    with np.errstate(all="ignore"):
        for lo, hi in chunks(n, size):
            readings = simulate(problem, draw(problem, rng, hi - lo))
            for tally, method in zip(tallies, methods, strict=True):
                torquing, reason = solve(method, problem, readings)
                err = _pipeline.residual(
                    torquing, readings.refsmmat_lm, eye[..., : hi - lo], reason != 0
                )
                tally.add(err)
                tally.refuse(_refusals(reason))
    return BlockTallies(index, tallies)


# --- the prediction at the nominal case ------------------------------------------------------


def nominal_lm_gimbals(problem: DispersionProblem) -> FloatArray:
    """The LM readings ``(k, 3)`` of the nominal case: no misalignment, flex or offset, exact
    readings."""
    r = simulate_docked(
        smnb(problem.csm_gimbals),
        refsmmat_csm=np.eye(3),
        refsmmat_lm=np.eye(3),
        docking_index=problem.docking_index,
    )
    return r.lm_gimbals


def predicted(problem: DispersionProblem, method: Method) -> float | None:
    """The method's predicted 1-sigma platform error (radians) at the nominal case, from the
    reading noise (and for the conventional transfer the misalignment, the flex at attitude 1
    and the index's reading error too); None where the solver refuses the nominal geometry.

    The conventional transfer's error is its reading errors' (``sigma sqrt(6)``, as in
    :func:`solver.study.conventional_row`) and every turn of the LM NB it assumes away, in
    quadrature."""
    csm, lm = problem.csm_gimbals, nominal_lm_gimbals(problem)
    try:
        if method is Method.MODE1:
            return float(predicted_docked_error(csm, lm, mode=1, noise=problem.noise).total)
        if method is Method.MODE2:
            pe = predicted_docked_error(
                csm, lm, mode=2, x_axis_attitude=problem.x_axis_attitude, noise=problem.noise
            )
            return float(pe.total)
        if method is Method.LSQ:
            xa = () if problem.attitudes >= 3 else (problem.x_axis_attitude,)
            sol = docked_least_squares(csm, lm, x_axis_attitudes=xa, noise=problem.noise)
            return float(sol.predicted_error)
    except DegenerateGeometryError:
        return None
    sigma = Noise.of(problem.noise).sigma
    assumed = (
        float(np.sum(problem.misalignment_sigma**2))
        + 3.0 * problem.flex_sigma**2
        + problem.docking_index_sigma**2
    )
    return math.sqrt(6.0 * sigma * sigma + assumed)


# --- the study --------------------------------------------------------------------------------


def _method_result(problem: DispersionProblem, method: Method, t: Tally) -> MethodDispersion:
    exceed = tuple(
        Exceedance(
            thr,
            over / t.n if t.n else math.nan,
            wilson(over, t.n),
        )
        for thr, over in zip(problem.thresholds, t.over, strict=True)
    )
    return MethodDispersion(
        method=method,
        solved=t.n,
        rms=t.rms() * ARCSEC,
        mean=t.mean() * ARCSEC,
        percentiles=tuple((name, t.percentile(q) * ARCSEC) for name, q in PERCENTILES),
        max=t.max * ARCSEC,
        exceed=exceed,
        predicted=predicted(problem, method),
        refused=tuple(sorted(t.refused.items())),
        tally=t,
    )


MAX_CASES = 10**12
"""Most cases of a study (10^9 take about twenty minutes on two cores)."""
MAX_IN_FLIGHT = 4096
"""Most blocks in flight (each holds a few thousand integers of tallies)."""


def _whole(value: object) -> bool:
    """A whole number: an int or numpy integer, not a bool."""
    return isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)


def check_problem(problem: object) -> DispersionProblem:
    """``problem`` if it is a :class:`DispersionProblem` (which checks its fields as it is
    made: :mod:`solver._dispersion_checks`); ValueError otherwise."""
    if not isinstance(problem, DispersionProblem):
        raise ValueError(f"Expected `problem` to be a DispersionProblem, got {shown(problem)}")
    return problem


def dispersion(
    problem: DispersionProblem,
    *,
    cases: int,
    seed: int = 1969,
    executor: Executor | None = None,
    in_flight: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Dispersion:
    """Monte Carlo dispersion of a planned docked alignment: how good will the LM platform be?

    Parameters
    ----------
    problem : DispersionProblem
        The planned attitudes (radians) and what the plan does not control: the LM platform's
        offset, the navigation-base misalignment, tunnel flex, the docking index's error and
        the reading noise; the methods to compare and the thresholds (radians).
    cases : int
        The number of Monte Carlo cases, 1 or more (keyword only).
    seed : int, default 1969
        The seed, 0 to 2**64 - 1: block ``i`` draws from ``SeedSequence(seed, spawn_key=(i,))``.
    executor : concurrent.futures.Executor, optional
        What runs the blocks, for example ``distributed.Client(address).get_executor()``; the
        function and its arguments must pickle, and the workers import :mod:`solver`.  Default:
        one thread per core, or one worker process per core from :data:`PROCESS_CASES` cases.
    in_flight : int, optional
        Blocks submitted and not yet merged (default 4 per core, at least 16; give a cluster
        about twice its worker threads).  The calling process holds at most this many blocks'
        tallies, so its memory does not grow with ``cases``.
    progress : callable, optional
        ``progress(done, cases)``, called in the calling thread after each block is merged.

    Returns
    -------
    Dispersion
        The study: each method's residual platform error in radians.  It is the same whatever
        runs the blocks.

    Raises
    ------
    ValueError
        ``problem`` is not a :class:`DispersionProblem` the study can run (the message names
        the field), or ``cases`` or ``seed`` is not a whole number in its range.

    See Also
    --------
    DispersionProblem : The study's input.
    Dispersion : Its result; ``Dispersion.to_json()`` gives the documented JSON.
    plan_docked_maneuvers : The attitudes to fly, which the study then checks.
    predicted_docked_error : The first-order prediction the study compares with.

    Notes
    -----
    The function is :func:`solver.dispersion`; the module of the same name, which holds it and
    :func:`solver.dispersion.to_json`, is reached only by ``from solver.dispersion import ...``
    (``solver.dispersion`` names the function).  A case draws the plan's gimbal angles missed
    within half a CDU count, the LM platform's offset, the misalignment, the flex and the
    docking index's error, then the readings; it is solved with each method's own kernel and
    measured as :func:`solver.platform_error` does.

    Examples
    --------
    A planned mode-1 alignment, its Monte Carlo RMS against the first-order prediction:

    >>> import numpy as np
    >>> from solver import DEG, DispersionProblem, Method, dispersion
    >>> plan = np.array([[20, 10, 30], [110, 10, 30], [20, 10, 120]]) * DEG
    >>> study = dispersion(DispersionProblem(plan, methods=(Method.MODE1,)), cases=20_000)
    >>> mode1 = study.methods[0]
    >>> mode1.solved
    20000
    >>> round(float(mode1.rms / mode1.predicted), 1)
    1.0
    """
    problem = check_problem(problem)
    if not _whole(cases) or not 1 <= cases <= MAX_CASES:
        raise ValueError(
            f"Expected `cases` to be a whole number from 1 to {MAX_CASES:.0e}, got {shown(cases)}"
        )
    if not _whole(seed) or not 0 <= seed < 2**64:
        raise ValueError(
            f"Expected `seed` to be a whole number from 0 to 2**64 - 1, got {shown(seed)}"
        )
    if in_flight is not None and (not _whole(in_flight) or not 1 <= in_flight <= MAX_IN_FLIGHT):
        raise ValueError(
            f"Expected `in_flight` to be None or a whole number of blocks from 1 to "
            f"{MAX_IN_FLIGHT}, got {shown(in_flight)}"
        )
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ValueError(
            f"Expected `executor` to be None or a concurrent.futures.Executor, got {shown(executor)}"
        )
    if progress is not None and not callable(progress):
        raise ValueError(f"Expected `progress` to be None or a callable, got {shown(progress)}")
    cases, seed = int(cases), int(seed)
    methods = problem.chosen_methods()
    thresholds = tuple(t / ARCSEC for t in problem.thresholds)
    totals = [Tally(thresholds) for _ in methods]
    sizes = blocks(cases, BLOCK)
    own: Executor | None = None
    if executor is None:
        executor = own = block_pool(cases >= PROCESS_CASES, "dispersion")
    depth = int(in_flight) if in_flight is not None else max(16, 4 * workers())
    pending: deque[Future[BlockTallies]] = deque()
    done = 0

    def merge(fut: Future[BlockTallies]) -> None:
        nonlocal done
        block = fut.result()
        for total, t in zip(totals, block.tallies, strict=True):
            total.merge(t)
        done += sizes[block.index]
        if progress is not None:
            progress(done, cases)

    finished = False
    try:
        for i, n in enumerate(sizes):
            if len(pending) >= depth:
                merge(pending.popleft())  # in block order: the float sums round alike
            pending.append(executor.submit(run_block, problem, seed, i, n))
        while pending:
            merge(pending.popleft())
        finished = True
    finally:
        for f in pending:
            f.cancel()
        if own is not None:
            own.shutdown(wait=finished, cancel_futures=True)
    return Dispersion(
        problem,
        cases,
        seed,
        tuple(_method_result(problem, m, t) for m, t in zip(methods, totals, strict=True)),
    )
