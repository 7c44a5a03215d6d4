"""View > IMU close-up: both IMUs drawn as their gimbals, side by side, large.

Each IMU is a chain of scene nodes, each relative to its parent (see
:mod:`explorer.scenario.gimbal_pose`): ``/closeup/<imu>`` is the case (the navigation base, turned by
the vehicle's attitude), ``.../outer`` turns in it about X by OGA, ``.../outer/middle`` in
that about Z by MGA, ``.../outer/middle/inner`` in that about Y by IGA, and carries the
stable member, which therefore stays where the REFSMMAT puts it.  Every ring lies in the
plane of its own bearings and the next ring's, as in a textbook gimbal drawing, and its
bearing axis is a rod of its colour.  Below each IMU an |MGA| gauge (0 to 90 deg) marks the
GIMBAL LOCK light at 70 deg and the forced coarse align at 85 deg.
"""

from __future__ import annotations

import math
from enum import Enum
from functools import cache
from typing import Any

import numpy as np
import numpy.typing as npt
import trimesh
import viser

from solver.units import DEG

from ..scenario.gimbal_pose import MGA_MARKS, RING_ANGLE, RING_AXIS, GimbalPose, Ring, lock_angle
from ..viser_door import Poser
from .closeup_layout import Layout, label_ends
from .poses import wxyz_of

FloatArray = npt.NDArray[np.float64]


class Imu(Enum):
    """One of the two IMUs; the value is its label."""

    CSM = "CSM"
    LM = "LM"


RADIUS = {Ring.OUTER: 1.55, Ring.MIDDLE: 1.25, Ring.INNER: 0.95}
"""Each ring's radius, m (the close-up is not to scale: an IMU is 0.3 m across)."""
TUBE = 0.045
COLOUR = {Ring.OUTER: (225, 130, 20), Ring.MIDDLE: (30, 140, 130), Ring.INNER: (130, 60, 190)}
"""Amber, teal, purple: apart from the stable member's red/green/blue triad."""
NORMAL = {Ring.OUTER: 1, Ring.MIDDLE: 0, Ring.INNER: 2}
"""The axis each ring's plane is normal to: the one neither of its bearings runs along."""
REACH = {Ring.OUTER: 1.95, Ring.MIDDLE: RADIUS[Ring.OUTER] + 0.08, Ring.INNER: 1.33}
"""Half-length of each ring's bearing axis rod, m; its label sits at one end."""
SM_SIZE = 0.8
SM_COLOUR = (205, 205, 212)
PATH = {
    Ring.OUTER: "outer",
    Ring.MIDDLE: "outer/middle",
    Ring.INNER: "outer/middle/inner",
}
TITLE_UP = 1.6
"""Height of each IMU's title above its centre, m (the ring labels keep away from it)."""
GAUGE_RADIUS = 0.9
GAUGE_BELOW = 2.7
"""The gauge sits this far below its IMU's centre on the screen, m."""
GAUGE_OK, GAUGE_WARN, GAUGE_LOCK = (40, 160, 60), (235, 150, 0), (210, 20, 30)
NEEDLE = (30, 30, 30)


@cache
def ring_mesh(ring: Ring) -> trimesh.Trimesh:
    """A torus in the ring's plane (normal to :data:`NORMAL`), in the ring's own frame."""
    mesh = trimesh.creation.torus(RADIUS[ring], TUBE, major_sections=64, minor_sections=10)
    n = NORMAL[ring]
    if n != 2:  # the torus is built around Z: turn Z onto the normal axis
        axis = [1.0, 0.0, 0.0] if n == 1 else [0.0, 1.0, 0.0]
        mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, axis))
    return mesh


def _rod(axis: int, half: float) -> FloatArray:
    p = np.zeros((1, 2, 3))
    p[0, 0, axis], p[0, 1, axis] = -half, half
    return p


def gauge_value_point(mga_abs: float, radius: float = GAUGE_RADIUS) -> FloatArray:
    """Where the gauge shows |MGA| (radians) on its dial, in the gauge's plane (x right,
    y up): 0 deg at the left end of the half circle, 90 deg at the right."""
    t = math.pi * (1.0 - min(max(mga_abs / (90 * DEG), 0.0), 1.0))
    return np.array([radius * math.cos(t), radius * math.sin(t), 0.0])


def _arc(lo: float, hi: float, n: int = 24) -> FloatArray:
    pts = np.stack([gauge_value_point(v) for v in np.linspace(lo, hi, n + 1)])
    return np.stack([pts[:-1], pts[1:]], axis=1)


class _ImuNodes:
    """The nodes of one IMU: its case, rings, stable member, labels and gauge."""

    def __init__(self, scene: viser.SceneApi, imu: Imu) -> None:
        base = f"/closeup/{imu.name.lower()}"
        self.case = scene.add_frame(base, show_axes=False)
        # The outer bearings are on the case, along NB X (the vehicle's axis).
        scene.add_line_segments(
            f"{base}/bearing", _rod(0, REACH[Ring.OUTER]), COLOUR[Ring.OUTER], thickness=0.07
        )
        self.rings: dict[Ring, Any] = {}
        self.labels: dict[Ring, Any] = {}
        for ring, child in zip(Ring, (Ring.MIDDLE, Ring.INNER, None), strict=True):
            path = f"{base}/{PATH[ring]}"
            self.rings[ring] = scene.add_frame(path, show_axes=False)
            mesh = ring_mesh(ring)
            scene.add_mesh_simple(
                f"{path}/ring", mesh.vertices, mesh.faces, color=COLOUR[ring], side="double"
            )
            if child is not None:  # the next ring's bearings, on this ring, along its axis
                scene.add_line_segments(
                    f"{path}/bearing",
                    _rod(RING_AXIS[child], REACH[child]),
                    COLOUR[child],
                    thickness=0.06,
                )
            # On the ring's own frame, at one end of its bearing axis (chosen in show()).
            self.labels[ring] = scene.add_label(
                f"{path}/label",
                "",
                anchor="center-center",
            )
        inner = f"{base}/{PATH[Ring.INNER]}"
        scene.add_box(
            f"{inner}/sm",
            SM_COLOUR,
            (SM_SIZE, SM_SIZE, SM_SIZE),
            opacity=0.55,
            cast_shadow=False,
            receive_shadow=False,
        )
        scene.add_frame(f"{inner}/sm/axes", axes_length=0.75, axes_radius=0.035)
        self.title = scene.add_label(
            f"/closeup/title_{imu.name.lower()}", f"{imu.value} IMU", anchor="bottom-center"
        )
        self.gauge = scene.add_frame(f"/closeup/gauge_{imu.name.lower()}", show_axes=False)
        g = f"/closeup/gauge_{imu.name.lower()}"
        lock, coarse = MGA_MARKS
        for name, lo, hi, colour in (
            ("ok", 0.0, lock, GAUGE_OK),
            ("warn", lock, coarse, GAUGE_WARN),
            ("lock", coarse, 90 * DEG, GAUGE_LOCK),
        ):
            scene.add_line_segments(f"{g}/{name}", _arc(lo, hi), colour, thickness=0.09)
        for value in (0.0, *MGA_MARKS, 90 * DEG):
            inner_p, outer_p = gauge_value_point(value, 0.75), gauge_value_point(value, 1.05)
            scene.add_line_segments(
                f"{g}/tick{round(value / DEG)}",
                np.stack([inner_p, outer_p])[None],
                NEEDLE,
                thickness=0.025,
            )
            scene.add_label(
                f"{g}/tick{round(value / DEG)}/label",
                f"{value / DEG:.0f}",
                position=tuple(gauge_value_point(value, 1.12 if value < 89 * DEG else 1.0)),
                anchor="bottom-center"
                if value < 80 * DEG
                else "center-left"
                if value < 89 * DEG
                else "top-center",
                font_screen_scale=0.85,
            )
        self.needle = scene.add_frame(f"{g}/needle", show_axes=False)
        scene.add_arrows(
            f"{g}/needle/arrow",
            np.array([[[0.0, 0.0, 0.0], [0.8, 0.0, 0.0]]]),
            np.array(NEEDLE, np.uint8),
            shaft_radius=0.03,
            head_radius=0.08,
            head_length=0.18,
        )
        self.gauge_label = scene.add_label(
            f"{g}/value", "", position=(0.0, -0.2, 0.0), anchor="top-center"
        )
        self.poser = {ring: Poser(node) for ring, node in self.rings.items()}
        self.case_poser = Poser(self.case)
        self._texts: dict[int, str] = {}

    def text(self, label: Any, text: str) -> None:
        if self._texts.get(id(label)) != text:
            self._texts[id(label)] = text
            label.text = text


class GimbalScene:
    """The close-up's nodes under ``/closeup`` (hidden unless View > IMU close-up is on)."""

    def __init__(self, scene: viser.SceneApi) -> None:
        self.root = scene.add_frame("/closeup", show_axes=False, visible=False)
        self.imus = {imu: _ImuNodes(scene, imu) for imu in Imu}
        self.caption = scene.add_label("/closeup/caption", "", anchor="top-center")
        self.lock_caption = scene.add_label("/closeup/lock", "", anchor="top-center")
        self.layout: Layout | None = None

    def place(self, layout: Layout) -> None:
        """Put the IMUs, titles and gauges where ``layout`` says (the camera frames it)."""
        self.layout = layout
        face = np.column_stack([layout.right, layout.up, -layout.direction])
        for imu, center in zip(Imu, layout.centers, strict=True):
            nodes = self.imus[imu]
            nodes.case_poser.position(center)
            nodes.title.position = tuple(center + TITLE_UP * layout.up)
            nodes.gauge.position = tuple(center - GAUGE_BELOW * layout.up)
            nodes.gauge.wxyz = wxyz_of(face)
        self.caption.position = tuple(-(GAUGE_BELOW + 0.7) * layout.up)
        self.lock_caption.position = tuple(-(GAUGE_BELOW + 1.25) * layout.up)

    def show(self, poses: dict[Imu, GimbalPose], attitude: int | None) -> None:
        """Turn each IMU's case and rings to its readings at ``attitude`` (None: between
        attitudes, during a maneuver)."""
        for imu, pose in poses.items():
            nodes = self.imus[imu]
            nodes.case_poser.wxyz(wxyz_of(pose.case))
            ends = (
                {r: 1.0 for r in Ring}
                if self.layout is None
                else label_ends(pose, self.layout, REACH, avoid=(np.array([0.0, TITLE_UP]),))
            )
            for ring in Ring:
                nodes.poser[ring].wxyz(wxyz_of(pose.local[ring]))
                at = np.zeros(3)
                at[RING_AXIS[ring]] = ends[ring] * (REACH[ring] + 0.15)
                nodes.labels[ring].position = tuple(at)
                nodes.text(
                    nodes.labels[ring],
                    f"{ring.value} {RING_ANGLE[ring]} {pose.angle(ring) / DEG:.1f} deg",
                )
            mga = abs(pose.mga)
            p = gauge_value_point(mga)
            nodes.needle.wxyz = (
                math.cos(math.atan2(p[1], p[0]) / 2),
                0.0,
                0.0,
                math.sin(math.atan2(p[1], p[0]) / 2),
            )
            lock, coarse = MGA_MARKS
            state = (
                "forced coarse align"
                if mga > coarse
                else "GIMBAL LOCK light"
                if mga > lock
                else "ok"
            )
            nodes.text(nodes.gauge_label, f"|MGA| {mga / DEG:.1f} deg: {state}")
        where = "In flight" if attitude is None else f"Attitude {attitude}"
        self._text(
            self.caption,
            f"{where}: each case turns with its vehicle (the amber outer axis is its X);\n"
            "the grey stable members (X red, Y green, Z blue) stay put in space.",
        )
        locked = [
            f"{imu.value}: inner (purple) and outer (amber) axes {lock_angle(pose) / DEG:.1f} deg "
            "apart"
            for imu, pose in poses.items()
            if abs(pose.mga) > MGA_MARKS[0]
        ]
        self._text(
            self.lock_caption,
            "Near gimbal lock. " + ";\n".join(locked) + ".\nAt 0 deg the two turn about one "
            "axis: the gimbals lose a degree of freedom (gimbal lock)."
            if locked
            else "",
        )

    def _text(self, label: Any, text: str) -> None:
        if label.text != text:
            label.text = text
