"""Sines and cosines of gimbal angles for the batch kernels (:mod:`solver.gimbals`): a sine
and cosine pair with the argument reduced once, and, for whole CDU counts, the table of
every count (bit for bit ``np.sin``/``np.cos``)."""

from __future__ import annotations

import functools

import numpy as np
import numpy.typing as npt

from .units import CDU_COUNT

FloatArray = npt.NDArray[np.float64]


TWO_PI_PARTS = (6.283185303211212, 3.968374295837407e-09, 2.2884754904439327e-17)
"""2 pi in three parts, the first two of 27 bits: k times them is exact for |k| < 2^26."""


def sin_cos(x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``(sin x, cos x)`` from one tangent of the quarter angle.

    ``x`` is reduced by whole turns to [-pi, pi] (Cody-Waite, exact for any
    angle a gimbal can read); then ``u = tan(x/4)``, whose argument lies in
    tan's fast range [-pi/4, pi/4]; ``sin(x/2) = 2u/(1+u^2)``,
    ``cos(x/2) = (1-u^2)/(1+u^2)``; and the double angle gives sin x and
    cos x.  One transcendental call, and a cheap one, instead of two: the
    method needs both of all 18 gimbal angles of a case, most of a batch's
    work.  Within 4 ulp of np.sin and np.cos (``tests/test_gimbals.py``).
    """
    p1, p2, p3 = TWO_PI_PARTS
    k = np.rint(x * (0.5 / np.pi))
    # In place from here: each line one pass over the batch, no temporaries to allocate.
    r = np.multiply(k, -p1)
    r += x
    r -= k * p2
    r -= k * p3
    r *= 0.25
    np.tan(r, out=r)  # u = tan(x / 4)
    u2 = np.multiply(r, r)
    d = np.add(u2, 1.0)
    np.reciprocal(d, out=d)
    sin_half = r
    sin_half *= 2.0
    sin_half *= d
    cos_half = np.subtract(1.0, u2, out=u2)
    cos_half *= d
    sin = np.multiply(sin_half, cos_half)
    sin *= 2.0
    cos = np.subtract(cos_half, sin_half, out=d)
    cos *= cos_half + sin_half
    return sin, cos


COUNTS = 2**16
"""Entries of the count table: the whole CDU counts -2^15 to 2^15 - 1, angles in [-2 pi, 2 pi)."""


_PER_COUNT = 1.0 / CDU_COUNT


_LOOK_FIRST = 16
"""Readings looked at before the whole batch: a batch that is not whole counts pays for these only."""


@functools.cache
def count_table() -> tuple[FloatArray, FloatArray]:
    """``sin_cos(k CDU_COUNT)`` for the :data:`COUNTS` whole counts ``k = -2^15 ... 2^15 - 1``
    (entry ``k + 2^15``): made by :func:`sin_cos` itself, once, so that a reading's sine and
    cosine from the table are those of :func:`sin_cos` to the last bit."""
    k = np.arange(-COUNTS // 2, COUNTS // 2, dtype=np.float64)
    sin, cos = sin_cos(k * CDU_COUNT)
    sin.flags.writeable = cos.flags.writeable = False
    return sin, cos


def count_sin_cos(x: FloatArray) -> tuple[FloatArray, FloatArray] | None:
    """:func:`sin_cos` of readings that are all whole CDU counts, from :func:`count_table`;
    None if any is not (or is not finite, or is a count beyond a turn either way).

    A CDU reads a gimbal in counts of 2 pi / 2^15 and the simulator quantizes to them, so a
    batch of readings is usually ``k * CDU_COUNT`` exactly, for whole ``k``; then two lookups
    replace the tangent's dozen passes (the method's largest cost).  The test is exact:
    ``rint(x / CDU_COUNT) * CDU_COUNT == x``.  The answers are the same either way, since
    the table is :func:`sin_cos`'s own output; the caller runs :func:`sin_cos` on None.
    """
    flat = x.reshape(-1)
    if not flat.size or not _whole(flat[:_LOOK_FIRST])[0]:
        return None
    ok, k = _whole(flat)
    if not ok:
        return None
    index = k.astype(np.intp)
    index += COUNTS // 2
    sin, cos = count_table()
    return sin.take(index).reshape(x.shape), cos.take(index).reshape(x.shape)


def _whole(x: FloatArray) -> tuple[bool, FloatArray]:
    """Whether every angle of ``x`` (flat) is a whole count within the table, and the counts."""
    k = np.multiply(x, _PER_COUNT)
    np.rint(k, out=k)  # NaN stays NaN and fails the test below; inf fails the range
    if not np.array_equal(k * CDU_COUNT, x):
        return False, k
    return bool(k.min() >= -COUNTS // 2 and k.max() < COUNTS // 2), k
