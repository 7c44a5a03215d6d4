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
- ``/stars``: the two-star tab's sky (:mod:`explorer.scene.sky_scene`); ``/closeup``: the IMUs as
  gimbals (:mod:`explorer.scene.gimbal_scene`).

The objects' names are :mod:`explorer.scene.stack_objects`'s enums, their colours
:mod:`explorer.scene.colours`', their labels' texts and places :mod:`explorer.scene.stack_labels`';
an error is drawn larger by :mod:`explorer.scene.exaggeration`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
import viser

from ..scenario.tour import OBJECTS, Obj
from ..scenario.view import DockedView
from ..viser_door import Poser
from .colours import CONVENTIONAL_RESULT, DESIRED, EIGEN_RESULT
from .exaggeration import axis_factor, exaggerated, exaggerated_axis
from .label_layer import LabelLayer
from .meshes import CSM_IMU, LM_IMU, Part, csm_parts, lm_parts
from .poses import eigen_frame, matrix_of, wxyz_along, wxyz_of
from .stack_labels import CAPTION, StackLabels, StackPose
from .stack_objects import AT_LM_IMU, AXIS_ARROWS, EXAGGERATED, Vehicle

FloatArray = npt.NDArray[np.float64]

AXIS_LENGTH = 14.0
"""Half-length of the eigen-axis arrows through the stack, m."""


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
        self.naming = StackLabels(self.labels)
        self.eigen_labels = {obj: self.labels.handle(obj.value) for obj in self.eigen}
        self.lm_label = self.labels.handle(Obj.LM_PLATFORM.value)
        self.exaggeration_label = self.labels.handle(CAPTION)
        self.pose = StackPose(np.zeros(3), np.zeros(3), np.eye(3), np.eye(3))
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
                factors["LM axes"] = axis_factor(a, vectors[arrow.index], exaggeration)
            q = wxyz_along(u)
            frames[arrow.obj] = matrix_of(q)
            self.poser[arrow.obj].wxyz(q)
        if view.axes_csm is not None:
            frames[Obj.FRAME] = eigen_frame(view.axes_csm[0], view.axes_csm[1])
            self.poser[Obj.FRAME].wxyz(wxyz_of(frames[Obj.FRAME]))
        else:
            shown.discard(Obj.FRAME)
        if only is None:
            shown.discard(Obj.FRAME)
        self._show_only(frozenset(shown))
        self.naming.objects(shown, frames, view, lm_label, show_nb, self.pose)
        exaggerated_shown = bool(shown & EXAGGERATED) or lm_factor is not None
        self.naming.caption(exaggeration, factors, flown, exaggerated_shown, self.pose)

    def pose_stack(self, b_csm: FloatArray, b_lm: FloatArray) -> None:
        """Put the vehicles (and the IMU-mounted triads) at attitudes ``b_csm``, ``b_lm``."""
        q_csm, q_lm = wxyz_of(b_csm.T), wxyz_of(b_lm.T)
        p_csm, p_lm = b_csm.T @ CSM_IMU, b_lm.T @ LM_IMU
        self.pose = StackPose(p_csm, p_lm, b_csm, b_lm)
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
