"""Small linear algebra of the least-squares kernel (:mod:`solver.least_squares`) on batches
laid out component-major: cross products, symmetric inverses, and sums in a fixed order."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


def cross_add(out: FloatArray, a: FloatArray, b: FloatArray, scale: FloatArray) -> None:
    """``out += scale (a x b)`` for ``a`` (3, n), ``b`` (P, 3, n), ``scale`` (n,)."""
    sa = a * scale
    out[:, 0] += sa[1] * b[:, 2] - sa[2] * b[:, 1]
    out[:, 1] += sa[2] * b[:, 0] - sa[0] * b[:, 2]
    out[:, 2] += sa[0] * b[:, 1] - sa[1] * b[:, 0]


def inverse_sym(p: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Inverse and determinant of symmetric (3, 3, n) matrices (adjugate over determinant)."""
    adj = np.empty_like(p)
    adj[0, 0] = p[1, 1] * p[2, 2] - p[1, 2] * p[2, 1]
    adj[0, 1] = p[0, 2] * p[2, 1] - p[0, 1] * p[2, 2]
    adj[0, 2] = p[0, 1] * p[1, 2] - p[0, 2] * p[1, 1]
    adj[1, 1] = p[0, 0] * p[2, 2] - p[0, 2] * p[2, 0]
    adj[1, 2] = p[0, 2] * p[1, 0] - p[0, 0] * p[1, 2]
    adj[2, 2] = p[0, 0] * p[1, 1] - p[0, 1] * p[1, 0]
    adj[1, 0], adj[2, 0], adj[2, 1] = adj[0, 1], adj[0, 2], adj[1, 2]
    det = p[0, 0] * adj[0, 0] + p[0, 1] * adj[1, 0] + p[0, 2] * adj[2, 0]
    return adj, det


def total_in_order(terms: FloatArray) -> FloatArray:
    """``terms[0] + terms[1] + ...`` in that order, whatever the batch: a batch then gives
    each case the bits it gets alone (a reduction's order may depend on the layout)."""
    out = terms[0].copy()
    for t in terms[1:]:
        out += t
    return out


def outer_sum(w: FloatArray, u: FloatArray, v: FloatArray) -> FloatArray:
    """``sum_m w_m u_m v_m^T`` (3, 3, n) of weights (m, n) and vectors (m, 3, n)."""
    out = np.empty((3, 3, w.shape[-1]))
    wu = w[:, None] * u
    for i in range(3):
        for j in range(3):
            out[i, j] = total_in_order(wu[:, i] * v[:, j])
    return out
