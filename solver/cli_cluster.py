"""``imu-solve dispersion --scheduler``: a Dask cluster's executor for the study, watched
against its deadlines (:mod:`solver._scheduler`), and ended at once on an interrupt.
Dask is an optional extra: without it the option is refused with the line that installs it.
"""

from __future__ import annotations

import atexit
import contextlib
import logging
import os
import sys
import time
from collections.abc import Iterator
from concurrent.futures import Executor
from typing import Any

from . import _scheduler
from .cli_base import PROG, CliError
from .cli_signals import EXIT_USAGE
from .echo import clip

INSTALL = (
    "--scheduler needs dask.distributed: `uv sync --extra cluster` or "
    "`pip install 'imu-alignment[cluster]'`"
)
CLOSE_SECONDS = 1.0
"""How long a client's close may wait for its scheduler (one lost or frozen never answers)."""


QUIET_LOGGERS = ("distributed", "asyncio", "tornado")
"""Loggers of Dask's machinery: an interrupt while a cluster starts or stops makes them write
tracebacks of its half-started tasks, and the CLI's contract is one line on stderr."""


@contextlib.contextmanager
def cluster_executor(
    address: str,
    timeout: float = _scheduler.TIMEOUT_SECONDS,
    block_timeout: float = _scheduler.BLOCK_TIMEOUT_SECONDS,
    started: float | None = None,
) -> Iterator[tuple[Executor, int]]:
    """A Dask client's executor for ``address``, watched against the deadlines (see
    :mod:`solver._scheduler`), and the blocks to keep in flight (two per worker thread);
    ``local:N`` starts a LocalCluster of N single-threaded worker processes (at most what
    :func:`solver._scheduler.local_workers_cap` allows, said on stderr), which end with it.
    A scheduler that cannot serve raises :class:`solver._scheduler.SchedulerUnavailable`;
    connecting and finding a worker share ``timeout`` from ``started`` (a
    ``time.monotonic()``; default now)."""
    started = time.monotonic() if started is None else started
    try:
        import distributed
    except ImportError:
        raise CliError(INSTALL, EXIT_USAGE) from None
    # Each of Dask's loggers, children included: a disabled logger still passes its
    # children's records ("distributed.client" logs the traceback of a lost scheduler's
    # reconnection) to its handlers.  Dask makes them as it is imported, above.
    names = {*QUIET_LOGGERS} | {
        name
        for name in list(logging.root.manager.loggerDict)
        if name.split(".")[0] in QUIET_LOGGERS
    }
    loggers = [logging.getLogger(name) for name in sorted(names)]
    was = [lg.disabled for lg in loggers]
    for lg in loggers:
        lg.disabled = True
    cluster = None
    client = None
    clean = False
    try:
        n = _scheduler.local_count(address)
        if n is not None:
            n, note = _scheduler.capped_local_workers(n)
            if note is not None:
                _note(note)
            with _workers_silent():
                cluster = distributed.LocalCluster(
                    n_workers=n,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    # No dashboard, and the HTTP server a scheduler always runs on a free
                    # loopback port (by default it takes 8787, another cluster's port).
                    scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                    silence_logs=logging.CRITICAL,
                )
            client = distributed.Client(cluster, timeout=timeout)
            scheduler = str(cluster.scheduler_address)
        else:
            _scheduler.wait_for_workers(address, timeout, started)
            try:
                client = distributed.Client(address, timeout=timeout)
            except Exception as exc:  # it answered a moment ago
                raise _scheduler.SchedulerUnavailable(
                    f"cannot connect a client to the Dask scheduler at {clip(address, 80)}: "
                    f"{type(exc).__name__}"
                ) from None
            scheduler = address
        watch = _scheduler.Watch(scheduler, timeout, block_timeout)
        threads = max(1, _scheduler.worker_threads(_scheduler.identity(scheduler, timeout)))
        try:
            yield _scheduler.WatchedExecutor(client.get_executor(), watch), max(8, 2 * threads)
        finally:
            _close(client, cluster)
            client = cluster = None
        clean = True
    finally:
        if client is not None or cluster is not None:
            _close(client, cluster)
        if clean:
            for lg, w in zip(loggers, was, strict=True):
                lg.disabled = w
        else:
            # After an interrupt, Dask's own exit hook closes a cluster that was still starting
            # and prints its traceback; the CLI will have said its one line by then.  (atexit
            # runs the last registered first: this before Dask's.)
            atexit.register(_silence_stderr)


def _note(line: str) -> None:
    """One line on stderr that is not an error (the study goes on)."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        sys.stderr.write(f"{PROG}: note: {line}\n")
        sys.stderr.flush()


@contextlib.contextmanager
def _workers_silent() -> Iterator[None]:
    """While a LocalCluster starts its worker processes, their stderr (inherited: file
    descriptor 2) is /dev/null, so that a Ctrl-C landing as one starts (it goes to the whole
    process group) cannot make it print ``Fatal Python error: init_sys_streams`` or a
    traceback; this process's own stderr comes back before anything is said."""
    try:
        saved = os.dup(2)
    except OSError:  # no stderr to protect
        yield
        return
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 2)
        os.close(null)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def _silence_stderr() -> None:
    with contextlib.suppress(OSError, ValueError):
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, 2)
        os.close(fd)


def _close(client: Any, cluster: Any) -> None:
    """End the client (and a LocalCluster's worker processes) at once: on an interrupt the
    blocks in flight are abandoned, and the processes killed rather than asked."""
    pids = []
    if cluster is not None:
        for nanny in list(cluster.workers.values()):
            proc = getattr(getattr(nanny, "process", None), "process", None)
            pid = getattr(proc, "pid", None)
            if pid is not None:
                pids.append(pid)
    if client is not None:
        with contextlib.suppress(Exception):
            client.close(timeout=CLOSE_SECONDS)
    if cluster is not None:
        import signal

        for pid in pids:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
        with contextlib.suppress(Exception):
            cluster.close(timeout=CLOSE_SECONDS)
