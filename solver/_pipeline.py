"""Simulate, solve and measure in one pass over a batch: the Monte Carlo pipeline.

The accuracy study runs through here.  Like the solvers' kernels (:mod:`solver._components`,
:mod:`solver._batch`) everything is component-major: a batch of 3-vectors is
``(3, m)``, of 3x3 matrices ``(3, 3, m)``, so each formula is one numpy pass
over a chunk of a few thousand cases, and chunks run on every core.

The simulation here is the ground-truth simulator's (``solver.simulate``), the
same physics written component-major (``tests/test_study.py`` checks it against the
plain simulator reading for reading): random rotations from normalized
Gaussian quaternions, rotations by Rodrigues' formula, the nominal docking
``Q_X(-(300 deg + index)) diag(-1, 1, -1)`` turned by the misalignment, and
gimbal readings read back with atan2 of other matrix elements than the 1969
note's eqs 13-16.  It shares nothing with the method under test but eq 1.

A block's random numbers are drawn in exactly the order, shapes and calls of the plain code
(``study.geometry_cases`` and ``simulate_docked``) from the block's own generator
(:func:`block_rng`, ``SeedSequence(seed).spawn``), in the worker: a seed gives the same
cases wherever the blocks run.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable
from concurrent.futures import Executor, Future
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _components as c
from . import eigen, tangents, transfer
from ._batch import block_pool, block_seed, chunks, workers
from ._sim_parts import OGA_OFFSET as OGA_OFFSET
from ._sim_parts import TWO_PI as TWO_PI
from ._sim_parts import attitudes_along
from ._sim_parts import docking_matrices as docking_matrices
from ._sim_parts import quaternion_rotations as quaternion_rotations
from ._sim_parts import read_docked as read_docked
from ._sim_parts import read_gimbals as read_gimbals
from ._sim_parts import rotation_matrices as rotation_matrices
from ._sim_parts import turn as turn
from ._sim_parts import unit_rows as unit_rows
from ._sim_parts import wrap_turn as wrap_turn
from ._workers import keep_freed_memory
from .gimbals import sin_cos, smnb_from_trig
from .tally import Tally
from .units import ARCSEC, CDU_COUNT, DEG

FloatArray = npt.NDArray[np.float64]


# --- component-major building blocks ---------------------------------------------------------


# --- the study's cases on a chunk -----------------------------------------------------------


@dataclass
class DockedDraws:
    """The random numbers of a block of study cases, batch-first, drawn as
    ``study.geometry_cases`` draws them."""

    q_start: FloatArray
    a: FloatArray
    p: FloatArray
    mis_dir: FloatArray | None
    mis_mag: FloatArray | None
    q_csm: FloatArray
    q_lm: FloatArray
    index: FloatArray
    noise_csm: FloatArray | None
    noise_lm: FloatArray | None

    @property
    def n(self) -> int:
        return int(self.index.shape[0])


def draw_docked(rng: np.random.Generator, n: int, mode: int, sigma: float) -> DockedDraws:
    """The draws of ``study.geometry_cases(rng, n, ..., mode, noise)``, call for call:
    the start rotation, the axis pair, (mode 1) the misalignment's direction and size, the two
    platforms, the docking index, then (Gaussian noise) the CSM and the LM reading noise."""
    q_start = rng.standard_normal((n, 4))  # random_rotations
    a = rng.standard_normal((n, 3))  # axes_at_angle
    p = rng.standard_normal((n, 3))
    mis_dir = mis_mag = None
    if mode == 1:
        mis_dir = rng.standard_normal((n, 3))  # random_unit_vectors
        mis_mag = rng.uniform(0, 10 * DEG, (n, 1))
    q_csm = rng.standard_normal((n, 4))
    q_lm = rng.standard_normal((n, 4))
    index = rng.uniform(-np.pi, np.pi, n)
    noise_csm = noise_lm = None
    if sigma > 0.0:
        k = 3 if mode == 1 else 2
        noise_csm = rng.normal(0.0, sigma, (n, k, 3))
        noise_lm = rng.normal(0.0, sigma, (n, k, 3))
    return DockedDraws(q_start, a, p, mis_dir, mis_mag, q_csm, q_lm, index, noise_csm, noise_lm)


def _cm(x: FloatArray, lo: int, hi: int) -> FloatArray:
    """Rows lo:hi of a batch-first array, component-major."""
    return np.ascontiguousarray(np.moveaxis(x[lo:hi], 0, -1))


def _noise_cm(csm: FloatArray | None, lm: FloatArray | None, lo: int, hi: int) -> FloatArray | None:
    """Rows lo:hi of the batch-first CSM and LM noise (n, k, 3) as one (3, 2k, m)."""
    if csm is None or lm is None:
        return None
    return np.concatenate([csm[lo:hi].transpose(2, 1, 0), lm[lo:hi].transpose(2, 1, 0)], axis=1)


def residual(
    torquing: FloatArray, r_lm: FloatArray, r_des: FloatArray, refused: npt.NDArray[np.bool_]
) -> FloatArray:
    """Angle (arcsec) between the torqued LM platform ``Q3(x) Q2(z) Q1(y) REFSMMAT_LM`` and the
    desired one, as :func:`solver.platform_error` measures it (atan2 of the skew part and the
    trace of ``E = T REFSMMAT_LM REFSMMAT_des^T``); NaN where the solver refused the case."""
    t = smnb_from_trig(*sin_cos(torquing[[1, 2, 0]]))  # the gimbal order: inner Y, middle Z, X
    u = c.times(t, r_lm)
    e = np.empty((3, 3, u.shape[-1]))
    for i in range(3):
        for j in range(3):
            o = e[i, j]
            np.multiply(u[i, 0], r_des[j, 0], out=o)
            o += u[i, 1] * r_des[j, 1]
            o += u[i, 2] * r_des[j, 2]
    sx = e[2, 1] - e[1, 2]
    sy = e[0, 2] - e[2, 0]
    sz = e[1, 0] - e[0, 1]
    sin2 = np.sqrt(sx * sx + sy * sy + sz * sz)
    cos2 = e[0, 0] + e[1, 1] + e[2, 2] - 1.0
    out = np.arctan2(sin2, cos2)
    out /= ARCSEC
    out[refused] = np.nan
    return out


def docked_chunk(
    d: DockedDraws,
    lo: int,
    hi: int,
    *,
    mode: int,
    phi: float,
    theta: float,
    quantize: bool,
) -> tuple[FloatArray, FloatArray]:
    """Cases lo:hi of a block: simulate, solve (the eigen vector method's kernel), and the
    residual platform error.  Returns (residual arcsec (m,), readings (3, 2k, m))."""
    start = quaternion_rotations(_cm(d.q_start, lo, hi))
    a = unit_rows(_cm(d.a, lo, hi))
    p = _cm(d.p, lo, hi)
    p -= c.dot(p, a) * a
    p = unit_rows(p)
    cos_t, sin_t = np.cos(theta), np.sin(theta)
    b = cos_t * a + sin_t * p  # the second axis, theta from the first
    cos_p, sin_p = float(np.cos(phi)), float(np.sin(phi))
    if mode == 1:
        # Unit again, as simulate.maneuver's rotation_about makes its axes.
        atts = attitudes_along(start, [(unit_rows(a), cos_p, sin_p), (unit_rows(b), cos_p, sin_p)])
        assert d.mis_dir is not None and d.mis_mag is not None
        mis = unit_rows(_cm(d.mis_dir, lo, hi)) * d.mis_mag[lo:hi, 0]
    else:
        # The rotation axis is theta from the docked X axis (LM +X = CSM -X, row 1 of B):
        # the pair turned rigidly (about a x X) so that its first axis is X.
        x = -start[0]
        v = c.cross(a, x)
        s = np.sqrt(c.dot(v, v))
        k = v * (1.0 / np.where(s > 0, s, 1.0))
        axis = unit_rows(turn(b, k, c.dot(a, x), s))
        atts = attitudes_along(start, [(axis, cos_p, sin_p)])
        mis = None
    r_csm = quaternion_rotations(_cm(d.q_csm, lo, hi))
    r_lm = quaternion_rotations(_cm(d.q_lm, lo, hi))
    dock = docking_matrices(mis, d.index[lo:hi])
    g = read_docked(atts, dock, r_csm, r_lm, _noise_cm(d.noise_csm, d.noise_lm, lo, hi), quantize)
    kk = len(atts)
    res = eigen.kernel(  # batch-first views; the kernel copies them component-major
        g[:, :kk].transpose(2, 1, 0),
        g[:, kk:].transpose(2, 1, 0),
        None,
        mode=mode,
        x_axis_attitude=1,
        reading_error=CDU_COUNT / 2,
    )
    refused = (res.reason != 0) | res.nonfinite
    return residual(res.torquing, r_lm, r_csm, refused), g


@dataclass
class ConventionalDraws:
    """The random numbers of a block of the conventional rows, drawn as
    ``study.conventional_row`` draws them."""

    mis_dir: FloatArray
    index: FloatArray
    q_att: FloatArray
    q_csm: FloatArray
    q_lm: FloatArray
    noise_csm: FloatArray | None
    noise_lm: FloatArray | None

    @property
    def n(self) -> int:
        return int(self.index.shape[0])


def draw_conventional(rng: np.random.Generator, n: int, sigma: float) -> ConventionalDraws:
    """The draws of ``study.conventional_row`` for a block, call for call."""
    mis_dir = rng.standard_normal((n, 3))
    index = rng.uniform(-np.pi, np.pi, n)
    q_att = rng.standard_normal((n, 1, 4))
    q_csm = rng.standard_normal((n, 4))
    q_lm = rng.standard_normal((n, 4))
    noise_csm = noise_lm = None
    if sigma > 0.0:
        noise_csm = rng.normal(0.0, sigma, (n, 1, 3))
        noise_lm = rng.normal(0.0, sigma, (n, 1, 3))
    return ConventionalDraws(mis_dir, index, q_att, q_csm, q_lm, noise_csm, noise_lm)


def conventional_chunk(
    d: ConventionalDraws, lo: int, hi: int, *, misalignment_deg: float, quantize: bool
) -> tuple[FloatArray, None]:
    """Cases lo:hi of a conventional block: one attitude simulated, the conventional
    transfer's kernel, the residual (arcsec)."""
    att = quaternion_rotations(_cm(d.q_att[:, 0], lo, hi))
    r_csm = quaternion_rotations(_cm(d.q_csm, lo, hi))
    r_lm = quaternion_rotations(_cm(d.q_lm, lo, hi))
    mis = unit_rows(_cm(d.mis_dir, lo, hi)) * misalignment_deg * DEG  # in the plain code's order
    index = d.index[lo:hi]
    pairs = [(att, r_csm), (c.times(docking_matrices(mis, index), att), r_lm)]
    noise = _noise_cm(d.noise_csm, d.noise_lm, lo, hi)
    g = read_gimbals(pairs, noise, quantize)
    res = transfer.kernel(g[:, 0][None], g[:, 1][None], index[None, None], None)
    return residual(res.torquing, r_lm, r_csm, res.reason != 0), None


# --- the predicted error on a chunk ---------------------------------------------------------


def predicted_sq(g: FloatArray, mode: int, sigma: float) -> FloatArray:
    """Squared predicted 1-sigma platform error (radians^2, (m,)) of the eigen vector method
    for readings ``g`` (3, 2k, m), CSM then LM, with independent reading errors ``sigma``.

    The same quantity as ``solver.accuracy.predicted_docked_error(...).total ** 2`` (the
    trace of ``sigma^2 J J^T``), worked out per reading as the turn of each vehicle's
    eigen-axis frame: the error of ``A = N^T M`` is the CSM frame's turn plus the LM's, so
    the squared Jacobian column of a reading is the squared turn of its own vehicle's frame.
    ``tests/test_study.py`` checks it against :mod:`solver.accuracy`.
    """
    k = g.shape[1] // 2
    both = np.concatenate([g[:, :k], g[:, k:]], axis=-1)  # (3, k, 2m): CSM cases, then LM
    return sigma * sigma * tangents.docked_error_sq(both, mode, 1)[0]


# --- running blocks on every core -----------------------------------------------------------


@dataclass(frozen=True)
class BlockResult:
    """A block's residual tally (arcsec; :class:`solver.tally.Tally`, the dispersion
    study's too) and, if asked, the predicted squared errors of its first cases."""

    tally: Tally
    predicted_sq: FloatArray | None


def run_block(
    chunk: Callable[[int, int], tuple[FloatArray, FloatArray | None]],
    n: int,
    keep: int = 0,
    predict: Callable[[FloatArray], FloatArray] | None = None,
) -> BlockResult:
    """A block of ``n`` cases through ``chunk(lo, hi)`` in the chunks of :func:`solver._batch.chunks`; the block's
    residuals are tallied at once, as the plain study tallies a block, so the sums agree.
    ``predict(g)`` gets the readings (3, 2k, keep) of the first ``keep`` cases."""
    residual = np.empty(n)
    kept: list[FloatArray] = []
    for lo, hi in chunks(n) if n else ():
        r, g = chunk(lo, hi)
        residual[lo:hi] = r
        if g is not None and lo < keep:
            kept.append(g[..., : keep - lo])
    predicted = None
    if kept and predict is not None:
        predicted = predict(np.concatenate(kept, axis=-1))
    tally = Tally(())
    tally.add(residual)
    return BlockResult(tally, predicted)


def block_rng(seed: int, index: int) -> np.random.Generator:
    """Block ``index``'s generator, from :func:`solver._batch.block_seed`."""
    return np.random.default_rng(block_seed(seed, index))


def seeded_docked_block(
    seed: int,
    index: int,
    n: int,
    *,
    mode: int,
    draw_sigma: float,
    phi: float,
    theta: float,
    quantize: bool,
    keep: int,
    predict_sigma: float,
) -> BlockResult:
    """A docked block drawn here, in the worker, from :func:`block_rng` and run by
    :func:`run_block`: a task is a few numbers, not its draws."""
    draws = draw_docked(block_rng(seed, index), n, mode, draw_sigma)
    chunk = functools.partial(
        docked_chunk, draws, mode=mode, phi=phi, theta=theta, quantize=quantize
    )
    predict = functools.partial(predicted_sq, mode=mode, sigma=predict_sigma)
    return run_block(chunk, n, keep, predict)


def seeded_conventional_block(
    seed: int, index: int, n: int, *, draw_sigma: float, misalignment_deg: float, quantize: bool
) -> BlockResult:
    """A conventional block drawn in the worker (:func:`seeded_docked_block`'s twin)."""
    draws = draw_conventional(block_rng(seed, index), n, draw_sigma)
    chunk = functools.partial(
        conventional_chunk, draws, misalignment_deg=misalignment_deg, quantize=quantize
    )
    return run_block(chunk, n)


class Pipeline:
    """A pool of one thread (or with ``processes``, one worker process) per core running
    blocks, each drawing its own random numbers.  At most ``depth`` blocks are in flight, so
    memory stays bounded whatever the number of cases."""

    def __init__(self, depth: int | None = None, processes: bool = False) -> None:
        keep_freed_memory()
        self._pool: Executor = block_pool(processes, "study")
        self._slots = threading.BoundedSemaphore(depth or 2 * workers() + 1)

    def submit(
        self, fn: Callable[..., BlockResult], *args: object, **kwargs: object
    ) -> Future[BlockResult]:
        self._slots.acquire()
        try:
            fut = self._pool.submit(functools.partial(fn, **kwargs) if kwargs else fn, *args)
        except BaseException:
            self._slots.release()
            raise
        fut.add_done_callback(lambda _: self._slots.release())
        return fut

    def close(self, wait: bool = True) -> None:
        """End the pool; without ``wait`` the blocks in flight are abandoned (worker
        processes are killed), for an interrupt that should end the study now."""
        self._pool.shutdown(wait=wait, cancel_futures=True)

    def __enter__(self) -> Pipeline:
        return self

    def __exit__(self, kind: type[BaseException] | None, *exc: object) -> None:
        self.close(wait=kind is None)
