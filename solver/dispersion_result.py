"""The result of a dispersion study (:func:`solver.dispersion`): each method's residual
statistics, exceedances and refusals, and the documented JSON form of them in arcsec."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .problems import DispersionProblem, Method
from .tally import Tally
from .units import ARCSEC

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]


PERCENTILES = (("p50_arcsec", 500), ("p90_arcsec", 900), ("p99_arcsec", 990), ("p999_arcsec", 999))
"""The percentiles reported, in thousandths."""


@dataclass(frozen=True)
class Exceedance:
    threshold: float
    """Radians."""
    p: float
    ci95: tuple[float, float]
    """Wilson score interval."""


@dataclass(frozen=True)
class MethodDispersion:
    """One method's residual platform error over the cases it solved (radians), read from
    its tally, and its refusals."""

    method: Method
    solved: int
    rms: float
    mean: float
    percentiles: tuple[tuple[str, float], ...]
    max: float
    exceed: tuple[Exceedance, ...]
    predicted: float | None
    refused: tuple[tuple[str, int], ...]
    tally: Tally


@dataclass(frozen=True)
class Dispersion:
    """A study's result: the cases, the seed and each method's dispersion.

    Attributes
    ----------
    problem : DispersionProblem
        The study's problem, as given.
    cases : int
        The number of Monte Carlo cases run.
    seed : int
        The seed the cases were drawn from (the same seed gives the same result to the last
        bit, wherever the blocks ran).
    methods : tuple of MethodDispersion
        Each method's residual platform error after torquing (radians) over the cases it
        solved, its percentiles, its chance of exceeding each threshold (with its 95 % Wilson
        interval), its first-order prediction at the nominal case and its refusals by reason,
        in the order of ``problem.chosen_methods()``.

    Methods
    -------
    to_json()
        The documented JSON form, in arcsec (what ``imu-solve dispersion --json`` prints).

    See Also
    --------
    dispersion : The function that runs a study.

    Examples
    --------
    >>> import numpy as np
    >>> from solver import ARCSEC, DEG, DispersionProblem, dispersion
    >>> plan = np.array([[20, 10, 30], [110, 10, 30], [20, 10, 120]]) * DEG
    >>> study = dispersion(DispersionProblem(plan), cases=4_000, seed=7)
    >>> study.cases, study.seed, [m.method.value for m in study.methods]
    (4000, 7, ['mode1', 'lsq', 'conventional'])
    >>> conventional = study.methods[-1]  # off by the 0.1 deg-per-axis misalignment
    >>> bool(conventional.rms / ARCSEC > 500)
    True
    """

    problem: DispersionProblem
    cases: int
    seed: int
    methods: tuple[MethodDispersion, ...]

    def to_json(self) -> dict[str, Any]:
        """The documented JSON form of the study (arcsec): :func:`to_json` of this module,
        as a method because ``solver.dispersion`` is the function, not this module."""
        return to_json(self)


def arcsec_or_none(x: float | None) -> float | None:
    return None if x is None or math.isnan(x) else x / ARCSEC


def to_json(result: Dispersion) -> dict[str, Any]:
    """The documented JSON form of a study (arcsec)."""
    methods: dict[str, Any] = {}
    for m in result.methods:
        out: dict[str, Any] = {
            "solved": m.solved,
            "rms_arcsec": arcsec_or_none(m.rms),
            "mean_arcsec": arcsec_or_none(m.mean),
            **{name: arcsec_or_none(v) for name, v in m.percentiles},
            "max_arcsec": arcsec_or_none(m.max) if m.solved else None,
            "exceed": [
                {
                    "threshold_arcsec": e.threshold / ARCSEC,
                    "p": None if math.isnan(e.p) else e.p,
                    "ci95": list(e.ci95),
                }
                for e in m.exceed
            ],
            "predicted_arcsec": arcsec_or_none(m.predicted),
            "refused": dict(m.refused),
        }
        methods[m.method.value] = out
    return {"cases": result.cases, "seed": result.seed, "methods": methods}
