"""Input checking shared by every public function.

Every message has the fixed form "Expected `name` to ..., got ...", naming the
argument, the expected form and what came, as scipy's do.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
OnInvalid = Literal["raise", "nan"]

ORTHONORMAL_TOL = 1e-6
"""Largest |M M^T - I| element accepted for a REFSMMAT or M_R-DS."""


def shape_text(tail: tuple[int | None, ...]) -> str:
    """``(3, None)`` -> ``"(..., 3, k)"``."""
    return "(..., " + ", ".join("k" if t is None else str(t) for t in tail) + ")"


def as_float_array(name: str, value: object, tail: tuple[int | None, ...], form: str) -> FloatArray:
    """``value`` as a float64 array whose trailing shape is ``tail`` (None matches any size).

    Rejects ragged input, strings, booleans, complex and object arrays with a
    ValueError that names the argument.
    """
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError) as exc:  # ragged nested lists
        raise ValueError(
            f"Expected `{name}` to be an array of shape {shape_text(tail)} ({form}), "
            f"got a ragged or unreadable value ({exc})"
        ) from None
    if arr.dtype.kind not in "iuf":
        raise ValueError(
            f"Expected `{name}` to be an array of real numbers of shape {shape_text(tail)} "
            f"({form}), got dtype {arr.dtype}"
        )
    ok = arr.ndim >= len(tail) and all(
        t is None or s == t for s, t in zip(arr.shape[arr.ndim - len(tail) :], tail, strict=True)
    )
    if not ok:
        raise ValueError(
            f"Expected `{name}` to have shape {shape_text(tail)} ({form}), got {arr.shape}"
        )
    return arr.astype(np.float64, copy=False)


def check_on_invalid(on_invalid: object) -> OnInvalid:
    if on_invalid not in ("raise", "nan"):
        raise ValueError(f"Expected `on_invalid` to be 'raise' or 'nan', got {on_invalid!r}")
    return on_invalid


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
    bad = np.asarray(bad_elem.reshape(*arr.shape[: arr.ndim - n_tail], -1).any(axis=-1))
    if on_invalid == "raise" and bad.any():
        idx = first_index(bad_elem)
        raise ValueError(f"Expected `{name}` to be finite, got {arr[idx]} at element {idx}")
    return bad


def not_rotation_cases(
    name: str, m: FloatArray, on_invalid: OnInvalid, finite: npt.NDArray[np.bool_] | None = None
) -> npt.NDArray[np.bool_]:
    """Per-case mask of ``(..., 3, 3)`` matrices that are not proper rotations to 1e-6.

    ``finite`` masks out cases already known to be non-finite.  Raises at the
    first bad case when ``on_invalid == "raise"``.
    """
    with np.errstate(invalid="ignore"):
        err = np.abs(m @ np.swapaxes(m, -1, -2) - np.eye(3)).max(axis=(-2, -1))
        det = np.linalg.det(m) if m.size else np.ones(m.shape[:-2])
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
