"""An IMU as its gimbals, computed: the rings' rotations and their axes.  No viser.

The conventions (docs/conventions.md; 1969 eq 1): ``SMNB = Q3(OGA) Q2(MGA) Q1(IGA)``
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
