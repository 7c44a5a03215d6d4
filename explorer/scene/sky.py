"""The two-star tab's sky, computed: where the stars and the sightings are drawn.  No viser.

The world frame is the inertial (basic reference) frame, so a catalogue star sits at its
own unit vector on a celestial sphere of radius :data:`SKY_RADIUS` around the platform.

A sighting is a direction measured in the present platform's coordinates.  It is drawn
as the crew would read it if the platform were where it should be (the desired
platform), so it misses the catalogue star by the platform error.  Torquing turns the
platform and the sighting with it: with the platform at ``m`` the same star is found at
``m present^T s`` in platform coordinates, drawn at ``desired^T m present^T s``.  At
``m = present`` that is the sighting as made; torqued onto the desired platform, it lies
on the catalogue line up to the residual (and the sighting noise).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..scenario.stars import Star, StarView
from . import labels
from .framing import DEFAULT_VIEWPORT, VIEW_DIRECTION, Frame

FloatArray = npt.NDArray[np.float64]

SKY_RADIUS = 7.0
"""Radius of the celestial sphere drawn around the platform, m."""
SKY_FRAME = Frame((0.0, 0.0, 0.0), SKY_RADIUS + 1.6)
"""What the camera frames in the two-star tab: the sphere and its stars' names."""


def unit(v: FloatArray) -> FloatArray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def star_points(catalog: list[Star]) -> FloatArray:
    """(n, 3) world positions of every catalogue star on the celestial sphere."""
    return SKY_RADIUS * unit(np.stack([s.vector for s in catalog]))


CLEARANCE = 30.0
"""A catalogue star's name is left out when the view puts it this close (px) to a
highlighted star, whose marker would cover it."""
NAME_OUT = 1.02
"""A catalogue star's name sits this much further out than its point (times the radius)."""


def screen_axes(direction: FloatArray = VIEW_DIRECTION) -> tuple[FloatArray, FloatArray]:
    """(right, up) of a camera looking along ``direction`` with +Z up."""
    right = np.cross(direction, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    return right, np.cross(right, direction)


LABEL_PX = 12.0
"""A label at viser's own size (``font_screen_scale`` 1)."""
NAME_PX = 9.0
"""A catalogue star's name (``font_screen_scale`` 0.75)."""
HIGHLIGHT_PX = 14.4
"""A highlighted star's label, "star 1: 01 Alpheratz" (``font_screen_scale`` 1.2)."""
CHAR_EM = 0.6
"""A generous mean advance of one character of viser's sans-serif, em."""
MARGIN_PX = 4.0
"""Room kept between a name and a highlighted star's label, px."""


def sky_view(viewport: tuple[float, float, float] = DEFAULT_VIEWPORT) -> labels.View:
    """The camera that frames the sky (:data:`SKY_FRAME`) in ``viewport``, as the tab's
    camera does before the student turns it."""
    return labels.framed_view(SKY_FRAME, viewport)


Tag = tuple[FloatArray, str, float, bool]
"""A label to keep the names from: world position, text, letter size (px), and whether it
hangs below its point (a top-left anchor) rather than standing on it (bottom-left)."""


def _box(
    at: FloatArray, text: str, px: float, below: bool = False
) -> tuple[float, float, float, float]:
    """The screen box (x0, y0, x1, y1), px, of a label anchored at its left end at ``at``."""
    top = float(at[1]) if below else float(at[1]) - 1.3 * px
    return (
        float(at[0]) - MARGIN_PX,
        top - MARGIN_PX,
        float(at[0]) + len(text) * CHAR_EM * px + MARGIN_PX,
        top + 1.3 * px + MARGIN_PX,
    )


def crowded(
    view: labels.View,
    points: FloatArray,
    names: list[str],
    highlighted: FloatArray,
    tags: list[Tag],
) -> npt.NDArray[np.bool_]:
    """(n,) which of the sky's ``points`` (named ``names``) ``view`` puts within
    :data:`CLEARANCE` px of a ``highlighted`` point, or whose name's box meets the box of one
    of the ``tags`` (the highlighted stars' and the sightings' labels), which would print
    over it (a highlighted point itself is not counted)."""
    p, _ = view.project(points * NAME_OUT)
    h, _ = view.project(highlighted)
    at, _ = view.project(np.stack([np.asarray(t[0], dtype=np.float64) for t in tags]))
    d = np.linalg.norm(p[:, None, :] - h[None, :, :], axis=-1)
    itself = np.linalg.norm(points[:, None, :] - highlighted[None, :, :], axis=-1).min(axis=1)
    itself_mask = itself < 1e-6
    near = (d < CLEARANCE).any(axis=1) & ~itself_mask
    boxes = [_box(a, text, px, below) for a, (_, text, px, below) in zip(at, tags, strict=True)]
    for i, (here, name) in enumerate(zip(p, names, strict=True)):
        if near[i] or itself_mask[i]:
            continue
        a = _box(here, name, NAME_PX)
        near[i] = any(a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3] for b in boxes)
    return np.asarray(near)


def sighting_directions(view: StarView, platform: FloatArray | None = None) -> FloatArray:
    """(2, 3) unit world directions of the two sightings, with the present platform at
    ``platform`` (a REFSMMAT; default: where it was when the stars were sighted)."""
    m = view.refsmmat_present if platform is None else platform
    carried = view.sighted @ view.refsmmat_present @ m.T  # rows: m present^T s
    return unit(carried @ view.refsmmat_desired)  # rows: desired^T (m present^T s)


def catalogue_directions(view: StarView) -> FloatArray:
    """(2, 3) unit world directions of the entered stars' catalogue lines."""
    return unit(np.stack([s.vector for s in view.stars]))
