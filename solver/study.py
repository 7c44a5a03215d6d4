"""The accuracy study: Monte Carlo of the simulator, solved, against the predicted error.

Every cell of the study is a set of random docked cases with a fixed geometry:
random CSM and LM platforms, a random start attitude and navigation-base
misalignment, rotations of ``phi`` about inertial axes ``theta`` apart (mode 1;
in mode 2 ``theta`` is the angle between the rotation axis and the docked X
axis, and there is no misalignment, which mode 2 assumes away).  The readings
are quantized to CDU counts or get Gaussian noise; the residual platform error
after torquing is measured against the truth and compared with
:mod:`solver.accuracy`'s prediction.  The conventional transfer is run against
navigation-base misalignment.

Cases are drawn in blocks of :data:`BLOCK` (the draws of :func:`geometry_cases`, in its
order), each block from its own ``SeedSequence(seed).spawn`` child, in the worker that
simulates, solves and measures it (:mod:`solver._pipeline`, component-major, in cache-sized
chunks, on every core); memory stays bounded whatever the number of cases.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from concurrent.futures import Future
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _pipeline
from ._batch import blocks
from .noise import Noise as Noise
from .study_geometry import geometry_cases as geometry_cases
from .study_geometry import rotate_onto as rotate_onto
from .tally import Tally
from .units import ARCSEC, DEG

FloatArray = npt.NDArray[np.float64]

PHI_DEG = (10.0, 30.0, 60.0, 90.0, 150.0)
THETA_DEG = (10.0, 30.0, 60.0, 90.0)
MISALIGNMENT_DEG = (0.0, 0.01, 0.1, 0.3, 1.0, 3.0, 10.0)
BLOCK = 20_000
"""Cases drawn at a time (it fixes the order of the random numbers, so a seed's cases)."""
PREDICTED_SAMPLE = 2_000
"""Cases per cell whose predicted error is computed (it is smooth across a cell)."""


@dataclass(frozen=True)
class Cell:
    """Residual platform error of one geometry, arcsec."""

    phi_deg: float
    theta_deg: float
    rms_arcsec: float
    max_arcsec: float
    predicted_arcsec: float
    cases: int


@dataclass(frozen=True)
class Row:
    """Residual platform error of the conventional transfer at one misalignment, arcsec."""

    misalignment_deg: float
    rms_arcsec: float
    max_arcsec: float
    predicted_arcsec: float
    cases: int


@dataclass(frozen=True)
class Study:
    noise: Noise
    mode1: tuple[Cell, ...]
    mode2: tuple[Cell, ...]
    conventional: tuple[Row, ...]


PROCESS_CASES = 400_000
"""From this many cases on, the study runs its blocks in worker processes (one per core)
instead of threads: starting them costs about half a second, which a study this large
repays (see benchmarks/study_pipeline.py)."""


def _sigma(noise: Noise) -> float:
    return noise.sigma if noise.kind == "gauss" else 0.0


def _submit_docked(
    pipe: _pipeline.Pipeline,
    seed: int,
    first: int,
    cases: int,
    phi_deg: float,
    theta_deg: float,
    mode: int,
    noise: Noise,
) -> tuple[Callable[[], Cell], list[Future[_pipeline.BlockResult]]]:
    """Hand a cell's blocks (numbered from ``first``) to the pipeline, each to be drawn in its
    worker; returns the cell's finisher and the blocks' futures."""
    futures = []
    have = 0
    for j, n in enumerate(blocks(cases, BLOCK)):
        keep = max(0, min(n, PREDICTED_SAMPLE - have))  # the first cases give the prediction
        have += keep
        futures.append(
            pipe.submit(
                _pipeline.seeded_docked_block,
                seed,
                first + j,
                n,
                mode=mode,
                draw_sigma=_sigma(noise),
                phi=phi_deg * DEG,
                theta=theta_deg * DEG,
                quantize=noise.kind == "cdu",
                keep=keep,
                predict_sigma=noise.sigma,
            )
        )

    def finish() -> Cell:
        tally = Tally(())
        pred_sq: list[FloatArray] = []
        for f in futures:
            block = f.result()
            tally.merge(block.tally)  # in block order: the float sums round alike
            if block.predicted_sq is not None:
                pred_sq.append(block.predicted_sq)
        predicted = math.sqrt(float(np.mean(np.concatenate(pred_sq)))) / ARCSEC
        return Cell(phi_deg, theta_deg, tally.rms(), tally.max, predicted, tally.n)

    return finish, futures


def _submit_conventional(
    pipe: _pipeline.Pipeline,
    seed: int,
    first: int,
    cases: int,
    misalignment_deg: float,
    noise: Noise,
) -> tuple[Callable[[], Row], list[Future[_pipeline.BlockResult]]]:
    futures = [
        pipe.submit(
            _pipeline.seeded_conventional_block,
            seed,
            first + j,
            n,
            draw_sigma=_sigma(noise),
            misalignment_deg=misalignment_deg,
            quantize=noise.kind == "cdu",
        )
        for j, n in enumerate(blocks(cases, BLOCK))
    ]

    def finish() -> Row:
        tally = Tally(())
        for f in futures:
            tally.merge(f.result().tally)
        predicted = math.hypot(misalignment_deg * 3600.0, math.sqrt(6.0) * noise.sigma / ARCSEC)
        return Row(misalignment_deg, tally.rms(), tally.max, predicted, tally.n)

    return finish, futures


def docked_cell(
    seed: int, cases: int, phi_deg: float, theta_deg: float, mode: int, noise: Noise
) -> Cell:
    """Monte Carlo of one geometry cell, with the predicted error on a sample of it.

    Block ``j`` holds the cases of :func:`geometry_cases` drawn from
    ``SeedSequence(seed).spawn(...)[j]``, solved with :func:`solver.docked_torquing_angles`'s
    kernel and measured as :func:`solver.platform_error` measures, all in
    :mod:`solver._pipeline`.
    """
    with _pipeline.Pipeline() as pipe:
        return _submit_docked(pipe, seed, 0, cases, phi_deg, theta_deg, mode, noise)[0]()


def conventional_row(seed: int, cases: int, misalignment_deg: float, noise: Noise) -> Row:
    """The conventional transfer's residual at one navigation-base misalignment (blocks
    seeded as in :func:`docked_cell`).

    Predicted: the transfer's error rotation is ``e = SMNB_CSM^T (w_CSM - D^T w_LM)``
    plus the misalignment, with ``w`` each vehicle's NB turn from its reading
    errors; every gimbal axis is a unit vector, so the noise part has RMS
    ``sigma sqrt(6)`` and the two add in quadrature.
    """
    with _pipeline.Pipeline() as pipe:
        return _submit_conventional(pipe, seed, 0, cases, misalignment_deg, noise)[0]()


def run(
    cases: int,
    noise: Noise,
    *,
    seed: int = 1969,
    progress: Callable[[int, int, str], None] | None = None,
) -> Study:
    """The whole study: ``cases`` Monte Carlo cases spread evenly over every cell.

    One pipeline serves every cell.  The blocks are numbered across the cells in order, and
    block ``b`` draws its cases from ``SeedSequence(seed).spawn(...)[b]`` in its worker, so
    a seed gives the same table whatever runs the blocks.
    """
    first = 0
    grid = [(p, t) for p in PHI_DEG for t in THETA_DEG]
    jobs = len(grid) * 2 + len(MISALIGNMENT_DEG)
    per = max(1, cases // jobs)
    pending: list[tuple[tuple[Callable[[], Cell | Row], list[Future[Any]]], list[Cell | Row], str]]
    pending = []
    done = 0

    def settle(wait: bool = False) -> None:
        """Finish the pending jobs whose blocks are all done, in order, ticking the progress
        (all of them with ``wait``).  This thread goes on submitting meanwhile: the pool's
        bound on blocks in flight is what holds it back, so both cores stay busy across cells."""
        nonlocal done
        while pending and (wait or all(f.done() for f in pending[0][0][1])):
            (finish, _), out, what = pending.pop(0)
            out.append(finish())
            done += 1
            if progress is not None:
                progress(done, jobs, what)

    mode1: list[Cell | Row] = []
    mode2: list[Cell | Row] = []
    rows: list[Cell | Row] = []
    with _pipeline.Pipeline(processes=cases >= PROCESS_CASES) as pipe:
        for mode, out in ((1, mode1), (2, mode2)):
            for p, t in grid:
                finish = _submit_docked(pipe, seed, first, per, p, t, mode, noise)
                first += len(finish[1])
                pending.append((finish, out, f"mode {mode}, phi {p:g}, theta {t:g}"))
                settle()
        for m in MISALIGNMENT_DEG:
            row = _submit_conventional(pipe, seed, first, per, m, noise)
            first += len(row[1])
            pending.append((row, rows, f"conventional, misalignment {m:g} deg"))
            settle()
        settle(wait=True)
    return Study(
        noise,
        tuple(x for x in mode1 if isinstance(x, Cell)),
        tuple(x for x in mode2 if isinstance(x, Cell)),
        tuple(x for x in rows if isinstance(x, Row)),
    )


def to_json(study: Study) -> dict[str, list[dict[str, float]]]:
    """The documented JSON form of a study."""

    def cell(c: Cell) -> dict[str, float]:
        return {
            "phi_deg": c.phi_deg,
            "theta_deg": c.theta_deg,
            "rms_arcsec": c.rms_arcsec,
            "max_arcsec": c.max_arcsec,
            "predicted_arcsec": c.predicted_arcsec,
        }

    return {
        "mode1": [cell(c) for c in study.mode1],
        "mode2": [cell(c) for c in study.mode2],
        "conventional": [
            {
                "misalignment_deg": r.misalignment_deg,
                "rms_arcsec": r.rms_arcsec,
                "max_arcsec": r.max_arcsec,
                "predicted_arcsec": r.predicted_arcsec,
            }
            for r in study.conventional
        ],
    }


def table(study: Study) -> str:
    """The study as text tables: observed RMS (predicted) and max, arcsec."""
    lines = [f"RESIDUAL PLATFORM ERROR AFTER TORQUING (ARCSEC)   NOISE: {study.noise.label()}"]
    for name, cells in (
        ("MODE 1 (theta between the eigen axes)", study.mode1),
        ("MODE 2 (theta between the rotation axis and the docked X axis)", study.mode2),
    ):
        lines += ["", name, "  RMS observed / predicted, and max; rows phi, columns theta (deg)"]
        lines.append("  phi\\theta " + "".join(f"{t:>24g}" for t in THETA_DEG))
        for p in PHI_DEG:
            row = [c for c in cells if c.phi_deg == p]
            lines.append(
                f"  {p:>8g} "
                + "".join(
                    f"{c.rms_arcsec:>9.1f} /{c.predicted_arcsec:>7.1f} ({c.max_arcsec:>5.0f})"
                    for c in row
                )
            )
    lines += [
        "",
        "CONVENTIONAL TRANSFER (one attitude, nominal docking assumed)",
        "  misalignment (deg)   RMS observed   predicted        max",
    ]
    for r in study.conventional:
        lines.append(
            f"  {r.misalignment_deg:>18g} {r.rms_arcsec:>14.1f} {r.predicted_arcsec:>11.1f} {r.max_arcsec:>10.1f}"
        )
    return "\n".join(lines)


PLOT_FORMATS = ("png", "pdf", "svg")


def plot(study: Study, path: str) -> None:
    """Heat maps of observed RMS (mode 1, mode 2) and the conventional curve, written to
    exactly ``path``, whose extension (.png, .pdf or .svg) gives the format.

    This and the CLI are the only places that write files.
    """
    fmt = os.path.splitext(path)[1].lower().removeprefix(".")
    if fmt not in PLOT_FORMATS:
        # matplotlib would append ".png" to a name without an extension (so `DIR`
        # became `DIR.png`), and refuse others only after drawing.
        raise ValueError(f"Expected `path` to end in .png, .pdf or .svg, got {path[:80]!r}")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    fig, axs = plt.subplots(1, 3, figsize=(15, 4.6), gridspec_kw={"width_ratios": [1, 1, 1.1]})
    grids = []
    for cells in (study.mode1, study.mode2):
        grids.append(
            np.array(
                [
                    [
                        next(c.rms_arcsec for c in cells if c.phi_deg == p and c.theta_deg == t)
                        for t in THETA_DEG
                    ]
                    for p in PHI_DEG
                ]
            )
        )
    norm = LogNorm(vmin=max(min(g.min() for g in grids), 1e-3), vmax=max(g.max() for g in grids))
    for ax, g, cells, title in zip(
        axs[:2],
        grids,
        (study.mode1, study.mode2),
        ("Mode 1: theta between the eigen axes", "Mode 2: theta to the docked X axis"),
        strict=True,
    ):
        im = ax.imshow(g, norm=norm, cmap="viridis_r", origin="lower", aspect="auto")
        ax.set_xticks(range(len(THETA_DEG)), [f"{t:g}" for t in THETA_DEG])
        ax.set_yticks(range(len(PHI_DEG)), [f"{p:g}" for p in PHI_DEG])
        ax.set_xlabel("theta (deg)")
        ax.set_title(title, fontsize=10)
        for i, p in enumerate(PHI_DEG):
            for j, t in enumerate(THETA_DEG):
                c = next(c for c in cells if c.phi_deg == p and c.theta_deg == t)
                ax.text(
                    j,
                    i,
                    f"{c.rms_arcsec:.0f}\n({c.predicted_arcsec:.0f})",
                    ha="center",
                    va="center",
                    fontsize=8,
                    color="white" if c.rms_arcsec > 100 else "black",
                )
    axs[0].set_ylabel("phi (deg)")
    fig.colorbar(im, ax=axs[:2], label="RMS residual, arcsec (predicted in brackets)")
    ax = axs[2]
    mis = [r.misalignment_deg for r in study.conventional]
    ax.loglog(
        [max(m, 3e-3) for m in mis],
        [r.rms_arcsec for r in study.conventional],
        "o-",
        label="observed RMS",
    )
    ax.loglog(
        [max(m, 3e-3) for m in mis],
        [r.predicted_arcsec for r in study.conventional],
        "k--",
        label="predicted",
    )
    best = min(c.rms_arcsec for c in study.mode1)
    ax.axhline(best, color="tab:green", lw=1, label=f"eigen vector method, best cell ({best:.0f})")
    ax.set_xlabel("navigation-base misalignment (deg; 0 drawn at 0.003)")
    ax.set_ylabel("RMS residual (arcsec)")
    ax.set_title("Conventional transfer", fontsize=10)
    ax.legend(fontsize=8)
    fig.suptitle(
        f"Residual LM platform error after torquing. Noise: {study.noise.label()}", fontsize=11
    )
    fig.savefig(path, format=fmt, dpi=110, bbox_inches="tight")
    plt.close(fig)
