"""An IMU as its gimbals, computed: the rings' rotations, their axes, the close-up's layout.

No viser here.  The conventions (docs/conventions.md; 1969 eq 1): ``SMNB = Q3(OGA) Q2(MGA) Q1(IGA)``
maps stable-member (SM) coordinates to navigation-base (NB) coordinates.  Read as a chain
of bodies from the vehicle inwards:

- the **outer** gimbal turns in the case (the NB) about the NB's X axis, by OGA:
  ``v_NB = Q3(OGA) v_outer``;
- the **middle** gimbal turns in the outer one about the outer's Z axis, by MGA:
  ``v_outer = Q2(MGA) v_middle``;
- the **inner** gimbal, which carries the stable member, turns in the middle one about
  the middle's Y axis, by IGA: ``v_middle = Q1(IGA) v_SM``.

Each factor is a ring's rotation relative to its parent (child-to-parent, as a scene
node's orientation is), so the rings composed give SMNB, and the case turned by the
vehicle's attitude (``B^T``) leaves the stable member at ``REFSMMAT^T``, still in space.
At |MGA| = 90 deg the inner axis (middle Y) lies along the outer axis (NB X): gimbal lock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np
import numpy.typing as npt

from solver.gimbals import gimbals_from_smnb, q1, q2, q3
from solver.policy import COARSE_ALIGN_MGA, GIMBAL_LOCK_WARN
from solver.units import DEG

from .framing import Frame

FloatArray = npt.NDArray[np.float64]

MGA_MARKS = (GIMBAL_LOCK_WARN, COARSE_ALIGN_MGA)
"""The gauge's marks: the GIMBAL LOCK light (70 deg) and the forced coarse align (85 deg)."""


class Ring(Enum):
    """A gimbal ring; the value is its label.  Ordered from the case inwards."""

    OUTER = "outer"
    MIDDLE = "middle"
    INNER = "inner"


RING_AXIS = {Ring.OUTER: 0, Ring.MIDDLE: 2, Ring.INNER: 1}
"""The axis (0 X, 1 Y, 2 Z) each ring turns about, in its parent's (and its own) frame."""
NORMAL_OF_OUTER = 1
"""The outer ring lies in its frame's X-Z plane (its bearings on X, the middle ring's on Z)."""
RING_ANGLE = {Ring.OUTER: "OGA", Ring.MIDDLE: "MGA", Ring.INNER: "IGA"}
_INDEX = {Ring.INNER: 0, Ring.MIDDLE: 1, Ring.OUTER: 2}  # position in (IGA, MGA, OGA)


@dataclass(frozen=True)
class GimbalPose:
    """One IMU at one attitude.  ``case``: NB-to-world (``B^T``); ``local``: each ring's
    child-to-parent rotation; ``gimbals``: (IGA, MGA, OGA) radians."""

    case: FloatArray
    local: dict[Ring, FloatArray]
    gimbals: FloatArray

    def world(self, ring: Ring) -> FloatArray:
        """The ring's frame-to-world rotation: the case, then each ring down to ``ring``."""
        m = self.case
        for r in Ring:
            m = m @ self.local[r]
            if r is ring:
                return m
        raise AssertionError(ring)

    def axis(self, ring: Ring) -> FloatArray:
        """The world direction of the axis the ring turns about (its bearings)."""
        return self.world(ring)[:, RING_AXIS[ring]]

    def angle(self, ring: Ring) -> float:
        return float(self.gimbals[_INDEX[ring]])

    @property
    def mga(self) -> float:
        return float(self.gimbals[1])


def gimbal_pose(attitude: FloatArray, gimbals: FloatArray) -> GimbalPose:
    """The pose of an IMU whose vehicle is at ``attitude`` (inertial-to-NB, ``B``) and whose
    CDUs read ``gimbals`` (IGA, MGA, OGA) radians."""
    g = np.asarray(gimbals, dtype=np.float64)
    return GimbalPose(
        case=np.asarray(attitude, dtype=np.float64).T,
        local={Ring.OUTER: q3(g[2]), Ring.MIDDLE: q2(g[1]), Ring.INNER: q1(g[0])},
        gimbals=g,
    )


def pose_in_flight(attitude: FloatArray, refsmmat: FloatArray) -> GimbalPose:
    """The pose of an IMU between readings (during Play): the gimbal angles the vehicle's
    attitude ``B`` and its platform's REFSMMAT give, ``SMNB = B REFSMMAT^T`` (eq 1 inverted)."""
    return gimbal_pose(attitude, gimbals_from_smnb(attitude @ refsmmat.T))


def lock_angle(pose: GimbalPose) -> float:
    """Angle between the inner and the outer axis as lines (0 at gimbal lock), radians:
    90 deg - |MGA|."""
    c = abs(float(pose.axis(Ring.INNER) @ pose.axis(Ring.OUTER)))
    return math.acos(min(c, 1.0))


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
