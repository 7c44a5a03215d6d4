"""The "Dispersion of this plan" button's texts: the study's table, its progress (no viser).

The study itself is :mod:`explorer.scenario.study`'s.
"""

from __future__ import annotations

import json

import solver
from solver import ARCSEC, DEG, Dispersion

from ..scenario.study import THRESHOLD_ARCSEC, cli_document

METHOD_NAMES = {
    solver.Method.MODE1: "mode 1",
    solver.Method.MODE2: "mode 2",
    solver.Method.LSQ: "least squares",
    solver.Method.CONVENTIONAL: "conventional",
}


def _arcsec(x: float | None) -> str:
    return "--" if x is None or x != x else f"{x / ARCSEC:.1f}"


def _percent(p: float) -> str:
    """A chance in percent: 2 decimals, or 2 significant digits below 0.1 %."""
    if p != p:
        return "--"
    if p == 0:
        return "0 %"
    return f"{100 * p:.2g} %" if p < 1e-3 else f"{100 * p:.2f} %"


def progress_markdown(done: int, total: int) -> str:
    return f"**Dispersion of this plan:** {done:,} of {total:,} simulated alignments ..."


STOPPED = (
    "**Dispersion of this plan:** stopped, since a control changed. Press the button again "
    "for the study."
)


def markdown(result: Dispersion) -> str:
    """Each method's residual platform error after torquing, its percentiles and the chance
    that it is worse than :data:`THRESHOLD_ARCSEC`, with what the cases drew."""
    problem = result.problem
    if problem.noise == "cdu":
        noise = "CDU quantization"
    else:
        noise = f"Gaussian, sigma {float(problem.noise) / ARCSEC:g} arcsec"
    sigma = problem.misalignment_sigma / DEG
    methods = result.methods
    cells = [m.method for m in methods]
    over = [
        next(e for e in m.exceed if abs(e.threshold / ARCSEC - THRESHOLD_ARCSEC) < 1e-9)
        for m in methods
    ]
    rows = [
        ("RMS", [_arcsec(m.rms) for m in methods]),
        ("predicted", [_arcsec(m.predicted) for m in methods]),
        *(
            (label, [_arcsec(dict(m.percentiles)[key]) for m in methods])
            for label, key in (
                ("median", "p50_arcsec"),
                ("90 % below", "p90_arcsec"),
                ("99 % below", "p99_arcsec"),
                ("99.9 % below", "p999_arcsec"),
            )
        ),
        ("worst", [_arcsec(m.max if m.solved else None) for m in methods]),
        (f"**P(> {THRESHOLD_ARCSEC:g} arcsec)**", [f"**{_percent(e.p)}**" for e in over]),
        (
            "95 % interval",
            [f"{_percent(e.ci95[0])} to {_percent(e.ci95[1])}" for e in over],
        ),
        ("refused", [f"{sum(n for _, n in m.refused):,}" for m in methods]),
    ]
    lines = [
        f"**Dispersion of this plan:** {result.cases:,} simulated alignments (seed "
        f"{result.seed}), each with its own navigation-base misalignment ({sigma[0]:g}, "
        f"{sigma[1]:g}, {sigma[2]:g} deg 1-sigma), LM platform before torquing (within "
        f"+-{problem.lm_platform_offset / DEG:g} deg), reading noise ({noise}), tunnel flex "
        f"({problem.flex_sigma / DEG:g} deg 1-sigma) and error in reading the docking index "
        f"({problem.docking_index / DEG:+.1f} deg, read to {problem.docking_index_sigma / DEG:g} "
        "deg 1-sigma).",
        "",
        "Residual LM platform error after torquing, arcsec:",
        "",
        "| | " + " | ".join(METHOD_NAMES[m] for m in cells) + " |",
        "|:--|" + "--:|" * len(cells),
        *(f"| {label} | " + " | ".join(values) + " |" for label, values in rows),
        "",
        "*Predicted:* the first-order 1-sigma error at the planned attitudes: from the reading "
        "noise alone for the eigen vector methods and least squares (tunnel flex is not in "
        "it"
        + (
            "; nor is the misalignment, which tilts the docked X axis that two attitudes take "
            "as known: hence mode 2's far larger spread"
            if problem.attitudes == 2
            else ""
        )
        + "), and with the misalignment, flex and index's reading for the conventional "
        "transfer.",
        "",
        "The same study from the command line, with this as `plan.json`: "
        f"`imu-solve dispersion plan.json --cases {result.cases}`",
        "",
        "```json\n" + json.dumps(cli_document(problem)) + "\n```",
    ]
    return "\n".join(lines)
