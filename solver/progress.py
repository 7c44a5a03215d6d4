"""How a long ``imu-solve`` command (``accuracy``, ``dispersion``) reports its progress.

On a terminal, a tqdm bar on stderr (tqdm comes with viser); with stderr redirected to a
file (``2> log``), a plain line at each tenth of the work, which a log can be read by; into
a pipe or with ``--quiet``, nothing, so that a script reading stderr sees only the one-line
error of the CLI's contract.  ``open_bars`` tells the CLI whether a bar's line is unfinished
when an interrupt comes (its line then starts anew), and :func:`abandon` stops an
interrupted bar from redrawing itself on the way out.
"""

from __future__ import annotations

import os
import stat
import sys
import time
from typing import IO, Any

from tqdm import tqdm

STEP_PERCENT = 10
"""A plain line each time the work done passes another multiple of this."""


class _Bar(tqdm):
    """tqdm without its monitor thread: the bar is redrawn by the work's own calls only, and
    no thread of the library outlives a study."""

    monitor_interval = 0


_open: list[Progress] = []
"""The reports whose bar is (or is about to be) on the terminal, unfinished: one is listed
before its bar first draws, so that an interrupt landing in tqdm's first draw still starts
its own line."""


def open_bars() -> bool:
    """Whether a progress bar's line is on the terminal, unfinished."""
    return bool(_open)


def abandon() -> None:
    """Leave the open bars where they are (an interrupt): they are never drawn again."""
    for report in _open:
        report.kind = ""
        if report._bar is not None:
            report._bar.disable = True
    _open.clear()


def _size(stream: IO[str]) -> tuple[int, int]:
    """The terminal's columns and lines, 80 x 24 where it says 0: a fresh pseudo-terminal
    does, and tqdm draws nothing at all on a terminal of 0 lines."""
    try:
        size = os.get_terminal_size(stream.fileno())
    except (OSError, ValueError, AttributeError):
        return 80, 24
    return size.columns or 80, size.lines or 24


def _kind(stream: IO[str] | None) -> str:
    """ "terminal", "file" or "" (a pipe, a capture, a closed stream: no report)."""
    if stream is None:
        return ""
    try:
        if stream.isatty():
            return "terminal"
        mode = os.fstat(stream.fileno()).st_mode
    except (OSError, ValueError, AttributeError):  # a StringIO has no descriptor
        return ""
    return "file" if stat.S_ISREG(mode) else ""


class Progress:
    """A ``progress(done, total[, what])`` callback for :func:`solver.study.run` and
    :func:`solver.dispersion`, drawing on ``stream`` (stderr by default).

    Parameters
    ----------
    label : str
        What runs, for the plain lines (``"dispersion"``).
    unit : str
        What ``done`` counts (``"cases"``, ``"cells"``).
    stream : file, optional
        Where to report; ``sys.stderr`` when None.
    quiet : bool
        Report nothing.

    Attributes
    ----------
    kind : str
        ``"terminal"`` (a tqdm bar), ``"file"`` (plain lines) or ``""`` (nothing).
    """

    def __init__(
        self, label: str, unit: str, stream: IO[str] | None = None, quiet: bool = False
    ) -> None:
        self.label = label
        self.unit = unit
        self.stream = sys.stderr if stream is None else stream
        self.kind = "" if quiet else _kind(self.stream)
        self._bar: _Bar | None = None
        self._step = 0
        self._finished = False
        self._started = time.time()  # tqdm's own clock

    def __bool__(self) -> bool:
        return bool(self.kind)

    def __call__(self, done: int, total: int, what: str = "") -> None:
        if self.kind == "terminal":
            self._draw(done, total, what)
        elif self.kind == "file":
            self._line(done, total, what)

    def _draw(self, done: int, total: int, what: str) -> None:
        if self._bar is None:
            _open.append(self)  # before the first draw
            self._bar = _Bar(
                total=total,
                file=self.stream,
                unit=f" {self.unit}",
                ncols=_size(self.stream)[0],
                nrows=_size(self.stream)[1],
                mininterval=0,  # one update per block or cell, a few a second at most
                miniters=1,
                leave=True,
                bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt}" + f" {self.unit}  "
                "{rate_fmt}  ETA {remaining}",
            )
            self._bar.start_t = self._bar.last_print_t = self._started  # the rate from the start
        bar = self._bar
        if what:
            bar.set_description_str(what[:40], refresh=False)
        bar.update(done - bar.n)
        if done >= total:
            bar.close()
            if self in _open:
                _open.remove(self)
            self._bar = None

    def _line(self, done: int, total: int, what: str) -> None:
        step = 100 * done // total // STEP_PERCENT if total else 0
        if done < total and step <= self._step:
            return  # not another tenth yet
        if done >= total:
            if self._finished:
                return
            self._finished = True
        self._step = step
        where = f"  {what}" if what else ""
        try:
            self.stream.write(
                f"imu-solve: {self.label} {100 * done // total:3d} % "
                f"({done:,}/{total:,} {self.unit}){where}\n"
            )
            self.stream.flush()
        except (OSError, ValueError):
            self.kind = ""  # the log went away: the work goes on without it


def reporter(label: str, unit: str, quiet: bool = False) -> Any:
    """A :class:`Progress` on stderr, or None when it would report nothing."""
    p = Progress(label, unit, quiet=quiet)
    return p if p else None
