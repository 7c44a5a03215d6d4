"""The options and the progress report that the ``imu-solve`` commands share: ``--cases``,
``--seed``, ``--plot`` (checked before a study runs for minutes), ``-v``/``--quiet``, and
the bar or lines a long command reports on stderr."""

from __future__ import annotations

import argparse
import contextlib
import os
from collections.abc import Callable
from typing import Any

from . import progress
from .cli_base import MAX_CASES, CliError
from .cli_signals import EXIT_OUTPUT, EXIT_USAGE
from .echo import clip

PLOT_INSTALL = (
    "--plot needs matplotlib: `uv sync --extra plot` or `pip install 'imu-alignment[plot]'`"
)
"""The line a --plot without matplotlib gets: the extra that installs it, as --scheduler's."""


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a whole number of cases, got {text!r}"
        ) from None
    if not 1 <= value <= MAX_CASES:
        raise argparse.ArgumentTypeError(
            f"expected 1 to {MAX_CASES:,} cases, got {clip(str(value))}"
        )
    return value


def seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a whole number from 0 to 2**64 - 1, got {clip(repr(text))}"
        ) from None
    if not 0 <= value < 2**64:
        raise argparse.ArgumentTypeError(
            f"expected a whole number from 0 to 2**64 - 1, got {clip(str(value))}"
        )
    return value


def plot_path(text: str) -> str:
    """The --plot FILE: written as given, so its extension must name a format we write
    (matplotlib would append .png to a name without one, and refuse .txt late, after
    the whole study ran)."""
    from .study import PLOT_FORMATS

    if os.path.splitext(text)[1].lower().removeprefix(".") not in PLOT_FORMATS:
        raise argparse.ArgumentTypeError(
            f"expected a file name ending in .{', .'.join(PLOT_FORMATS)}, got {clip(repr(text))}"
        )
    return text


def check_writable(path: str) -> None:
    """Refuse a --plot FILE that cannot be written, before the study runs for minutes, by
    creating it (``os.access`` passes paths that cannot be written, such as /proc/x.png).
    A file that was not there is removed again; one that was is left for the plot to
    overwrite."""
    if os.path.isdir(path):
        raise CliError(
            f"argument --plot: cannot write {clip(path, 80)}: it is a directory", EXIT_USAGE
        )
    existed = os.path.lexists(path)
    try:
        with open(path, "ab"):
            pass
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise CliError(
            f"argument --plot: cannot write {clip(path, 80)}: {clip(reason, 100)}", EXIT_USAGE
        ) from None
    if not existed:
        with contextlib.suppress(OSError):
            os.remove(path)


def add_output_options(p: argparse.ArgumentParser, quiet: bool = False) -> None:
    """``-v``/``-vv`` on every command, and ``--quiet`` on those that report progress."""
    p.add_argument(
        "-v",
        "--verbose",
        action="count",
        default=0,
        help="log what the command does to stderr (-v: its steps, -vv: details too)",
    )
    if quiet:
        p.add_argument(
            "-q",
            "--quiet",
            action="store_true",
            help="no progress report (by default a bar on a terminal, a line per 10 %% when "
            "stderr is a file)",
        )


def add_cases(p: argparse.ArgumentParser, default: int, help_text: str) -> None:
    """``--cases N``: how many Monte Carlo cases (``default``; ``help_text`` says so)."""
    p.add_argument("--cases", type=positive_int, default=default, help=help_text)


def add_seed(p: argparse.ArgumentParser) -> None:
    """``--seed``: the study's random seed (default 1969)."""
    p.add_argument(
        "--seed", type=seed, default=1969, help="random seed, 0 to 2**64 - 1 (default 1969)"
    )


def add_plot(p: argparse.ArgumentParser, what: str) -> None:
    """``--plot FILE``: write ``what`` to exactly that file."""
    p.add_argument(
        "--plot",
        metavar="FILE.png",
        type=plot_path,
        help=f"write {what} to exactly this file (.png, .pdf or .svg)",
    )


def check_plot(path: str | None) -> None:
    """Before the study: refuse a ``--plot`` that cannot be written or drawn (no
    matplotlib), rather than after minutes of work."""
    if path is None:
        return
    check_writable(path)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise CliError(PLOT_INSTALL, EXIT_USAGE) from None


def write_plot(plot: Callable[[Any, str], None], result: Any, path: str | None) -> None:
    """``plot(result, path)`` when ``--plot`` was given, a failed write one line."""
    if path is None:
        return
    try:
        plot(result, path)
    except OSError as exc:  # it could be created before the study: the disk filled, say
        raise CliError(
            f"cannot write {clip(path, 80)}: {exc.strerror or exc}", EXIT_OUTPUT
        ) from None


def reporter(label: str, unit: str, quiet: bool) -> Any:
    """The progress report of a long command (:func:`solver.progress.reporter`)."""
    return progress.reporter(label, unit, quiet=quiet)


def after_bar() -> str:
    """A newline if a progress bar's line is unfinished (the interrupt's line starts anew),
    and the bar left as it is, never drawn again."""
    was_open = progress.open_bars()
    progress.abandon()
    return "\n" if was_open else ""
