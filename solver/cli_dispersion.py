"""``imu-solve dispersion``: the dispersion study of a plan from the command line.

Its input is the dispersion JSON form (:func:`solver.jsonio.read_dispersion`; the output of
``imu-solve plan --json`` is one), its output the study's JSON (:func:`solver.dispersion.to_json`)
or a display in the CLI's style.  ``--scheduler`` runs the blocks on a Dask cluster, which is
an optional extra: without it the option is refused with the line that installs it.
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import json
import logging
import os
import re
from collections.abc import Iterator
from concurrent.futures import Executor
from typing import Any

from . import cli_base as base
from .dispersion import Dispersion, dispersion, to_json
from .jsonio import clip, read_dispersion
from .problems import DispersionProblem
from .progress import reporter
from .units import ARCSEC, DEG

DEFAULT_CASES = 100_000
MAX_LOCAL_WORKERS = 64
INSTALL = (
    "--scheduler needs dask.distributed: `uv sync --extra cluster` or "
    "`pip install 'imu-alignment[cluster]'`"
)
_ADDRESS = re.compile(r"^(tcp|tls|inproc|ucx|ws|wss)://[^\s/]+$")
_LOCAL = re.compile(r"^local:([0-9]{1,3})$")
CONNECT_SECONDS = 10
log = logging.getLogger(__name__)


def _scheduler(text: str) -> str:
    """The --scheduler ADDRESS: ``tcp://HOST:PORT`` (any Dask protocol) or ``local:N``."""
    local = _LOCAL.match(text)
    if local and 1 <= int(local.group(1)) <= MAX_LOCAL_WORKERS:
        return text
    if not local and _ADDRESS.match(text):
        return text
    raise argparse.ArgumentTypeError(
        f"expected tcp://HOST:PORT of a Dask scheduler or local:N with N from 1 to "
        f"{MAX_LOCAL_WORKERS}, got {clip(repr(text))}"
    )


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
    base.add_output_options(p, quiet=True)
    p.add_argument(
        "file",
        metavar="FILE",
        help="JSON input file, or - for stdin (the output of `plan --json` is one)",
    )
    p.add_argument(
        "--cases",
        type=base.positive_int,
        default=DEFAULT_CASES,
        help=f"Monte Carlo cases, 1 to {base.MAX_CASES:,} (default {DEFAULT_CASES})",
    )
    p.add_argument(
        "--seed", type=base.seed, default=1969, help="random seed, 0 to 2**64 - 1 (default 1969)"
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument(
        "--plot",
        metavar="FILE.png",
        type=base.plot_path,
        help="write the residual distributions to exactly this file (.png, .pdf or .svg)",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        type=_scheduler,
        help="run on a Dask cluster: tcp://HOST:PORT of its scheduler, or local:N to start N "
        "worker processes here (needs the `cluster` extra)",
    )


QUIET_LOGGERS = ("distributed", "asyncio", "tornado")
"""Loggers of Dask's machinery: an interrupt while a cluster starts or stops makes them write
tracebacks of its half-started tasks, and the CLI's contract is one line on stderr."""


@contextlib.contextmanager
def cluster_executor(address: str) -> Iterator[tuple[Executor, int]]:
    """A Dask client's executor for ``address`` and the blocks to keep in flight (two per
    worker thread); ``local:N`` starts a LocalCluster of N single-threaded worker processes,
    which end with it."""
    try:
        import distributed
    except ImportError:
        raise base.CliError(INSTALL, base.EXIT_USAGE) from None
    loggers = [logging.getLogger(name) for name in QUIET_LOGGERS]
    was = [lg.disabled for lg in loggers]
    for lg in loggers:
        lg.disabled = True
    cluster = None
    clean = False
    try:
        local = _LOCAL.match(address)
        try:
            if local:
                cluster = distributed.LocalCluster(
                    n_workers=int(local.group(1)),
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    silence_logs=logging.CRITICAL,
                )
                client = distributed.Client(cluster)
            else:
                client = distributed.Client(address, timeout=CONNECT_SECONDS)
        except OSError as exc:
            raise base.CliError(
                f"cannot reach the Dask scheduler at {clip(address, 80)}: {clip(str(exc), 120)}",
                base.EXIT_USAGE,
            ) from None
        try:
            threads = max(1, sum(client.nthreads().values()))
            yield client.get_executor(), max(8, 2 * threads)
        finally:
            _close(client, cluster)
            cluster = None
        clean = True
    finally:
        if cluster is not None:
            _close(None, cluster)
        if clean:
            for lg, w in zip(loggers, was, strict=True):
                lg.disabled = w
        else:
            # After an interrupt, Dask's own exit hook closes a cluster that was still starting
            # and prints its traceback; the CLI will have said its one line by then.  (atexit
            # runs the last registered first: this before Dask's.)
            atexit.register(_silence_stderr)


def _silence_stderr() -> None:
    with contextlib.suppress(OSError, ValueError):
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, 2)
        os.close(fd)


def _close(client: Any, cluster: Any) -> None:
    """End the client (and a LocalCluster's worker processes) at once: on an interrupt the
    blocks in flight are abandoned, and the processes killed rather than asked."""
    pids = []
    if cluster is not None:
        for nanny in list(cluster.workers.values()):
            proc = getattr(getattr(nanny, "process", None), "process", None)
            pid = getattr(proc, "pid", None)
            if pid is not None:
                pids.append(pid)
    if client is not None:
        with contextlib.suppress(Exception):
            client.close(timeout=2)
    if cluster is not None:
        import signal

        for pid in pids:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
        with contextlib.suppress(Exception):
            cluster.close(timeout=2)


def _p(x: float | None) -> str:
    return "--" if x is None else f"{x:.4g}"


def _a(x: float | None, width: int = 7) -> str:
    return f"{'--':>{width}s}" if x is None else f"{x:{width}.1f}"


def show(out: dict[str, Any], problem: DispersionProblem) -> str:
    """The display of a study: each method's residual statistics and exceedances."""
    mis = " ".join(f"{s / DEG:.3f}" for s in problem.misalignment_sigma)
    noise = (
        "CDU QUANTIZATION"
        if problem.noise == "cdu"
        else f"GAUSSIAN {float(problem.noise) / ARCSEC:g} ARCSEC"
    )
    lines = [
        f"DISPERSION OF A DOCKED ALIGNMENT PLAN  {problem.attitudes} ATTITUDES  "
        f"{out['cases']:,} CASES  SEED {out['seed']}",
        f"  READINGS {noise}   NB MISALIGNMENT 1-SIGMA X Y Z {mis} (DEG)",
        f"  LM PLATFORM OFFSET +-{problem.lm_platform_offset / DEG:g} (DEG, UNIFORM PER AXIS)   "
        f"TUNNEL FLEX 1-SIGMA {problem.flex_sigma / DEG:g} (DEG)",
        f"  DOCKING INDEX {problem.docking_index / DEG:+.2f} DEG READ TO "
        f"{problem.docking_index_sigma / DEG:g} DEG 1-SIGMA (CONVENTIONAL TRANSFER)",
        "RESIDUAL PLATFORM ERROR AFTER TORQUING (ARCSEC)",
        "  METHOD           RMS   PRED    MEAN     P50     P90     P99   P99.9     MAX  REFUSED",
    ]
    for name, m in out["methods"].items():
        refused = sum(m["refused"].values())
        lines.append(
            f"  {name.upper():<12s}{_a(m['rms_arcsec'], 8)}{_a(m['predicted_arcsec'])}"
            f"{_a(m['mean_arcsec'], 8)}{_a(m['p50_arcsec'], 8)}{_a(m['p90_arcsec'], 8)}"
            f"{_a(m['p99_arcsec'], 8)}{_a(m['p999_arcsec'], 8)}{_a(m['max_arcsec'], 8)}"
            f"{refused:>9,d}"
        )
    thresholds = [e["threshold_arcsec"] for e in next(iter(out["methods"].values()))["exceed"]]
    if thresholds:
        lines.append("CHANCE OF A WORSE PLATFORM (95 % WILSON INTERVAL)")
        lines.append(
            "  METHOD        "
            + "".join(f"{'> ' + format(t, 'g') + ' ARCSEC':<28s}" for t in thresholds).rstrip()
        )
        for name, m in out["methods"].items():
            cells = "".join(
                f"{_p(e['p']) + ' [' + _p(e['ci95'][0]) + ', ' + _p(e['ci95'][1]) + ']':<28s}"
                for e in m["exceed"]
            )
            lines.append(f"  {name.upper():<14s}{cells}".rstrip())
    reasons = sorted({r for m in out["methods"].values() for r in m["refused"]})
    if reasons:
        lines.append(
            "  REFUSED BY REASON: "
            + "; ".join(
                f"{name.upper()} " + ", ".join(f"{r} {n:,}" for r, n in m["refused"].items())
                for name, m in out["methods"].items()
                if m["refused"]
            )
        )
    lines.append(
        "  PRED: PREDICTED 1-SIGMA AT THE NOMINAL CASE; PERCENTILES TO 0.6 % (200 BINS A DECADE)"
    )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> str:
    """``imu-solve dispersion``: the text to print; raises base.CliError."""
    if args.plot is not None:
        base.check_writable(args.plot)
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            raise base.CliError(
                base.PLOT_INSTALL,
                base.EXIT_USAGE,
            ) from None
    if args.scheduler is not None:
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise base.CliError(INSTALL, base.EXIT_USAGE) from None
    doc = base.read_input(args.file)
    try:
        problem = read_dispersion(doc)
    except ValueError as exc:
        raise base.CliError(str(exc), base.EXIT_INPUT) from None
    progress = reporter("dispersion", "cases", quiet=args.quiet)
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
        with cluster_executor(args.scheduler) as (executor, depth):
            result = dispersion(
                problem,
                cases=args.cases,
                seed=args.seed,
                executor=executor,
                in_flight=depth,
                progress=progress,
            )
    if args.plot is not None:
        from .dispersion_plot import plot

        try:
            plot(result, args.plot)
        except OSError as exc:
            raise base.CliError(
                f"cannot write {clip(args.plot, 80)}: {exc.strerror or exc}", base.EXIT_OUTPUT
            ) from None
    out = to_json(result)
    return json.dumps(base.rounded(out), indent=2) if args.json else show(out, problem)
