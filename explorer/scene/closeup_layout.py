"""The IMU close-up's layout: where the two IMUs stand and the camera looks from.  No viser.

Pure geometry on the IMUs' poses (:mod:`explorer.scenario.gimbal_pose`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from solver.units import DEG

from ..scenario.gimbal_pose import NORMAL_OF_OUTER, GimbalPose, Ring
from .framing import Frame

FloatArray = npt.NDArray[np.float64]

# The close-up's layout --------------------------------------------------------------------

TILTS = (25.0 * DEG, 45.0 * DEG)
"""The close-up camera looks this far off the outer ring's normal, turned about the outer
axis: the outer and inner axes stay across the screen at their true angle, and the middle
ring is not seen edge-on."""
ELEVATION = -0.45
"""The z of the view direction the close-up prefers (looking down about 27 deg)."""
MAX_ELEVATION = 0.75
"""Largest |z| of the close-up's view direction (the orbit controls keep +Z up)."""
SPACING = 4.6
"""Distance between the two IMUs' centres in the close-up, m."""


@dataclass(frozen=True)
class Layout:
    """Where the close-up puts the two IMUs and looks from: unit ``direction`` the camera
    looks along, screen ``right`` and ``up``, each IMU's centre (CSM, LM)."""

    direction: FloatArray
    right: FloatArray
    up: FloatArray
    centers: tuple[FloatArray, FloatArray]


def _unit(v: FloatArray) -> FloatArray:
    return v / np.linalg.norm(v)


def layout(pose: GimbalPose) -> Layout:
    """A view of ``pose`` (the CSM's) that shows its inner and outer axes across the screen.

    The camera looks at the outer ring's face, turned about the outer axis by one of
    :data:`TILTS` towards the side that looks down about as steeply as :data:`ELEVATION`.
    Near gimbal lock the inner axis lies in the outer ring's plane too, so the two axes are
    seen nearly at their true (small) angle.  With a nominal docking the LM's outer axis is
    antiparallel to the CSM's and its inner axis (on a nearly common platform) parallel, so
    the same view serves both IMUs.
    """
    outer = pose.axis(Ring.OUTER)
    normal = pose.world(Ring.OUTER)[:, NORMAL_OF_OUTER]  # the outer ring's plane is X-Z
    side = np.cross(outer, normal)
    candidates = [
        -(math.cos(t) * n + math.sin(t) * s)
        for n in (normal, -normal)
        for t in TILTS
        for s in (side, -side)
    ]
    d = min(candidates, key=lambda c: abs(float(c[2]) - ELEVATION))
    if abs(d[2]) > MAX_ELEVATION:
        h = math.sqrt(1.0 - MAX_ELEVATION**2) / max(math.hypot(d[0], d[1]), 1e-9)
        d = np.array([d[0] * h, d[1] * h, math.copysign(MAX_ELEVATION, d[2])])
    d = _unit(d)
    right = _unit(np.cross(d, [0.0, 0.0, 1.0]))
    up = np.cross(right, d)
    half = 0.5 * SPACING * right
    return Layout(direction=d, right=right, up=up, centers=(-half, half))


CLOSEUP_RADIUS = 4.2
"""Radius of the sphere the close-up's camera frames (both IMUs, titles, gauges, captions), m."""


def frame(layout_: Layout) -> Frame:
    """What the camera frames in the close-up: centred a little below the IMUs, since the
    gauges and the captions hang under them."""
    center = -1.1 * layout_.up
    return Frame((float(center[0]), float(center[1]), float(center[2])), CLOSEUP_RADIUS)


def label_ends(
    pose: GimbalPose,
    layout_: Layout,
    reach: dict[Ring, float],
    avoid: tuple[FloatArray, ...] = (),
) -> dict[Ring, float]:
    """Which end (+1 or -1) of each ring's bearing axis its label goes to, so that the three
    labels stay apart on the close-up's screen: the outer one at the upper end, each next one
    at the end further from those already placed.  ``reach``: each axis' half-length, m;
    ``avoid``: other labels' points on the screen (right, up; m from the IMU's centre), which
    count as placed from the start (the IMU's title above it)."""
    screen = np.stack([layout_.right, layout_.up])
    placed: list[FloatArray] = [np.asarray(a, dtype=np.float64) for a in avoid]
    ends: dict[Ring, float] = {}
    for ring in Ring:
        tips = {e: screen @ (e * reach[ring] * pose.axis(ring)) for e in (1.0, -1.0)}
        if not placed:
            end = max(tips, key=lambda e: float(tips[e][1]))
        else:
            end = max(tips, key=lambda e: min(float(np.linalg.norm(tips[e] - q)) for q in placed))
        ends[ring] = end
        placed.append(tips[end])
    return ends


def screen_angle(layout_: Layout, a: FloatArray, b: FloatArray) -> float:
    """Angle between the lines along ``a`` and ``b`` as the close-up camera sees them
    (projected onto its screen), radians in [0, pi/2]."""
    pa = np.array([a @ layout_.right, a @ layout_.up])
    pb = np.array([b @ layout_.right, b @ layout_.up])
    c = abs(float(pa @ pb)) / float(np.linalg.norm(pa) * np.linalg.norm(pb))
    return math.acos(min(c, 1.0))
