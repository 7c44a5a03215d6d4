"""Angle units and the Apollo coupling data unit (CDU) resolution.

The library works in radians; multiply by these constants at the edges.
"""

import math

DEG = math.pi / 180.0
"""One degree in radians."""

ARCSEC = DEG / 3600.0
"""One arcsecond in radians."""

CDU_COUNT = 2.0 * math.pi / 2**15
"""One Apollo CDU count, 2^-15 revolution, in radians (39.55 arcsec)."""

CDU_SIGMA = CDU_COUNT / math.sqrt(12.0)
"""Standard deviation of a reading quantized to one CDU count (uniform error), radians."""
