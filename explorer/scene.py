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
from dataclasses import dataclass
from enum import Enum
from typing import Any

import numpy as np
import numpy.typing as npt
import viser

from .meshes import CSM_IMU, LM_IMU, Part, csm_parts, lm_parts
from .model import DockedView, StarView

FloatArray = npt.NDArray[np.float64]

AXIS_LENGTH = 14.0
"""Half-length of the eigen-axis arrows through the stack, m."""
STAR_LINE = 7.0
"""Length of a line of sight in the two-star tab, m (the two-star scene has its own tab)."""
EXAGGERATION_CAP_DEG = 60.0
"""An exaggerated error is never drawn larger than this (a larger turn would wrap around)."""

# Colours, named in the legend (readout.LEGEND).
RV1_CSM, RV1_LM = (110, 50, 220), (190, 170, 250)  # violet, pale violet
RV2_CSM, RV2_LM = (225, 110, 0), (255, 195, 110)  # orange, pale orange
DESIRED = (70, 70, 70)  # dark grey
EIGEN_RESULT = (0, 150, 160)  # teal
CONVENTIONAL_RESULT = (200, 0, 70)  # pink on screen (crimson, lit)
CATALOG_LINE = (20, 40, 200)  # deep blue
SIGHTED_LINE = (230, 90, 0)  # orange
DIM = (200, 200, 200)  # a walk-through step's objects that are not the point
HIGHLIGHT_RADIUS = 2.2
"""How much thicker the walk-through draws the objects of its step."""


def _rotation_vector(m: FloatArray) -> tuple[float, float, float]:
    """:func:`solver.rotations.rotation_vector` of one matrix in plain floats (the scene
    calls it each draw; numpy's per-call overhead on a 3x3 is most of its cost)."""
    (a, b, c), (d, e, f), (g, h, i) = m.tolist()
    v = (h - f, c - g, d - b)
    sin2 = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    scale = math.atan2(sin2, a + e + i - 1.0) / sin2 if sin2 > 0.0 else 0.5
    return (v[0] * scale, v[1] * scale, v[2] * scale)


def _rotation_from_vector(x: float, y: float, z: float) -> FloatArray:
    """:func:`solver.rotations.rotation_from_vector` of one vector in plain floats."""
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-8:
        p, q = 1.0 - angle**2 / 6.0, 0.5 - angle**2 / 24.0
    else:
        p, q = math.sin(angle) / angle, (1.0 - math.cos(angle)) / angle**2
    xx, yy, zz, xy, xz, yz = x * x, y * y, z * z, x * y, x * z, y * z
    return np.array(
        [
            [1.0 - q * (yy + zz), -p * z + q * xy, p * y + q * xz],
            [p * z + q * xy, 1.0 - q * (xx + zz), -p * x + q * yz],
            [-p * y + q * xz, p * x + q * yz, 1.0 - q * (xx + yy)],
        ]
    )


def exaggerated(m: FloatArray, reference: FloatArray, factor: float) -> tuple[FloatArray, float]:
    """``m`` turned away from ``reference`` ``factor`` times as far (capped): the drawn matrix
    and the factor actually used.  Both are inertial-to-frame matrices."""
    x, y, z = _rotation_vector(m @ reference.T)
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-15:
        return m, factor
    used = min(factor, max(1.0, EXAGGERATION_CAP_DEG * math.pi / 180.0 / angle))
    return _rotation_from_vector(used * x, used * y, used * z) @ reference, used


def exaggerated_axis(a: FloatArray, b: FloatArray, factor: float) -> FloatArray:
    """Unit vector ``b`` turned away from ``a`` ``factor`` times as far (capped)."""
    ax, ay, az = a.tolist()
    bx, by, bz = b.tolist()
    na, nb = math.sqrt(ax * ax + ay * ay + az * az), math.sqrt(bx * bx + by * by + bz * bz)
    ax, ay, az, bx, by, bz = ax / na, ay / na, az / na, bx / nb, by / nb, bz / nb
    cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    s = math.sqrt(cx * cx + cy * cy + cz * cz)
    if s < 1e-15:
        return np.array([bx, by, bz])
    angle = math.atan2(s, ax * bx + ay * by + az * bz)
    used = min(factor * angle, max(angle, EXAGGERATION_CAP_DEG * math.pi / 180.0))
    k = used / s
    return _rotation_from_vector(cx * k, cy * k, cz * k) @ np.array([ax, ay, az])


HULL_OPACITY = 0.45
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


def _triad_points(length: float) -> FloatArray:
    return np.array(
        [[[0, 0, 0], [length, 0, 0]], [[0, 0, 0], [0, length, 0]], [[0, 0, 0], [0, 0, length]]],
        float,
    )


def _solid_triad(
    scene: viser.SceneApi,
    name: str,
    length: float,
    colour: tuple[int, int, int],
    label: str,
    at: tuple[float, float, float] | None = None,
) -> tuple[Any, Any]:
    """A platform drawn in one colour (X, Y, Z arrows), labelled at ``at`` (default: just
    past the X tip, which tells X from the others): (node, label)."""
    node = scene.add_frame(name, show_axes=False)
    scene.add_arrows(
        f"{name}/arrows",
        _triad_points(length),
        np.array(colour, np.uint8),
        shaft_radius=0.012 * length,
        head_radius=0.035 * length,
        head_length=0.1 * length,
    )
    text = scene.add_label(f"{name}/label", label, position=at or (length + 0.4, 0.0, 0.0))
    return node, text


class Obj(Enum):
    """The docked scene's objects a walk-through step can show (the others are hidden)."""

    CSM_PLATFORM = "csm_platform"
    LM_PLATFORM = "lm_platform"
    LM_DESIRED = "lm_desired"
    EIGEN_RESULT = "eigen_result"
    CONVENTIONAL_RESULT = "conventional_result"
    RV1_CSM = "rv1_csm"
    RV1_LM = "rv1_lm"
    RV2_CSM = "rv2_csm"
    RV2_LM = "rv2_lm"
    FRAME = "frame"


OBJECTS = tuple(Obj)


@dataclass(frozen=True)
class AxisArrow:
    """One eigen-axis arrow: which axis (0: RV1, 1: RV2) as which vehicle measures it."""

    obj: Obj
    index: int
    lm: bool  # measured by the LM (else the CSM)
    colour: tuple[int, int, int]
    radius: float
    label: str


AXIS_ARROWS = (
    AxisArrow(Obj.RV1_CSM, 0, False, RV1_CSM, 0.06, "RV1 (CSM)"),
    AxisArrow(Obj.RV2_CSM, 1, False, RV2_CSM, 0.06, "RV2 (CSM)"),
    AxisArrow(Obj.RV1_LM, 0, True, RV1_LM, 0.035, "RV1 (LM)"),
    AxisArrow(Obj.RV2_LM, 1, True, RV2_LM, 0.035, "RV2 (LM)"),
)
EIGEN_AXES = frozenset(a.obj for a in AXIS_ARROWS)
AT_LM_IMU = (Obj.LM_PLATFORM, Obj.LM_DESIRED, Obj.EIGEN_RESULT, Obj.CONVENTIONAL_RESULT)
"""The triads drawn at the LM IMU (they move with the LM)."""


class Vehicle(Enum):
    """The docked scene's nodes that only the stack's attitude moves."""

    CSM = "csm"
    LM = "lm"
    CSM_NB = "csm_nb"
    LM_NB = "lm_nb"


class StackScene:
    """Scene nodes of the docked tab and the pose updates that show a :class:`DockedView`.

    Everything hangs under ``/docked``, so the tab switch hides the whole scene at once.
    """

    def __init__(self, scene: viser.SceneApi) -> None:
        self.scene = scene
        scene.set_up_direction("+z")
        self.root = scene.add_frame("/docked", show_axes=False)
        scene.add_grid(
            "/docked/grid", width=40.0, height=40.0, cell_size=2.0, position=(0.0, 0.0, -12.0)
        )
        self.csm = _add_vehicle(scene, "docked/csm", csm_parts())
        self.lm = _add_vehicle(scene, "docked/lm", lm_parts())
        self.csm_platform = scene.add_frame(
            "/docked/platform/csm", axes_length=3.6, axes_radius=0.1
        )
        scene.add_label("/docked/platform/csm/label", "CSM platform", position=(0.0, 0.0, 3.9))
        self.lm_platform = scene.add_frame("/docked/platform/lm", axes_length=3.6, axes_radius=0.1)
        self.lm_label = scene.add_label(
            "/docked/platform/lm/label", "LM platform", position=(0.0, 0.0, 3.9)
        )
        # The three triads point almost the same way: their labels are stacked 1.4 m apart
        # beside the X tips, so that they do not print over each other.
        self.lm_desired, _ = _solid_triad(
            scene, "/docked/platform/lm_desired", 4.6, DESIRED, "desired", (4.8, 0.0, -2.0)
        )
        self.eigen_result, self.eigen_label = _solid_triad(
            scene,
            "/docked/platform/eigen_result",
            5.2,
            EIGEN_RESULT,
            "eigen result",
            (5.6, 0.0, -0.6),
        )
        self.conventional_result, self.conventional_label = _solid_triad(
            scene,
            "/docked/platform/conventional_result",
            5.2,
            CONVENTIONAL_RESULT,
            "conventional",
            (5.6, 0.0, 0.8),
        )
        self.csm_nb = scene.add_frame(
            "/docked/nb/csm", axes_length=1.6, axes_radius=0.035, visible=False
        )
        scene.add_label("/docked/nb/csm/label", "CSM NB", position=(1.7, 0.0, 0.0))
        self.lm_nb = scene.add_frame(
            "/docked/nb/lm", axes_length=1.6, axes_radius=0.035, visible=False
        )
        scene.add_label("/docked/nb/lm/label", "LM NB", position=(1.7, 0.0, 0.0))
        self.eigen: dict[Obj, Any] = {}
        self.eigen_labels: dict[Obj, Any] = {}
        for arrow in AXIS_ARROWS:
            path = f"/docked/eigen/{arrow.obj.value}"
            node = scene.add_frame(path, show_axes=False)
            scene.add_arrows(
                f"{path}/arrow",
                np.array([[[-AXIS_LENGTH, 0, 0], [AXIS_LENGTH, 0, 0]]]),
                np.array(arrow.colour, np.uint8),
                shaft_radius=arrow.radius,
                head_radius=3 * arrow.radius,
                head_length=0.8,
            )
            # CSM labels at the arrow's head, LM labels at its tail: never on top of each other.
            x = -AXIS_LENGTH - 0.5 if arrow.lm else AXIS_LENGTH + 0.5
            self.eigen_labels[arrow.obj] = scene.add_label(
                f"{path}/label", arrow.label, position=(x, 0.0, 0.0)
            )
            self.eigen[arrow.obj] = node
        # The eigen frame (eqs 8-11): X along RV1, Y along RV1 x RV2, at the tunnel.
        self.frame, _ = _solid_triad(
            scene, "/docked/eigen/frame", 8.0, (40, 40, 40), "eigen frame: N = M (eqs 8-11)"
        )
        self.exaggeration_label = scene.add_label(
            "/docked/exaggeration", "", position=(0.0, 0.0, -11.0)
        )
        self.objects: dict[Obj, Any] = {
            Obj.CSM_PLATFORM: self.csm_platform,
            Obj.LM_PLATFORM: self.lm_platform,
            Obj.LM_DESIRED: self.lm_desired,
            Obj.EIGEN_RESULT: self.eigen_result,
            Obj.CONVENTIONAL_RESULT: self.conventional_result,
            **self.eigen,
            Obj.FRAME: self.frame,
        }
        self.poser = {obj: _Poser(node) for obj, node in self.objects.items()}
        self.vehicle_poser = {
            v: _Poser(node)
            for v, node in (
                (Vehicle.CSM, self.csm),
                (Vehicle.LM, self.lm),
                (Vehicle.CSM_NB, self.csm_nb),
                (Vehicle.LM_NB, self.lm_nb),
            )
        }
        self._visible: dict[Obj, bool] = {}
        self._texts: dict[int, str] = {}

    def _text(self, label: Any, text: str) -> None:
        if self._texts.get(id(label)) != text:
            self._texts[id(label)] = text
            label.text = text

    def _show_only(self, objs: frozenset[Obj]) -> None:
        for obj, node in self.objects.items():
            v = obj in objs
            if self._visible.get(obj) != v:
                self._visible[obj] = v
                node.visible = v

    def show(
        self,
        view: DockedView,
        attitude: int,
        *,
        show_nb: bool,
        exaggeration: float,
        lm_platform: FloatArray | None = None,
        lm_label: str = "LM platform",
        only: frozenset[Obj] | None = None,
    ) -> None:
        """Pose everything for ``view`` with the stack at ``attitude`` (1-3).

        ``lm_platform``: the LM platform's REFSMMAT as drawn (the torqued one after
        Torque; default the actual one).  ``only``: the objects a walk-through step shows.
        """
        r = view.readings
        j = min(attitude, len(r.csm_attitudes)) - 1  # flown readings: two attitudes only
        flown = view.flown is not None
        self.csm_nb.visible = show_nb
        self.lm_nb.visible = show_nb
        self.pose_stack(r.csm_attitudes[j], r.lm_attitudes[j])
        des = r.refsmmat_lm_desired
        self.poser[Obj.CSM_PLATFORM].wxyz(wxyz_of(r.refsmmat_csm.T))
        self.pose_lm_platform(r.refsmmat_lm if lm_platform is None else lm_platform)
        self._text(self.lm_label, lm_label)
        self.poser[Obj.LM_DESIRED].wxyz(wxyz_of(des.T))
        shown = set(OBJECTS if only is None else only)
        used = []
        for obj, conventional, label, title in (
            (Obj.EIGEN_RESULT, False, self.eigen_label, "eigen result"),
            (Obj.CONVENTIONAL_RESULT, True, self.conventional_label, "conventional result"),
        ):
            t = view.torqued(conventional)
            if t is None:
                shown.discard(obj)
                continue
            m, k = exaggerated(t, des, exaggeration)
            used.append(k)
            self.poser[obj].wxyz(wxyz_of(m.T))
            what = "turn" if flown else "error"  # flown: no truth, only each method's turn
            self._text(label, title if k == 1 else f"{title} ({what} x{k:.0f})")
        for arrow in AXIS_ARROWS:
            vectors = view.axes_lm if arrow.lm else view.axes_csm
            if vectors is None:
                shown.discard(arrow.obj)
                continue
            if arrow.index == 1:  # mode 2's second axis is the docked X axis
                who = "LM" if arrow.lm else "CSM"
                self._text(
                    self.eigen_labels[arrow.obj],
                    f"docked X ({who})" if view.mode == 2 else f"RV2 ({who})",
                )
            u = vectors[arrow.index]
            if arrow.lm and view.axes_csm is not None:
                u = exaggerated_axis(view.axes_csm[arrow.index], u, exaggeration)
            self.poser[arrow.obj].wxyz(wxyz_along(u))
        if view.axes_csm is not None:
            ux = view.axes_csm[0]
            uy = np.cross(ux, view.axes_csm[1])
            uy /= np.linalg.norm(uy)
            self.poser[Obj.FRAME].wxyz(wxyz_of(np.column_stack([ux, uy, np.cross(ux, uy)])))
        else:
            shown.discard(Obj.FRAME)
        if only is None:
            shown.discard(Obj.FRAME)
        self._show_only(frozenset(shown))
        what = "turns and splits" if flown else "errors"  # flown: no truth, so no errors
        self._text(
            self.exaggeration_label,
            f"{what} drawn x{exaggeration:g}"
            if exaggeration != 1
            else f"{what} drawn at true size",
        )

    def pose_stack(self, b_csm: FloatArray, b_lm: FloatArray) -> None:
        """Put the vehicles (and the IMU-mounted triads) at attitudes ``b_csm``, ``b_lm``."""
        q_csm, q_lm = wxyz_of(b_csm.T), wxyz_of(b_lm.T)
        p_csm, p_lm = b_csm.T @ CSM_IMU, b_lm.T @ LM_IMU
        v = self.vehicle_poser
        v[Vehicle.CSM].wxyz(q_csm)
        v[Vehicle.LM].wxyz(q_lm)
        self.poser[Obj.CSM_PLATFORM].position(p_csm)
        for obj in AT_LM_IMU:
            self.poser[obj].position(p_lm)
        self.poser[Obj.FRAME].position(0.5 * (p_csm + p_lm))
        if self.csm_nb.visible:  # hidden triads catch up when shown
            v[Vehicle.CSM_NB].position(p_csm)
            v[Vehicle.CSM_NB].wxyz(q_csm)
            v[Vehicle.LM_NB].position(p_lm)
            v[Vehicle.LM_NB].wxyz(q_lm)

    def pose_lm_platform(self, refsmmat: FloatArray) -> None:
        """Turn the LM platform triad to ``refsmmat`` (during the torquing animation)."""
        self.poser[Obj.LM_PLATFORM].wxyz(wxyz_of(refsmmat.T))


class StarsScene:
    """The two-star tab's scene: present and desired platform, the stars' lines of sight.

    Its own root (``/stars``) at the origin, hidden while the docked tab is shown.
    """

    def __init__(self, scene: viser.SceneApi) -> None:
        self.root = scene.add_frame("/stars", show_axes=False, visible=False)
        self.present = scene.add_frame("/stars/present", axes_length=3.0, axes_radius=0.08)
        self.present_label = scene.add_label(
            "/stars/present/label", "present platform", position=(0.0, 0.0, 3.3)
        )
        self.desired, _ = _solid_triad(scene, "/stars/desired", 3.8, DESIRED, "desired platform")
        self.lines = []
        self.labels = []
        for i in range(2):
            node = scene.add_frame(f"/stars/star{i + 1}", show_axes=False)
            scene.add_arrows(
                f"/stars/star{i + 1}/catalog",
                np.array([[[0, 0, 0], [STAR_LINE, 0, 0]]]),
                np.array(CATALOG_LINE, np.uint8),
                shaft_radius=0.06,
                head_radius=0.2,
                head_length=0.6,
            )
            self.labels.append(
                scene.add_label(f"/stars/star{i + 1}/label", "", position=(STAR_LINE + 0.5, 0, 0))
            )
            sighted = scene.add_frame(f"/stars/sighted{i + 1}", show_axes=False)
            scene.add_arrows(
                f"/stars/sighted{i + 1}/arrow",
                np.array([[[0, 0, 0], [STAR_LINE * 0.85, 0, 0]]]),
                np.array(SIGHTED_LINE, np.uint8),
                shaft_radius=0.05,
                head_radius=0.17,
                head_length=0.5,
            )
            scene.add_label(
                f"/stars/sighted{i + 1}/label",
                f"star {i + 1} as sighted",
                position=(STAR_LINE * 0.85 + 0.4, 0, -0.5),
            )
            self.lines.append((node, sighted))

    def show(self, view: StarView, exaggeration: float, platform: FloatArray | None = None) -> None:
        """Pose the lines of sight; ``platform`` is the present platform as drawn (torqued)."""
        des = view.refsmmat_desired
        m = view.refsmmat_present if platform is None else platform
        self.present.wxyz = wxyz_of(m.T)
        self.desired.wxyz = wxyz_of(des.T)
        for i, ((catalog, sighted), label) in enumerate(zip(self.lines, self.labels, strict=True)):
            star = view.stars[i]
            catalog.wxyz = wxyz_along(star.vector)
            # The sighting, read as if the platform were where it should be: off by the
            # platform error (exaggerated, like the docked tab's), which the torquing removes.
            seen = des.T @ view.sighted[i]
            sighted.wxyz = wxyz_along(exaggerated_axis(star.vector, seen, exaggeration))
            label.text = f"star {i + 1} catalogue: {star.code} {star.name}"

    def pose_present(self, refsmmat: FloatArray) -> None:
        self.present.wxyz = wxyz_of(refsmmat.T)
