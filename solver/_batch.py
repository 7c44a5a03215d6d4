"""Run a component-major kernel over a batch in cache-sized chunks on every core.

numpy releases the GIL inside its loops, so two threads on two cores run two
chunks at once.  Chunks of a few thousand cases keep a kernel's temporaries in
the L2 cache instead of streaming them through memory.
"""

from __future__ import annotations

import dataclasses
import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, ThreadPoolExecutor
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from ._workers import ProcessPool, keep_freed_memory

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


@dataclasses.dataclass(frozen=True)
class ChunkResult:
    """Base of a kernel's typed result: frozen, one field per output, component-major, each
    array with the batch as its last axis (vectors ``(3, m)``, matrices ``(3, 3, m)``, the
    rest ``(m,)``); a field that is None (an output another mode has) stays None.
    :func:`run_chunked` writes the chunks' fields into arrays of the whole batch.  The
    kernels' own are in :mod:`solver._results`."""


Result = TypeVar("Result", bound=ChunkResult)
Kernel = Callable[..., Result]


def _fields(res: ChunkResult) -> dict[str, npt.NDArray[Any]]:
    """A result's arrays by name (None fields left out)."""
    return {f.name: v for f in dataclasses.fields(res) if (v := getattr(res, f.name)) is not None}


CHUNK = 8192
"""Cases per chunk: long enough numpy passes for two threads to share, short enough for the cache."""
PARALLEL_MIN = 4 * CHUNK
"""Batches smaller than this run on the calling thread: threads would cost more than they save."""

_pool: ThreadPoolExecutor | None = None
_pool_lock = threading.Lock()


def workers() -> int:
    """Threads used for large batches: one per core."""
    return max(1, os.cpu_count() or 1)


def blocks(cases: int, block: int) -> list[int]:
    """The cases of each block of a study of ``cases`` in blocks of ``block``: the study and
    the dispersion study cut their cases here (only the length and the last entry vary)."""
    full, rest = divmod(cases, block)
    return [block] * full + ([rest] if rest else [])


def block_seed(seed: int, index: int) -> np.random.SeedSequence:
    """Block ``index``'s seed: ``SeedSequence(seed).spawn(...)[index]`` made on its own
    (``spawn_key=(index,)`` is what spawn gives its children), so a worker draws its block
    and a seed gives the same answer on any number of workers."""
    return np.random.SeedSequence(seed, spawn_key=(index,))


def block_pool(processes: bool, name: str) -> Executor:
    """One worker per core for a study's blocks: worker processes where ``processes`` and
    there is more than one core (threads share one interpreter lock, which a block's many
    short numpy passes hold for their overhead: two threads ran no faster than one),
    threads named ``name`` otherwise."""
    w = workers()
    if processes and w > 1:
        return ProcessPool(w)
    return ThreadPoolExecutor(max_workers=w, thread_name_prefix=name)


def _executor() -> ThreadPoolExecutor:
    global _pool
    with _pool_lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(max_workers=workers(), thread_name_prefix="solver")
        return _pool


def _chunk(
    rows: FloatArray | None, start: int, stop: int, sanitize: bool, transpose: bool
) -> FloatArray | None:
    """Rows ``start:stop`` of a batch-first input (a length-1 batch broadcasts), component-major.

    The transposition happens here, in the worker thread, so it runs in parallel too;
    ``transpose=False`` hands the kernel the batch-first rows themselves.  A length-1
    input is spread over the chunk's ``stop - start`` cases (for a chunk of 0 too):
    every input of a kernel then has the same length, so its outputs do, and each case
    goes through the same operations as it would alone (a batch equals a loop over
    singles).  The copy is one row per case, small beside the kernel's work.
    """
    if rows is None:
        return None
    if rows.shape[0] != 1:
        part = rows[start:stop]
    elif stop - start == 1:
        part = rows
    else:
        part = np.broadcast_to(rows, (stop - start, *rows.shape[1:]))
    if transpose:
        part = np.ascontiguousarray(np.moveaxis(part, 0, -1), dtype=np.float64)
    if sanitize:  # refused cases' NaN and inf become 0, so no formula warns about them
        part = np.where(np.isfinite(part), part, 0.0)
    return part


def chunks(n: int, size: int | None = None) -> list[tuple[int, int]]:
    """``(start, stop)`` of the chunks of a batch of ``n`` cases (one empty chunk for n = 0),
    ``size`` (default :data:`CHUNK`) cases each: every batch loop of the package cuts its
    cases here."""
    size = size or CHUNK
    return [(a, min(a + size, n)) for a in range(0, max(n, 1), size)]


def run_chunked(
    kernel: Kernel[Result],
    inputs: Sequence[FloatArray | None],
    n: int,
    *,
    sanitize: bool = False,
    transpose: bool = True,
    chunk: int | None = None,
    **options: object,
) -> Result:
    """``kernel(*inputs, **options)`` over a batch of ``n`` cases in chunks.

    ``inputs`` are batch-first ``(n, ...)`` (or ``(1, ...)`` to broadcast); the
    kernel sees each chunk component-major ``(..., m)``.  Every output of the
    kernel has the batch as its last axis; the chunks' outputs are written into
    arrays of the full length, and the result is of the kernel's own type (its None
    fields None).  A kernel returns only what its callers keep: intermediates are not
    worth copying out of every chunk.  ``chunk``: cases per chunk, for a kernel whose
    memory per case is large.
    """
    bounds = chunks(n, chunk)

    def run(bound: tuple[int, int]) -> Result:
        return kernel(*(_chunk(x, *bound, sanitize, transpose) for x in inputs), **options)

    if len(bounds) == 1:
        return run(bounds[0])
    # Every chunk allocates the same temporaries again; glibc would hand the freed ones back
    # to the kernel and each chunk would fault its pages in anew (measured: 6,200 to 7,500
    # minor faults a 400,000-case mode-1 call, 0 to 3 with this).
    keep_freed_memory()
    out: dict[str, npt.NDArray[Any]] = {}
    first: list[Result] = []  # the first chunk's result: the kind and the None fields
    ready = threading.Event()  # set once the first chunk has sized the outputs

    def store(group: Sequence[tuple[int, int]]) -> None:
        for bound in group:
            res = run(bound)
            arrays = _fields(res)
            if not ready.is_set():
                if bound is bounds[0]:
                    for key, val in arrays.items():
                        out[key] = np.empty((*val.shape[:-1], n), dtype=val.dtype)
                    first.append(res)
                    ready.set()
                else:
                    ready.wait()
                    if not first:  # the first chunk failed; its thread reports why
                        return
            for key, val in arrays.items():
                out[key][..., bound[0] : bound[1]] = val

    w = workers()
    if (n < PARALLEL_MIN and len(bounds) < 4) or w == 1:
        store(bounds)
        return dataclasses.replace(first[0], **out)
    # Interleaved groups of chunks: the calling thread takes the first (which sizes the
    # outputs) and the pool the others, all starting at once.
    groups = [bounds[i::w] for i in range(w)]
    futures = [_executor().submit(store, g) for g in groups[1:]]
    try:
        store(groups[0])
    finally:
        ready.set()  # never leave a worker waiting, even if this thread failed
        for f in futures:
            f.result()
    return dataclasses.replace(first[0], **out)
