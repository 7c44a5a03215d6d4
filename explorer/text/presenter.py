"""The presenter view's sizes for what viser's rem scaling does not reach: lengths written
in CSS px (the accuracy map's HTML) and uPlot's options (fonts drawn on its canvas).

Mantine's ``--mantine-scale`` (:mod:`explorer.server.page_script`) scales the panel's text, which
is in rem; the map and the |MGA| plot give their sizes in px, so the server scales those.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

_PX = re.compile(r"(\d+(?:\.\d+)?)px")
_LENGTHS = ("size", "labelSize", "gap")
"""uPlot axis options that are lengths in CSS px (the room for ticks and the label)."""


def scaled_px(css: str, scale: float) -> str:
    """``css`` with every ``<number>px`` length times ``scale``, to whole px (``"bold 14px sans"`` at
    1.5: ``"bold 21px sans"``)."""
    if scale == 1.0:
        return css
    # Whole px: uPlot reads a font's size with the pattern (\d+)px, so "23.1px" would read 1.
    return _PX.sub(lambda m: f"{round(float(m[1]) * scale)}px", css)


def scaled_axes(axes: Iterable[dict[str, object]], scale: float) -> tuple[dict[str, object], ...]:
    """uPlot ``axes`` with their fonts and their px lengths times ``scale``."""
    out = []
    for axis in axes:
        a = dict(axis)
        for key in ("font", "labelFont"):
            if isinstance(a.get(key), str):
                a[key] = scaled_px(str(a[key]), scale)
        for key in _LENGTHS:
            value = a.get(key)
            if isinstance(value, int | float):
                a[key] = value * scale
        out.append(a)
    return tuple(out)
