"""``imu-solve dispersion``: the dispersion study of a plan from the command line.

Its input is the dispersion JSON form (:func:`solver.jsonio.read_dispersion`; the output of
``imu-solve plan --json`` is one), its output the study's JSON (:func:`solver.dispersion.to_json`)
or a display in the CLI's style.  ``--scheduler`` runs the blocks on a Dask cluster, which is
an optional extra: without it the option is refused with the line that installs it.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from collections.abc import Callable
from typing import Any

from . import _scheduler
from . import cli_base as base
from .cli_cluster import INSTALL as INSTALL
from .cli_cluster import cluster_executor as cluster_executor
from .cli_options import add_cases, add_output_options, add_plot, add_seed, check_plot, reporter
from .cli_options import write_plot as write_plot
from .cli_signals import EXIT_INPUT, EXIT_UNAVAILABLE, EXIT_USAGE
from .dispersion import Dispersion, dispersion, to_json
from .dispersion_display import RESIDUAL_COLUMNS as RESIDUAL_COLUMNS
from .dispersion_display import show as show
from .jsonio import read_dispersion

DEFAULT_CASES = 100_000
MAX_LOCAL_WORKERS = _scheduler.MAX_LOCAL_WORKERS
log = logging.getLogger(__name__)


def _argument(check: Callable[[str], Any]) -> Callable[[str], Any]:
    """An argparse type from a check that raises ValueError (argparse would print its own
    "invalid value" words for a ValueError, not the check's)."""

    def parse(text: str) -> Any:
        try:
            return check(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = check.__name__
    return parse


_address = _argument(_scheduler.parse_address)
_seconds = _argument(_scheduler.timeout_seconds)


def add_parser(sub: Any) -> None:
    """The ``dispersion`` subcommand and its options."""
    text = (
        "Monte Carlo dispersion of a planned docked alignment: percentiles of the residual "
        "platform error of each method and the chance of exceeding thresholds, on every core "
        "or a Dask cluster"
    )
    p = sub.add_parser(
        "dispersion",
        help=text.split(":")[0],
        description=text,
        epilog=base.epilog(
            "imu-solve example plan | imu-solve plan - --json | imu-solve dispersion -",
            "imu-solve example plan | imu-solve plan - --json | imu-solve dispersion - "
            "--cases 20000 --json",
        ),
        formatter_class=base.HelpFormatter,
    )
    add_output_options(p, quiet=True)
    p.add_argument(
        "file",
        metavar="FILE",
        help="JSON input file, or - for stdin (the output of `plan --json` is one)",
    )
    add_cases(
        p, DEFAULT_CASES, f"Monte Carlo cases, 1 to {base.MAX_CASES:,} (default {DEFAULT_CASES})"
    )
    add_seed(p)
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    add_plot(p, "the residual distributions")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        type=_address,
        help="run on a Dask cluster: tcp://HOST:PORT of its scheduler, or local:N to start N "
        "worker processes here, at most one a core (needs the `cluster` extra)",
    )
    p.add_argument(
        "--scheduler-timeout",
        metavar="SECONDS",
        type=_seconds,
        default=_scheduler.TIMEOUT_SECONDS,
        help="give up (exit 69) on a scheduler that does not answer, or has no worker, for "
        f"this long (default {_scheduler.TIMEOUT_SECONDS:g})",
    )
    p.add_argument(
        "--block-timeout",
        metavar="SECONDS",
        type=_seconds,
        default=_scheduler.BLOCK_TIMEOUT_SECONDS,
        help="give up (exit 69) when no block of 32,768 cases comes back from the cluster for "
        f"this long (default {_scheduler.BLOCK_TIMEOUT_SECONDS:g})",
    )


def run(args: argparse.Namespace) -> str:
    """``imu-solve dispersion``: the text to print; raises base.CliError."""
    started = time.monotonic()  # --scheduler-timeout counts from here, Dask's import included
    check_plot(args.plot)
    if args.scheduler is not None:
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise base.CliError(INSTALL, EXIT_USAGE) from None
    doc = base.read_input(args.file)
    try:
        problem = read_dispersion(doc)
    except ValueError as exc:
        raise base.CliError(str(exc), EXIT_INPUT) from None
    progress = reporter("dispersion", "cases", args.quiet)
    log.info(
        "dispersion: %d attitudes, %s cases, seed %d, on %s",
        problem.attitudes,
        f"{args.cases:,}",
        args.seed,
        "this machine's cores" if args.scheduler is None else args.scheduler,
    )
    result: Dispersion
    if args.scheduler is None:
        result = dispersion(problem, cases=args.cases, seed=args.seed, progress=progress)
    else:
        try:
            with cluster_executor(
                args.scheduler, args.scheduler_timeout, args.block_timeout, started
            ) as (
                executor,
                depth,
            ):
                result = dispersion(
                    problem,
                    cases=args.cases,
                    seed=args.seed,
                    executor=executor,
                    in_flight=depth,
                    progress=progress,
                )
        except _scheduler.SchedulerUnavailable as exc:
            raise base.CliError(str(exc), EXIT_UNAVAILABLE) from None
    if args.plot is not None:
        from .dispersion_plot import plot

        write_plot(plot, result, args.plot)
    out = to_json(result)
    return json.dumps(base.rounded(out), indent=2) if args.json else show(out, problem)
