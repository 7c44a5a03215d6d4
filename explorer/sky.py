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

from .framing import VIEW_DIRECTION, Frame
from .model import Star, StarView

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


CLEARANCE = 1.0
"""A catalogue star's name is left out when the framed view puts it this close (m, across
the screen) to a highlighted star, whose own label would print over it."""


def screen_axes(direction: FloatArray = VIEW_DIRECTION) -> tuple[FloatArray, FloatArray]:
    """(right, up) of a camera looking along ``direction`` with +Z up."""
    right = np.cross(direction, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    return right, np.cross(right, direction)


def crowded(points: FloatArray, highlighted: FloatArray) -> npt.NDArray[np.bool_]:
    """(n,) which of the sky's ``points`` the framed view puts within :data:`CLEARANCE` of
    one of the ``highlighted`` points (not counting themselves)."""
    right, up = screen_axes()
    screen = np.stack([right, up])
    p, h = points @ screen.T, highlighted @ screen.T
    d = np.linalg.norm(p[:, None, :] - h[None, :, :], axis=-1)
    return np.asarray(((d < CLEARANCE) & (d > 1e-9)).any(axis=1))


def sighting_directions(view: StarView, platform: FloatArray | None = None) -> FloatArray:
    """(2, 3) unit world directions of the two sightings, with the present platform at
    ``platform`` (a REFSMMAT; default: where it was when the stars were sighted)."""
    m = view.refsmmat_present if platform is None else platform
    carried = view.sighted @ view.refsmmat_present @ m.T  # rows: m present^T s
    return unit(carried @ view.refsmmat_desired)  # rows: desired^T (m present^T s)


def catalogue_directions(view: StarView) -> FloatArray:
    """(2, 3) unit world directions of the entered stars' catalogue lines."""
    return unit(np.stack([s.vector for s in view.stars]))
