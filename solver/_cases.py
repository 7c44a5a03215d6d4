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
    batch_shape,
    check_both_or_neither,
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
        self._deferred: list[tuple[str, FloatArray]] = []
        self.shape: tuple[int, ...] = ()
        self.n = 1
        self._reason: IntArray = np.zeros(1, dtype=np.int64)

    def add(
        self, name: str, arr: FloatArray, *, rotation: bool = False, kernel_checks: bool = False
    ) -> FloatArray:
        """Register an input of shape ``(..., a, b)``; NaN, inf and (for ``rotation``)
        non-rotation matrices are raised at once or marked as refused cases.

        With ``kernel_checks`` the finiteness test is left to the kernel, which
        runs it chunk by chunk on every core and reports it to :meth:`nonfinite`.
        For ``rotation`` the result has the identity in place of each refused matrix:
        those cases come back NaN anyway, and a 1e308 or NaN stand-in would only make
        the formulas overflow or warn on their way there.
        """
        self._inputs.append((name, arr))
        if kernel_checks:
            self._deferred.append((name, arr))
            return arr
        nonfinite = nonfinite_cases(name, arr, 2, self.on_invalid)
        self._bad.append((nonfinite, Reason.NONFINITE_INPUT))
        if rotation:
            not_rotation = not_rotation_cases(name, arr, self.on_invalid, ~nonfinite)
            self._bad.append((not_rotation, Reason.NOT_ORTHONORMAL))
            refused = nonfinite | not_rotation
            if refused.any():
                arr = np.where(refused[..., None, None], np.eye(3), arr)
        return arr

    def mark(self, mask: BoolArray, reason: Reason) -> None:
        """Mark input cases (a mask over an input's batch shape) as refused for ``reason``."""
        self._bad.append((mask, reason))

    def freeze(self) -> None:
        """Fix the batch shape: the broadcast of every input's leading dimensions."""
        self.shape = batch_shape([(name, a, 2) for name, a in self._inputs])
        self.n = math.prod(self.shape)
        reason = np.zeros(self.shape, dtype=np.int64)
        for mask, r in self._bad:
            reason |= np.where(np.broadcast_to(mask, self.shape), int(r), 0)
        self._reason = reason.reshape(-1)

    def rows(self, arr: FloatArray | None) -> FloatArray | None:
        """``(..., a, b)`` batch-first as ``(n, a, b)``, or ``(1, a, b)`` if it has no batch
        (it then broadcasts); a view unless broadcasting needs a copy."""
        if arr is None:
            return None
        tail = arr.shape[-2:]
        if math.prod(arr.shape[:-2]) == 1:
            return arr.reshape(1, *tail)
        return np.broadcast_to(arr, (*self.shape, *tail)).reshape(-1, *tail)

    @property
    def sanitize(self) -> bool:
        """Some checked input holds NaN or inf: zero it before the kernel (those cases are
        refused); ``kernel_checks`` inputs are the kernel's own business."""
        return bool((self._reason & int(Reason.NONFINITE_INPUT)).any())

    def nonfinite(self, bad: BoolArray) -> None:
        """The kernel found NaN or inf in the flat cases ``bad`` of the ``kernel_checks``
        inputs: raise as :meth:`add` would, or refuse those cases."""
        if not bad.any():
            return
        if self.on_invalid == "raise":
            for name, arr in self._deferred:  # the first offending input raises, by name
                nonfinite_cases(name, arr, 2, "raise")
        self._reason = np.where(bad, self._reason | int(Reason.NONFINITE_INPUT), self._reason)

    def merge(self, geometry: IntArray) -> None:
        """Add the kernel's geometry reasons (flat ``(n,)``), except where an input was refused."""
        self._reason = np.where(self._reason != 0, self._reason, geometry)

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
        if self._reason.any():
            flags[self._reason != 0] = 0
        present = int(np.bitwise_or.reduce(flags)) if flags.size else 0
        out: list[str] = []
        for w in Warn:
            if not present & int(w):
                continue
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

    def output(self, val: FloatArray) -> FloatArray:
        """Kernel output ``(*tail, n)`` as ``(*batch, *tail)``, NaN for refused cases."""
        if self._reason.any():
            val[..., self._reason != 0] = np.nan  # the kernel's own buffer: no copy
        # A view, not a copy: the batch axis moves to the front by strides alone.
        out = val.transpose(val.ndim - 1, *range(val.ndim - 1)).reshape(
            (*self.shape, *val.shape[:-1])
        )
        return out if out.ndim else out[()]


def prepare_refsmmat_option(
    cases: Cases, refsmmat_csm: npt.ArrayLike | None, refsmmat_lm_desired: npt.ArrayLike | None
) -> FloatArray | None:
    """Check the REFSMMAT option's two matrices (both or neither) and return
    ``G = REFSMMAT_LM,desired REFSMMAT_CSM,actual^T`` so that ``A1 = G A``."""
    if not check_both_or_neither(
        ("refsmmat_csm", "refsmmat_lm_desired"),
        (refsmmat_csm, refsmmat_lm_desired),
        "the REFSMMAT option needs the CSM actual and the LM desired REFSMMAT",
    ):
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
    batch_shape([("refsmmat_csm", rc, 2), ("refsmmat_lm_desired", rd, 2)])
    return rd @ np.swapaxes(rc, -1, -2)  # refused matrices are identities here: no overflow
