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
- ``/stars``: the two-star tab's sky (:mod:`explorer.sky_scene`); ``/closeup``: the IMUs as
  gimbals (:mod:`explorer.gimbal_scene`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import Any

import numpy as np
import numpy.typing as npt
import viser
from viser import _messages

from .label_layer import LabelLayer
from .meshes import CSM_IMU, LM_IMU, Part, csm_parts, lm_parts
from .model import DockedView

FloatArray = npt.NDArray[np.float64]

AXIS_LENGTH = 14.0
"""Half-length of the eigen-axis arrows through the stack, m."""
EXAGGERATION_CAP_DEG = 60.0
"""An exaggerated error is never drawn larger than this (a larger turn would wrap around)."""

# Colours, named in the legend (readout.LEGEND).
RV1_CSM, RV1_LM = (110, 50, 220), (190, 170, 250)  # violet, pale violet
RV2_CSM, RV2_LM = (225, 110, 0), (255, 195, 110)  # orange, pale orange
DESIRED = (0, 0, 0)  # black, dashed in the docked scene (the landing legs are solid grey)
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


def _axis_factor(a: FloatArray, b: FloatArray, factor: float) -> float:
    """The factor :func:`exaggerated_axis` really turns ``b`` away from ``a`` by (capped)."""
    # In plain floats, as exaggerated_axis: numpy's per-call cost on 3-vectors is most of it.
    ax, ay, az = a.tolist()
    bx, by, bz = b.tolist()
    na, nb = math.sqrt(ax * ax + ay * ay + az * az), math.sqrt(bx * bx + by * by + bz * bz)
    ax, ay, az, bx, by, bz = ax / na, ay / na, az / na, bx / nb, by / nb, bz / nb
    cx, cy, cz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    angle = math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), ax * bx + ay * by + az * bz)
    if angle < 1e-15:
        return factor
    return min(factor * angle, max(angle, EXAGGERATION_CAP_DEG * math.pi / 180.0)) / angle


def _eigen_frame(rv1: FloatArray, rv2: FloatArray) -> FloatArray:
    """Columns X along ``rv1``, Y along ``rv1 x rv2``, Z = X x Y (eqs 8-11), in plain floats."""
    ux, uy, uz = rv1.tolist()
    vx, vy, vz = rv2.tolist()
    yx, yy, yz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    n = math.sqrt(yx * yx + yy * yy + yz * yz)
    yx, yy, yz = yx / n, yy / n, yz / n
    zx, zy, zz = uy * yz - uz * yy, uz * yx - ux * yz, ux * yy - uy * yx
    return np.array([[ux, yx, zx], [uy, yy, zy], [uz, yz, zz]])


def _matrix_of(q: tuple[float, float, float, float]) -> FloatArray:
    """The rotation matrix (local to world) of viser's scalar-first quaternion."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


HULL_OPACITY = 0.3
"""Translucent hulls: the stable members sit inside the vehicles (and must show through
the CSM when it is in front of them, as in the Apollo 13 preset)."""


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


def _allclose(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    """``np.allclose(a, b)`` (rtol 1e-5, atol 1e-8, NaN never close) in plain floats."""
    return all(abs(x - y) <= 1e-8 + 1e-5 * abs(y) for x, y in zip(a, b, strict=True))


class Poser:
    """Sets a node's pose only when it changed, as viser's own setter decides, but without
    its per-call numpy: the scene sets a dozen poses per update, and viser's setter (a cast,
    ``np.allclose``, a copy) costs three times the message itself (viser 1.1)."""

    def __init__(self, node: Any) -> None:
        self.node = node
        self._impl = node._impl

    def _set(self, current: FloatArray, value: tuple[float, ...], message: Any) -> None:
        # What viser's _set_pose_vector does for a tuple of floats: skip a value allclose to
        # the node's, else store it and queue the message through the node's scene.
        if _allclose(value, tuple(current.tolist())):
            return
        current[:] = value
        self._impl.api._queue_scene_message(message(self._impl.name, value))

    def wxyz(self, q: tuple[float, float, float, float]) -> None:
        self._set(self._impl.wxyz, q, _messages.SetOrientationMessage)

    def position(self, p: FloatArray) -> None:
        self._set(self._impl.position, tuple(p.tolist()), _messages.SetPositionMessage)


def _triad_points(length: float) -> FloatArray:
    return np.array(
        [[[0, 0, 0], [length, 0, 0]], [[0, 0, 0], [0, length, 0]], [[0, 0, 0], [0, 0, length]]],
        float,
    )


def solid_triad(
    scene: viser.SceneApi,
    name: str,
    length: float,
    colour: tuple[int, int, int],
    label: str | None,
    at: tuple[float, float, float] | None = None,
) -> tuple[Any, Any]:
    """A platform drawn in one colour (X, Y, Z arrows), labelled at ``at`` (default: just
    past the X tip, which tells X from the others): (node, label; None without a label)."""
    node = scene.add_frame(name, show_axes=False)
    scene.add_arrows(
        f"{name}/arrows",
        _triad_points(length),
        np.array(colour, np.uint8),
        shaft_radius=0.012 * length,
        head_radius=0.035 * length,
        head_length=0.1 * length,
    )
    if label is None:
        return node, None
    text = scene.add_label(f"{name}/label", label, position=at or (length + 0.4, 0.0, 0.0))
    return node, text


DASH = 0.35
"""Length of a dash of the desired platform's triad, m (a dash and a gap per 2 DASH)."""


def _dashed_triad(
    scene: viser.SceneApi, name: str, length: float, colour: tuple[int, int, int]
) -> Any:
    """A platform drawn as dashed X, Y, Z axes with small heads: a target, not hardware
    (the landing gear is solid grey)."""
    node = scene.add_frame(name, show_axes=False)
    starts = np.arange(0.0, length * 0.86, 2 * DASH)
    dashes = np.stack([starts, np.minimum(starts + DASH, length * 0.86)], axis=-1)  # (n, 2)
    points = np.zeros((3, len(starts), 2, 3))
    for axis in range(3):
        points[axis, :, :, axis] = dashes
    scene.add_line_segments(
        f"{name}/dashes",
        points.reshape(-1, 2, 3),
        np.array(colour, np.uint8),
        thickness=3.0,
        thickness_units="screen",
    )
    tips = np.zeros((3, 2, 3))
    for axis in range(3):
        tips[axis, :, axis] = (length * 0.86, length)
    scene.add_arrows(
        f"{name}/heads",
        tips,
        np.array(colour, np.uint8),
        shaft_radius=0.01 * length,
        head_radius=0.04 * length,
        head_length=0.12 * length,
    )
    return node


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


CAPTION = "caption"
"""The exaggeration caption's label key (beside the LM IMU)."""
EXAGGERATED = frozenset({Obj.EIGEN_RESULT, Obj.CONVENTIONAL_RESULT, Obj.RV1_LM, Obj.RV2_LM})
"""The objects drawn with their errors exaggerated (the caption says by how much)."""
AXIS_LABEL_AT = (13.0, 11.5, 10.0, 8.5, 7.0, 5.5, 4.0)
"""Where along an eigen axis (m from the stack's centre) its label may sit, best first."""
TRIAD_LENGTH = {
    Obj.CSM_PLATFORM: 3.6,
    Obj.LM_PLATFORM: 3.6,
    Obj.LM_DESIRED: 4.6,
    Obj.EIGEN_RESULT: 5.2,
    Obj.CONVENTIONAL_RESULT: 5.2,
    Obj.FRAME: 8.0,
}
"""Axis length of each labelled triad, m: its label sits beside an axis tip."""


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
        self.labels = LabelLayer(scene)
        self.csm_platform = scene.add_frame(
            "/docked/platform/csm", axes_length=3.6, axes_radius=0.1
        )
        self.lm_platform = scene.add_frame("/docked/platform/lm", axes_length=3.6, axes_radius=0.1)
        self.lm_desired = _dashed_triad(scene, "/docked/platform/lm_desired", 4.6, DESIRED)
        self.eigen_result, _ = solid_triad(
            scene, "/docked/platform/eigen_result", 5.2, EIGEN_RESULT, None
        )
        self.conventional_result, _ = solid_triad(
            scene, "/docked/platform/conventional_result", 5.2, CONVENTIONAL_RESULT, None
        )
        self.csm_nb = scene.add_frame(
            "/docked/nb/csm", axes_length=1.6, axes_radius=0.035, visible=False
        )
        self.lm_nb = scene.add_frame(
            "/docked/nb/lm", axes_length=1.6, axes_radius=0.035, visible=False
        )
        self.eigen: dict[Obj, Any] = {}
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
            self.eigen[arrow.obj] = node
        # The eigen frame (eqs 8-11): X along RV1, Y along RV1 x RV2, at the tunnel.
        self.frame, _ = solid_triad(scene, "/docked/eigen/frame", 8.0, (40, 40, 40), None)
        self.caption = scene.add_frame("/docked/caption", show_axes=False)
        # The labels, in the order they get the best places on screen.
        for key, parent in (
            (Obj.CSM_PLATFORM.value, "/docked/platform/csm"),
            (Obj.LM_PLATFORM.value, "/docked/platform/lm"),
            (Obj.LM_DESIRED.value, "/docked/platform/lm_desired"),
            (Obj.EIGEN_RESULT.value, "/docked/platform/eigen_result"),
            (Obj.CONVENTIONAL_RESULT.value, "/docked/platform/conventional_result"),
            (CAPTION, "/docked/caption"),
            *((a.obj.value, f"/docked/eigen/{a.obj.value}") for a in AXIS_ARROWS),
            (Obj.FRAME.value, "/docked/eigen/frame"),
            (Vehicle.CSM_NB.value, "/docked/nb/csm"),
            (Vehicle.LM_NB.value, "/docked/nb/lm"),
        ):
            self.labels.add(key, parent)
        self.eigen_labels = {obj: self.labels.handle(obj.value) for obj in self.eigen}
        self.lm_label = self.labels.handle(Obj.LM_PLATFORM.value)
        self.exaggeration_label = self.labels.handle(CAPTION)
        self._p_csm = np.zeros(3)
        self._p_lm = np.zeros(3)
        self._b_csm = np.eye(3)
        self._b_lm = np.eye(3)
        self.objects: dict[Obj, Any] = {
            Obj.CSM_PLATFORM: self.csm_platform,
            Obj.LM_PLATFORM: self.lm_platform,
            Obj.LM_DESIRED: self.lm_desired,
            Obj.EIGEN_RESULT: self.eigen_result,
            Obj.CONVENTIONAL_RESULT: self.conventional_result,
            **self.eigen,
            Obj.FRAME: self.frame,
        }
        self.poser = {obj: Poser(node) for obj, node in self.objects.items()}
        self.vehicle_poser = {
            v: Poser(node)
            for v, node in (
                (Vehicle.CSM, self.csm),
                (Vehicle.LM, self.lm),
                (Vehicle.CSM_NB, self.csm_nb),
                (Vehicle.LM_NB, self.lm_nb),
            )
        }
        self._visible: dict[Obj, bool] = {}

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
        lm_factor: float | None = None,
        only: frozenset[Obj] | None = None,
    ) -> None:
        """Pose everything for ``view`` with the stack at ``attitude`` (1-3).

        ``lm_platform``: the LM platform's REFSMMAT as drawn (the torqued one after
        Torque; default the actual one), ``lm_factor`` its exaggeration when it is drawn
        exaggerated.  ``only``: the objects a walk-through step shows.
        """
        r = view.readings
        j = min(attitude, len(r.csm_attitudes)) - 1  # flown readings: two attitudes only
        flown = view.flown is not None
        self.csm_nb.visible = show_nb
        self.lm_nb.visible = show_nb
        self.pose_stack(r.csm_attitudes[j], r.lm_attitudes[j])
        des = r.refsmmat_lm_desired
        lm = r.refsmmat_lm if lm_platform is None else lm_platform
        self.poser[Obj.CSM_PLATFORM].wxyz(wxyz_of(r.refsmmat_csm.T))
        self.pose_lm_platform(lm)
        self.poser[Obj.LM_DESIRED].wxyz(wxyz_of(des.T))
        shown = set(OBJECTS if only is None else only)
        frames = {Obj.CSM_PLATFORM: r.refsmmat_csm.T, Obj.LM_PLATFORM: lm.T, Obj.LM_DESIRED: des.T}
        factors: dict[str, float] = {}
        if lm_factor is not None:
            factors["LM platform"] = lm_factor
        for obj, conventional, name in (
            (Obj.EIGEN_RESULT, False, "eigen"),
            (Obj.CONVENTIONAL_RESULT, True, "conventional"),
        ):
            t = view.torqued(conventional)
            if t is None:
                shown.discard(obj)
                continue
            m, k = exaggerated(t, des, exaggeration)
            factors[name] = k
            frames[obj] = m.T
            self.poser[obj].wxyz(wxyz_of(m.T))
        for arrow in AXIS_ARROWS:
            vectors = view.axes_lm if arrow.lm else view.axes_csm
            if vectors is None:
                shown.discard(arrow.obj)
                continue
            u = vectors[arrow.index]
            if arrow.lm and view.axes_csm is not None:
                a = view.axes_csm[arrow.index]
                u = exaggerated_axis(a, u, exaggeration)
                factors["LM axes"] = _axis_factor(a, vectors[arrow.index], exaggeration)
            q = wxyz_along(u)
            frames[arrow.obj] = _matrix_of(q)
            self.poser[arrow.obj].wxyz(q)
        if view.axes_csm is not None:
            frames[Obj.FRAME] = _eigen_frame(view.axes_csm[0], view.axes_csm[1])
            self.poser[Obj.FRAME].wxyz(wxyz_of(frames[Obj.FRAME]))
        else:
            shown.discard(Obj.FRAME)
        if only is None:
            shown.discard(Obj.FRAME)
        self._show_only(frozenset(shown))
        self._label(shown, frames, view, lm_label, show_nb)
        exaggerated_shown = bool(shown & EXAGGERATED) or lm_factor is not None
        self._caption(exaggeration, factors, flown, exaggerated_shown)

    def _label(
        self,
        shown: set[Obj],
        frames: dict[Obj, FloatArray],
        view: DockedView,
        lm_label: str,
        show_nb: bool,
    ) -> None:
        """Each shown object's label, beside the tips of its axes (or along its axis)."""
        at = {Obj.CSM_PLATFORM: self._p_csm, Obj.FRAME: 0.5 * (self._p_csm + self._p_lm)}
        texts = {
            Obj.CSM_PLATFORM: "CSM platform",
            Obj.LM_PLATFORM: lm_label,
            Obj.LM_DESIRED: "desired",
            Obj.EIGEN_RESULT: "eigen result",
            Obj.CONVENTIONAL_RESULT: "conventional result",
            Obj.FRAME: "eigen frame: N = M (eqs 8-11)",
        }
        for arrow in AXIS_ARROWS:
            who = "LM" if arrow.lm else "CSM"
            second = arrow.index == 1 and view.mode == 2  # mode 2: the docked X axis
            texts[arrow.obj] = f"docked X ({who})" if second else arrow.label
        for obj, text in texts.items():
            if obj not in shown:
                self.labels.hide(obj.value)
                continue
            if obj in EIGEN_AXES:
                # Along the axis, as far out as the window allows: CSM's at the head, LM's
                # at the tail, so the two never start at the same point.
                sign = -1.0 if obj in (Obj.RV1_LM, Obj.RV2_LM) else 1.0
                tips = [(sign * t, 0.0, 0.0) for t in AXIS_LABEL_AT]
                self.labels.show(obj.value, text, frames[obj], np.zeros(3), tips)
            else:
                n = TRIAD_LENGTH[obj]
                self.labels.show(
                    obj.value, text, frames[obj], at.get(obj, self._p_lm), n * np.eye(3)[[2, 0, 1]]
                )
        for v, name, b, p in (
            (Vehicle.CSM_NB, "CSM NB", self._b_csm, self._p_csm),
            (Vehicle.LM_NB, "LM NB", self._b_lm, self._p_lm),
        ):
            if show_nb:
                self.labels.show(v.value, name, b.T, p, 1.6 * np.eye(3))
            else:
                self.labels.hide(v.value)

    def _caption(
        self, exaggeration: float, factors: dict[str, float], flown: bool, shown: bool
    ) -> None:
        """One caption beside the LM IMU: the exaggeration, and every factor the cap cut."""
        if not shown:
            self.labels.hide(CAPTION)
            return
        what = "turns and splits" if flown else "errors"  # flown: no truth, so no errors
        if exaggeration == 1:
            text = f"{what} drawn at true size"
        else:
            text = f"{what} drawn x{exaggeration:g}"
            capped = [f"{name} x{k:.0f}" for name, k in factors.items() if k < exaggeration - 0.5]
            if capped:
                text += f"\n{', '.join(capped)}: capped at {EXAGGERATION_CAP_DEG:.0f} deg"
        self.labels.show(CAPTION, text, np.eye(3), np.zeros(3), self._p_lm[None])

    def pose_stack(self, b_csm: FloatArray, b_lm: FloatArray) -> None:
        """Put the vehicles (and the IMU-mounted triads) at attitudes ``b_csm``, ``b_lm``."""
        q_csm, q_lm = wxyz_of(b_csm.T), wxyz_of(b_lm.T)
        p_csm, p_lm = b_csm.T @ CSM_IMU, b_lm.T @ LM_IMU
        self._p_csm, self._p_lm, self._b_csm, self._b_lm = p_csm, p_lm, b_csm, b_lm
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
