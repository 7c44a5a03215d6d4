"""Component-major vector algebra for the batch kernels.

A batch of 3-vectors is held as an array of shape ``(3, n)`` and a batch of
3x3 matrices as ``(3, 3, n)``, so every component is one contiguous row and each
operation is a single pass of numpy over the batch.  This is where the speed of
the solvers comes from; the formulas stay those of the documents.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .checks import power_of_two_scale

FloatArray = npt.NDArray[np.float64]


def dot(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a . b`` for ``(3, n)`` vectors, shape ``(n,)``."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def alloc(lead: tuple[int, ...], *rows: FloatArray) -> FloatArray:
    """Output of shape ``(*lead, n)``, n the longest batch among ``rows`` (1 broadcasts).

    Filling a preallocated array row by row costs a fraction of ``np.stack``,
    which matters for single cases, where call overhead is all there is.
    """
    return np.empty((*lead, max(r.shape[-1] for r in rows)))


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a x b`` for ``(3, n)`` vectors."""
    out = alloc((3,), a[0], b[0])
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]
    return out


def unit(a: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The documents' ``Unit[a]`` and ``|a|``.

    Where ``|a| = 0`` the result is 0 instead of 0/0; callers test the returned
    norm against their threshold and refuse those cases.  Below a norm of 1e-150
    (always a refused case: every caller refuses 1e-3) the result is ``a * 1e150``,
    shorter than 1, so that the refused case's garbage cannot overflow the formulas
    after it (a 1e-200 vector, whose square underflows, would otherwise become 1e100).
    """
    norm = np.sqrt(dot(a, a))
    return a * (1.0 / np.maximum(norm, 1e-150)), norm


def unit_any(a: FloatArray) -> FloatArray:
    """``Unit[a]`` for ``(3, n)`` vectors of any finite length (1e-300 or 1e300).

    Each vector is first scaled by the power of two that brings its largest
    component into [0.5, 1), so that ``|a|^2`` neither overflows nor underflows.
    The scaling is exact, and so the result has the same bits as :func:`unit`
    wherever that one does not overflow.  Zero stays zero.
    """
    big = np.maximum(np.maximum(np.abs(a[0]), np.abs(a[1])), np.abs(a[2]))
    return unit(a * power_of_two_scale(big))[0]


def transpose_times(n: FloatArray, m: FloatArray) -> FloatArray:
    """``N^T M`` for ``(3, 3, n)`` matrices (1969 eq 12, 1972 eq 10).

    Every case is computed by the same sequence of operations whatever the
    batch size, so that a batch equals a loop over singles to the last bit:
    einsum does that (and fastest) when both have the same batch length,
    which tests/test_properties.py pins; a broadcast one is written out.
    """
    if n.shape == m.shape:
        return np.einsum("ki...,kj...->ij...", n, m, optimize=False)
    out = alloc((3, 3), n[0, 0], m[0, 0])
    tmp = np.empty(out.shape[-1])
    for i in range(3):
        for j in range(3):
            o = out[i, j]
            np.multiply(n[0, i], m[0, j], out=o)
            o += np.multiply(n[1, i], m[1, j], out=tmp)
            o += np.multiply(n[2, i], m[2, j], out=tmp)
    return out


def times(g: FloatArray, a: FloatArray) -> FloatArray:
    """``G A`` for ``(3, 3, n)`` (or ``(3, 3, 1)``) matrices, element by element."""
    out = alloc((3, 3), g[0, 0], a[0, 0])
    tmp = np.empty(out.shape[-1])
    for i in range(3):
        for j in range(3):
            o = out[i, j]
            np.multiply(g[i, 0], a[0, j], out=o)
            o += np.multiply(g[i, 1], a[1, j], out=tmp)
            o += np.multiply(g[i, 2], a[2, j], out=tmp)
    return out


def matvec(m: FloatArray, v: FloatArray) -> FloatArray:
    """``M v`` for ``(3, 3, n)`` matrices and ``(3, n)`` vectors, element by element."""
    out = alloc((3,), m[0, 0], v[0])
    for i in range(3):
        out[i] = m[i, 0] * v[0] + m[i, 1] * v[1] + m[i, 2] * v[2]
    return out


def matvecs(m: FloatArray, v: FloatArray) -> FloatArray:
    """``M v`` for ``(3, 3, n)`` matrices and P vectors each, ``(P, 3, n)``."""
    out = np.empty(np.broadcast_shapes(v.shape, (1, 3, m.shape[-1])))
    for i in range(3):
        out[:, i] = m[i, 0] * v[:, 0] + m[i, 1] * v[:, 1] + m[i, 2] * v[:, 2]
    return out
