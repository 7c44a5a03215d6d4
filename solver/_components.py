"""Component-major vector algebra for the batch kernels.

A batch of 3-vectors is held as an array of shape ``(3, n)`` and a batch of
3x3 matrices as ``(3, 3, n)``, so every component is one contiguous row and each
operation is a single pass of numpy over the batch.  This is where the speed of
the solvers comes from; the formulas stay those of the documents.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


def dot(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a . b`` for ``(3, n)`` vectors, shape ``(n,)``."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a x b`` for ``(3, n)`` vectors."""
    return np.stack(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def unit(a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The documents' ``Unit[a]`` and ``|a|``.

    Where ``|a| = 0`` the result is 0 instead of 0/0; callers test the returned
    norm against their threshold and refuse those cases.
    """
    norm = np.sqrt(dot(a, a))
    return a * (1.0 / np.where(norm > 0.0, norm, 1.0)), norm


def arccos_clipped(c: FloatArray) -> FloatArray:
    """ARCOS of a cosine that rounding may have pushed a few ulp beyond [-1, 1]."""
    return np.arccos(np.clip(c, -1.0, 1.0))


def transpose_times(n: FloatArray, m: FloatArray) -> FloatArray:
    """``N^T M`` for ``(3, 3, n)`` matrices (1969 eq 12, 1972 eq 10)."""
    return np.einsum("ki...,kj...->ij...", n, m, optimize=False)


def times(g: FloatArray, a: FloatArray) -> FloatArray:
    """``G A`` for ``(3, 3, n)`` (or ``(3, 3, 1)``) matrices."""
    return np.einsum("ik...,kj...->ij...", g, a, optimize=False)
