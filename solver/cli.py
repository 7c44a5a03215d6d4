"""``imu-solve``: the solvers from the command line, on JSON files in degrees.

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
import contextlib
import json
import logging
import os
import signal
import sys
import threading
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from types import FrameType
from typing import Any, NoReturn

import numpy as np
import numpy.typing as npt

from . import __version__, progress
from .cli_base import (
    EXIT_DEGENERATE,
    EXIT_INPUT,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OUTPUT,
    EXIT_TERMINATED,
    EXIT_USAGE,
    LINE_CHARS,
    MAX_CASES,
    MAX_INPUT_BYTES,
    MAX_SIGMA_ARCSEC,
    MIN_SIGMA_ARCSEC,
    PLOT_INSTALL,
    PROG,
    CliError,
    HelpFormatter,
    add_output_options,
    epilog,
    logging_to_stderr,
    rounded,
)
from .cli_base import EXIT_UNAVAILABLE as EXIT_UNAVAILABLE  # for callers of main(), as the others
from .cli_base import check_writable as _check_writable
from .cli_base import decode as decode
from .cli_base import plot_path as _plot_path
from .cli_base import positive_int as _positive_int
from .cli_base import read_input as _read
from .cli_base import seed as _seed
from .echo import clip
from .errors import DegenerateGeometryError
from .examples import BY_NAME
from .examples import listing as example_listing
from .examples import read as read_example
from .jsonio import (
    GimbalOrder,
    docked_output,
    in_json_words,
    lsq_output,
    plan_output,
    read_docked,
    read_options,
    read_plan,
    read_stars,
    read_transfer,
    stars_output,
    torquing_output,
    transfer_output,
)
from .least_squares import LeastSquaresSolution
from .planner import ManeuverPlan, PlanMode
from .problems import DockedProblem, LeastSquaresProblem, compare_conventional
from .units import ARCSEC, DEG

log = logging.getLogger(__name__)


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that the study's workers are ended on the way
    out (not an Exception: no ``except Exception`` on the way may swallow it)."""


RETRY_SECONDS = 0.02
"""How soon a signal that arrived inside a finalizer is raised again."""

_pending: list[type[BaseException]] = []


def _raise_outside_finalizers(exc_type: type[BaseException], frame: FrameType | None) -> None:
    """Raise ``exc_type`` in the main thread, but never inside a ``__del__``.

    Python prints and drops an exception raised in a finalizer ("Exception ignored in"), and
    the CLI would go on waiting: a Ctrl-C landing in dask.distributed's ``Future.__del__``,
    which runs each time a finished block is freed, left a cluster study running.  There the
    signal is kept and raised again :data:`RETRY_SECONDS` later, by a SIGALRM.
    """
    f = frame if hasattr(signal, "setitimer") else None  # no timers on Windows
    while f is not None:
        if f.f_code.co_name == "__del__":
            _pending[:] = [exc_type]
            signal.setitimer(signal.ITIMER_REAL, RETRY_SECONDS)
            return
        f = f.f_back
    _pending.clear()
    raise exc_type


def _on_signal(signum: int, frame: FrameType | None) -> None:
    if signum == getattr(signal, "SIGALRM", None):
        if _pending:
            _raise_outside_finalizers(_pending[0], frame)
        return
    _raise_outside_finalizers(KeyboardInterrupt if signum == signal.SIGINT else Terminated, frame)


@contextlib.contextmanager
def signals_raise() -> Iterator[None]:
    """While solving, SIGINT raises KeyboardInterrupt and SIGTERM :class:`Terminated`, both
    outside finalizers (see :func:`_raise_outside_finalizers`; only the main thread can set
    handlers)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    timers = hasattr(signal, "setitimer")
    watched = (signal.SIGINT, signal.SIGTERM) + ((signal.SIGALRM,) if timers else ())
    previous = [signal.signal(s, _on_signal) for s in watched]
    try:
        yield
    finally:
        if timers:
            signal.setitimer(signal.ITIMER_REAL, 0)
        _pending.clear()
        for s, handler in zip(watched, previous, strict=True):
            signal.signal(s, handler)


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


def _signed(x: float) -> str:
    return f"{round(x, 5) + 0.0:+11.5f}"  # + 0.0 turns -0.0 into 0.0


def warning_lines(warnings: Sequence[str]) -> list[str]:
    if not warnings:
        return ["  WARNINGS   NONE"]
    return ["  WARNINGS"] + [f"   - {w}" for w in warnings]


def torquing_lines(t: dict[str, float]) -> list[str]:
    return [
        "  GYRO          TORQUING ANGLE (DEG)",
        f"  X   OT       {_signed(t['x'])}",
        f"  Y   IN       {_signed(t['y'])}",
        f"  Z   MI       {_signed(t['z'])}",
        "  TORQUE ORDER Y (IN), Z (MI), X (OT)",
    ]


def _conventional_lines(conv: dict[str, Any], docking_index_deg: float) -> list[str]:
    diff = conv["difference_arcsec"]
    return [
        "CONVENTIONAL TRANSFER FROM ATTITUDE 1  (NOMINAL DOCKING ASSUMED)",
        f"  DOCKING INDEX {docking_index_deg:+7.2f} DEG (AS READ IN THE TUNNEL)",
        *torquing_lines(conv["torquing_deg"]),
        f"  EIGEN MINUS CONVENTIONAL {diff:9.1f} ARCSEC  ({diff / 3600:.4f} DEG)",
        "  (A DIFFERENCE BEYOND THE PREDICTED ERROR IS NAVIGATION-BASE MISALIGNMENT",
        "   OR A WRONG DOCKING INDEX: THE EIGEN VECTOR METHOD DOES NOT ASSUME EITHER)",
        *warning_lines(conv["warnings"]),
    ]


def show_docked(
    out: dict[str, Any],
    mode: int,
    predicted_arcsec: float | None = None,
    docking_index_deg: float | None = None,
) -> str:
    """The RTCC-style display of a docked solution, with the conventional one if given."""
    phi2 = "  ----  " if out["phi2_deg"] is None else f"{out['phi2_deg']:9.4f}"
    lines = [
        f"LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  MODE {mode}",
        *torquing_lines(out["torquing_deg"]),
        f"  PHI1 {out['phi1_deg']:9.4f}   PHI2 {phi2}   THETA {out['theta_deg']:9.4f}   (DEG)",
        *(
            [
                f"  PREDICTED 1-SIGMA PLATFORM ERROR {predicted_arcsec:7.1f} ARCSEC (CDU-QUANTIZED READINGS)"
            ]
            if predicted_arcsec is not None
            else []
        ),
        *warning_lines(out["warnings"]),
    ]
    if "conventional" in out and docking_index_deg is not None:
        lines += _conventional_lines(out["conventional"], docking_index_deg)
    return "\n".join(lines)


def show_stars(out: dict[str, Any]) -> str:
    """The display of a two-star solution."""
    diff = round(out["star_angle_present_deg"] - out["star_angle_reference_deg"], 4) + 0.0
    lines = [
        "IMU FINE ALIGNMENT GYRO TORQUING ANGLES  TWO STARS",
        *torquing_lines(out["torquing_deg"]),
        f"  STAR ANGLE  SIGHTED {out['star_angle_present_deg']:9.4f}   CATALOG "
        f"{out['star_angle_reference_deg']:9.4f}   DIFFERENCE {diff:+8.4f}   (DEG)",
        *warning_lines(out["warnings"]),
    ]
    return "\n".join(lines)


_N20_ROWS = {"OGA": "R1 OGA (ROLL) ", "IGA": "R2 IGA (PITCH)", "MGA": "R3 MGA (YAW)  "}


def show_transfer(
    out: dict[str, Any],
    docking_index_deg: float,
    order: GimbalOrder = GimbalOrder.IGA_MGA_OGA,
) -> str:
    """The display of the predicted LM gimbal angles, and of the torquing angles if given."""
    lines = [
        "LM GIMBAL ANGLES  CONVENTIONAL DOCKED TRANSFER (NOMINAL DOCKING)",
        f"  DOCKING INDEX {docking_index_deg:+7.2f} DEG (AS READ IN THE TUNNEL)",
        "  GIMBAL        ANGLE (DEG)",
    ]
    for name, value in zip(order.labels(), out["lm_gimbals_deg"], strict=True):
        if order is GimbalOrder.N20:  # as the DSKY shows them, 0 to 360
            lines.append(f"  {_N20_ROWS[name]}  {value:10.2f}")
        else:
            lines.append(
                f"  {name:<12s} {value:+11.5f}" if name == "MGA" else f"  {name:<12s} {value:11.5f}"
            )
    if "torquing_deg" in out:
        lines += [
            "LM IMU TORQUING ANGLES  DOCKED  CONVENTIONAL TRANSFER",
            *torquing_lines(out["torquing_deg"]),
        ]
        lines += warning_lines(out["warnings"])
    return "\n".join(lines)


def show_docked_lsq(
    out: dict[str, Any], sol: LeastSquaresSolution, docking_index_deg: float | None = None
) -> str:
    """The RTCC-style display of a least-squares docked solution: each observation with its
    rotation angle and the weight it got."""
    phis = out["phi_deg"]
    weights = [float(w) for w in sol.weights]
    lines = [
        f"LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  LEAST SQUARES  "
        f"{len(phis) + 1} ATTITUDES",
        *torquing_lines(out["torquing_deg"]),
        "  OBSERVATION          PHI (DEG)   WEIGHT",
        *(
            f"  EIGEN AXIS {j + 1}  {j + 1}-{j + 2}  {phi:9.4f}   {w:6.3f}"
            for j, (phi, w) in enumerate(zip(phis, weights, strict=False))
        ),
        *(
            f"  X AXIS  ATT {a}       {'----':>9s}   {w:6.3f}"
            for a, w in zip(sol.x_axis_attitudes, weights[len(phis) :], strict=True)
        ),
        f"  SPREAD THETA {float(sol.theta) / DEG:9.4f} (DEG)",
        f"  PREDICTED 1-SIGMA PLATFORM ERROR {out['predicted_error_arcsec']:7.1f} ARCSEC "
        "(CDU-QUANTIZED READINGS)",
        *warning_lines(out["warnings"]),
    ]
    if "conventional" in out and docking_index_deg is not None:
        lines += _conventional_lines(out["conventional"], docking_index_deg)
    return "\n".join(lines)


def _conventional(
    problem: DockedProblem | LeastSquaresProblem, docking_index: float, eigen: npt.ArrayLike
) -> dict[str, Any]:
    """The conventional transfer from attitude 1's pair, beside an eigen solution: the
    comparison the explorer shows (:func:`solver.problems.compare_conventional`)."""
    comparison = compare_conventional(problem, eigen, docking_index)
    return {
        "torquing_deg": torquing_output(comparison.conventional.torquing),
        "difference_arcsec": comparison.difference / ARCSEC,
        "warnings": list(comparison.conventional.warnings),
    }


def _docked(doc: Any) -> tuple[dict[str, Any], str]:
    problem = read_docked(doc)
    index = problem.docking_index
    index_deg = None if index is None else index / DEG
    if isinstance(problem, LeastSquaresProblem):
        lsq = problem.solve()
        out = lsq_output(lsq)
        if index is not None:
            out["conventional"] = _conventional(problem, index, lsq.torquing)
        return out, show_docked_lsq(out, lsq, index_deg)
    sol = problem.solve()
    out = docked_output(sol)
    if index is not None:
        out["conventional"] = _conventional(problem, index, sol.torquing)
    predicted = problem.predicted()
    return out, show_docked(out, problem.mode, float(predicted.total) / ARCSEC, index_deg)


def _stars(doc: Any) -> tuple[dict[str, Any], str]:
    out = stars_output(read_stars(doc).solve())
    return out, show_stars(out)


def _transfer(doc: Any) -> tuple[dict[str, Any], str]:
    problem = read_transfer(doc)
    order = read_options(doc).gimbal_order
    torquing = None
    warnings: list[str] = []
    if problem.lm_gimbals is not None:
        # The LM platform goes to the one the predicted angles assume: refsmmat_lm (or common).
        sol = problem.solve()
        torquing, warnings = sol.torquing, list(sol.warnings)
    out = transfer_output(problem.lm_gimbals_predicted(), torquing, order)
    if problem.lm_gimbals is not None:
        out["warnings"] = warnings
    return out, show_transfer(out, problem.docking_index / DEG, order)


def show_plan(out: dict[str, Any], plan: ManeuverPlan) -> str:
    """The RTCC-style display of a maneuver plan: the attitudes to fly (CSM gimbal angles),
    the LM angles to expect there, and each maneuver's single-axis rotation."""
    method = "LEAST SQUARES" if plan.mode is PlanMode.LSQ else f"MODE {plan.mode.value}"
    k = len(out["csm_gimbals_deg"])
    lines = [
        f"DOCKED ALIGNMENT MANEUVER PLAN  EIGEN VECTOR METHOD  {method}  {k} ATTITUDES",
        "  ATT   CSM IGA   CSM MGA   CSM OGA     LM IGA    LM MGA    LM OGA   (DEG)",
    ]
    for j, (c, m) in enumerate(zip(out["csm_gimbals_deg"], out["lm_gimbals_deg"], strict=True)):
        lines.append(
            f"  {j + 1:3d}  {c[0]:8.2f}  {c[1]:+8.2f}  {c[2]:8.2f}   {m[0]:8.2f}  {m[1]:+8.2f}  "
            f"{m[2]:8.2f}"
        )
    lines.append("  MANEUVER   ROTATION (DEG)   AXIS IN CSM PLATFORM (X, Y, Z)")
    for j, (phi, axis) in enumerate(zip(out["phi_deg"], plan.axes, strict=True)):
        x, y, z = (round(float(a), 4) + 0.0 for a in axis)
        lines.append(f"  {j + 1} TO {j + 2}     {phi:9.2f}        {x:+7.4f} {y:+7.4f} {z:+7.4f}")
    theta_note = {
        PlanMode.MODE_1: "BETWEEN THE EIGEN AXES",
        PlanMode.MODE_2: "ROTATION AXIS TO DOCKED X AXIS",
        PlanMode.LSQ: "SPREAD OF THE AXES",
    }[plan.mode]
    lines += [
        f"  THETA {out['theta_deg']:7.2f} (DEG, {theta_note})",
        f"  MAX |MGA| ALONG THE MANEUVERS {out['max_mga_deg']:6.2f} (DEG, LIMIT "
        f"{plan.max_mga_limit / DEG:.2f}, BOTH IMUS)",
        f"  PREDICTED 1-SIGMA PLATFORM ERROR {out['predicted_error_arcsec']:7.1f} ARCSEC "
        "(CDU-QUANTIZED READINGS)",
        "  MANEUVER EACH STEP ABOUT ONE AXIS; READ BOTH IMUS AT EVERY ATTITUDE, 1 FIRST"
        + ("; X AXIS AT ATT 1" if plan.mode is PlanMode.MODE_2 else ""),
    ]
    return "\n".join(lines)


def _plan(doc: Any) -> tuple[dict[str, Any], str]:
    plan = read_plan(doc).solve()
    out = plan_output(plan)
    return out, show_plan(out, plan)


COMMANDS: dict[str, tuple[Callable[[Any], tuple[dict[str, Any], str]], str]] = {
    "docked": (
        _docked,
        "LM torquing angles from docked CSM and LM readings (1969 eigen vector method)",
    ),
    "stars": (_stars, "torquing angles from two star sightings (1972 Shuttle fine alignment)"),
    "transfer": (_transfer, "LM gimbal angles predicted from CSM gimbal angles (nominal docking)"),
    "plan": (
        _plan,
        "the docked attitudes to fly for the smallest predicted error, |MGA| within a limit",
    ),
}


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
    text = "Monte Carlo accuracy study: residual platform error over phi x theta (modes 1 and 2) and of the conventional transfer against misalignment, with the predicted error"
    acc = sub.add_parser(
        "accuracy",
        help=text.split(":")[0],
        description=text,
        epilog=epilog(*EXAMPLE_COMMANDS["accuracy"]),
        formatter_class=HelpFormatter,
    )
    acc.add_argument(
        "--cases",
        type=_positive_int,
        default=50_000,
        help=f"Monte Carlo cases in all, spread over the cells, 1 to {MAX_CASES:,} (default 50000)",
    )
    acc.add_argument(
        "--noise",
        default="cdu",
        metavar="cdu|gauss:SIGMA_ARCSEC",
        help="reading noise: CDU quantization (default) or Gaussian with sigma in arcsec",
    )
    acc.add_argument(
        "--plot",
        metavar="FILE.png",
        type=_plot_path,
        help="write heat maps of the table to exactly this file (.png, .pdf or .svg)",
    )
    acc.add_argument(
        "--seed", type=_seed, default=1969, help="random seed, 0 to 2**64 - 1 (default 1969)"
    )
    acc.add_argument("--json", action="store_true", help="print the table as JSON")
    add_output_options(acc, quiet=True)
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
    from . import cli_dispersion

    cli_dispersion.add_parser(sub)
    return parser


def _accuracy(args: argparse.Namespace) -> str:
    from . import study

    try:
        noise = study.Noise.parse(args.noise)
        ok = noise.kind != "gauss" or MIN_SIGMA_ARCSEC <= noise.sigma / ARCSEC <= MAX_SIGMA_ARCSEC
    except ValueError:
        ok = False
    if not ok:
        raise CliError(
            "--noise: Expected the noise to be 'cdu' or 'gauss:SIGMA_ARCSEC' with SIGMA_ARCSEC "
            f"from {MIN_SIGMA_ARCSEC:g} to {MAX_SIGMA_ARCSEC:g} (one degree), "
            f"got {clip(repr(args.noise))}",
            EXIT_USAGE,
        )
    if args.plot is not None:
        _check_writable(args.plot)
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            raise CliError(
                PLOT_INSTALL,
                EXIT_USAGE,
            ) from None
    result = study.run(
        args.cases,
        noise,
        seed=args.seed,
        progress=progress.reporter("accuracy", "cells", quiet=args.quiet),
    )
    if args.plot is not None:
        try:
            study.plot(result, args.plot)
        except OSError as exc:  # it could be created before the study: the disk filled, say
            raise CliError(
                f"cannot write {clip(args.plot, 80)}: {exc.strerror or exc}", EXIT_OUTPUT
            ) from None
    if args.json:
        return json.dumps(rounded(study.to_json(result)), indent=2)
    return study.table(result)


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
        return _accuracy(args)
    if args.command == "dispersion":
        from . import cli_dispersion

        return cli_dispersion.run(args)
    doc = _read(args.file)
    log.info("read %s", "stdin" if args.file == "-" else args.file)
    started = time.perf_counter()
    out, text = solve(args.command, doc)
    log.info("solved in %.1f ms", 1e3 * (time.perf_counter() - started))
    log.debug("result: %s", json.dumps(out, allow_nan=False))
    return json.dumps(rounded(out), indent=2, allow_nan=False) if args.json else text


def solve(command: str, doc: Any) -> tuple[dict[str, Any], str]:
    """The output object and display of ``command`` (``"docked"``, ...) on the decoded
    input ``doc``; raises CliError with the message ``imu-solve`` prints."""
    try:
        out, text = COMMANDS[command][0](doc)
    except DegenerateGeometryError as exc:
        raise CliError(f"degenerate geometry: {exc}", EXIT_DEGENERATE) from None
    except OverflowError:
        raise CliError(_TOO_LARGE, EXIT_INPUT) from None
    except ValueError as exc:
        raise CliError(in_json_words(str(exc)), EXIT_INPUT) from None
    try:  # a number that overflowed on the way must not print as NaN or Infinity
        json.dumps(out, allow_nan=False)
    except ValueError:
        raise CliError(_TOO_LARGE, EXIT_INPUT) from None
    return out, text


_TOO_LARGE = "the input's numbers are too large to compute with: the result is not finite"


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


def _after_bar() -> str:
    """A newline if a progress bar's line is unfinished (the interrupt's line starts anew),
    and the bar left as it is, never drawn again."""
    was_open = progress.open_bars()
    progress.abandon()
    return "\n" if was_open else ""


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point; returns the exit status."""
    try:
        # Warnings (numpy's RuntimeWarnings on overflowing input, say) are not for the
        # user: inputs are refused with a message, and results are checked to be finite.
        with signals_raise(), warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            text = run(argv)
    except CliError as exc:  # mid-study (a lost scheduler) the bar's line is still open
        _say(_after_bar() + one_line(str(exc)))
        return exc.status
    except KeyboardInterrupt:
        _say(_after_bar() + f"{PROG}: interrupted")
        return EXIT_INTERRUPTED
    except Terminated:
        _say(_after_bar() + f"{PROG}: terminated")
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
