"""Run a component-major kernel over a batch in cache-sized chunks on every core.

numpy releases the GIL inside its loops, so two threads on two cores run two
chunks at once.  Chunks of a few thousand cases keep a kernel's temporaries in
the L2 cache instead of streaming them through memory.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
Outputs = dict[str, npt.NDArray[Any]]
"""A kernel's results by name, each with the batch as its last axis."""
Kernel = Callable[..., Outputs]

CHUNK = 4096
"""Cases per chunk: its temporaries (two vehicles, so 2 x 4096 doubles each) stay in L2."""
PARALLEL_MIN = 4 * CHUNK
"""Batches smaller than this run on the calling thread: threads would cost more than they save."""

_pool: ThreadPoolExecutor | None = None
_pool_lock = threading.Lock()


def workers() -> int:
    """Threads used for large batches: one per core."""
    return max(1, os.cpu_count() or 1)


def _executor() -> ThreadPoolExecutor:
    global _pool
    with _pool_lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(max_workers=workers(), thread_name_prefix="solver")
        return _pool


def _chunk(rows: FloatArray | None, start: int, stop: int, sanitize: bool) -> FloatArray | None:
    """Rows ``start:stop`` of a batch-first input (a length-1 batch broadcasts), component-major.

    The transposition happens here, in the worker thread, so it runs in parallel too.
    """
    if rows is None:
        return None
    part = rows if rows.shape[0] == 1 else rows[start:stop]
    out = np.ascontiguousarray(np.moveaxis(part, 0, -1), dtype=np.float64)
    if sanitize:  # refused cases' NaN and inf become 0, so no formula warns about them
        out[~np.isfinite(out)] = 0.0
    return out


def run_chunked(
    kernel: Kernel,
    inputs: Sequence[FloatArray | None],
    n: int,
    *,
    sanitize: bool = False,
    **options: object,
) -> Outputs:
    """``kernel(*inputs, **options)`` over a batch of ``n`` cases in chunks.

    ``inputs`` are batch-first ``(n, ...)`` (or ``(1, ...)`` to broadcast); the
    kernel sees each chunk component-major ``(..., m)``.  Every output of the
    kernel has the batch as its last axis; the chunks' outputs are written into
    arrays of the full length.
    """
    bounds = [(a, min(a + CHUNK, n)) for a in range(0, max(n, 1), CHUNK)]

    def run(bound: tuple[int, int]) -> Outputs:
        return kernel(*(_chunk(x, *bound, sanitize) for x in inputs), **options)

    first = run(bounds[0])
    if len(bounds) == 1:
        return first
    out = {key: np.empty((*val.shape[:-1], n), dtype=val.dtype) for key, val in first.items()}

    def store(group: Sequence[tuple[int, int]]) -> None:
        for bound in group:
            res = first if bound is bounds[0] else run(bound)
            for key, val in res.items():
                out[key][..., bound[0] : bound[1]] = val

    w = workers()
    if n < PARALLEL_MIN or w == 1:
        store(bounds)
    else:
        # Interleaved groups of chunks, one per thread, so each thread gets an even share.
        list(_executor().map(store, [bounds[i::w] for i in range(w)]))
    return out
