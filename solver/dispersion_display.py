"""The display ``imu-solve dispersion`` prints of a study: each method's residual statistics
and exceedances, from the numbers of its JSON output (:func:`solver.dispersion.to_json`,
their one home: the percentiles and intervals the display shows are the JSON's)."""

from __future__ import annotations

from typing import Any

from .dispersion import Dispersion, to_json
from .noise import Noise
from .problems import DispersionProblem
from .units import ARCSEC, DEG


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
    reading = Noise.of(problem.noise)
    noise = (
        "CDU QUANTIZATION"
        if reading.kind == "cdu"
        else f"GAUSSIAN {reading.sigma / ARCSEC:g} ARCSEC"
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


def show_dispersion(result: Dispersion) -> str:
    """The display of the study ``result``."""
    return show(to_json(result), result.problem)
