"""``imu-solve dispersion --plot``: each method's residual distribution on log axes.

Drawn from the tallies' bins (nothing else is kept of the cases): the fraction of the solved
cases per bin, ten bins merged into one point (20 per decade) so that a small study's curve
is not noise, with the thresholds as vertical lines.  Like :func:`solver.study.plot`, this and
the CLI are the only places that write files.
"""

from __future__ import annotations

import os

import numpy as np

from .dispersion import Dispersion
from .study import PLOT_FORMATS
from .tally import BINS, BINS_PER_DECADE, LOW_ARCSEC
from .units import ARCSEC

MERGE = 10
"""Bins drawn as one point."""


def plot(result: Dispersion, path: str) -> None:
    """The methods' residual distributions, written to exactly ``path`` (.png, .pdf, .svg)."""
    fmt = os.path.splitext(path)[1].lower().removeprefix(".")
    if fmt not in PLOT_FORMATS:
        raise ValueError(f"Expected `path` to end in .png, .pdf or .svg, got {path[:80]!r}")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 5))
    inner = (BINS - 2) // MERGE
    edges = LOW_ARCSEC * 10.0 ** (np.arange(inner + 1) * MERGE / BINS_PER_DECADE)
    centres = np.sqrt(edges[:-1] * edges[1:])
    lo_all, hi_all = [], []
    for m in result.methods:
        t = m.tally
        if t.n == 0:
            continue
        merged = t.counts[1 : 1 + inner * MERGE].reshape(inner, MERGE).sum(axis=1)
        frac = merged / t.n
        shown = frac > 0
        ax.step(
            centres[shown],
            frac[shown],
            where="mid",
            label=f"{m.method.value}: RMS {m.rms / ARCSEC:.1f}, 99.9 % below "
            f"{dict(m.percentiles)['p999_arcsec'] / ARCSEC:.1f} arcsec",
        )
        lo_all.append(centres[shown].min())
        hi_all.append(centres[shown].max())
    for thr in result.problem.thresholds:
        ax.axvline(thr / ARCSEC, color="0.3", ls="--", lw=1)
        ax.text(
            thr / ARCSEC,
            1.02,
            f"{thr / ARCSEC:g}\u2033",
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=9,
            color="0.3",
        )
    ax.set_xscale("log")
    ax.set_yscale("log")
    if lo_all:
        ax.set_xlim(
            min(lo_all) / 1.5,
            max(max(hi_all), *(t / ARCSEC for t in result.problem.thresholds)) * 1.5,
        )
    ax.set_xlabel("residual LM platform error after torquing (arcsec)")
    ax.set_ylabel(f"fraction of solved cases per 1/{BINS_PER_DECADE // MERGE} decade")
    ax.set_title(
        f"Dispersion of the plan: {result.cases:,} cases, seed {result.seed}; dashed: thresholds",
        fontsize=10,
        pad=18,
    )
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.savefig(path, format=fmt, dpi=110, bbox_inches="tight")
    plt.close(fig)
