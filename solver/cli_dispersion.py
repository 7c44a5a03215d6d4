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
import sys
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Executor
from typing import Any

from . import _scheduler
from . import cli_base as base
from .dispersion import Dispersion, dispersion, to_json
from .jsonio import clip, read_dispersion
from .problems import DispersionProblem
from .progress import reporter
from .units import ARCSEC, DEG

DEFAULT_CASES = 100_000
MAX_LOCAL_WORKERS = _scheduler.MAX_LOCAL_WORKERS
INSTALL = (
    "--scheduler needs dask.distributed: `uv sync --extra cluster` or "
    "`pip install 'imu-alignment[cluster]'`"
)
log = logging.getLogger(__name__)
CLOSE_SECONDS = 1.0
"""How long a client's close may wait for its scheduler (one lost or frozen never answers)."""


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


QUIET_LOGGERS = ("distributed", "asyncio", "tornado")
"""Loggers of Dask's machinery: an interrupt while a cluster starts or stops makes them write
tracebacks of its half-started tasks, and the CLI's contract is one line on stderr."""


@contextlib.contextmanager
def cluster_executor(
    address: str,
    timeout: float = _scheduler.TIMEOUT_SECONDS,
    block_timeout: float = _scheduler.BLOCK_TIMEOUT_SECONDS,
    started: float | None = None,
) -> Iterator[tuple[Executor, int]]:
    """A Dask client's executor for ``address``, watched against the deadlines (see
    :mod:`solver._scheduler`), and the blocks to keep in flight (two per worker thread);
    ``local:N`` starts a LocalCluster of N single-threaded worker processes (at most what
    :func:`solver._scheduler.local_workers_cap` allows, said on stderr), which end with it.
    A scheduler that cannot serve raises :class:`solver._scheduler.SchedulerUnavailable`;
    connecting and finding a worker share ``timeout`` from ``started`` (a
    ``time.monotonic()``; default now)."""
    started = time.monotonic() if started is None else started
    try:
        import distributed
    except ImportError:
        raise base.CliError(INSTALL, base.EXIT_USAGE) from None
    # Each of Dask's loggers, children included: a disabled logger still passes its
    # children's records ("distributed.client" logs the traceback of a lost scheduler's
    # reconnection) to its handlers.  Dask makes them as it is imported, above.
    names = {*QUIET_LOGGERS} | {
        name
        for name in list(logging.root.manager.loggerDict)
        if name.split(".")[0] in QUIET_LOGGERS
    }
    loggers = [logging.getLogger(name) for name in sorted(names)]
    was = [lg.disabled for lg in loggers]
    for lg in loggers:
        lg.disabled = True
    cluster = None
    client = None
    clean = False
    try:
        n = _scheduler.local_count(address)
        if n is not None:
            n, note = _scheduler.capped_local_workers(n)
            if note is not None:
                _note(note)
            with _workers_silent():
                cluster = distributed.LocalCluster(
                    n_workers=n,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    # No dashboard, and the HTTP server a scheduler always runs on a free
                    # loopback port (by default it takes 8787, another cluster's port).
                    scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                    silence_logs=logging.CRITICAL,
                )
            client = distributed.Client(cluster, timeout=timeout)
            scheduler = str(cluster.scheduler_address)
        else:
            _scheduler.wait_for_workers(address, timeout, started)
            try:
                client = distributed.Client(address, timeout=timeout)
            except Exception as exc:  # it answered a moment ago
                raise _scheduler.SchedulerUnavailable(
                    f"cannot connect a client to the Dask scheduler at {clip(address, 80)}: "
                    f"{type(exc).__name__}"
                ) from None
            scheduler = address
        watch = _scheduler.Watch(scheduler, timeout, block_timeout)
        threads = max(1, _scheduler.worker_threads(_scheduler.identity(scheduler, timeout)))
        try:
            yield _scheduler.WatchedExecutor(client.get_executor(), watch), max(8, 2 * threads)
        finally:
            _close(client, cluster)
            client = cluster = None
        clean = True
    finally:
        if client is not None or cluster is not None:
            _close(client, cluster)
        if clean:
            for lg, w in zip(loggers, was, strict=True):
                lg.disabled = w
        else:
            # After an interrupt, Dask's own exit hook closes a cluster that was still starting
            # and prints its traceback; the CLI will have said its one line by then.  (atexit
            # runs the last registered first: this before Dask's.)
            atexit.register(_silence_stderr)


def _note(line: str) -> None:
    """One line on stderr that is not an error (the study goes on)."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        sys.stderr.write(f"{base.PROG}: note: {line}\n")
        sys.stderr.flush()


@contextlib.contextmanager
def _workers_silent() -> Iterator[None]:
    """While a LocalCluster starts its worker processes, their stderr (inherited: file
    descriptor 2) is /dev/null, so that a Ctrl-C landing as one starts (it goes to the whole
    process group) cannot make it print ``Fatal Python error: init_sys_streams`` or a
    traceback; this process's own stderr comes back before anything is said."""
    try:
        saved = os.dup(2)
    except OSError:  # no stderr to protect
        yield
        return
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 2)
        os.close(null)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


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
            client.close(timeout=CLOSE_SECONDS)
    if cluster is not None:
        import signal

        for pid in pids:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
        with contextlib.suppress(Exception):
            cluster.close(timeout=CLOSE_SECONDS)


def _p(x: float | None) -> str:
    return "--" if x is None else f"{x:.4g}"


def _a(x: float | None) -> str:
    return "--" if x is None else f"{x:.1f}"


RESIDUAL_COLUMNS = (
    ("RMS", "rms_arcsec"),
    ("PRED", "predicted_arcsec"),
    ("MEAN", "mean_arcsec"),
    ("P50", "p50_arcsec"),
    ("P90", "p90_arcsec"),
    ("P99", "p99_arcsec"),
    ("P99.9", "p999_arcsec"),
    ("MAX", "max_arcsec"),
)
"""The residual table's columns: heading and JSON key."""


def residual_table(out: dict[str, Any]) -> list[str]:
    """The residual table's heading and one row a method, each column right-aligned as wide
    as its widest cell and two spaces from the next, so that no two numbers run together
    (647972.1 is as wide as the old fixed columns were)."""
    names = [name.upper() for name in out["methods"]]
    rows = [
        [_a(m[key]) for _, key in RESIDUAL_COLUMNS] + [f"{sum(m['refused'].values()):,d}"]
        for m in out["methods"].values()
    ]
    heads = [head for head, _ in RESIDUAL_COLUMNS] + ["REFUSED"]
    widths = [max(len(c) for c in col) for col in zip(heads, *rows, strict=True)]
    first = max(len("METHOD"), *map(len, names))

    def line(label: str, cells: list[str]) -> str:
        return f"  {label:<{first}s}" + "".join(
            f"  {c:>{w}s}" for c, w in zip(cells, widths, strict=True)
        )

    return [line("METHOD", heads)] + [line(n, r) for n, r in zip(names, rows, strict=True)]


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
        *residual_table(out),
    ]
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
    started = time.monotonic()  # --scheduler-timeout counts from here, Dask's import included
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
            raise base.CliError(str(exc), base.EXIT_UNAVAILABLE) from None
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
