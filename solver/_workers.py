"""Worker processes for the Monte Carlo pipeline's blocks.

The pipeline's passes are many short numpy calls, each holding the interpreter lock for
its overhead, so two threads run a block no faster than one; two processes do run twice
as many.  multiprocessing's spawn and forkserver re-import the caller's main script in
every worker (a script without an ``if __name__ == "__main__"`` guard would start the
study again there), and fork copies the locks of the caller's threads.  So each worker
here is a fresh ``python -c`` that imports only :mod:`solver`, and reads pickled
``(function, args)`` tasks from its stdin and writes pickled results to its stdout; one
feeder thread per worker in the calling process moves the tasks (it waits on pipes, with
the lock released).
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import pickle
import platform
import queue
import signal
import subprocess
import sys
import threading
from collections.abc import Callable
from concurrent.futures import Executor, Future
from pathlib import Path
from typing import IO, Any

_ROOT = str(Path(__file__).resolve().parents[1])  # where `solver` is importable from
_SERVE = "from solver._workers import serve; serve()"


def _send(stream: IO[bytes], obj: object) -> None:
    """One message: its length in 8 bytes, then its pickle (so a reader that cannot unpickle
    one still knows where the next begins)."""
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(len(data).to_bytes(8, "little") + data)
    stream.flush()


def _receive(stream: IO[bytes]) -> bytes:
    """One message's pickle; EOFError at the end of the stream."""
    head = stream.read(8)
    if len(head) < 8:
        raise EOFError("the stream ended")
    size = int.from_bytes(head, "little")
    data = stream.read(size)
    if len(data) < size:
        raise EOFError("the stream ended inside a message")
    return data


_MALLOC_TUNED = False


def keep_freed_memory() -> None:
    """Ask glibc's malloc to keep freed memory for reuse instead of returning it at once.

    A chunk's temporaries are arrays of 30 to 300 kB.  By default glibc serves the larger
    ones by mmap and gives every freed one back to the kernel, so each new chunk pays page
    faults to get zeroed pages again: measured, a third of the pipeline's CPU time went to
    the kernel.  With the mmap threshold at 16 MB and the trim threshold at 64 MB they are
    reused from the heap.  Process-wide, once, and only where the C library is glibc
    (through ctypes: nothing to compile); elsewhere it does nothing.
    """
    global _MALLOC_TUNED
    if _MALLOC_TUNED:
        return
    _MALLOC_TUNED = True
    if platform.system() != "Linux" or platform.libc_ver()[0] != "glibc":
        return
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return
    m_trim_threshold, m_mmap_threshold = -1, -3  # <malloc.h>
    mallopt(m_mmap_threshold, 16 << 20)
    mallopt(m_trim_threshold, 64 << 20)


def serve() -> None:
    """A worker's loop: run each task read from stdin, write its outcome to stdout.

    The worker ends, silently, when its stdin ends or its stdout breaks: its parent
    closed the pool, or died (a SIGTERM, a SIGKILL) and the pipes went with it.  A
    Ctrl-C is for the parent, which ends its workers itself.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    keep_freed_memory()
    tasks = os.fdopen(os.dup(0), "rb")
    results = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)  # a stray print must not corrupt the results stream
    with contextlib.suppress(OSError):  # a broken pipe: nobody is left to tell
        _serve(tasks, results)


def _serve(tasks: IO[bytes], results: IO[bytes]) -> None:
    while True:
        try:
            data = _receive(tasks)
        except EOFError:
            return
        try:
            fn, args = pickle.loads(data)
            outcome: tuple[bool, Any] = (True, fn(*args))
        except Exception as exc:
            outcome = (False, exc)
        try:
            _send(results, outcome)
        except pickle.PicklingError as exc:
            _send(results, (False, RuntimeError(f"a result could not be sent back: {exc}")))


class ProcessPool(Executor):
    """``count`` worker processes behind the :class:`concurrent.futures.Executor` interface."""

    def __init__(self, count: int) -> None:
        self._tasks: queue.SimpleQueue[tuple[Future[Any], Callable[..., Any], tuple] | None]
        self._tasks = queue.SimpleQueue()
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (_ROOT, env.get("PYTHONPATH")) if p)
        self._procs = [
            subprocess.Popen(
                [sys.executable, "-c", _SERVE],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                # Never a word from a worker (a failure comes back as the task's exception,
                # a dead worker as "a study worker process stopped"), and a terminal's Ctrl-C
                # goes to the caller alone (its own process group), which ends the pool.
                stderr=subprocess.DEVNULL,
                process_group=0,
                env=env,
            )
            for _ in range(count)
        ]
        self._feeders = [
            threading.Thread(target=self._feed, args=(p,), name="study-feeder", daemon=True)
            for p in self._procs
        ]
        for t in self._feeders:
            t.start()

    def _feed(self, proc: subprocess.Popen[bytes]) -> None:
        send: IO[bytes] = proc.stdin  # type: ignore[assignment]
        receive: IO[bytes] = proc.stdout  # type: ignore[assignment]
        broken: BaseException | None = None
        while (item := self._tasks.get()) is not None:
            fut, fn, args = item
            if not fut.set_running_or_notify_cancel():
                continue
            if broken is None:
                try:
                    _send(send, (fn, args))
                    ok, value = pickle.loads(_receive(receive))
                except (OSError, EOFError, pickle.UnpicklingError) as exc:
                    broken = RuntimeError(f"a study worker process stopped: {exc!r}")
            if broken is not None:
                fut.set_exception(broken)
            elif ok:
                fut.set_result(value)
            else:
                fut.set_exception(value)

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        if kwargs:
            raise TypeError("ProcessPool.submit takes positional arguments only")
        fut: Future[Any] = Future()
        self._tasks.put((fut, fn, args))
        return fut

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        if cancel_futures:
            pending = []
            while True:
                try:
                    item = self._tasks.get_nowait()
                except queue.Empty:
                    break
                if item is not None:
                    pending.append(item[0])
            for fut in pending:
                fut.cancel()
        for _ in self._feeders:
            self._tasks.put(None)
        if not wait:
            for p in self._procs:
                p.kill()
        for t in self._feeders:
            t.join()
        for p in self._procs:
            if p.stdin is not None:
                p.stdin.close()
            p.wait()
            if p.stdout is not None:
                p.stdout.close()
