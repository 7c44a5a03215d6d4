"""A coalescing worker: one thread that serves the latest request, whatever the burst.

viser runs GUI callbacks on a thread pool, many at once, and merges nothing.  A
callback here only calls :meth:`Worker.request` with a :class:`Request` (the
action and the data it needs); the worker thread wakes, takes the newest action,
and calls ``serve`` once for however many requests came in meanwhile.  A burst of slider messages therefore costs one or two computations,
and the last one always sees the final values.  No viser here: the tests drive
it with plain functions.
"""

from __future__ import annotations

import threading
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum


class Action(Enum):
    """What a request asks for besides an update."""

    TORQUE = "torque"
    PLAY = "play"
    EXPORT = "export"
    RESEED = "reseed"
    STEP = "step"
    PLAN = "plan"
    DISPERSION = "dispersion"


@dataclass(frozen=True)
class Request:
    """One request: an update, with an optional action and what that action needs."""

    action: Action | None = None
    step: int | None = None
    """Action.STEP: how far to move the walk-through (+1 Next, -1 Back); None ends it."""
    stars: bool = False
    """Action.TORQUE and Action.RESEED: the two-star tab's button (else the docked tab's)."""

    def after(self, pending: Request | None) -> Request:
        """This request, merged with the one still waiting: the newest action wins, a plain
        update keeps the waiting action, and walk-through moves add up (two quick Nexts are
        two steps)."""
        if pending is None:
            return self
        if self.action is None:
            return pending
        if self.action is pending.action is Action.STEP and None not in (self.step, pending.step):
            assert self.step is not None and pending.step is not None
            return Request(Action.STEP, step=self.step + pending.step)
        return self

    @classmethod
    def of(cls, request: Request | Action | str | None) -> Request:
        """A request from an action, its name, or None (a plain update)."""
        if request is None or isinstance(request, Request):
            return request or cls()
        return cls(Action(request))


class Worker:
    """Calls ``serve(request)`` on its own thread until :meth:`close`.

    ``serve`` gets the newest request with an action since its last call (else a
    plain one); when it returns True, ``idle`` runs after it if no request arrives
    within ``rest`` seconds (the work that may wait until the controls rest).  An
    exception in either goes to ``on_error`` and the worker keeps running.
    """

    def __init__(
        self,
        serve: Callable[[Request], bool | None],
        *,
        idle: Callable[[], None] | None = None,
        rest: float = 0.05,
        on_error: Callable[[BaseException], None] | None = None,
        name: str = "explorer-worker",
    ) -> None:
        self._serve = serve
        self._idle = idle
        self._rest = rest
        self._on_error = on_error
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._done = threading.Condition()
        self._requested = 0
        self._finished = 0
        self._pending: Request | None = None
        self._closed = False
        self.served = 0
        """How many times ``serve`` has run."""
        self._thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self._thread.start()

    def request(self, request: Request | Action | str | None = None) -> None:
        """Ask for an update (and an optional action); returns at once."""
        r = Request.of(request)
        with self._lock:
            self._requested += 1
            self._pending = r.after(self._pending)
        self._wake.set()

    def busy(self) -> bool:
        """A newer request is waiting: an animation should stop and let it through."""
        return self._wake.is_set() or self._closed

    def wait_idle(self, timeout: float = 10.0) -> bool:
        """Block until every request so far has been served."""
        deadline = time.monotonic() + timeout
        with self._done:
            while self._finished < self._requested:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._done.wait(left)
        return True

    def close(self, wait: float = 0.0) -> None:
        """Stop after the request being served; with ``wait`` (seconds), block until then.
        A server's tab closes without waiting (it must not hold the event loop); an export
        waits, so that nothing is drawn on a server it is about to stop."""
        self._closed = True
        self._wake.set()
        if wait > 0 and threading.current_thread() is not self._thread:
            self._thread.join(wait)

    def _loop(self) -> None:
        while True:
            self._wake.wait()
            if self._closed:
                return
            with self._lock:
                self._wake.clear()
                served = self._requested
                request, self._pending = self._pending or Request(), None
            try:
                pending = self._serve(request)
                self.served += 1
                if self._idle is not None and pending and not self._wake.wait(self._rest):
                    self._idle()
            except Exception as exc:  # keep the worker alive, and say what happened
                traceback.print_exc()
                if self._on_error is not None:
                    self._on_error(exc)
            with self._done:
                self._finished = max(self._finished, served)
                self._done.notify_all()
