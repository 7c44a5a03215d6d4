"""Exact, mergeable tallies of residuals: counts over fixed log-spaced bins, sums and maxima.

A dispersion study runs its blocks anywhere (threads, worker processes, a cluster), so what a
block sends back must merge into the same totals whatever the order of arrival and however
many workers there were.  Counts are integers, so they merge exactly; the float sums are
merged block by block in block order (:mod:`solver.dispersion` does it), so they round the
same way every time.  Nothing here grows with the number of cases: a tally is a few
thousand integers.

Bins: :data:`BINS_PER_DECADE` per decade of arcsec from :data:`LOW_ARCSEC` to
:data:`HIGH_ARCSEC`, plus one bin below (0 included) and one above.  A percentile read from
the bins is the geometric centre of the bin that holds the order statistic of rank
``ceil(p n)``, so it is within a factor ``10 ** (1 / (2 BINS_PER_DECADE))`` (0.58 %) of it:
:data:`RELATIVE_RESOLUTION`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

BINS_PER_DECADE = 200
LOW_ARCSEC = 1e-6
"""Lower edge of the first bin: residuals below it (0 too) share the bin under it."""
DECADES = 13
HIGH_ARCSEC = LOW_ARCSEC * 10.0**DECADES
"""Upper edge of the last bin (1e7 arcsec, beyond the largest angle, 648000 arcsec)."""
BINS = BINS_PER_DECADE * DECADES + 2
"""Bins of a tally: the one under LOW_ARCSEC, the log-spaced ones, the one over HIGH_ARCSEC."""
RELATIVE_RESOLUTION = 10.0 ** (1.0 / (2 * BINS_PER_DECADE)) - 1.0
"""Largest relative distance of a percentile read from the bins to the order statistic."""
Z95 = 1.959963984540054
"""The standard normal's 97.5 % point: two-sided 95 % intervals."""


def bin_index(arcsec: FloatArray) -> IntArray:
    """The bin of each finite residual >= 0 (arcsec)."""
    with np.errstate(divide="ignore"):
        pos = np.floor((np.log10(arcsec) - math.log10(LOW_ARCSEC)) * BINS_PER_DECADE)
    pos = np.where(arcsec < LOW_ARCSEC, -1.0, pos)
    return (np.clip(pos, -1.0, BINS - 2) + 1).astype(np.int64)


def bin_center(i: int) -> float:
    """Geometric centre of bin ``i`` (arcsec): 0 for the bin under LOW_ARCSEC, HIGH_ARCSEC
    for the one above."""
    if i <= 0:
        return 0.0
    if i >= BINS - 1:
        return HIGH_ARCSEC
    return LOW_ARCSEC * 10.0 ** ((i - 0.5) / BINS_PER_DECADE)


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a proportion ``k / n`` (``(0, 1)`` for n = 0)."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    z2n = z * z / n
    centre = (p + z2n / 2.0) / (1.0 + z2n)
    half = z / (1.0 + z2n) * math.sqrt(p * (1.0 - p) / n + z2n / (4.0 * n))
    # At k = 0 (k = n) the lower (upper) end is exactly 0 (1); rounding would leave ~1e-17.
    lo = 0.0 if k == 0 else max(0.0, centre - half)
    hi = 1.0 if k == n else min(1.0, centre + half)
    return lo, hi


@dataclass
class Tally:
    """Residuals of one method (arcsec): bin counts, the count, sum, sum of squares and
    maximum of the solved cases, counts over each threshold, refused cases by reason."""

    thresholds: tuple[float, ...]
    counts: IntArray = field(default_factory=lambda: np.zeros(BINS, dtype=np.int64))
    n: int = 0
    total: float = 0.0
    total_sq: float = 0.0
    max: float = 0.0
    over: list[int] = field(default_factory=list)
    refused: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.over:
            self.over = [0] * len(self.thresholds)

    def add(self, arcsec: FloatArray) -> None:
        """Tally the finite residuals of a block (NaN, a refused case, is not counted here:
        :meth:`refuse` counts it)."""
        r = arcsec[np.isfinite(arcsec)]
        self.counts += np.bincount(bin_index(r), minlength=BINS)
        self.n += int(r.size)
        self.total += float(np.sum(r))
        self.total_sq += float(np.sum(r * r))
        self.max = max(self.max, float(r.max(initial=0.0)))
        for j, t in enumerate(self.thresholds):
            self.over[j] += int(np.count_nonzero(r > t))

    def refuse(self, reasons: dict[str, int]) -> None:
        for name, count in reasons.items():
            self.refused[name] = self.refused.get(name, 0) + count

    def merge(self, other: Tally) -> None:
        """Add another block's tally (in block order, for the float sums to round alike)."""
        self.counts += other.counts
        self.n += other.n
        self.total += other.total
        self.total_sq += other.total_sq
        self.max = max(self.max, other.max)
        self.over = [a + b for a, b in zip(self.over, other.over, strict=True)]
        self.refuse(other.refused)

    def percentile(self, per_mille: int) -> float:
        """The ``per_mille / 1000`` quantile read from the bins: the centre of the bin of the
        order statistic of rank ``ceil(p n)``, or the maximum where that is below the centre
        (NaN with no solved case).

        The order statistic is never above the maximum, which can lie in the lower half of
        the same bin: the centre alone then reads above it (a 99.9th percentile of 649,381.6
        arcsec over a maximum of 647,972.1, above 180 deg).  The maximum is nearer the order
        statistic than the centre is, so the 0.58 % bound holds."""
        if self.n == 0:
            return math.nan
        rank = max(1, -(-per_mille * self.n // 1000))  # ceil, in integers
        return min(bin_center(int(np.searchsorted(np.cumsum(self.counts), rank))), self.max)

    def rms(self) -> float:
        return math.sqrt(self.total_sq / self.n) if self.n else math.nan

    def mean(self) -> float:
        return self.total / self.n if self.n else math.nan
