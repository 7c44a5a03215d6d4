"""The values of the JSON forms as :mod:`solver.jsonio` reads them: strict parsing (finite
numbers, unique keys, bounded nesting), numbers of a shape, objects of known keys, angles in
degrees and gimbal triples in the input's order, each refused with the key, the expected
form and what came."""

from __future__ import annotations

import enum
import json
import math
import re
import sys
from typing import Any

import numpy as np
import numpy.typing as npt

from .checks import check_angle_range
from .echo import clip, shown
from .units import DEG

FloatArray = npt.NDArray[np.float64]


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


def json_text(value: object, limit: int | None = None) -> str:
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


def shape_of(value: object, depth: int = 0) -> str:
    """What ``value`` is, for a message: its list lengths and element types, from at most
    the first few elements of each list and a few levels down, so that describing a
    huge or deep value stays cheap (``...`` marks what was not looked at)."""
    if isinstance(value, list):
        if not value:
            return "a list of 0"
        if depth >= _SHAPE_DEPTH:
            return f"a list of {len(value)} (...)"
        kinds = sorted({shape_of(v, depth + 1) for v in value[:_SHAPE_ITEMS]})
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
        raise ValueError(f"Expected `{key}` to be {form}, got {shape_of(value)}")
    try:  # a document made in Python, not read by loads, may hold 10**400 or inf
        arr = np.asarray(value, dtype=np.float64)
    except OverflowError:
        arr = np.asarray(math.inf)
    if not np.isfinite(arr).all():
        raise ValueError(
            f"Expected `{key}` to be {form}, finite as 64-bit floats, got a number beyond them"
        )
    return arr


def json_object(
    doc: object, keys: tuple[str, ...], required: tuple[str, ...], what: str
) -> dict[str, Any]:
    if not isinstance(doc, dict):
        raise ValueError(f"Expected the {what} input to be a JSON object, got {shape_of(doc)}")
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
    raise ValueError(f"Expected `gimbal_order` to be {names}, got {json_text(value, 40)}")


def triples(
    doc: dict[str, Any], key: str, shape: tuple[int, ...], form: str, order: GimbalOrder
) -> FloatArray:
    """Gimbal triples of ``doc[key]`` in degrees and ``order``, as (IGA, MGA, OGA) radians."""
    names = ", ".join(order.labels())
    values = numbers(key, doc[key], shape, form.replace("IGA, MGA, OGA", names))
    check_angle_range(key, values, "degrees")  # in degrees: before the conversion rounds
    return order.to_library(values) * DEG


def degrees_or(doc: dict[str, Any], key: str, default: float | None) -> float | None:
    """A number of degrees as radians, or ``default`` when the key is absent."""
    if key not in doc:
        return default
    value = numbers(key, doc[key], (), "a number of degrees")
    check_angle_range(key, value, "degrees")
    return float(value) * DEG


def scaled_down(v: FloatArray) -> FloatArray:
    """Star vectors ``(..., 3)`` longer than 1 scaled by a power of two to a largest
    component in [0.5, 1): only their direction counts, and a vector of length 1e200
    would overflow the solver's norm (its square is 1e400).  A power of two scales
    exactly, so an ordinary vector gives the same bits as before; short vectors are
    left alone for the solver's zero-length check."""
    big = np.max(np.abs(v), axis=-1, keepdims=True)
    exponent = np.where(big >= 1.0, np.frexp(big)[1], 0)
    return np.ldexp(v, -exponent)


def list_of_triples(d: dict[str, Any], key: str, what: str, order: GimbalOrder) -> FloatArray:
    """A list of gimbal triples of any length (the length is checked by the caller), radians."""
    value = d[key]
    form = f"a list of {what} [IGA, MGA, OGA] in degrees"
    if not isinstance(value, list) or not value:
        form = form.replace("IGA, MGA, OGA", ", ".join(order.labels()))
        raise ValueError(f"Expected `{key}` to be {form}, got {shape_of(value)}")
    return triples(d, key, (len(value), 3), form, order)
