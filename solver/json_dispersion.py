"""The reader of the dispersion JSON form (``imu-solve dispersion``'s input; the output of
``imu-solve plan --json`` is one): its keys, ranges and methods, each refused with the key,
the expected form and what came."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ._dispersion_checks import MIN_THRESHOLD
from .json_output import PLAN_OUTPUT_KEYS
from .json_values import (
    GimbalOrder,
    json_object,
    json_text,
    list_of_triples,
    numbers,
    shape_of,
)
from .problems import (
    DispersionProblem,
    Method,
)
from .units import ARCSEC, DEG

FloatArray = npt.NDArray[np.float64]


DISPERSION_KEYS = (
    "csm_gimbals_deg",
    "methods",
    "x_axis_attitude",
    "misalignment_sigma_deg",
    "lm_platform_offset_deg",
    "noise",
    "flex_sigma_deg",
    "docking_index_deg",
    "docking_index_sigma_deg",
    "thresholds_arcsec",
    "about",
)


DISPERSION_ATTITUDES = 6
"""Most attitudes of a dispersion input (the planner's most)."""


DISPERSION_RANGES_DEG = {
    "lm_platform_offset_deg": 180.0,
    "flex_sigma_deg": 10.0,
    "docking_index_sigma_deg": 10.0,
}
"""Largest value of each number of degrees of the dispersion input (each at least 0)."""


MISALIGNMENT_SIGMA_MAX_DEG = 10.0


GAUSS_ARCSEC = (1e-6, 3600.0)
"""Range of ``{"gauss_arcsec": S}``, as ``imu-solve accuracy --noise gauss:S`` takes it."""


MAX_THRESHOLDS = 20


MAX_THRESHOLD_ARCSEC = 648_000.0


MIN_THRESHOLD_ARCSEC = MIN_THRESHOLD / ARCSEC
"""A micro-arcsecond: a smaller threshold would not survive its conversion to radians."""


def _bounded(d: dict[str, Any], key: str, low: float, high: float, what: str) -> float:
    """``d[key]``, a number from ``low`` to ``high`` (``what`` says it in the message)."""
    value = float(numbers(key, d[key], (), what))
    if not low <= value <= high:
        raise ValueError(
            f"Expected `{key}` to be {what} from {low:g} to {high:g}, got {json_text(d[key])}"
        )
    return value


def _methods(d: dict[str, Any], k: int) -> tuple[Method, ...]:
    if "methods" not in d:
        return ()
    value = d["methods"]
    names = ", ".join(f'"{m.value}"' for m in Method)
    if not isinstance(value, list) or not value or len(value) > len(Method):
        raise ValueError(
            f"Expected `methods` to be a list of some of {names}, got {shape_of(value)}"
        )
    out: list[Method] = []
    for v in value:
        method = next((m for m in Method if v == m.value), None)
        if method is None:
            raise ValueError(f"Expected `methods` to hold only {names}, got {json_text(v)}")
        if method in out:
            raise ValueError(f'Expected each method once in `methods`, got "{v}" twice')
        if not method.fits(k):
            need = {
                Method.MODE1: "3 attitudes",
                Method.MODE2: "2 attitudes",
                Method.LSQ: f"2 to {DISPERSION_ATTITUDES} attitudes",
            }[method]
            raise ValueError(f'Expected {need} in `csm_gimbals_deg` for method "{v}", got {k}')
        out.append(method)
    return tuple(out)


def _noise(d: dict[str, Any]) -> float | str:
    value = d.get("noise", "cdu")
    if value == "cdu":
        return "cdu"
    form = '"cdu" or {"gauss_arcsec": S}'
    if not isinstance(value, dict) or set(value) != {"gauss_arcsec"}:
        shown_ = json_text(value) if not isinstance(value, dict) else "another object"
        raise ValueError(f"Expected `noise` to be {form}, got {shown_}")
    low, high = GAUSS_ARCSEC
    return _bounded(value, "gauss_arcsec", low, high, "a sigma in arcsec") * ARCSEC


def read_dispersion(doc: object) -> DispersionProblem:
    """The :class:`solver.problems.DispersionProblem` of the dispersion JSON form (the output
    of ``imu-solve plan --json`` is one: its other keys are known and ignored)."""
    d = json_object(doc, DISPERSION_KEYS + PLAN_OUTPUT_KEYS, ("csm_gimbals_deg",), "dispersion")
    value = d["csm_gimbals_deg"]
    if isinstance(value, list) and len(value) > DISPERSION_ATTITUDES:
        raise ValueError(
            f"Expected at most {DISPERSION_ATTITUDES} attitudes in `csm_gimbals_deg`, "
            f"got {len(value)}"
        )
    csm = list_of_triples(d, "csm_gimbals_deg", "attitudes", GimbalOrder.IGA_MGA_OGA)
    out: dict[str, Any] = {"csm_gimbals": csm, "methods": _methods(d, len(csm))}
    if not any(m.fits(len(csm)) for m in out["methods"] or Method):
        raise ValueError(
            f"Expected `csm_gimbals_deg` to be attitudes some method fits, got {len(csm)}"
        )
    if "x_axis_attitude" in d:
        xa = d["x_axis_attitude"]
        if xa not in (1, 2) or isinstance(xa, bool) or not isinstance(xa, int):
            raise ValueError(f"Expected `x_axis_attitude` to be 1 or 2, got {json_text(xa)}")
        out["x_axis_attitude"] = xa
    if "misalignment_sigma_deg" in d:
        mis = numbers(
            "misalignment_sigma_deg",
            d["misalignment_sigma_deg"],
            (3,),
            "three 1-sigma angles [x, y, z] in degrees",
        )
        if not ((mis >= 0).all() and (mis <= MISALIGNMENT_SIGMA_MAX_DEG).all()):
            raise ValueError(
                f"Expected each of `misalignment_sigma_deg` from 0 to "
                f"{MISALIGNMENT_SIGMA_MAX_DEG:g} degrees, got {json_text(mis.tolist())}"
            )
        out["misalignment_sigma"] = mis * DEG
    names = {
        "lm_platform_offset_deg": "lm_platform_offset",
        "flex_sigma_deg": "flex_sigma",
        "docking_index_sigma_deg": "docking_index_sigma",
    }
    for key, name in names.items():
        if key in d:
            top = DISPERSION_RANGES_DEG[key]
            out[name] = _bounded(d, key, 0.0, top, "a number of degrees") * DEG
    if "docking_index_deg" in d:
        out["docking_index"] = (
            _bounded(d, "docking_index_deg", -360, 360, "an angle in degrees") * DEG
        )
    out["noise"] = _noise(d)
    if "thresholds_arcsec" in d:
        t = d["thresholds_arcsec"]
        if not isinstance(t, list) or len(t) > MAX_THRESHOLDS:
            raise ValueError(
                f"Expected `thresholds_arcsec` to be a list of at most {MAX_THRESHOLDS} numbers "
                f"of arcsec, got {shape_of(t)}"
            )
        values = numbers("thresholds_arcsec", t, (len(t),), "a list of numbers of arcsec")
        if not ((values >= MIN_THRESHOLD_ARCSEC).all() and (values < MAX_THRESHOLD_ARCSEC).all()):
            raise ValueError(
                f"Expected each of `thresholds_arcsec` from {MIN_THRESHOLD_ARCSEC:g} to below "
                f"{MAX_THRESHOLD_ARCSEC:g} (180 degrees), got {json_text(t)}"
            )
        out["thresholds"] = tuple(float(x) * ARCSEC for x in values)
    return DispersionProblem(**out)
