"""``imu-solve accuracy``: the Monte Carlo accuracy study (:mod:`solver.study`) from the
command line, as a table, JSON, or heat maps."""

from __future__ import annotations

import argparse
import json
from typing import Any

from .cli_base import MAX_CASES, MAX_SIGMA_ARCSEC, MIN_SIGMA_ARCSEC, CliError, rounded
from .cli_options import (
    add_cases,
    add_output_options,
    add_plot,
    add_seed,
    check_plot,
    reporter,
    write_plot,
)
from .cli_signals import EXIT_USAGE
from .echo import clip
from .units import ARCSEC

DESCRIPTION = (
    "Monte Carlo accuracy study: residual platform error over phi x theta (modes 1 and 2) "
    "and of the conventional transfer against misalignment, with the predicted error"
)


def add_parser(sub: Any, **kwargs: Any) -> None:
    """The ``accuracy`` subcommand and its options (``kwargs``: its epilog and formatter)."""
    acc = sub.add_parser(
        "accuracy", help=DESCRIPTION.split(":")[0], description=DESCRIPTION, **kwargs
    )
    add_cases(
        acc,
        50_000,
        f"Monte Carlo cases in all, spread over the cells, 1 to {MAX_CASES:,} (default 50000)",
    )
    acc.add_argument(
        "--noise",
        default="cdu",
        metavar="cdu|gauss:SIGMA_ARCSEC",
        help="reading noise: CDU quantization (default) or Gaussian with sigma in arcsec",
    )
    add_plot(acc, "heat maps of the table")
    add_seed(acc)
    acc.add_argument("--json", action="store_true", help="print the table as JSON")
    add_output_options(acc, quiet=True)


def run(args: argparse.Namespace) -> str:
    """``imu-solve accuracy``: the text to print; raises CliError."""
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
    check_plot(args.plot)
    result = study.run(
        args.cases, noise, seed=args.seed, progress=reporter("accuracy", "cells", args.quiet)
    )
    write_plot(study.plot, result, args.plot)
    if args.json:
        return json.dumps(rounded(study.to_json(result)), indent=2)
    return study.table(result)
