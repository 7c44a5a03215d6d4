"""What every ``imu-solve`` command shares: its limits, the error it reports as one line,
the input reader, the JSON numbers it writes, its logging and its ``--help`` (the exit
statuses are :mod:`solver.cli_signals`', the shared options :mod:`solver.cli_options`')."""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import math
import sys
from collections.abc import Iterator
from typing import Any

from .cli_signals import EXIT_DEGENERATE as EXIT_DEGENERATE
from .cli_signals import EXIT_INPUT as EXIT_INPUT
from .cli_signals import EXIT_INTERNAL as EXIT_INTERNAL
from .cli_signals import EXIT_INTERRUPTED as EXIT_INTERRUPTED
from .cli_signals import EXIT_OUTPUT as EXIT_OUTPUT
from .cli_signals import EXIT_TERMINATED as EXIT_TERMINATED
from .cli_signals import EXIT_UNAVAILABLE as EXIT_UNAVAILABLE
from .cli_signals import EXIT_USAGE as EXIT_USAGE
from .echo import clip
from .jsonio import loads

PROG = "imu-solve"
MAX_INPUT_BYTES = 10 * 1024 * 1024
"""Largest input FILE read (10 MiB; the forms take a few hundred bytes)."""
LINE_CHARS = 300
"""Longest error line written to stderr, prefix included."""
MAX_CASES = 1_000_000_000
"""Most --cases: memory is flat, but 10^9 cases take about twenty minutes on two cores."""
MIN_SIGMA_ARCSEC = 1e-6
MAX_SIGMA_ARCSEC = 3600.0
"""Range of --noise gauss:SIGMA_ARCSEC: beyond a degree a reading is not merely noisy, and
below a micro-arcsecond the noise is lost in float64 rounding of the angles."""


JSON_DIGITS = 12
"""Significant digits of every number ``--json`` writes.  The inputs are degrees in float64
(about 16 digits), and a round trip through radians costs the last one or two
(``12.000000000000002``); 12 digits keep 1e-9 deg of an angle under 1000 deg, ten million
times finer than one CDU count (0.011 deg), and print a round input as it was written."""


def rounded(value: Any) -> Any:
    """``value`` (a JSON document) with every float rounded to :data:`JSON_DIGITS`
    significant digits, so that ``json.dumps`` writes the ``repr`` of the rounded value."""
    if isinstance(value, float):
        return float(f"{value:.{JSON_DIGITS}g}") if math.isfinite(value) else value
    if isinstance(value, dict):
        return {k: rounded(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [rounded(v) for v in value]
    return value


class CliError(Exception):
    """An error to print as one line, with its exit status."""

    def __init__(self, message: str, status: int) -> None:
        super().__init__(message)
        self.status = status


def read_input(path: str) -> Any:
    """The decoded JSON document at ``path`` (``-`` for stdin), at most MAX_INPUT_BYTES.

    Reads MAX_INPUT_BYTES + 1 bytes at most, so /dev/zero or a huge file costs
    10 MiB of memory and is then refused, rather than read until memory runs out.
    """
    name = "stdin" if path == "-" else clip(path, 80)
    try:
        if path == "-":
            if sys.stdin is None:  # started with stdin closed (<&-)
                raise CliError("cannot read stdin: it is closed", EXIT_INPUT)
            stream = getattr(sys.stdin, "buffer", None)
            data = (
                stream.read(MAX_INPUT_BYTES + 1)
                if stream is not None
                else sys.stdin.read(MAX_INPUT_BYTES + 1).encode("utf-8", "surrogatepass")
            )
        else:
            with open(path, "rb") as f:
                data = f.read(MAX_INPUT_BYTES + 1)
    except OSError as exc:
        raise CliError(f"cannot read {name}: {exc.strerror or exc}", EXIT_INPUT) from None
    except ValueError as exc:  # a closed or odd stdin object, an embedded NUL in the path
        raise CliError(f"cannot read {name}: {exc}", EXIT_INPUT) from None
    return decode(name, data)


def decode(name: str, data: bytes, limit: int | None = None) -> Any:
    """The decoded JSON document of the bytes ``data`` read from ``name``, at most ``limit``
    bytes (default MAX_INPUT_BYTES); raises CliError with the message ``imu-solve`` prints
    (the explorer's "Open readings" shows the same)."""
    limit = MAX_INPUT_BYTES if limit is None else limit
    if len(data) > limit:
        size = f"{limit // 2**20} MiB" if limit >= 2**20 else f"{limit // 2**10} KiB"
        raise CliError(
            f"cannot read {name}: it is larger than the input limit of {size} ({limit} bytes)",
            EXIT_INPUT,
        )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise CliError(f"cannot read {name}: it is not UTF-8 text", EXIT_INPUT) from None
    try:
        return loads(text)
    except json.JSONDecodeError as exc:
        raise CliError(f"{name} is not valid JSON: {exc}", EXIT_INPUT) from None
    except ValueError as exc:
        raise CliError(f"{name}: {exc}", EXIT_INPUT) from None
    except RecursionError:  # loads refuses deep nesting first; this is a last guard
        raise CliError(f"{name}: the JSON is nested too deeply", EXIT_INPUT) from None


LOG_FORMAT = f"{PROG}: %(levelname)s: %(name)s: %(message)s"


@contextlib.contextmanager
def logging_to_stderr(verbose: int) -> Iterator[None]:
    """While a command runs with ``-v`` (INFO) or ``-vv`` (DEBUG), the ``solver`` loggers
    write to stderr; without, nothing is logged (the one-line contract)."""
    if verbose <= 0 or sys.stderr is None:
        yield
        return
    logger = logging.getLogger("solver")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter(LOG_FORMAT))
    was = logger.level
    logger.setLevel(logging.DEBUG if verbose >= 2 else logging.INFO)
    logger.addHandler(handler)
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(was)


class HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter, except that a paragraph of indented lines (an example command)
    is kept as written instead of being filled into the text around it."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        paragraphs = text.split("\n\n")
        return "\n\n".join(
            p if p.startswith("  ") else super(HelpFormatter, self)._fill_text(p, width, indent)
            for p in paragraphs
        )


def docs_url() -> str:
    """The documentation's address: the ``Documentation`` URL of the installed package's
    metadata (``[project.urls]`` of pyproject.toml, its one home), or, run from a checkout
    that was never installed, the ``docs/`` folder."""
    from importlib import metadata

    try:
        urls = metadata.metadata("imu-alignment").get_all("Project-URL") or []
    except metadata.PackageNotFoundError:
        urls = []
    for entry in urls:
        label, _, url = entry.partition(",")
        if label.strip().lower() == "documentation":
            return url.strip()
    return "the docs/ folder of the source repository"


def epilog(*examples: str, before: str = "") -> str:
    """The end of a ``--help``: ``before`` (a paragraph), example commands, the docs' address."""
    lines = "\n".join(f"  {e}" for e in examples)
    head = f"{before}\n\n" if before else ""
    return f"{head}examples:\n\n{lines}\n\ndocumentation: {docs_url()}"
