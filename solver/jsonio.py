"""The JSON forms of the three problems, in degrees, read strictly and written exactly.

Readers turn a decoded JSON object into keyword arguments (radians) for the
solver, refusing unknown keys, wrong types, wrong shapes and non-finite
numbers with a message that names the key.  Writers turn a solution into the
documented output object.  The CLI and the explorer's "Export readings" both
go through here.
"""

from __future__ import annotations

import enum
import json
import math
import re
import sys
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ._dispersion_checks import MIN_THRESHOLD
from .checks import attitude_numbers, check_angle_range
from .echo import clip, shown
from .eigen import DockedSolution
from .least_squares import MAX_ATTITUDES, LeastSquaresSolution, fewest_attitudes
from .planner import ManeuverPlan, PlanMode
from .problems import (
    DispersionProblem,
    DockedProblem,
    LeastSquaresProblem,
    Method,
    PlanProblem,
    StarProblem,
    TransferProblem,
)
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
    "gimbal_order",
    "docking_index_deg",
    "about",
)
LSQ_KEYS = (
    "mode",
    "csm_gimbals_deg",
    "lm_gimbals_deg",
    "x_axis_attitudes",
    "refsmmat_csm",
    "refsmmat_lm_desired",
    "gimbal_order",
    "docking_index_deg",
    "about",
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
    "about",
)
STARS_KEYS = ("stars_present", "stars_reference", "m_r_ds", "about")
TRANSFER_KEYS = (
    "csm_gimbals_deg",
    "lm_gimbals_deg",
    "docking_index_deg",
    "refsmmat_csm",
    "refsmmat_lm",
    "gimbal_order",
    "about",
)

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
PLAN_OUTPUT_KEYS = (
    "lm_gimbals_deg",
    "phi_deg",
    "theta_deg",
    "predicted_error_arcsec",
    "max_mga_deg",
)
"""Keys of ``imu-solve plan --json``'s output that a dispersion input may carry: known, and
ignored, so that a plan is an input as it stands."""


RETIRED_KEYS = {
    "ring_angle_deg": (
        "The key `ring_angle_deg` is gone: give `docking_index_deg`, the docking index with "
        "its sign as the crew read it in the tunnel (OGA_LM = 300 + index - OGA_CSM); the "
        "1968 memo's ring angle is minus the index"
    ),
}
"""Keys of earlier versions, refused with a message that says what replaced them."""


MAX_DEPTH = 32
"""Deepest nesting of arrays and objects that :func:`loads` reads (the forms need 3)."""
_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"')


def _reject_constant(name: str) -> float:
    raise ValueError(f"JSON number {name} is not allowed: every value must be finite")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"JSON number {clip(text)} is out of range: every value must be finite")
    return value


_INT_DIGITS = len(str(int(sys.float_info.max)))


def _finite_int(text: str) -> int:
    # Refuse before int() sees it: a 10**400 would overflow float64 later, and a
    # string of millions of digits costs quadratic time (and trips Python's limit).
    if len(text) < _INT_DIGITS:  # fewer than 309 digits: below 1e308, the common case
        return int(text)
    digits = len(text.lstrip("-"))
    value = int(text) if digits <= _INT_DIGITS else None
    if value is None or abs(value) > sys.float_info.max:
        raise ValueError(
            f"JSON number {clip(text, 20)} ({digits} digits) is out of range: every value "
            "must be finite as a 64-bit float"
        )
    return value


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    doc = dict(pairs)
    if len(doc) != len(pairs):
        seen: set[str] = set()
        for key, _ in pairs:
            if key in seen:
                raise ValueError(f"Duplicate key `{clip(key)}` in a JSON object: give each once")
            seen.add(key)
    return doc


def nesting_depth(text: str) -> int:
    """How deep arrays and objects nest in JSON ``text`` (brackets inside strings do not
    count); linear time, no recursion, so it can run before the parser does."""
    b = np.frombuffer(_STRING.sub("", text).encode("utf-8", "surrogatepass"), dtype=np.uint8)
    opens = (b == ord("[")) | (b == ord("{"))
    at = np.flatnonzero(opens | (b == ord("]")) | (b == ord("}")))
    step = opens[at].astype(np.int32) * 2 - 1  # +1 opens, -1 closes
    return int(np.cumsum(step, dtype=np.int32).max(initial=0))


def loads(text: str) -> Any:
    """``json.loads`` for the input forms, strict.

    Refuses NaN, Infinity, numbers that overflow float64 (``1e999``, ``10**400``),
    duplicate keys (json would keep the last silently), and nesting deeper than
    :data:`MAX_DEPTH` (checked before parsing, which recurses).  Raises ValueError
    (``json.JSONDecodeError`` for a syntax error).
    """
    # Counting brackets first keeps the common case (a few dozen of them) free.
    if text.count("[") + text.count("{") > MAX_DEPTH and nesting_depth(text) > MAX_DEPTH:
        raise ValueError(
            f"Expected JSON nested at most {MAX_DEPTH} deep, got deeper nesting of arrays "
            "or objects"
        )
    return json.loads(
        text,
        parse_constant=_reject_constant,
        parse_float=_finite_float,
        parse_int=_finite_int,
        object_pairs_hook=_unique_keys,
    )


def _json(value: object, limit: int | None = None) -> str:
    """``value`` as JSON for a message, cut as :func:`solver.echo.clip` cuts; a value no JSON
    document holds (a complex number, an object: the readers take Python objects too) is
    shown by its repr instead."""
    try:
        text = json.dumps(value)
    except (TypeError, ValueError, RecursionError):
        return shown(value) if limit is None else shown(value, limit)
    return clip(text) if limit is None else clip(text, limit)


def _is_number(v: object) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


_SHAPE_ITEMS = 4
_SHAPE_DEPTH = 3


def _shape_of(value: object, depth: int = 0) -> str:
    """What ``value`` is, for a message: its list lengths and element types, from at most
    the first few elements of each list and a few levels down, so that describing a
    huge or deep value stays cheap (``...`` marks what was not looked at)."""
    if isinstance(value, list):
        if not value:
            return "a list of 0"
        if depth >= _SHAPE_DEPTH:
            return f"a list of {len(value)} (...)"
        kinds = sorted({_shape_of(v, depth + 1) for v in value[:_SHAPE_ITEMS]})
        more = ", ..." if len(value) > _SHAPE_ITEMS else ""
        return f"a list of {len(value)} ({', '.join(kinds)}{more})"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__ if value is not None else "null"


def numbers(key: str, value: object, shape: tuple[int, ...], form: str) -> FloatArray:
    """``value`` as a float array of exactly ``shape``: nested lists of numbers."""

    def ok(v: object, dims: tuple[int, ...]) -> bool:
        if not dims:
            return _is_number(v)
        return isinstance(v, list) and len(v) == dims[0] and all(ok(x, dims[1:]) for x in v)

    if not ok(value, shape):
        raise ValueError(f"Expected `{key}` to be {form}, got {_shape_of(value)}")
    try:  # a document made in Python, not read by loads, may hold 10**400 or inf
        arr = np.asarray(value, dtype=np.float64)
    except OverflowError:
        arr = np.asarray(math.inf)
    if not np.isfinite(arr).all():
        raise ValueError(
            f"Expected `{key}` to be {form}, finite as 64-bit floats, got a number beyond them"
        )
    return arr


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
                f"Unknown key `{clip(key)}` in the {what} input; the keys are {', '.join(keys)}"
            )
    for key in required:
        if key not in doc:
            raise ValueError(f"Expected key `{key}` in the {what} input, got none")
    return doc


MATRIX_FORM = "a 3x3 rotation matrix as a list of 3 rows of 3 numbers"


class GimbalOrder(enum.Enum):
    """How a JSON gimbal triple is ordered.

    ``IGA_MGA_OGA`` is the library's order.  ``N20`` is the DSKY's Noun 20, as
    the crews and the ground read the angles aloud: R1 OGA (roll), R2 IGA
    (pitch), R3 MGA (yaw).
    """

    IGA_MGA_OGA = "iga_mga_oga"
    N20 = "n20"

    def labels(self) -> tuple[str, str, str]:
        """The names of a triple's three places, in this order."""
        return ("IGA", "MGA", "OGA") if self is GimbalOrder.IGA_MGA_OGA else ("OGA", "IGA", "MGA")

    def to_library(self, triples: FloatArray) -> FloatArray:
        """Triples ``(..., 3)`` in this order, as (IGA, MGA, OGA)."""
        return triples if self is GimbalOrder.IGA_MGA_OGA else triples[..., [1, 2, 0]]

    def from_library(self, gimbals: FloatArray) -> FloatArray:
        """(IGA, MGA, OGA) triples ``(..., 3)`` in this order; N20 in [0, 2 pi) as the DSKY shows."""
        if self is GimbalOrder.IGA_MGA_OGA:
            return gimbals
        return np.mod(gimbals[..., [2, 0, 1]], 2 * np.pi)


def gimbal_order(doc: dict[str, Any]) -> GimbalOrder:
    """The input's ``gimbal_order`` (default ``"iga_mga_oga"``)."""
    value = doc.get("gimbal_order", GimbalOrder.IGA_MGA_OGA.value)
    for order in GimbalOrder:
        if value == order.value:
            return order
    names = " or ".join(f'"{o.value}"' for o in GimbalOrder)
    raise ValueError(f"Expected `gimbal_order` to be {names}, got {_json(value, 40)}")


def _triples(
    doc: dict[str, Any], key: str, shape: tuple[int, ...], form: str, order: GimbalOrder
) -> FloatArray:
    """Gimbal triples of ``doc[key]`` in degrees and ``order``, as (IGA, MGA, OGA) radians."""
    names = ", ".join(order.labels())
    values = numbers(key, doc[key], shape, form.replace("IGA, MGA, OGA", names))
    check_angle_range(key, values, "degrees")  # in degrees: before the conversion rounds
    return order.to_library(values) * DEG


def _degrees(doc: dict[str, Any], key: str, default: float | None) -> float | None:
    """A number of degrees as radians, or ``default`` when the key is absent."""
    if key not in doc:
        return default
    value = numbers(key, doc[key], (), "a number of degrees")
    check_angle_range(key, value, "degrees")
    return float(value) * DEG


@dataclass(frozen=True)
class InputOptions:
    """What an input says about its own form, apart from the solver's arguments.

    ``gimbal_order``: the order of every triple, in and out.  ``docking_index``:
    radians (the crew's reading, flown sign), or None when not given.
    """

    gimbal_order: GimbalOrder
    docking_index: float | None


def read_options(doc: dict[str, Any]) -> InputOptions:
    """The :class:`InputOptions` of a docked or transfer input already read by its reader."""
    return InputOptions(gimbal_order(doc), _degrees(doc, "docking_index_deg", None))


def _refsmmat_pair(doc: dict[str, Any], a: str, b: str) -> dict[str, FloatArray]:
    if (a in doc) != (b in doc):
        raise ValueError(
            f"Expected `{a}` and `{b}` both or neither, got only `{a if a in doc else b}`"
        )
    if a not in doc:
        return {}
    return {a: numbers(a, doc[a], (3, 3), MATRIX_FORM), b: numbers(b, doc[b], (3, 3), MATRIX_FORM)}


def read_docked(doc: object) -> DockedProblem | LeastSquaresProblem:
    """The problem of the docked JSON form: the eigen vector method's (modes 1 and 2), or with
    ``"mode": "lsq"`` the least squares'.

    Parameters
    ----------
    doc : object
        A decoded JSON document (``json.loads`` of an ``imu-solve docked`` input): its angles
        in degrees, as :doc:`/cli` gives every key.

    Returns
    -------
    DockedProblem or LeastSquaresProblem
        The typed problem, angles in radians; ``solve()`` solves it.

    Raises
    ------
    ValueError
        A document that is not the docked form: the message names the JSON key, the expected
        form (in degrees) and what came, as ``imu-solve docked`` prints it.

    See Also
    --------
    solver.problems.DockedProblem : The problem it returns (modes 1 and 2).

    Examples
    --------
    >>> import json
    >>> from pathlib import Path
    >>> import numpy as np
    >>> from solver.jsonio import read_docked
    >>> case = read_docked(json.loads(Path("assets/examples/docked_mode1.json").read_text()))
    >>> print(type(case).__name__, case.mode, case.csm_gimbals.shape)
    DockedProblem 1 (3, 3)
    >>> print(np.degrees(case.solve().torquing).round(5))
    [-1.17821  2.28439 -0.74585]
    >>> lsq = read_docked(json.loads(Path("assets/examples/docked_lsq.json").read_text()))
    >>> print(type(lsq).__name__)
    LeastSquaresProblem
    """
    if isinstance(doc, dict) and doc.get("mode") == "lsq":
        return read_docked_lsq(doc)
    d = _object(doc, DOCKED_KEYS, ("csm_gimbals_deg", "lm_gimbals_deg"), "docked")
    mode = d.get("mode", 1)
    if mode not in (1, 2) or isinstance(mode, bool) or not isinstance(mode, int):
        raise ValueError(f'Expected `mode` to be 1, 2 or "lsq", got {_json(mode)}')
    k = 3 if mode == 1 else 2
    out: dict[str, Any] = {"mode": mode}
    order = gimbal_order(d)
    for key in ("csm_gimbals_deg", "lm_gimbals_deg"):
        form = f"a list of {k} attitudes [IGA, MGA, OGA] in degrees for mode {mode}"
        out[key.removesuffix("_deg")] = _triples(d, key, (k, 3), form, order)
    out["docking_index"] = _degrees(d, "docking_index_deg", None)
    if "x_axis_attitude" in d:
        xa = d["x_axis_attitude"]
        if mode != 2:
            raise ValueError("Expected `x_axis_attitude` only with mode 2, got it with mode 1")
        if xa not in (1, 2) or isinstance(xa, bool) or not isinstance(xa, int):
            raise ValueError(f"Expected `x_axis_attitude` to be 1 or 2, got {_json(xa)}")
        out["x_axis_attitude"] = xa
    out.update(_refsmmat_pair(d, "refsmmat_csm", "refsmmat_lm_desired"))
    return DockedProblem(**out)


def _scaled_down(v: FloatArray) -> FloatArray:
    """Star vectors ``(..., 3)`` longer than 1 scaled by a power of two to a largest
    component in [0.5, 1): only their direction counts, and a vector of length 1e200
    would overflow the solver's norm (its square is 1e400).  A power of two scales
    exactly, so an ordinary vector gives the same bits as before; short vectors are
    left alone for the solver's zero-length check."""
    big = np.max(np.abs(v), axis=-1, keepdims=True)
    exponent = np.where(big >= 1.0, np.frexp(big)[1], 0)
    return np.ldexp(v, -exponent)


def _list_of_triples(d: dict[str, Any], key: str, what: str, order: GimbalOrder) -> FloatArray:
    """A list of gimbal triples of any length (the length is checked by the caller), radians."""
    value = d[key]
    form = f"a list of {what} [IGA, MGA, OGA] in degrees"
    if not isinstance(value, list) or not value:
        form = form.replace("IGA, MGA, OGA", ", ".join(order.labels()))
        raise ValueError(f"Expected `{key}` to be {form}, got {_shape_of(value)}")
    return _triples(d, key, (len(value), 3), form, order)


def read_docked_lsq(doc: object) -> LeastSquaresProblem:
    """The least-squares problem of the docked JSON form with ``"mode": "lsq"``: any k >= 3
    attitudes (k >= 2 with ``x_axis_attitudes``)."""
    d = _object(doc, LSQ_KEYS, ("csm_gimbals_deg", "lm_gimbals_deg"), "docked least-squares")
    for key in ("csm_gimbals_deg", "lm_gimbals_deg"):  # before any is converted
        if isinstance(d[key], list) and len(d[key]) > MAX_ATTITUDES:
            raise ValueError(
                f"Expected at most {MAX_ATTITUDES} attitudes in `{key}` for mode lsq, "
                f"got {len(d[key])}"
            )
    out: dict[str, Any] = {}
    order = gimbal_order(d)
    for key in ("csm_gimbals_deg", "lm_gimbals_deg"):
        out[key.removesuffix("_deg")] = _list_of_triples(d, key, "k >= 3 attitudes", order)
    out["docking_index"] = _degrees(d, "docking_index_deg", None)
    k_csm, k_lm = len(out["csm_gimbals"]), len(out["lm_gimbals"])
    if k_csm != k_lm:
        raise ValueError(
            f"Expected `lm_gimbals_deg` to have as many attitudes as `csm_gimbals_deg` "
            f"({k_csm}), got {k_lm}"
        )
    if "x_axis_attitudes" in d:
        xa = d["x_axis_attitudes"]
        numbers_ = attitude_numbers(xa, k_csm) if isinstance(xa, list) else None
        if numbers_ is None:
            raise ValueError(
                f"Expected `x_axis_attitudes` to be a list of distinct attitude numbers 1 to "
                f"{k_csm}, got {_json(xa)}"
            )
        out["x_axis_attitudes"] = numbers_
    need = fewest_attitudes(bool(out.get("x_axis_attitudes")))
    if k_csm < need:
        raise ValueError(
            f"Expected at least {need} attitudes in `csm_gimbals_deg` for mode lsq"
            f"{'' if need == 2 else ' (2 with x_axis_attitudes)'}, got {k_csm}"
        )
    out.update(_refsmmat_pair(d, "refsmmat_csm", "refsmmat_lm_desired"))
    return LeastSquaresProblem(**out)


LIBRARY_NAMES = {
    "csm_gimbals": "csm_gimbals_deg",
    "lm_gimbals": "lm_gimbals_deg",
    "csm_gimbals_start": "csm_gimbals_deg",
    "max_mga": "max_mga_deg",
    "docking_index": "docking_index_deg",
}
"""The library's argument names in its messages, and the JSON keys they came from: what
the JSON checks leave to the library (a plan beyond ``max_mga``, say) is reported in the
input's words.  Values the library quotes in radians are checked here first, in degrees."""


def in_json_words(message: str) -> str:
    """A library message with its argument names replaced by the JSON keys."""
    for name, key in LIBRARY_NAMES.items():
        message = message.replace(f"`{name}`", f"`{key}`")
    return message


def read_plan(doc: object) -> PlanProblem:
    """The :class:`solver.problems.PlanProblem` of the plan JSON form."""
    d = _object(doc, PLAN_KEYS, ("csm_gimbals_deg",), "plan")
    out: dict[str, Any] = {
        "csm_gimbals_start": _triples(
            d, "csm_gimbals_deg", (3,), "[IGA, MGA, OGA] in degrees", GimbalOrder.IGA_MGA_OGA
        )
    }
    mode = d.get("mode", 1)
    if mode not in (1, 2, "lsq") or isinstance(mode, bool) or isinstance(mode, float):
        raise ValueError(f'Expected `mode` to be 1, 2 or "lsq", got {_json(mode)}')
    out["mode"] = PlanMode.parse(mode)
    if "attitudes" in d:
        k = d["attitudes"]
        if isinstance(k, bool) or not isinstance(k, int):
            raise ValueError(
                f"Expected `attitudes` to be a whole number of attitudes, got {_json(k)}"
            )
        out["attitudes"] = k
    for key, name in (("max_mga_deg", "max_mga"), ("docking_index_deg", "docking_index")):
        if key in d:
            out[name] = _degrees(d, key, None)
    if "max_mga_deg" in d and not 0.0 < out["max_mga"] < 90.0 * DEG:  # in degrees, here
        raise ValueError(
            f"Expected `max_mga_deg` to be an angle in (0, 90) degrees, got "
            f"{_json(d['max_mga_deg'])}"
        )
    for key in ("refsmmat_csm", "refsmmat_lm"):
        if key in d:
            out[key] = numbers(key, d[key], (3, 3), MATRIX_FORM)
    return PlanProblem(**out)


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
            f"Expected `{key}` to be {what} from {low:g} to {high:g}, got {_json(d[key])}"
        )
    return value


def _methods(d: dict[str, Any], k: int) -> tuple[Method, ...]:
    if "methods" not in d:
        return ()
    value = d["methods"]
    names = ", ".join(f'"{m.value}"' for m in Method)
    if not isinstance(value, list) or not value or len(value) > len(Method):
        raise ValueError(
            f"Expected `methods` to be a list of some of {names}, got {_shape_of(value)}"
        )
    out: list[Method] = []
    for v in value:
        method = next((m for m in Method if v == m.value), None)
        if method is None:
            raise ValueError(f"Expected `methods` to hold only {names}, got {_json(v)}")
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
        shown_ = _json(value) if not isinstance(value, dict) else "another object"
        raise ValueError(f"Expected `noise` to be {form}, got {shown_}")
    low, high = GAUSS_ARCSEC
    return _bounded(value, "gauss_arcsec", low, high, "a sigma in arcsec") * ARCSEC


def read_dispersion(doc: object) -> DispersionProblem:
    """The :class:`solver.problems.DispersionProblem` of the dispersion JSON form (the output
    of ``imu-solve plan --json`` is one: its other keys are known and ignored)."""
    d = _object(doc, DISPERSION_KEYS + PLAN_OUTPUT_KEYS, ("csm_gimbals_deg",), "dispersion")
    value = d["csm_gimbals_deg"]
    if isinstance(value, list) and len(value) > DISPERSION_ATTITUDES:
        raise ValueError(
            f"Expected at most {DISPERSION_ATTITUDES} attitudes in `csm_gimbals_deg`, "
            f"got {len(value)}"
        )
    csm = _list_of_triples(d, "csm_gimbals_deg", "attitudes", GimbalOrder.IGA_MGA_OGA)
    out: dict[str, Any] = {"csm_gimbals": csm, "methods": _methods(d, len(csm))}
    if not any(m.fits(len(csm)) for m in out["methods"] or Method):
        raise ValueError(
            f"Expected `csm_gimbals_deg` to be attitudes some method fits, got {len(csm)}"
        )
    if "x_axis_attitude" in d:
        xa = d["x_axis_attitude"]
        if xa not in (1, 2) or isinstance(xa, bool) or not isinstance(xa, int):
            raise ValueError(f"Expected `x_axis_attitude` to be 1 or 2, got {_json(xa)}")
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
                f"{MISALIGNMENT_SIGMA_MAX_DEG:g} degrees, got {_json(mis.tolist())}"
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
                f"of arcsec, got {_shape_of(t)}"
            )
        values = numbers("thresholds_arcsec", t, (len(t),), "a list of numbers of arcsec")
        if not ((values >= MIN_THRESHOLD_ARCSEC).all() and (values < MAX_THRESHOLD_ARCSEC).all()):
            raise ValueError(
                f"Expected each of `thresholds_arcsec` from {MIN_THRESHOLD_ARCSEC:g} to below "
                f"{MAX_THRESHOLD_ARCSEC:g} (180 degrees), got {_json(t)}"
            )
        out["thresholds"] = tuple(float(x) * ARCSEC for x in values)
    return DispersionProblem(**out)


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


def read_stars(doc: object) -> StarProblem:
    """The :class:`solver.problems.StarProblem` of the stars JSON form."""
    d = _object(doc, STARS_KEYS, STARS_KEYS[:3], "stars")
    form = "two star vectors as a list of 2 lists of 3 numbers"
    return StarProblem(
        stars_present=_scaled_down(numbers("stars_present", d["stars_present"], (2, 3), form)),
        stars_reference=_scaled_down(
            numbers("stars_reference", d["stars_reference"], (2, 3), form)
        ),
        m_r_ds=numbers("m_r_ds", d["m_r_ds"], (3, 3), MATRIX_FORM),
    )


def read_transfer(doc: object) -> TransferProblem:
    """The :class:`solver.problems.TransferProblem` of the transfer JSON form (with the LM's
    readings when given: :func:`read_transfer_lm`)."""
    d = _object(doc, TRANSFER_KEYS, ("csm_gimbals_deg",), "transfer")
    order = gimbal_order(d)
    form = "[IGA, MGA, OGA] in degrees"
    out: dict[str, Any] = {
        "csm_gimbals": _triples(d, "csm_gimbals_deg", (3,), form, order),
        "docking_index": _degrees(d, "docking_index_deg", 0.0),
        "lm_gimbals": read_transfer_lm(d),
    }
    out.update(_refsmmat_pair(d, "refsmmat_csm", "refsmmat_lm"))
    return TransferProblem(**out)


def read_transfer_lm(doc: object) -> FloatArray | None:
    """The transfer input's optional ``lm_gimbals_deg`` as (IGA, MGA, OGA) radians, or None."""
    d = _object(doc, TRANSFER_KEYS, ("csm_gimbals_deg",), "transfer")
    if "lm_gimbals_deg" not in d:
        return None
    return _triples(d, "lm_gimbals_deg", (3,), "[IGA, MGA, OGA] in degrees", gimbal_order(d))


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


def torquing_output(torquing: FloatArray) -> dict[str, float]:
    """Torquing angles ``(3,)`` in radians as the ``{"x", "y", "z"}`` degrees object."""
    return _xyz_deg(torquing)


def transfer_output(
    lm_gimbals: FloatArray,
    torquing: FloatArray | None = None,
    order: GimbalOrder = GimbalOrder.IGA_MGA_OGA,
) -> dict[str, Any]:
    """The transfer output object; ``torquing_deg`` only when the LM readings were given."""
    out: dict[str, Any] = {"lm_gimbals_deg": [_deg(v) for v in order.from_library(lm_gimbals)]}
    if torquing is not None:
        out["torquing_deg"] = _xyz_deg(torquing)
    return out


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
