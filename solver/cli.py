"""``imu-solve``: the solvers from the command line, on JSON files in degrees: its parser,
its ``main`` and the one line it says (each command is a module of its own:
:mod:`solver.cli_solve`, :mod:`solver.cli_accuracy`, :mod:`solver.cli_dispersion`).

Exit status: 0 solved; 1 the input was refused (unreadable file, bad JSON,
unknown or duplicate key, bad value, too large or too deeply nested); 2 bad
command line; 3 the geometry is degenerate (the formulas are 0/0 there); 70 an
internal error (a bug: please report it); 74 the result could not be written
(stdout closed, full, or a broken pipe); 130 interrupted (SIGINT); 143 terminated
(SIGTERM).  On any error exactly one line, of at
most :data:`LINE_CHARS` characters with control characters escaped, goes to
stderr and nothing to stdout; Python warnings never reach stderr.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
import warnings
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np

from . import __version__, cli_accuracy, cli_dispersion
from .cli_base import (
    LINE_CHARS,
    MAX_INPUT_BYTES,
    PROG,
    CliError,
    HelpFormatter,
    epilog,
    logging_to_stderr,
    read_input,
    rounded,
)
from .cli_base import MAX_CASES as MAX_CASES  # the names callers of main() use, as before
from .cli_base import MAX_SIGMA_ARCSEC as MAX_SIGMA_ARCSEC
from .cli_base import MIN_SIGMA_ARCSEC as MIN_SIGMA_ARCSEC
from .cli_base import decode as decode
from .cli_options import add_output_options, after_bar
from .cli_signals import EXIT_DEGENERATE as EXIT_DEGENERATE
from .cli_signals import EXIT_INPUT as EXIT_INPUT
from .cli_signals import (
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OUTPUT,
    EXIT_TERMINATED,
    EXIT_USAGE,
    Terminated,
    signals_raise,
)
from .cli_signals import EXIT_UNAVAILABLE as EXIT_UNAVAILABLE
from .cli_solve import COMMANDS, solve
from .echo import clip
from .examples import BY_NAME
from .examples import listing as example_listing
from .examples import read as read_example

log = logging.getLogger(__name__)

__all__ = [
    "COMMANDS",
    "EXIT_DEGENERATE",
    "EXIT_INPUT",
    "EXIT_INTERNAL",
    "EXIT_INTERRUPTED",
    "EXIT_OUTPUT",
    "EXIT_TERMINATED",
    "EXIT_UNAVAILABLE",
    "EXIT_USAGE",
    "LINE_CHARS",
    "MAX_CASES",
    "MAX_INPUT_BYTES",
    "MAX_SIGMA_ARCSEC",
    "MIN_SIGMA_ARCSEC",
    "PROG",
    "CliError",
    "Terminated",
    "build_parser",
    "decode",
    "epilog",
    "main",
    "one_line",
    "run",
    "signals_raise",
    "solve",
]


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line instead of the usage text."""

    def error(self, message: str) -> NoReturn:
        raise CliError(f"{message} (see `{PROG} --help`)", EXIT_USAGE)

    def _print_message(self, message: str, file: Any = None) -> None:
        # Only --help and --version print (to stdout: argparse passes None when it is
        # closed); argparse would swallow a failed write and exit 0 with nothing shown.
        if not message:
            return
        if file is None:
            raise CliError("cannot write to stdout: it is closed", EXIT_OUTPUT)
        try:
            file.write(message)
            file.flush()
        except (OSError, ValueError) as exc:
            _silence_stdout()
            raise CliError(f"cannot write to stdout: {_reason(exc)}", EXIT_OUTPUT) from None


EXAMPLE_COMMANDS = {
    "docked": (
        "imu-solve example docked | imu-solve docked -",
        "imu-solve example docked-lsq | imu-solve docked - --json",
    ),
    "stars": ("imu-solve example stars | imu-solve stars -",),
    "transfer": ("imu-solve example transfer | imu-solve transfer -",),
    "plan": (
        "imu-solve example plan | imu-solve plan -",
        "imu-solve example plan | imu-solve plan - --json | imu-solve dispersion -",
    ),
    "accuracy": ("imu-solve accuracy --cases 20000 --noise gauss:20",),
    "example": ("imu-solve example --list", "imu-solve example docked-lsq > case.json"),
}
"""The examples each ``--help`` ends with (tests/test_cli_help.py runs every one)."""


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog=PROG,
        formatter_class=HelpFormatter,
        description="IMU platform alignment of the Apollo and Shuttle era. Input and output "
        "JSON are in degrees; `imu-solve example --list` names the sample inputs, and the "
        "documentation below gives every key.",
        epilog=epilog(
            EXAMPLE_COMMANDS["docked"][0],
            EXAMPLE_COMMANDS["plan"][1],
            before="exit status: 0 solved, 1 input refused, 2 bad command line, 3 degenerate "
            "geometry, 69 a Dask scheduler that does not serve (dispersion --scheduler), 70 "
            "internal error (a bug), 74 the result could not be written, 130 "
            "interrupted (Ctrl-C, SIGINT), 143 terminated (SIGTERM). Input is "
            f"at most {MAX_INPUT_BYTES // 2**20} MiB; errors are one line on stderr.",
        ),
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, (_, help_text) in COMMANDS.items():
        p = sub.add_parser(
            name,
            help=help_text,
            description=help_text,
            epilog=epilog(*EXAMPLE_COMMANDS[name]),
            formatter_class=HelpFormatter,
        )
        p.add_argument("file", metavar="FILE", help="JSON input file, or - for stdin")
        p.add_argument("--json", action="store_true", help="print the result as JSON")
        add_output_options(p)
    cli_accuracy.add_parser(
        sub, epilog=epilog(*EXAMPLE_COMMANDS["accuracy"]), formatter_class=HelpFormatter
    )
    ex = sub.add_parser(
        "example",
        help="print a sample input (JSON) to stdout, to try a command on or to edit",
        description="Print the sample input NAME to stdout: the input of the command its "
        "first word names. --list names them all.",
        epilog=epilog(*EXAMPLE_COMMANDS["example"]),
        formatter_class=HelpFormatter,
    )
    ex.add_argument("name", metavar="NAME", nargs="?", choices=list(BY_NAME), help="its name")
    ex.add_argument("--list", action="store_true", help="list the names and what each is")
    add_output_options(ex)
    cli_dispersion.add_parser(sub)
    return parser


def _example(args: argparse.Namespace) -> str:
    if args.list:
        return example_listing()
    if args.name is None:
        raise CliError(
            f"example: name a sample ({', '.join(BY_NAME)}) or give --list "
            f"(see `{PROG} example --help`)",
            EXIT_USAGE,
        )
    try:
        return read_example(args.name).rstrip("\n")
    except OSError as exc:
        raise CliError(f"cannot read the sample {args.name}: {exc}", EXIT_INTERNAL) from None


def run(argv: Sequence[str] | None = None) -> str:
    """Parse ``argv``, solve, and return the text to print; raises CliError."""
    parser = build_parser()
    if not (sys.argv[1:] if argv is None else list(argv)):
        return parser.format_help().rstrip("\n")  # a bare `imu-solve`: what it can do
    args = parser.parse_args(argv)
    with logging_to_stderr(args.verbose):
        log.info("%s: %s", args.command, "solving" if hasattr(args, "file") else "running")
        return _command(args)


def _command(args: argparse.Namespace) -> str:
    if args.command == "example":
        return _example(args)
    if args.command == "accuracy":
        return cli_accuracy.run(args)
    if args.command == "dispersion":
        return cli_dispersion.run(args)
    doc = read_input(args.file)
    log.info("read %s", "stdin" if args.file == "-" else args.file)
    started = time.perf_counter()
    out, text = solve(args.command, doc)
    log.info("solved in %.1f ms", 1e3 * (time.perf_counter() - started))
    log.debug("result: %s", json.dumps(out, allow_nan=False))
    return json.dumps(rounded(out), indent=2, allow_nan=False) if args.json else text


def one_line(message: str, prefix: str = f"{PROG}: error: ") -> str:
    """``prefix + message`` as one line of at most LINE_CHARS: whitespace runs become one
    space, control characters are escaped, and a longer line is cut with ``...``."""
    room = LINE_CHARS - len(prefix)
    body = " ".join(message[: 4 * LINE_CHARS].split())  # cut first: the message may be huge
    return prefix + clip(body, room)


def _say(line: str) -> None:
    """Write one line to stderr if there is a stderr that works."""
    try:
        if sys.stderr is not None:  # print(file=None) would write to stdout
            print(line, file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass  # nowhere left to report to; the exit status still tells


def _reason(exc: Exception) -> str:
    return getattr(exc, "strerror", None) or str(exc)


def _silence_stdout() -> None:
    """Point stdout's descriptor at /dev/null, so that the interpreter's final flush of
    what could not be written succeeds instead of printing a second error (the recipe
    of the Python docs for SIGPIPE)."""
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
        os.close(fd)
    except (OSError, ValueError, AttributeError):
        pass


def _write(text: str) -> int:
    """Print ``text`` to stdout; the exit status (0, or EXIT_OUTPUT with one line said)."""
    if sys.stdout is None:  # started with stdout closed (>&-)
        _say(one_line("cannot write the result: stdout is closed"))
        return EXIT_OUTPUT
    try:
        sys.stdout.write(text + "\n")
        sys.stdout.flush()
    except (OSError, ValueError) as exc:  # ValueError: the stream was closed under us
        _silence_stdout()
        _say(one_line(f"cannot write the result to stdout: {_reason(exc)}"))
        return EXIT_OUTPUT
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point; returns the exit status."""
    try:
        # Warnings (numpy's RuntimeWarnings on overflowing input, say) are not for the
        # user: inputs are refused with a message, and results are checked to be finite.
        with signals_raise(), warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            text = run(argv)
    except CliError as exc:  # mid-study (a lost scheduler) the bar's line is still open
        _say(after_bar() + one_line(str(exc)))
        return exc.status
    except KeyboardInterrupt:
        _say(after_bar() + f"{PROG}: interrupted")
        return EXIT_INTERRUPTED
    except Terminated:
        _say(after_bar() + f"{PROG}: terminated")
        return EXIT_TERMINATED
    except MemoryError:
        _say(one_line("out of memory", f"{PROG}: internal error: "))
        return EXIT_INTERNAL
    except Exception as exc:  # a bug of ours: still one line, never a traceback
        _say(one_line(f"{type(exc).__name__}: {exc}", f"{PROG}: internal error: "))
        return EXIT_INTERNAL
    return _write(text)


if __name__ == "__main__":
    sys.exit(main())
