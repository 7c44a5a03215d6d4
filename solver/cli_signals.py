"""The exit statuses of ``imu-solve`` and the signals that end it.

While a command runs, SIGINT raises KeyboardInterrupt and SIGTERM :class:`Terminated` in
the main thread (exit 130 and 143), never inside a finalizer: see :func:`signals_raise`.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType

EXIT_INPUT = 1
EXIT_USAGE = 2
EXIT_DEGENERATE = 3
EXIT_UNAVAILABLE = 69  # EX_UNAVAILABLE of sysexits.h: a Dask scheduler that does not serve
EXIT_INTERNAL = 70
EXIT_OUTPUT = 74  # EX_IOERR of sysexits.h, as 70 is EX_SOFTWARE
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report a Ctrl-C
EXIT_TERMINATED = 143  # 128 + SIGTERM


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that the study's workers are ended on the way
    out (not an Exception: no ``except Exception`` on the way may swallow it)."""


RETRY_SECONDS = 0.02
"""How soon a signal that arrived inside a finalizer is raised again."""


class _Handler:
    """The signal handler of one :func:`signals_raise`, with the signal it still owes (the
    state is the handler's, not the module's: each ``with`` starts with none pending)."""

    def __init__(self) -> None:
        self.pending: type[BaseException] | None = None

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        if signum == getattr(signal, "SIGALRM", None):
            if self.pending is not None:
                self.raise_outside_finalizers(self.pending, frame)
            return
        exc_type = KeyboardInterrupt if signum == signal.SIGINT else Terminated
        self.raise_outside_finalizers(exc_type, frame)

    def raise_outside_finalizers(
        self, exc_type: type[BaseException], frame: FrameType | None
    ) -> None:
        """Raise ``exc_type`` in the main thread, but never inside a ``__del__``.

        Python prints and drops an exception raised in a finalizer ("Exception ignored in"),
        and the CLI would go on waiting: a Ctrl-C landing in dask.distributed's
        ``Future.__del__``, which runs each time a finished block is freed, left a cluster
        study running.  There the signal is kept and raised again :data:`RETRY_SECONDS`
        later, by a SIGALRM.
        """
        f = frame if hasattr(signal, "setitimer") else None  # no timers on Windows
        while f is not None:
            if f.f_code.co_name == "__del__":
                self.pending = exc_type
                signal.setitimer(signal.ITIMER_REAL, RETRY_SECONDS)
                return
            f = f.f_back
        self.pending = None
        raise exc_type


@contextlib.contextmanager
def signals_raise() -> Iterator[None]:
    """While solving, SIGINT raises KeyboardInterrupt and SIGTERM :class:`Terminated`, both
    outside finalizers (only the main thread can set handlers)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    timers = hasattr(signal, "setitimer")
    watched = (signal.SIGINT, signal.SIGTERM) + ((signal.SIGALRM,) if timers else ())
    handler = _Handler()
    previous = [signal.signal(s, handler) for s in watched]
    try:
        yield
    finally:
        if timers:
            signal.setitimer(signal.ITIMER_REAL, 0)
        handler.pending = None
        for s, was in zip(watched, previous, strict=True):
            signal.signal(s, was)
