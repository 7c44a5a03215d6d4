"""The JSON forms of the three problems, in degrees, read strictly and written exactly.

Readers turn a decoded JSON object into keyword arguments (radians) for the
solver, refusing unknown keys, wrong types, wrong shapes and non-finite
numbers with a message that names the key.  Writers turn a solution into the
documented output object.  The CLI and the explorer's "Export readings" both
go through here.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import numpy.typing as npt

from .eigen import DockedSolution
from .least_squares import LeastSquaresSolution
from .planner import ManeuverPlan
from .stars import StarSolution
from .units import ARCSEC, DEG

FloatArray = npt.NDArray[np.float64]

DOCKED_KEYS = (
    "mode",
    "csm_gimbals_deg",
    "lm_gimbals_deg",
    "x_axis_attitude",
    "refsmmat_csm",
    "refsmmat_lm_desired",
)
LSQ_KEYS = (
    "mode",
    "csm_gimbals_deg",
    "lm_gimbals_deg",
    "x_axis_attitudes",
    "refsmmat_csm",
    "refsmmat_lm_desired",
)
"""The docked input with ``"mode": "lsq"`` (least squares over any number of attitudes)."""
PLAN_KEYS = (
    "csm_gimbals_deg",
    "attitudes",
    "mode",
    "max_mga_deg",
    "docking_index_deg",
    "refsmmat_csm",
    "refsmmat_lm",
)
STARS_KEYS = ("stars_present", "stars_reference", "m_r_ds")
TRANSFER_KEYS = (
    "csm_gimbals_deg",
    "lm_gimbals_deg",
    "docking_index_deg",
    "refsmmat_csm",
    "refsmmat_lm",
)


RETIRED_KEYS = {
    "ring_angle_deg": (
        "The key `ring_angle_deg` is gone: give `docking_index_deg`, the docking index with "
        "its sign as the crew read it in the tunnel (OGA_LM = 300 + index - OGA_CSM); the "
        "1968 memo's ring angle is minus the index"
    ),
}
"""Keys of earlier versions, refused with a message that says what replaced them."""


def _reject_constant(name: str) -> float:
    raise ValueError(f"JSON number {name} is not allowed: every value must be finite")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"JSON number {text} is out of range: every value must be finite")
    return value


def loads(text: str) -> Any:
    """``json.loads`` that refuses NaN, Infinity and numbers that overflow to inf."""
    return json.loads(text, parse_constant=_reject_constant, parse_float=_finite_float)


def _is_number(v: object) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _shape_of(value: object) -> str:
    if isinstance(value, list):
        return f"a list of {len(value)}" + (
            f" ({', '.join(sorted({_shape_of(v) for v in value}))})" if value else ""
        )
    return type(value).__name__ if value is not None else "null"


def numbers(key: str, value: object, shape: tuple[int, ...], form: str) -> FloatArray:
    """``value`` as a float array of exactly ``shape``: nested lists of numbers."""

    def ok(v: object, dims: tuple[int, ...]) -> bool:
        if not dims:
            return _is_number(v)
        return isinstance(v, list) and len(v) == dims[0] and all(ok(x, dims[1:]) for x in v)

    if not ok(value, shape):
        raise ValueError(f"Expected `{key}` to be {form}, got {_shape_of(value)}")
    return np.asarray(value, dtype=np.float64)


def _object(
    doc: object, keys: tuple[str, ...], required: tuple[str, ...], what: str
) -> dict[str, Any]:
    if not isinstance(doc, dict):
        raise ValueError(f"Expected the {what} input to be a JSON object, got {_shape_of(doc)}")
    for key in doc:
        if key in RETIRED_KEYS:
            raise ValueError(RETIRED_KEYS[key])
        if key not in keys:
            raise ValueError(
                f"Unknown key `{key}` in the {what} input; the keys are {', '.join(keys)}"
            )
    for key in required:
        if key not in doc:
            raise ValueError(f"Expected key `{key}` in the {what} input, got none")
    return doc


MATRIX_FORM = "a 3x3 rotation matrix as a list of 3 rows of 3 numbers"


def _refsmmat_pair(doc: dict[str, Any], a: str, b: str) -> dict[str, FloatArray]:
    if (a in doc) != (b in doc):
        raise ValueError(
            f"Expected `{a}` and `{b}` both or neither, got only `{a if a in doc else b}`"
        )
    if a not in doc:
        return {}
    return {a: numbers(a, doc[a], (3, 3), MATRIX_FORM), b: numbers(b, doc[b], (3, 3), MATRIX_FORM)}


def read_docked(doc: object) -> dict[str, Any]:
    """Keyword arguments for :func:`solver.docked_torquing_angles` from the docked JSON form."""
    if isinstance(doc, dict) and doc.get("mode") == "lsq":
        return {"mode": "lsq", **read_docked_lsq(doc)}
    d = _object(doc, DOCKED_KEYS, ("csm_gimbals_deg", "lm_gimbals_deg"), "docked")
    mode = d.get("mode", 1)
    if mode not in (1, 2) or isinstance(mode, bool) or not isinstance(mode, int):
        raise ValueError(
            f'Expected `mode` to be 1 or 2, got {json.dumps(mode)} ("lsq": least squares)'
        )
    k = 3 if mode == 1 else 2
    out: dict[str, Any] = {"mode": mode}
    for key in ("csm_gimbals_deg", "lm_gimbals_deg"):
        form = f"a list of {k} attitudes [IGA, MGA, OGA] in degrees for mode {mode}"
        out[key.removesuffix("_deg")] = numbers(key, d[key], (k, 3), form) * DEG
    if "x_axis_attitude" in d:
        xa = d["x_axis_attitude"]
        if mode != 2:
            raise ValueError("Expected `x_axis_attitude` only with mode 2, got it with mode 1")
        if xa not in (1, 2) or isinstance(xa, bool) or not isinstance(xa, int):
            raise ValueError(f"Expected `x_axis_attitude` to be 1 or 2, got {json.dumps(xa)}")
        out["x_axis_attitude"] = xa
    out.update(_refsmmat_pair(d, "refsmmat_csm", "refsmmat_lm_desired"))
    return out


def _list_of_lists(key: str, value: object, what: str) -> FloatArray:
    """A list of [IGA, MGA, OGA] triples of any length (the length is checked by the solver)."""
    form = f"a list of {what} [IGA, MGA, OGA] in degrees"
    if not isinstance(value, list) or not value:
        raise ValueError(f"Expected `{key}` to be {form}, got {_shape_of(value)}")
    return numbers(key, value, (len(value), 3), form)


def read_docked_lsq(doc: object) -> dict[str, Any]:
    """Keyword arguments for :func:`solver.docked_least_squares` from the docked JSON form
    with ``"mode": "lsq"``: any k >= 3 attitudes (k >= 2 with ``x_axis_attitudes``)."""
    d = _object(doc, LSQ_KEYS, ("csm_gimbals_deg", "lm_gimbals_deg"), "docked least-squares")
    out: dict[str, Any] = {}
    for key in ("csm_gimbals_deg", "lm_gimbals_deg"):
        out[key.removesuffix("_deg")] = _list_of_lists(key, d[key], "k >= 3 attitudes") * DEG
    k_csm, k_lm = len(out["csm_gimbals"]), len(out["lm_gimbals"])
    if k_csm != k_lm:
        raise ValueError(
            f"Expected `lm_gimbals_deg` to have as many attitudes as `csm_gimbals_deg` "
            f"({k_csm}), got {k_lm}"
        )
    if "x_axis_attitudes" in d:
        xa = d["x_axis_attitudes"]
        ok = isinstance(xa, list) and all(
            isinstance(a, int) and not isinstance(a, bool) and 1 <= a <= k_csm for a in xa
        )
        if not ok or len(set(xa)) != len(xa):
            raise ValueError(
                f"Expected `x_axis_attitudes` to be a list of distinct attitude numbers 1 to "
                f"{k_csm}, got {json.dumps(xa)}"
            )
        out["x_axis_attitudes"] = tuple(xa)
    need = 2 if out.get("x_axis_attitudes") else 3
    if k_csm < need:
        raise ValueError(
            f"Expected at least {need} attitudes in `csm_gimbals_deg` for mode lsq"
            f"{'' if need == 2 else ' (2 with x_axis_attitudes)'}, got {k_csm}"
        )
    out.update(_refsmmat_pair(d, "refsmmat_csm", "refsmmat_lm_desired"))
    return out


def read_plan(doc: object) -> dict[str, Any]:
    """Keyword arguments for :func:`solver.plan_docked_maneuvers` from the plan JSON form."""
    d = _object(doc, PLAN_KEYS, ("csm_gimbals_deg",), "plan")
    out: dict[str, Any] = {
        "csm_gimbals_start": numbers(
            "csm_gimbals_deg", d["csm_gimbals_deg"], (3,), "[IGA, MGA, OGA] in degrees"
        )
        * DEG
    }
    mode = d.get("mode", 1)
    if mode not in (1, 2, "lsq") or isinstance(mode, bool) or isinstance(mode, float):
        raise ValueError(f'Expected `mode` to be 1, 2 or "lsq", got {json.dumps(mode)}')
    out["mode"] = mode
    if "attitudes" in d:
        k = d["attitudes"]
        if isinstance(k, bool) or not isinstance(k, int):
            raise ValueError(
                f"Expected `attitudes` to be a whole number of attitudes, got {json.dumps(k)}"
            )
        out["attitudes"] = k
    for key, name in (("max_mga_deg", "max_mga"), ("docking_index_deg", "docking_index")):
        if key in d:
            out[name] = float(numbers(key, d[key], (), "a number of degrees")) * DEG
    for key in ("refsmmat_csm", "refsmmat_lm"):
        if key in d:
            out[key] = numbers(key, d[key], (3, 3), MATRIX_FORM)
    return out


def plan_output(plan: ManeuverPlan) -> dict[str, Any]:
    """The plan output object."""
    return {
        "csm_gimbals_deg": (np.asarray(plan.csm_gimbals) / DEG).tolist(),
        "lm_gimbals_deg": (np.asarray(plan.lm_gimbals) / DEG).tolist(),
        "phi_deg": (np.asarray(plan.phi) / DEG).tolist(),
        "theta_deg": plan.theta / DEG,
        "predicted_error_arcsec": plan.predicted_error / ARCSEC,
        "max_mga_deg": plan.max_mga / DEG,
    }


def read_stars(doc: object) -> dict[str, Any]:
    """Positional arguments for :func:`solver.star_torquing_angles`, as a dict."""
    d = _object(doc, STARS_KEYS, STARS_KEYS, "stars")
    form = "two star vectors as a list of 2 lists of 3 numbers"
    return {
        "stars_present": numbers("stars_present", d["stars_present"], (2, 3), form),
        "stars_reference": numbers("stars_reference", d["stars_reference"], (2, 3), form),
        "m_r_ds": numbers("m_r_ds", d["m_r_ds"], (3, 3), MATRIX_FORM),
    }


def read_transfer(doc: object) -> dict[str, Any]:
    """Keyword arguments for :func:`solver.transfer_lm_gimbals` from the transfer JSON form."""
    d = _object(doc, TRANSFER_KEYS, ("csm_gimbals_deg",), "transfer")
    out: dict[str, Any] = {
        "csm_gimbals": numbers(
            "csm_gimbals_deg", d["csm_gimbals_deg"], (3,), "[IGA, MGA, OGA] in degrees"
        )
        * DEG,
        "docking_index": float(
            numbers("docking_index_deg", d.get("docking_index_deg", 0.0), (), "a number of degrees")
        )
        * DEG,
    }
    out.update(_refsmmat_pair(d, "refsmmat_csm", "refsmmat_lm"))
    return out


def _deg(x: object) -> float:
    return float(np.asarray(x, dtype=np.float64)) / DEG


def _xyz_deg(t: FloatArray) -> dict[str, float]:
    return {"x": _deg(t[..., 0]), "y": _deg(t[..., 1]), "z": _deg(t[..., 2])}


def docked_output(sol: DockedSolution) -> dict[str, Any]:
    """The docked output object of a single-case solution."""
    return {
        "torquing_deg": _xyz_deg(sol.torquing),
        "phi1_deg": _deg(sol.phi1),
        "phi2_deg": None if sol.phi2 is None else _deg(sol.phi2),
        "theta_deg": _deg(sol.theta),
        "warnings": list(sol.warnings),
    }


def lsq_output(sol: LeastSquaresSolution) -> dict[str, Any]:
    """The docked least-squares output object of a single-case solution."""
    return {
        "torquing_deg": _xyz_deg(sol.torquing),
        "predicted_error_arcsec": float(sol.predicted_error) / ARCSEC,
        "phi_deg": [_deg(p) for p in sol.phi],
        "warnings": list(sol.warnings),
    }


def stars_output(sol: StarSolution) -> dict[str, Any]:
    """The stars output object of a single-case solution."""
    return {
        "torquing_deg": _xyz_deg(sol.torquing),
        "star_angle_present_deg": _deg(sol.star_angle_present),
        "star_angle_reference_deg": _deg(sol.star_angle_reference),
        "warnings": list(sol.warnings),
    }


def transfer_output(lm_gimbals: FloatArray) -> dict[str, Any]:
    """The transfer output object."""
    return {"lm_gimbals_deg": [_deg(v) for v in lm_gimbals]}


def docked_input(
    csm_gimbals: npt.ArrayLike,
    lm_gimbals: npt.ArrayLike,
    *,
    mode: int = 1,
    x_axis_attitude: int = 1,
    refsmmat_csm: npt.ArrayLike | None = None,
    refsmmat_lm_desired: npt.ArrayLike | None = None,
) -> dict[str, Any]:
    """The docked input object for readings in radians (what ``imu-solve docked`` reads)."""
    doc: dict[str, Any] = {
        "mode": mode,
        "csm_gimbals_deg": (np.asarray(csm_gimbals) / DEG).tolist(),
        "lm_gimbals_deg": (np.asarray(lm_gimbals) / DEG).tolist(),
    }
    if mode == 2:
        doc["x_axis_attitude"] = x_axis_attitude
    if refsmmat_csm is not None and refsmmat_lm_desired is not None:
        doc["refsmmat_csm"] = np.asarray(refsmmat_csm, dtype=np.float64).tolist()
        doc["refsmmat_lm_desired"] = np.asarray(refsmmat_lm_desired, dtype=np.float64).tolist()
    return doc
