"""Where the camera goes so that a scene fills the part of the window the panel leaves free.

Pure geometry, no viser: the session passes the browser's viewport size.
viser's control panel floats over the right-hand side of the canvas; the
scene is framed in the rest, by moving the camera sideways (a pure
translation, so the view direction stays the same) and back far enough.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

PANEL_PX = 420.0
"""Width of viser's "large" floating control panel and its margin, CSS px (measured)."""
PRESENT_PANEL_PX = 640.0
"""The presenter view's panel width, CSS px (the page script sets it); the 36 px beyond the
384 px panel are its margin, as in :data:`PANEL_PX`."""
PRESENT_SCALE = 1.65
"""Presenter view: every size of viser's panel (Mantine's rem sizes) times this: its text
13 px to 21 px, its matrices (code) 11 px to 18 px, and its width with them; the 3D labels
and the map with them."""
NARROW_PX = 700.0
"""Below this width the panel is collapsed to its title bar, so nothing is covered."""
LABEL_SHARE = 1.0
"""How much of the widest label's width the framing leaves free, half at each side."""
VIEW_DIRECTION = np.array([-17.0, 12.0, -10.0]) / math.sqrt(17.0**2 + 12.0**2 + 10.0**2)
"""Direction the camera looks along (from above, in front and to one side of the stack)."""


@dataclass(frozen=True)
class Frame:
    """A scene to frame: the centre and radius of a sphere around it, m."""

    center: tuple[float, float, float]
    radius: float


DOCKED = Frame((0.0, 0.0, 0.0), 11.0)
"""The docked stack turns about the docking interface at the origin, so a sphere there that
holds its farthest point (the SPS bell's rim, 10.97 m) holds the stack and its triads at
every attitude."""


def panel_px(width_px: float, presenting: bool = False) -> float:
    """How much of a ``width_px`` window the panel covers, CSS px (presenter view: wider)."""
    if width_px < NARROW_PX:
        return 0.0
    if presenting:
        return min(PRESENT_PANEL_PX, 0.5 * width_px) + PANEL_PX - 384.0
    return PANEL_PX


@dataclass(frozen=True)
class _Span:
    """The free area along one screen axis, as the tangents of its edges' view angles."""

    lo: float
    hi: float

    def depth(self, radius: float) -> float:
        """The least depth at which a sphere of ``radius`` fits between the edges' planes."""
        return radius * (math.hypot(1.0, self.lo) + math.hypot(1.0, self.hi)) / (self.hi - self.lo)

    def offset(self, radius: float, depth: float) -> float:
        """Where the sphere's centre goes at ``depth``, off the view axis: midway between
        the nearest places the two planes allow it."""
        k_lo, k_hi = math.hypot(1.0, self.lo), math.hypot(1.0, self.hi)
        return ((self.lo + self.hi) * depth + radius * (k_lo - k_hi)) / 2


DEFAULT_VIEWPORT = (1280.0, 800.0, math.radians(75.0))
"""Width, height (CSS px) and vertical field of view until the page reports its own (75 deg:
viser's page camera, measured in Chromium)."""


def camera_pose(
    frame: Frame,
    width_px: float,
    height_px: float,
    fov_rad: float,
    label_px: tuple[float, float] = (0.0, 0.0),
    direction: FloatArray = VIEW_DIRECTION,
    presenting: bool = False,
) -> tuple[FloatArray, FloatArray]:
    """(position, look_at) for a camera of vertical field of view ``fov_rad`` showing the
    whole of ``frame`` in the part of a ``width_px`` x ``height_px`` viewport left of the panel,
    looking along unit ``direction`` (the IMU close-up picks its own).

    ``label_px``: the (width, height) of the scene's widest label box.  Labels keep their
    screen size while the scene shrinks with distance, so the scene is framed in the free
    area less a margin for them: half a label's width at each side (a label goes left or
    right of its object, whichever has room) and one label's height at top and bottom.

    The sphere is fitted between the free area's four edge planes, not in a cone about the
    view axis: the free area's centre is off the axis (the panel covers the right), and off
    the axis a sphere's image is larger than on it (by 11 % beside the presenter view's
    panel at 1920 x 1080, which cut the CSM)."""
    panel = panel_px(width_px, presenting)
    free = max(width_px - panel, 0.3 * width_px)
    label_w, label_h = label_px
    margin_w = min(LABEL_SHARE * label_w, 0.5 * free) / 2
    margin_h = min(label_h, 0.25 * height_px)
    per_px = math.tan(fov_rad / 2) / (height_px / 2)  # screen tangent per px off the centre
    across = _Span((margin_w - width_px / 2) * per_px, (free - margin_w - width_px / 2) * per_px)
    down = _Span((margin_h - height_px / 2) * per_px, (height_px / 2 - margin_h) * per_px)
    r = frame.radius
    depth = max(across.depth(r), down.depth(r))
    d = np.asarray(direction, dtype=np.float64)
    right = np.cross(d, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, d)
    # The camera goes where the sphere's centre is at (x, y) off its axis, ``depth`` ahead.
    x, y = across.offset(r, depth), down.offset(r, depth)
    look_at = np.array(frame.center) - right * x - up * y
    return look_at - d * depth, look_at
