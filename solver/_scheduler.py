"""The ``--scheduler`` of ``imu-solve dispersion``: its address, how many local workers this
machine holds, and a Dask scheduler watched against deadlines.

A Dask client waits as long as its scheduler keeps a connection open: a listener that
accepts and never answers, a scheduler frozen with SIGSTOP or one with no worker left hold
it forever, whatever ``timeout=`` says.  So before the client exists the scheduler is asked
who it is (Dask's ``identity`` message, over Dask's own comm, each step under its own
deadline), and while a study waits for a block it is asked again every
:data:`POLL_SECONDS`: no answer within the timeout, no worker for the timeout, or no block
done within the block timeout ends the study with :class:`SchedulerUnavailable`.
Everything here imports ``distributed`` only when called.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import ipaddress
import math
import os
import re
import socket
import time
from collections.abc import Callable
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from typing import Any

from .echo import clip

MAX_LOCAL_WORKERS = 64
"""Most ``local:N`` written on any machine; :func:`local_workers_cap` caps it to this one."""
WORKER_BYTES = 200 * 2**20
"""Memory to allow each local worker process (measured: 16 workers peaked at 1.39 GB, about
87 MB each; twice that leaves room for the blocks' temporaries)."""
TIMEOUT_SECONDS = 10.0
"""Default ``--scheduler-timeout``: to connect, to be answered, to find a worker."""
BLOCK_TIMEOUT_SECONDS = 600.0
"""Default ``--block-timeout``: a block of 32,768 cases takes about a second on one core."""
MAX_TIMEOUT_SECONDS = 86_400.0
STEP_FLOOR_SECONDS = 1.0
"""Least time a step of the identity probe gets, however little of the budget is left."""
POLL_SECONDS = 1.0
"""How often a study waiting for a block asks the scheduler how it is."""

_LOCAL = re.compile(r"^local:([0-9]{1,3})$")
_TCP = re.compile(r"^tcp://(\[[^\]\s]*\]|[^\[\]:/\s?#@]+):([0-9]{1,5})$")
_HOSTNAME = re.compile(
    r"^(?=.{1,253}$)[A-Za-z0-9]([A-Za-z0-9-]{0,61}[A-Za-z0-9])?(\.[A-Za-z0-9]([A-Za-z0-9-]{0,61}[A-Za-z0-9])?)*\.?$"
)
_OTHER = re.compile(r"^([A-Za-z][A-Za-z0-9+.-]*)://")
FORM = "tcp://HOST:PORT of a Dask scheduler or local:N"


class SchedulerUnavailable(Exception):
    """The scheduler cannot serve the study: unreachable, silent, not Dask, workerless."""


def parse_address(text: str) -> str:
    """``text`` if it is ``local:N`` (N from 1 to :data:`MAX_LOCAL_WORKERS`) or
    ``tcp://HOST:PORT`` (HOST a name, an IPv4 address or a bracketed IPv6 one, PORT from 1
    to 65535, nothing after it); ValueError saying what is wrong otherwise.  No connection
    is made."""
    got = clip(repr(text))
    local = _LOCAL.match(text)
    if local:
        if 1 <= int(local.group(1)) <= MAX_LOCAL_WORKERS:
            return text
        raise ValueError(f"expected local:N with N from 1 to {MAX_LOCAL_WORKERS}, got {got}")
    other = _OTHER.match(text)
    if other and other.group(1) != "tcp":
        raise ValueError(
            f"expected {FORM}: only the tcp protocol is supported (tls needs certificates, "
            f"and inproc, ucx and ws are not offered), got {got}"
        )
    tcp = _TCP.match(text)
    if tcp is None:
        raise ValueError(f"expected {FORM} (the port a number, nothing after it), got {got}")
    host, port = tcp.group(1), int(tcp.group(2))
    if not 1 <= port <= 65535:
        raise ValueError(f"expected {FORM} with PORT from 1 to 65535, got {got}")
    if host.startswith("["):
        try:
            ipaddress.IPv6Address(host[1:-1])
        except ValueError:
            raise ValueError(
                f"expected {FORM}: [{host[1:-1]}] is not an IPv6 address, got {got}"
            ) from None
    elif re.fullmatch(r"[0-9.]+", host):
        try:
            ipaddress.IPv4Address(host)
        except ValueError:
            raise ValueError(f"expected {FORM}: {host} is not an IPv4 address, got {got}") from None
    elif not _HOSTNAME.match(host):
        raise ValueError(f"expected {FORM}: {clip(host, 60)} is not a host name, got {got}")
    return text


def local_count(address: str) -> int | None:
    """N of ``local:N``, None for a tcp address."""
    local = _LOCAL.match(address)
    return int(local.group(1)) if local else None


def _cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _available_bytes() -> int | None:
    """MemAvailable of /proc/meminfo (Linux), else free pages; None if neither is known."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, OSError, ValueError):
        return None


@dataclass(frozen=True)
class LocalCap:
    """How many local workers this machine holds, and why."""

    workers: int
    cores: int
    available_bytes: int | None

    def reason(self) -> str:
        memory = (
            ""
            if self.available_bytes is None
            else f", {self.available_bytes / 2**30:.1f} GiB of memory available at "
            f"{WORKER_BYTES // 2**20} MiB a worker"
        )
        return f"{self.cores} core{'s' if self.cores != 1 else ''}{memory}"


def local_workers_cap() -> LocalCap:
    """One worker per core (the work holds the interpreter lock: more processes than cores
    run no faster), and no more than the available memory holds at :data:`WORKER_BYTES`."""
    cores, avail = _cores(), _available_bytes()
    cap = min(MAX_LOCAL_WORKERS, cores)
    if avail is not None:
        cap = min(cap, avail // WORKER_BYTES)
    return LocalCap(max(1, int(cap)), cores, avail)


def capped_local_workers(n: int) -> tuple[int, str | None]:
    """``n`` local workers capped at :func:`local_workers_cap`, and the note that says so
    (None when ``n`` fits)."""
    cap = local_workers_cap()
    if n <= cap.workers:
        return n, None
    plural = "s" if cap.workers != 1 else ""
    return cap.workers, (
        f"local:{n} capped to local:{cap.workers}: this machine holds {cap.workers} "
        f"worker{plural} ({cap.reason()})"
    )


def timeout_seconds(text: str) -> float:
    """A ``--scheduler-timeout`` or ``--block-timeout``: seconds above 0, at most a day."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and 0 < value <= MAX_TIMEOUT_SECONDS):
        raise ValueError(
            f"expected seconds above 0 and at most {MAX_TIMEOUT_SECONDS:g}, got {clip(repr(text))}"
        )
    return value


async def _identity(address: str, timeout: float) -> dict[str, Any]:
    from distributed.comm import connect

    async with asyncio.timeout(timeout):  # the three steps together
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity", "reply": True})
            reply = await comm.read()
        finally:
            comm.abort()
    if not isinstance(reply, dict):
        raise ValueError(f"a {type(reply).__name__} came back to identity")
    return reply


def identity(address: str, timeout: float, deadline: float | None = None) -> dict[str, Any]:
    """The scheduler's answer to Dask's ``identity`` message within ``timeout`` seconds (and
    by the ``time.monotonic()`` ``deadline``, if given); SchedulerUnavailable when it cannot
    be reached, does not answer in time, or answers as no Dask scheduler does (an HTTP
    server, garbage)."""
    where = clip(address, 80)

    def left() -> float:
        if deadline is None:
            return timeout
        # At least a second (or the whole timeout, if less) to answer, even past the
        # deadline: on a loaded machine Dask's import alone can take the budget, and a live
        # scheduler answers in milliseconds.
        return max(min(timeout, STEP_FLOOR_SECONDS), min(timeout, deadline - time.monotonic()))

    # A plain TCP connection first: Dask's own connect retries a refused one until its
    # timeout, and then says no more than that it timed out.
    host, _, port = address.removeprefix("tcp://").rpartition(":")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=left()).close()
    except TimeoutError:
        raise SchedulerUnavailable(
            f"the Dask scheduler at {where} did not accept a connection within {timeout:g} s "
            "(--scheduler-timeout)"
        ) from None
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc) or type(exc).__name__
        raise SchedulerUnavailable(
            f"cannot reach the Dask scheduler at {where}: {clip(reason, 120)}"
        ) from None
    try:
        reply = asyncio.run(_identity(address, left()))
    except TimeoutError:
        raise SchedulerUnavailable(
            f"the Dask scheduler at {where} did not answer within {timeout:g} s "
            "(--scheduler-timeout)"
        ) from None
    except OSError as exc:
        raise SchedulerUnavailable(
            f"cannot reach the Dask scheduler at {where}: {clip(str(exc) or type(exc).__name__, 120)}"
        ) from None
    except Exception as exc:  # whatever a non-Dask server makes Dask's reader raise
        raise SchedulerUnavailable(
            f"{where} did not answer as a Dask scheduler ({type(exc).__name__})"
        ) from None
    if reply.get("type") != "Scheduler":
        raise SchedulerUnavailable(f"{where} did not answer as a Dask scheduler")
    return reply


def wait_for_workers(address: str, timeout: float, started: float | None = None) -> dict[str, Any]:
    """The scheduler's identity once it has a worker thread, asking every
    :data:`POLL_SECONDS`; SchedulerUnavailable when it has none, or has not answered,
    ``timeout`` seconds after ``started`` (a ``time.monotonic()``; default now): one budget
    for connecting and finding a worker."""
    end = (time.monotonic() if started is None else started) + timeout
    while True:
        reply = identity(address, timeout, end)
        if worker_threads(reply) > 0:
            return reply
        if time.monotonic() >= end:
            raise SchedulerUnavailable(
                f"the Dask scheduler at {clip(address, 80)} has no worker (waited {timeout:g} s, "
                "--scheduler-timeout)"
            )
        time.sleep(min(POLL_SECONDS, max(0.0, end - time.monotonic())))


def worker_threads(reply: dict[str, Any]) -> int:
    value = reply.get("total_threads")
    if isinstance(value, int):
        return value
    workers = reply.get("workers")
    return len(workers) if isinstance(workers, dict | list) else 0


class Watch:
    """What a study's wait for a block checks every :data:`POLL_SECONDS`: the scheduler
    answers within ``timeout``, has a worker within ``timeout``, and the block is done within
    ``block_timeout``."""

    def __init__(self, address: str, timeout: float, block_timeout: float) -> None:
        self.address = address
        self.timeout = timeout
        self.block_timeout = block_timeout
        self._workerless_since: float | None = None

    def check(self, waiting_since: float) -> None:
        now = time.monotonic()
        if now - waiting_since > self.block_timeout:
            raise SchedulerUnavailable(
                f"no block came back from the Dask scheduler at {clip(self.address, 80)} "
                f"within {self.block_timeout:g} s (--block-timeout)"
            )
        try:
            reply = identity(self.address, self.timeout)
        except SchedulerUnavailable as exc:
            raise SchedulerUnavailable(f"lost mid-study: {exc}") from None
        if worker_threads(reply) > 0:
            self._workerless_since = None
            return
        if self._workerless_since is None:
            self._workerless_since = now
        elif now - self._workerless_since > self.timeout:
            raise SchedulerUnavailable(
                f"the Dask scheduler at {clip(self.address, 80)} has had no worker for "
                f"{self.timeout:g} s mid-study (--scheduler-timeout)"
            )


class WatchedFuture(Future[Any]):
    """A block's future whose ``result()`` waits under the :class:`Watch`."""

    def __init__(self, inner: Future[Any], watch: Watch) -> None:
        super().__init__()
        self._inner = inner
        self._watch = watch

    def result(self, timeout: float | None = None) -> Any:
        start = time.monotonic()
        while True:
            try:
                return self._inner.result(timeout=POLL_SECONDS)
            except concurrent.futures.TimeoutError:
                self._watch.check(start)
            except concurrent.futures.CancelledError:
                raise SchedulerUnavailable(
                    f"the Dask scheduler at {clip(self._watch.address, 80)} was lost "
                    "mid-study: its blocks were cancelled"
                ) from None

    def cancel(self) -> bool:
        return self._inner.cancel()


class WatchedExecutor(Executor):
    """``inner`` (a Dask client's executor) whose futures wait under ``watch``."""

    def __init__(self, inner: Executor, watch: Watch) -> None:
        self._inner = inner
        self._watch = watch

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        return WatchedFuture(self._inner.submit(fn, *args, **kwargs), self._watch)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        self._inner.shutdown(wait=wait, cancel_futures=cancel_futures)
