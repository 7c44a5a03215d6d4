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
"""The presenter view's panel width, CSS px (:data:`explorer.page_script.PRESENT_PANEL_PX`);
the 36 px beyond the 384 px panel are its margin, as in :data:`PANEL_PX`."""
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


DOCKED = Frame((0.0, 0.0, -0.5), 10.5)


def panel_px(width_px: float, presenting: bool = False) -> float:
    """How much of a ``width_px`` window the panel covers, CSS px (presenter view: wider)."""
    if width_px < NARROW_PX:
        return 0.0
    if presenting:
        return min(PRESENT_PANEL_PX, 0.5 * width_px) + PANEL_PX - 384.0
    return PANEL_PX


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
    right of its object, whichever has room) and one label's height at top and bottom."""
    panel = panel_px(width_px, presenting)
    free = max(width_px - panel, 0.3 * width_px)
    label_w, label_h = label_px
    free_w = max(free - LABEL_SHARE * label_w, 0.5 * free)
    free_h = max(height_px - 2 * label_h, 0.5 * height_px)
    tan_v = math.tan(fov_rad / 2)
    tan_h = tan_v * free_w / height_px  # half-width of the framed area, as a tangent
    tan_v = tan_v * free_h / height_px
    half = math.atan(min(tan_v, tan_h))
    distance = frame.radius / math.sin(half)
    d = np.asarray(direction, dtype=np.float64)
    right = np.cross(d, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    # The free area's centre is panel/2 px left of the screen's: move the camera right.
    shift = (panel / 2) / (height_px / 2) * math.tan(fov_rad / 2) * distance
    center = np.array(frame.center)
    look_at = center + right * shift
    return look_at - d * distance, look_at
