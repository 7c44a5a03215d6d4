"""Input checking shared by every public function.

Every message has the fixed form "Expected `name` to ..., got ...", naming the
argument, the expected form and what came, as scipy's do.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
import numpy.typing as npt

from .echo import shown
from .units import DEG

FloatArray = npt.NDArray[np.float64]
OnInvalid = Literal["raise", "nan"]

ORTHONORMAL_TOL = 1e-6
"""Largest |M M^T - I| element accepted for a REFSMMAT or M_R-DS."""


def shape_text(tail: tuple[int | None, ...]) -> str:
    """``(3, None)`` -> ``"(..., 3, k)"``; ``()`` -> ``"(...)"``."""
    return "(" + ", ".join(["...", *("k" if t is None else str(t) for t in tail)]) + ")"


def as_float_array(name: str, value: object, tail: tuple[int | None, ...], form: str) -> FloatArray:
    """``value`` as a float64 array whose trailing shape is ``tail`` (None matches any size).

    Rejects ragged input, strings, booleans, complex and object arrays with a
    ValueError that names the argument.
    """
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError):  # ragged nested lists; numpy's words are not ours
        raise ValueError(
            f"Expected `{name}` to be an array of shape {shape_text(tail)} ({form}), "
            f"got a ragged or unreadable {type(value).__name__} (nested lists of unequal "
            "lengths, or items that are not numbers)"
        ) from None
    if arr.dtype.kind not in "iuf":
        raise ValueError(
            f"Expected `{name}` to be an array of real numbers of shape {shape_text(tail)} "
            f"({form}), got dtype {arr.dtype}"
        )
    got = arr.shape[arr.ndim - len(tail) :]
    ok = arr.ndim >= len(tail) and (
        got == tail or all(t is None or s == t for s, t in zip(got, tail, strict=True))
    )
    if not ok:
        raise ValueError(
            f"Expected `{name}` to have shape {shape_text(tail)} ({form}), got {arr.shape}"
        )
    if arr.dtype == np.float64:
        return arr
    with np.errstate(over="ignore"):  # a long double beyond float64 is inf: refused later
        return arr.astype(np.float64)


MAX_ANGLE_DEG = 1e6
"""Largest magnitude of an angle (a gimbal reading, a docking index) that any command or
public function takes, in degrees; larger ones are refused, never reduced.  Up to it a
float64 angle is exact to better than a micro-arcsecond (its spacing at 1e6 degrees is
7.5e-7 arcsec) and so is its conversion between degrees and radians; beyond it the
conversion alone moves an angle by arcseconds, and at 3.6e15 degrees by half a degree."""
MAX_ANGLE = MAX_ANGLE_DEG * DEG
""":data:`MAX_ANGLE_DEG` in radians (17,453.3)."""


def check_angle_range(name: str, arr: FloatArray, unit: str = "radians") -> None:
    """Refuse ``arr`` (float64 angles in ``unit``, ``"radians"`` or ``"degrees"``) if any
    finite element exceeds :data:`MAX_ANGLE_DEG` in magnitude: the one bound for angles,
    whatever ``on_invalid`` says (NaN and inf are left to the finiteness checks).  Two
    reductions and no temporary array when every angle is within it."""
    bound = MAX_ANGLE_DEG if unit == "degrees" else MAX_ANGLE
    if arr.size == 0:
        return
    with np.errstate(invalid="ignore"):
        hi = float(np.fmax.reduce(arr, axis=None))
        lo = float(np.fmin.reduce(arr, axis=None))
    if -bound <= lo and hi <= bound:  # the usual case (False for all NaN: checked below)
        return
    big = np.isfinite(arr) & (np.abs(arr) > bound)
    if big.any():
        idx = first_index(big)
        within = f"{MAX_ANGLE_DEG:,.0f} degrees" + (
            "" if unit == "degrees" else f" ({bound:,.1f} radians)"
        )
        at = f" at element {idx}" if idx else ""
        raise ValueError(
            f"Expected `{name}` to be angles within +-{within} in magnitude (the bound on every "
            f"angle: far beyond it float64 cannot carry an angle to the arcsecond, so a larger "
            f"one is refused, not reduced), got {float(arr[idx]):.17g}{at}"
        )


def angle_array(name: str, value: object, tail: tuple[int | None, ...], form: str) -> FloatArray:
    """:func:`as_float_array` of angles in radians, each within :data:`MAX_ANGLE`
    (:func:`check_angle_range`)."""
    arr = as_float_array(name, value, tail, form)
    check_angle_range(name, arr)
    return arr


def batch_shape(inputs: Sequence[tuple[str, FloatArray, int]]) -> tuple[int, ...]:
    """The broadcast of the batch (leading) dimensions of ``(name, array, n_tail)`` inputs."""
    try:
        return tuple(np.broadcast_shapes(*(a.shape[: a.ndim - t] for _, a, t in inputs)))
    except ValueError:
        shapes = ", ".join(f"`{name}` {a.shape[: a.ndim - t]}" for name, a, t in inputs)
        raise ValueError(
            f"Expected the batch (leading) dimensions of the inputs to broadcast, got {shapes}"
        ) from None


def check_on_invalid(on_invalid: object) -> OnInvalid:
    if not isinstance(on_invalid, str) or on_invalid not in ("raise", "nan"):
        raise ValueError(f"Expected `on_invalid` to be 'raise' or 'nan', got {shown(on_invalid)}")
    return on_invalid  # type: ignore[return-value]


def check_choice(name: str, value: object, allowed: Sequence[int]) -> int:
    """An integer option (``mode``, ``x_axis_attitude``): one of ``allowed``; not a bool,
    a float or a string that looks like one."""
    if isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_):
        if int(value) in allowed:
            return int(value)
    raise ValueError(
        f"Expected `{name}` to be one of {', '.join(map(str, allowed))}, got {shown(value)}"
    )


def check_mode(mode: object, x_axis_attitude: object) -> tuple[int, int]:
    """``(mode, x_axis_attitude)`` checked: each 1 or 2, and the attitude only with mode 2."""
    m = check_choice("mode", mode, (1, 2))
    xatt = check_choice("x_axis_attitude", x_axis_attitude, (1, 2))
    if m == 1 and xatt != 1:
        raise ValueError(
            f"Expected `x_axis_attitude` only with mode 2, got x_axis_attitude={xatt} with mode 1"
        )
    return m, xatt


def check_real(
    name: str,
    value: object,
    what: str = "finite radians",
    at_least: float = -math.inf,
    at_most: float = math.inf,
) -> float:
    """A finite real number in [``at_least``, ``at_most``] as a float: not a bool, a string,
    NaN, inf or an integer too large for a float.  ``what`` describes it in the message."""
    e = math.nan
    real = isinstance(value, int | float | np.integer | np.floating) or (
        isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf"
    )
    if real and not isinstance(value, bool | np.bool_):
        try:
            e = float(value)  # type: ignore[arg-type]
        except OverflowError:  # an int beyond float range
            e = math.nan
    if not (math.isfinite(e) and at_least <= e <= at_most):
        raise ValueError(f"Expected `{name}` to be {what}, got {shown(value)}")
    return e


def check_nonnegative(
    name: str,
    value: object,
    what: str = "a finite angle >= 0 in radians",
    at_most: float = math.inf,
) -> float:
    """A finite real number in [0, ``at_most``] as a float (see :func:`check_real`)."""
    return check_real(name, value, what, 0.0, at_most)


def check_both_or_neither(names: tuple[str, str], values: tuple[object, object], why: str) -> bool:
    """Two optional arguments that come together: True if both are given, False if neither;
    one alone is refused (``why`` says what the pair is for)."""
    given = [v is not None for v in values]
    if given[0] != given[1]:
        only = names[0] if given[0] else names[1]
        raise ValueError(
            f"Expected `{names[0]}` and `{names[1]}` both or neither ({why}), got only `{only}`"
        )
    return given[0]


def index_text(index: tuple[int, ...]) -> str:
    """`` at index (3,)`` for a batch entry, nothing for a single case."""
    return f" at index {index}" if index else ""


def first_index(mask: npt.NDArray[np.bool_]) -> tuple[int, ...]:
    """Index of the first True entry of ``mask`` in C order."""
    return tuple(int(i) for i in np.unravel_index(int(np.argmax(mask)), mask.shape))


def nonfinite_cases(
    name: str, arr: FloatArray, n_tail: int, on_invalid: OnInvalid
) -> npt.NDArray[np.bool_]:
    """Per-case mask (shape ``arr.shape[:-n_tail]``) of entries holding NaN or inf.

    Raises at the first bad element when ``on_invalid == "raise"``.
    """
    bad_elem = ~np.isfinite(arr)
    lead = arr.shape[: arr.ndim - n_tail]
    if not bad_elem.any():  # the usual case, in one pass
        return np.zeros(lead, dtype=bool)
    # The tail's size spelled out, not -1: an empty batch has no size to infer it from.
    bad = np.asarray(bad_elem.reshape(*lead, math.prod(arr.shape[arr.ndim - n_tail :])).any(-1))
    if on_invalid == "raise" and bad.any():
        idx = first_index(bad_elem)
        raise ValueError(f"Expected `{name}` to be finite, got {arr[idx]} at element {idx}")
    return bad


_EYE = np.eye(3)


def det3(m: FloatArray) -> FloatArray:
    """Determinants of ``(..., 3, 3)`` matrices by cofactors along the first row: the sign
    test of a rotation needs no LU, and this is about twice as fast on a batch."""
    c0 = m[..., 1, 1] * m[..., 2, 2] - m[..., 1, 2] * m[..., 2, 1]
    c1 = m[..., 1, 2] * m[..., 2, 0] - m[..., 1, 0] * m[..., 2, 2]
    c2 = m[..., 1, 0] * m[..., 2, 1] - m[..., 1, 1] * m[..., 2, 0]
    return np.asarray(m[..., 0, 0] * c0 + m[..., 0, 1] * c1 + m[..., 0, 2] * c2)


def not_rotation_cases(
    name: str, m: FloatArray, on_invalid: OnInvalid, finite: npt.NDArray[np.bool_] | None = None
) -> npt.NDArray[np.bool_]:
    """Per-case mask of ``(..., 3, 3)`` matrices that are not proper rotations to 1e-6.

    ``finite`` masks out cases already known to be non-finite.  Raises at the
    first bad case when ``on_invalid == "raise"``.
    """
    # Huge entries (1e308) overflow M M^T: inf is a fine verdict, the warning is not.
    with np.errstate(all="ignore"):
        g = m @ np.swapaxes(m, -1, -2)
        g -= _EYE
        err = np.abs(g, out=g).reshape((*g.shape[:-2], 9)).max(-1)
        det = det3(m)
    bad = ~(err <= ORTHONORMAL_TOL) | ~(det > 0.0)
    if finite is not None:
        bad &= finite
    if on_invalid == "raise" and bad.any():
        idx = first_index(bad)
        raise ValueError(
            f"Expected `{name}` to be a rotation matrix (orthonormal to {ORTHONORMAL_TOL:g}, "
            f"determinant +1), got max |M M^T - I| = {err[idx]:.3g} and determinant "
            f"{det[idx]:.6g}{index_text(idx)}"
        )
    return bad


def rotation_matrices(
    name: str, value: object, form: str, tail: tuple[int | None, ...] = (3, 3)
) -> FloatArray:
    """Finite proper rotation matrices (to 1e-6) of trailing shape ``tail`` (ending in 3, 3);
    anything else raises, naming ``name``."""
    arr = as_float_array(name, value, tail, form)
    nonfinite_cases(name, arr, len(tail), "raise")
    not_rotation_cases(name, arr, "raise")
    return arr


def rotation_input(name: str, value: object, form: str) -> FloatArray:
    """``(..., 3, 3)`` rotation matrices; one holding NaN or inf becomes all NaN (its
    results are NaN, and its finite entries cannot overflow anything), a finite one that
    is not a rotation to 1e-6 raises."""
    m = as_float_array(name, value, (3, 3), form)
    nonfinite = nonfinite_cases(name, m, 2, "nan")
    not_rotation_cases(name, m, "raise", ~nonfinite)
    if nonfinite.any():
        m = np.where(nonfinite[..., None, None], np.nan, m)
    return m


def power_of_two_scale(big: FloatArray) -> FloatArray:
    """The power of two that brings ``big`` (>= 0) into [0.5, 1): multiplying by it is
    exact.  Clamped to 2^+-1020 so that it is itself a normal float (a subnormal ``big``
    then comes only up to about 1e-17, which squares without underflow)."""
    _, exponent = np.frexp(big)
    return np.ldexp(1.0, np.clip(-exponent, -1020, 1020))


def vector_length(v: FloatArray) -> FloatArray:
    """``|v|`` of ``(..., 3)`` vectors without overflow or underflow (1e200 or 1e-200 long)."""
    scale = power_of_two_scale(np.abs(v).max(axis=-1))[..., None]
    with np.errstate(over="ignore"):  # longer than the largest float: inf, as it should be
        return np.sqrt(np.sum((v * scale) ** 2, axis=-1)) / scale[..., 0]


def unit_vectors(v: FloatArray) -> FloatArray:
    """``v / |v|`` of ``(..., 3)`` nonzero finite vectors of any length, without overflow."""
    scaled = v * power_of_two_scale(np.abs(v).max(axis=-1))[..., None]
    return scaled / np.sqrt(np.sum(scaled * scaled, axis=-1, keepdims=True))


def attitude_numbers(value: object, k: int) -> tuple[int, ...] | None:
    """Distinct whole attitude numbers 1 to ``k`` (1-based) as a tuple, or None where
    ``value`` is not that: the one rule for ``x_axis_attitudes``, whichever caller words
    the refusal."""
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | np.ndarray):
        return None
    out: list[int] = []
    for item in value:
        if isinstance(item, bool) or not isinstance(item, int | np.integer) or not 1 <= item <= k:
            return None
        out.append(int(item))
    return tuple(out) if len(set(out)) == len(out) else None
