"""The 3D scene of one browser tab: the docked stack, the platforms and the eigen axes.

World frame: viser's world frame *is* the inertial frame (right-handed, +Z up
on screen).  Scene nodes are created once per tab; afterwards only their poses
(and a few visibilities) change.

- ``/csm``, ``/lm``: the meshes, turned by each vehicle's NB attitude
  (body-to-world is ``B^T``).
- ``/platform/csm``, ``/platform/lm``: the stable members as axis triads
  (X red, Y green, Z blue) at each IMU, oriented in inertial space
  (SM-to-world is ``REFSMMAT^T``); ``/platform/lm_desired``: the desired LM
  platform as pale ghost arrows at the LM IMU.
- ``/nb/csm``, ``/nb/lm``: the navigation bases (switchable).
- ``/eigen/rv*_csm`` and ``/eigen/rv*_lm``: the eigen axes through the stack as
  the CSM and the LM measure them; they coincide for consistent readings.
- ``/stars``: the two-star tab's platform and lines of sight, beside the stack.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt
import viser

from .meshes import CSM_IMU, LM_IMU, Part, csm_parts, lm_parts
from .model import DockedView, StarView

FloatArray = npt.NDArray[np.float64]

AXIS_LENGTH = 14.0
"""Half-length of the eigen-axis arrows through the stack, m."""
STARS_ORIGIN = np.array([4.0, -17.0, -6.0])
"""Where the two-star tab's platform sits, beside the stack, m."""
STAR_LINE = 7.0

RV1_CSM, RV1_LM = (200, 40, 200), (255, 150, 255)
RV2_CSM, RV2_LM = (240, 130, 0), (255, 205, 120)
GHOST = ((255, 170, 170), (170, 255, 170), (170, 190, 255))


HULL_OPACITY = 0.55
"""Translucent hulls: the stable members sit inside the vehicles."""


def _add_vehicle(scene: viser.SceneApi, name: str, parts: tuple[Part, ...]) -> Any:
    """A parent node with one translucent mesh per part; only the parent is ever moved."""
    node = scene.add_frame(f"/{name}", show_axes=False)
    for part in parts:
        scene.add_mesh_simple(
            f"/{name}/{part.name}",
            part.mesh.vertices,
            part.mesh.faces,
            color=part.rgb,
            opacity=HULL_OPACITY,
            side="double",
            cast_shadow=False,
            receive_shadow=False,
        )
    return node


def wxyz_of(m: FloatArray) -> tuple[float, float, float, float]:
    """viser's scalar-first quaternion of a rotation matrix (local to world).

    Shepperd's method in plain floats: the scene converts a dozen matrices per
    update, and this is a fiftieth of the cost of a general-purpose converter.
    """
    (a, b, c), (d, e, f), (g, h, i) = m.tolist()
    tr = a + e + i
    if tr > 0.0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = (0.25 * s, (h - f) / s, (c - g) / s, (d - b) / s)
    elif a > e and a > i:
        s = 2.0 * math.sqrt(1.0 + a - e - i)
        q = ((h - f) / s, 0.25 * s, (b + d) / s, (c + g) / s)
    elif e > i:
        s = 2.0 * math.sqrt(1.0 + e - a - i)
        q = ((c - g) / s, (b + d) / s, 0.25 * s, (f + h) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + i - a - e)
        q = ((d - b) / s, (c + g) / s, (f + h) / s, 0.25 * s)
    n = math.sqrt(sum(x * x for x in q))
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def wxyz_along(u: FloatArray) -> tuple[float, float, float, float]:
    """A rotation taking local +X onto the direction of ``u``."""
    x, y, z = (float(t) for t in u)
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    hx, hy, hz = (0.0, 0.0, 1.0) if abs(z) < 0.9 else (1.0, 0.0, 0.0)
    vx, vy, vz = hy * z - hz * y, hz * x - hx * z, hx * y - hy * x  # helper x u
    m = math.sqrt(vx * vx + vy * vy + vz * vz)
    vx, vy, vz = vx / m, vy / m, vz / m
    w = (y * vz - z * vy, z * vx - x * vz, x * vy - y * vx)  # u x v
    return wxyz_of(np.array([[x, vx, w[0]], [y, vy, w[1]], [z, vz, w[2]]]))


class _Poser:
    """Sets a node's pose only when it changed: viser's own check costs far more."""

    def __init__(self, node: Any) -> None:
        self.node = node
        self._wxyz: tuple[float, ...] | None = None
        self._position: tuple[float, ...] | None = None

    def wxyz(self, q: tuple[float, float, float, float]) -> None:
        if q != self._wxyz:
            self._wxyz = q
            self.node.wxyz = q

    def position(self, p: FloatArray) -> None:
        t = tuple(p.tolist())
        if t != self._position:
            self._position = t
            self.node.position = t


def _ghost_triad(scene: viser.SceneApi, name: str, length: float, label: str) -> Any:
    """A desired platform: pale X, Y, Z arrows from the origin, labelled at its X tip."""
    node = scene.add_arrows(
        name,
        _triad_points(length),
        np.array(GHOST, np.uint8),
        shaft_radius=0.011 * length,
        head_radius=0.032 * length,
        head_length=0.1 * length,
    )
    scene.add_label(f"{name}/label", label, position=(length + 0.1, 0.0, 0.3))
    return node


def _triad_points(length: float) -> FloatArray:
    return np.array(
        [[[0, 0, 0], [length, 0, 0]], [[0, 0, 0], [0, length, 0]], [[0, 0, 0], [0, 0, length]]],
        float,
    )


class StackScene:
    """Scene nodes of one tab and the pose updates that show a :class:`DockedView`."""

    def __init__(self, scene: viser.SceneApi) -> None:
        self.scene = scene
        scene.set_up_direction("+z")
        scene.add_grid("/grid", width=40.0, height=40.0, cell_size=2.0, position=(0.0, 0.0, -12.0))
        self.csm = _add_vehicle(scene, "csm", csm_parts())
        self.lm = _add_vehicle(scene, "lm", lm_parts())
        self.csm_platform = scene.add_frame("/platform/csm", axes_length=3.6, axes_radius=0.1)
        scene.add_label("/platform/csm/label", "CSM platform", position=(0.0, 0.0, 3.9))
        self.lm_platform = scene.add_frame("/platform/lm", axes_length=3.6, axes_radius=0.1)
        scene.add_label("/platform/lm/label", "LM platform", position=(0.0, 0.0, 3.9))
        self.lm_desired = _ghost_triad(scene, "/platform/lm_desired", 4.4, "LM desired")
        self.csm_nb = scene.add_frame("/nb/csm", axes_length=1.6, axes_radius=0.035, visible=False)
        scene.add_label("/nb/csm/label", "CSM NB", position=(1.7, 0.0, 0.0))
        self.lm_nb = scene.add_frame("/nb/lm", axes_length=1.6, axes_radius=0.035, visible=False)
        scene.add_label("/nb/lm/label", "LM NB", position=(1.7, 0.0, 0.0))
        self.eigen: dict[str, Any] = {}
        for name, color, radius, label in (
            ("rv1_csm", RV1_CSM, 0.06, "RV1 (CSM)"),
            ("rv2_csm", RV2_CSM, 0.06, "RV2 (CSM)"),
            ("rv1_lm", RV1_LM, 0.035, "RV1 (LM)"),
            ("rv2_lm", RV2_LM, 0.035, "RV2 (LM)"),
        ):
            node = scene.add_frame(f"/eigen/{name}", show_axes=False)
            scene.add_arrows(
                f"/eigen/{name}/arrow",
                np.array([[[-AXIS_LENGTH, 0, 0], [AXIS_LENGTH, 0, 0]]]),
                np.array(color, np.uint8),
                shaft_radius=radius,
                head_radius=3 * radius,
                head_length=0.8,
            )
            offset = 0.6 if name.endswith("csm") else -0.6
            scene.add_label(
                f"/eigen/{name}/label", label, position=(AXIS_LENGTH + 0.5, 0.0, offset)
            )
            self.eigen[name] = node
        self.stars = StarsScene(scene)
        nodes = {
            "csm": self.csm,
            "lm": self.lm,
            "csm_platform": self.csm_platform,
            "lm_platform": self.lm_platform,
            "lm_desired": self.lm_desired,
            "csm_nb": self.csm_nb,
            "lm_nb": self.lm_nb,
            **self.eigen,
        }
        self.poser = {name: _Poser(node) for name, node in nodes.items()}

    def show(self, view: DockedView, attitude: int, *, show_nb: bool) -> None:
        """Pose everything for ``view`` with the stack at ``attitude`` (1-3)."""
        r = view.readings
        j = attitude - 1
        self.csm_nb.visible = show_nb
        self.lm_nb.visible = show_nb
        self.pose_stack(r.csm_attitudes[j], r.lm_attitudes[j])
        self.poser["csm_platform"].wxyz(wxyz_of(r.refsmmat_csm.T))
        self.poser["lm_platform"].wxyz(wxyz_of(r.refsmmat_lm.T))
        self.poser["lm_desired"].wxyz(wxyz_of(r.refsmmat_lm_desired.T))
        axes = {"csm": view.axes_csm, "lm": view.axes_lm}
        for name, node in self.eigen.items():
            vectors = axes[name.split("_")[1]]
            node.visible = vectors is not None
            if vectors is not None:
                self.poser[name].wxyz(wxyz_along(vectors[int(name[2]) - 1]))

    def pose_stack(self, b_csm: FloatArray, b_lm: FloatArray) -> None:
        """Put the vehicles (and the IMU-mounted triads) at attitudes ``b_csm``, ``b_lm``."""
        q_csm, q_lm = wxyz_of(b_csm.T), wxyz_of(b_lm.T)
        p_csm, p_lm = b_csm.T @ CSM_IMU, b_lm.T @ LM_IMU
        self.poser["csm"].wxyz(q_csm)
        self.poser["lm"].wxyz(q_lm)
        for name in ("csm_platform", "lm_platform", "lm_desired"):
            self.poser[name].position(p_csm if name.startswith("csm") else p_lm)
        if self.csm_nb.visible:  # hidden triads catch up when shown
            self.poser["csm_nb"].position(p_csm)
            self.poser["csm_nb"].wxyz(q_csm)
            self.poser["lm_nb"].position(p_lm)
            self.poser["lm_nb"].wxyz(q_lm)

    def pose_lm_platform(self, refsmmat: FloatArray) -> None:
        """Turn the LM platform triad to ``refsmmat`` (during the torquing animation)."""
        self.poser["lm_platform"].wxyz(wxyz_of(refsmmat.T))


class StarsScene:
    """The two-star tab's part of the scene: present and desired platform, stars' lines of sight."""

    def __init__(self, scene: viser.SceneApi) -> None:
        self.root = scene.add_frame("/stars", show_axes=False, position=STARS_ORIGIN)
        scene.add_label("/stars/title", "Two-star fine alignment (1972)", position=(0.0, 0.0, -1.2))
        self.present = scene.add_frame("/stars/present", axes_length=2.4, axes_radius=0.06)
        scene.add_label("/stars/present/label", "present platform", position=(0.0, 0.0, 2.6))
        self.desired = _ghost_triad(scene, "/stars/desired", 3.0, "desired")
        self.lines = []
        self.labels = []
        for i in range(2):
            node = scene.add_frame(f"/stars/star{i + 1}", show_axes=False)
            scene.add_arrows(
                f"/stars/star{i + 1}/catalog",
                np.array([[[0, 0, 0], [STAR_LINE, 0, 0]]]),
                np.array((255, 240, 120), np.uint8),
                shaft_radius=0.03,
                head_radius=0.12,
                head_length=0.5,
            )
            self.labels.append(
                scene.add_label(f"/stars/star{i + 1}/label", "", position=(STAR_LINE + 0.4, 0, 0))
            )
            sighted = scene.add_frame(f"/stars/sighted{i + 1}", show_axes=False)
            scene.add_arrows(
                f"/stars/sighted{i + 1}/arrow",
                np.array([[[0, 0, 0], [STAR_LINE * 0.9, 0, 0]]]),
                np.array((120, 220, 255), np.uint8),
                shaft_radius=0.02,
                head_radius=0.08,
                head_length=0.4,
            )
            self.lines.append((node, sighted))

    def show(self, view: StarView) -> None:
        self.present.wxyz = wxyz_of(view.refsmmat_present.T)
        self.desired.wxyz = wxyz_of(view.refsmmat_desired.T)
        for i, ((catalog, sighted), label) in enumerate(zip(self.lines, self.labels, strict=True)):
            star = view.stars[i]
            catalog.wxyz = wxyz_along(star.vector)
            # The sighting, read as if the platform were where it should be: off by the
            # platform error, which is what the torquing removes.
            sighted.wxyz = wxyz_along(view.refsmmat_desired.T @ view.sighted[i])
            label.text = f"{star.code} {star.name}"
