"""Bookkeeping shared by the solvers: batch shape, refused cases, warnings, outputs.

A solver registers its array inputs (each is checked as it comes), freezes the
batch shape, hands the kernel flat component-major copies, marks the cases its
formulas cannot serve, and finally shapes the outputs back.  With
``on_invalid="raise"`` the first refused case raises; with ``"nan"`` refused
cases become NaN with their reason bits.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from .checks import (
    OnInvalid,
    as_float_array,
    index_text,
    nonfinite_cases,
    not_rotation_cases,
)
from .errors import DegenerateGeometryError
from .flags import Reason, Warn

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.int64]


class Cases:
    """The batch of one solver call."""

    def __init__(self, on_invalid: OnInvalid) -> None:
        self.on_invalid = on_invalid
        self._inputs: list[tuple[str, FloatArray]] = []
        self._bad: list[tuple[BoolArray, Reason]] = []
        self.shape: tuple[int, ...] = ()
        self.n = 1
        self._reason: IntArray = np.zeros(1, dtype=np.int64)
        self._input_ok: BoolArray = np.ones(1, dtype=bool)

    def add(self, name: str, arr: FloatArray, *, rotation: bool = False) -> FloatArray:
        """Register an input of shape ``(..., a, b)``; NaN, inf and (for ``rotation``)
        non-rotation matrices are raised at once or marked as refused cases."""
        self._inputs.append((name, arr))
        nonfinite = nonfinite_cases(name, arr, 2, self.on_invalid)
        self._bad.append((nonfinite, Reason.NONFINITE_INPUT))
        if rotation:
            self._bad.append(
                (not_rotation_cases(name, arr, self.on_invalid, ~nonfinite), Reason.NOT_ORTHONORMAL)
            )
        return arr

    def mark(self, mask: BoolArray, reason: Reason) -> None:
        """Mark input cases (a mask over an input's batch shape) as refused for ``reason``."""
        self._bad.append((mask, reason))

    def freeze(self) -> None:
        """Fix the batch shape: the broadcast of every input's leading dimensions."""
        try:
            self.shape = tuple(np.broadcast_shapes(*(a.shape[:-2] for _, a in self._inputs)))
        except ValueError:
            shapes = ", ".join(f"`{name}` {a.shape[:-2]}" for name, a in self._inputs)
            raise ValueError(
                f"Expected the batch (leading) dimensions of the inputs to broadcast, got {shapes}"
            ) from None
        self.n = math.prod(self.shape)
        reason = np.zeros(self.shape, dtype=np.int64)
        for mask, r in self._bad:
            reason |= np.where(np.broadcast_to(mask, self.shape), int(r), 0)
        self._reason = reason.reshape(-1)
        self._input_ok = self._reason == 0

    def flat(self, arr: FloatArray | None) -> FloatArray | None:
        """``(..., a, b)`` as a contiguous component-major ``(a, b, n)`` (``(a, b, 1)`` if it
        has no batch), with non-finite elements (refused cases) replaced by 0."""
        if arr is None:
            return None
        if math.prod(arr.shape[:-2]) == 1:
            out = arr.reshape(*arr.shape[-2:], 1)
        else:
            full = np.broadcast_to(arr, (*self.shape, *arr.shape[-2:])).reshape(-1, *arr.shape[-2:])
            out = np.moveaxis(full, 0, -1)
        out = np.ascontiguousarray(out, dtype=np.float64)
        if not np.isfinite(out).all():
            out = np.where(np.isfinite(out), out, 0.0)
        return out

    def refuse(self, reason: Reason, mask: BoolArray) -> None:
        """Refuse the flat cases in ``mask`` for a geometry ``reason``.  Cases already
        refused for their input are left with that reason alone."""
        clean = (
            self._reason & (Reason.NONFINITE_INPUT | Reason.NOT_ORTHONORMAL | Reason.ZERO_VECTOR)
        ) == 0
        self._reason |= np.where(mask & clean, int(reason), 0)

    def raise_first(self, message: Callable[[Reason, int], tuple[str, str, float]]) -> None:
        """With ``on_invalid="raise"``, raise DegenerateGeometryError for the first refused case."""
        if self.on_invalid != "raise" or not self._reason.any():
            return
        i = int(np.argmax(self._reason != 0))
        code = int(self._reason[i])
        reason = next(r for r in Reason if code & r)
        text, quantity, value = message(reason, i)
        index = self.index(i)
        raise DegenerateGeometryError(
            text + index_text(index),
            quantity=quantity,
            value=value,
            index=index,
            reason=int(reason),
        )

    def index(self, i: int) -> tuple[int, ...]:
        """Batch index of flat case ``i``."""
        return tuple(int(j) for j in np.unravel_index(i, self.shape)) if self.shape else ()

    def describe_warnings(
        self, flags: IntArray, message: Callable[[Warn, int], str]
    ) -> tuple[str, ...]:
        """Warning texts: each message for a single case; counts and the first case for a batch.

        Clears the flags of refused cases in place.
        """
        flags[self._reason != 0] = 0
        out: list[str] = []
        if not flags.any():
            return ()
        for w in Warn:
            hit = (flags & int(w)) != 0
            count = int(hit.sum())
            if not count:
                continue
            i = int(np.argmax(hit))
            if not self.shape:
                out.append(message(w, i))
            else:
                out.append(
                    f"{w.name.lower() if w.name else w}: {count} of {self.n} cases; first at "
                    f"index {self.index(i)}: {message(w, i)}"
                )
        return tuple(out)

    def valid(self) -> npt.NDArray[np.bool_]:
        return (self._reason == 0).reshape(self.shape)[()]

    def reasons(self) -> IntArray:
        return self._reason.reshape(self.shape)[()]

    def shaped(self, flat: IntArray) -> IntArray:
        """A flat per-case ``(n,)`` array in the batch shape."""
        return flat.reshape(self.shape)[()]

    def output(self, res: dict[str, FloatArray], key: str, n_tail: int = 0) -> FloatArray:
        """Kernel output ``(*tail, n)`` as ``(*batch, *tail)``, NaN for refused cases."""
        val = res[key]
        out = val.transpose(val.ndim - 1, *range(val.ndim - 1)).reshape(
            (*self.shape, *val.shape[:-1])
        )
        if self._reason.any():
            bad = (self._reason != 0).reshape(self.shape + (1,) * n_tail)
            out = np.where(bad, np.nan, out)
        return np.ascontiguousarray(out) if out.ndim else out[()]


def finish(cases: Cases, res: dict[str, FloatArray]) -> Callable[..., FloatArray]:
    """``f(key, n_tail=0)``: the shaped output of ``key``."""
    return lambda key, n_tail=0: cases.output(res, key, n_tail)


def prepare_refsmmat_option(
    cases: Cases, refsmmat_csm: npt.ArrayLike | None, refsmmat_lm_desired: npt.ArrayLike | None
) -> FloatArray | None:
    """Check the REFSMMAT option's two matrices (both or neither) and return
    ``G = REFSMMAT_LM,desired REFSMMAT_CSM,actual^T`` so that ``A1 = G A``."""
    if (refsmmat_csm is None) != (refsmmat_lm_desired is None):
        given = "refsmmat_csm" if refsmmat_csm is not None else "refsmmat_lm_desired"
        raise ValueError(
            "Expected `refsmmat_csm` and `refsmmat_lm_desired` both or neither (the REFSMMAT "
            f"option needs the CSM actual and the LM desired REFSMMAT), got only `{given}`"
        )
    if refsmmat_csm is None:
        return None
    form = "a rotation matrix, inertial to stable member"
    rc = cases.add(
        "refsmmat_csm", as_float_array("refsmmat_csm", refsmmat_csm, (3, 3), form), rotation=True
    )
    rd = cases.add(
        "refsmmat_lm_desired",
        as_float_array("refsmmat_lm_desired", refsmmat_lm_desired, (3, 3), form),
        rotation=True,
    )
    with np.errstate(invalid="ignore", over="ignore"):
        return rd @ np.swapaxes(rc, -1, -2)
