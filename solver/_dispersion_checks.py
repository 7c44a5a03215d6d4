"""The checks of a :class:`solver.problems.DispersionProblem`, run when one is made.

Every field is checked and normalized there (arrays of float64, a tuple of methods, +0.0
for -0.0), so that a problem that exists is one the study can run, and anything else is a
ValueError that names the field, says what it expects and shows what came: never a
TypeError, an OverflowError, a numpy message or a warning.  ``bool`` is not a number here
and complex is refused.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .checks import angle_array, check_choice, check_real
from .echo import shown
from .noise import Noise
from .policy import noise_sigma
from .units import ARCSEC, DEG

MAX_K = 6
"""Most attitudes a study flies (the planner's most, for least squares)."""
SIGMA_MAX = 10 * DEG
"""Largest misalignment, flex and index-reading sigma (radians)."""
OFFSET_MAX = math.pi
"""Largest LM platform offset per axis (radians)."""
MIN_THRESHOLD = 1e-6 * ARCSEC
"""Smallest threshold (radians): a micro-arcsecond, the tally's finest bin edge; below it a
threshold in arcsec would not survive its conversion to radians (5e-324 arcsec is 0)."""
MAX_THRESHOLDS = 20


def _fix(problem: Any, name: str, value: object) -> None:
    object.__setattr__(problem, name, value)  # frozen: set once, while it is made


def _sigmas(name: str, value: object, top: float) -> float:
    what = f"a finite sigma from 0 to {top / DEG:g} deg, in radians"
    return check_real(name, value, what, 0.0, top) + 0.0  # -0.0 is 0


def check_dispersion_problem(problem: Any, method: type[enum.Enum]) -> None:
    """Check and normalize every field of ``problem`` (a DispersionProblem whose methods are
    members of ``method``, :class:`solver.problems.Method`: passed in, as this module is a
    layer below the problems) in place (see the module)."""
    Method: Any = method  # the class, named as where it lives

    form = f"1 to {MAX_K} attitudes x (IGA, MGA, OGA) in radians"
    g = angle_array("csm_gimbals", problem.csm_gimbals, (3,), form)
    if g.ndim != 2 or not 1 <= g.shape[0] <= MAX_K:
        raise ValueError(f"Expected `csm_gimbals` to have shape (k, 3) ({form}), got {g.shape}")
    if not np.isfinite(g).all():
        raise ValueError(f"Expected `csm_gimbals` to be finite angles, got {shown(g.tolist())}")
    _fix(problem, "csm_gimbals", g)
    k = g.shape[0]

    methods: Any = problem.methods
    if isinstance(methods, Method | str | bytes) or not isinstance(methods, Sequence):
        raise ValueError(
            f"Expected `methods` to be a sequence of solver.Method members, got {shown(methods)}"
        )
    if len(methods) > len(Method):
        raise ValueError(f"Expected `methods` to hold each method at most once, got {len(methods)}")
    for m in methods:
        if not isinstance(m, Method):
            raise ValueError(f"Expected `methods` to be solver.Method members, got {shown(m)}")
        if not m.fits(k):
            raise ValueError(f"Expected `methods` to fit {k} attitude(s), got {m.value}")
    if len(set(methods)) != len(methods):
        raise ValueError("Expected `methods` to hold each method at most once")
    _fix(problem, "methods", tuple(methods))
    if not problem.chosen_methods():
        raise ValueError(f"Expected `csm_gimbals` to be attitudes some method fits, got {k}")

    _fix(
        problem, "x_axis_attitude", check_choice("x_axis_attitude", problem.x_axis_attitude, (1, 2))
    )

    mis = problem.misalignment_sigma
    what = f"3 finite sigmas [x, y, z] from 0 to {SIGMA_MAX / DEG:g} deg, in radians"
    try:
        arr = np.asarray(mis) if not isinstance(mis, str | bytes) else np.asarray(math.nan)
    except (ValueError, TypeError):
        arr = np.asarray(math.nan)
    if arr.dtype.kind not in "iuf" or arr.shape != (3,):
        raise ValueError(f"Expected `misalignment_sigma` to be {what}, got {shown(mis)}")
    with np.errstate(over="ignore"):
        arr = arr.astype(np.float64)
    if not (np.isfinite(arr).all() and (arr >= 0).all() and (arr <= SIGMA_MAX).all()):
        raise ValueError(f"Expected `misalignment_sigma` to be {what}, got {shown(mis)}")
    _fix(problem, "misalignment_sigma", arr + 0.0)

    offset_what = f"a finite angle from 0 to {OFFSET_MAX / DEG:g} deg, in radians"
    offset = check_real(
        "lm_platform_offset", problem.lm_platform_offset, offset_what, 0.0, OFFSET_MAX
    )
    _fix(problem, "lm_platform_offset", offset + 0.0)
    _fix(problem, "flex_sigma", _sigmas("flex_sigma", problem.flex_sigma, SIGMA_MAX))
    _fix(
        problem,
        "docking_index_sigma",
        _sigmas("docking_index_sigma", problem.docking_index_sigma, SIGMA_MAX),
    )
    index_what = "a finite angle within +-360 deg, in radians"
    index = check_real(
        "docking_index", problem.docking_index, index_what, -2 * math.pi, 2 * math.pi
    )
    _fix(problem, "docking_index", index + 0.0)

    noise = problem.noise
    if isinstance(noise, Noise):  # a study's noise: kept in the documented form
        noise = noise.prediction()
        _fix(problem, "noise", noise)
    if not (isinstance(noise, str) and noise == "cdu"):
        _fix(problem, "noise", noise_sigma(noise, cdu=True) + 0.0)

    thresholds: Any = problem.thresholds
    t_what = (
        f"a sequence of at most {MAX_THRESHOLDS} thresholds, each from {MIN_THRESHOLD / ARCSEC:g} "
        "arcsec to below 180 deg, in radians"
    )
    if (
        isinstance(thresholds, str | bytes)
        or not isinstance(thresholds, Sequence | np.ndarray)
        or len(thresholds) > MAX_THRESHOLDS
    ):
        raise ValueError(f"Expected `thresholds` to be {t_what}, got {shown(thresholds)}")
    checked = []
    for t in thresholds:
        value = check_real("thresholds", t, t_what, MIN_THRESHOLD, math.pi)
        if value >= math.pi:
            raise ValueError(f"Expected `thresholds` to be {t_what}, got {shown(t)}")
        checked.append(value)
    _fix(problem, "thresholds", tuple(checked))
