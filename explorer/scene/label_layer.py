"""The labels of one scene: each a child of its object's node, moved to where
:func:`labels.place` finds room for it on screen.

A label stays a child of its object, so during an animation it travels with it; after
each update :meth:`LabelLayer.place` turns the screen layout into each label's
position in its parent's frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import viser

from . import framing, labels

FloatArray = npt.NDArray[np.float64]


@dataclass
class _Label:
    handle: Any
    text: str
    shown: bool = False
    rotation: FloatArray | None = None  # parent's frame to world
    origin: FloatArray | None = None  # parent's origin, world
    anchors: FloatArray | None = None  # (k, 3) in the parent's frame
    position: tuple[float, ...] | None = None  # as last sent


class LabelLayer:
    """Labels keyed by name, placed in the order they were added (earlier: better spots)."""

    def __init__(self, scene: viser.SceneApi) -> None:
        self.scene = scene
        self._labels: dict[str, _Label] = {}
        self.placed: dict[str, labels.Placed] = {}
        self.scale = 1.0
        """Every label's ``font_screen_scale`` (the presenter view's is larger)."""
        self.presenting = False
        """The last layout: each shown label's box on screen (CSS px) and 3D corner."""

    def add(self, key: str, parent: str, text: str = "") -> Any:
        """A label under the node ``parent`` (a scene path), hidden until :meth:`show`."""
        handle = self.scene.add_label(f"{parent}/label", text, visible=False)
        self._labels[key] = _Label(handle, text)
        return handle

    def show(
        self,
        key: str,
        text: str,
        rotation: FloatArray,
        origin: FloatArray,
        anchors: npt.ArrayLike,
    ) -> None:
        """Show label ``key`` with ``text`` beside one of ``anchors`` (points in its parent's
        frame, best first); the parent is at ``origin``, turned by ``rotation`` (to world)."""
        label = self._labels[key]
        if label.text != text:
            label.text = text
            label.handle.text = text
        label.rotation = rotation
        label.origin = np.asarray(origin, dtype=np.float64)
        label.anchors = np.atleast_2d(np.asarray(anchors, dtype=np.float64))
        if not label.shown:
            label.shown = True
            label.handle.visible = True

    def present(self, presenting: bool, scale: float) -> None:
        """Scale every label for the presenter view (or back), and leave room for its panel."""
        self.presenting, self.scale = presenting, scale
        for label in self._labels.values():
            label.handle.font_screen_scale = scale

    def hide(self, key: str) -> None:
        label = self._labels[key]
        if label.shown:
            label.shown = False
            label.handle.visible = False

    def handle(self, key: str) -> Any:
        return self._labels[key].handle

    def text(self, key: str) -> str:
        return self._labels[key].text

    def shown(self) -> list[str]:
        return [k for k, label in self._labels.items() if label.shown]

    def wants(self) -> list[labels.Want]:
        """The shown labels as :func:`labels.place` takes them (anchors in world)."""
        out = []
        for key, label in self._labels.items():
            if not label.shown:
                continue
            assert label.rotation is not None and label.origin is not None
            assert label.anchors is not None
            world = label.origin + label.anchors @ label.rotation.T
            out.append(labels.Want(key, label.text, world))
        return out

    def place(self, view: labels.View) -> dict[str, labels.Placed]:
        """Lay the shown labels out for ``view`` and move each to its place."""
        free = labels.free_area(view.width, view.height, self.presenting)
        self.placed = labels.place(self.wants(), view, free, self.scale)
        for key, p in self.placed.items():
            label = self._labels[key]
            assert label.rotation is not None and label.origin is not None
            local = tuple((label.rotation.T @ (p.corner - label.origin)).tolist())
            if local != label.position:
                label.position = local
                label.handle.position = local
        return self.placed

    def widest(self) -> tuple[float, float]:
        """The largest (width, height) of the shown labels' boxes, CSS px (for the framing)."""
        sizes = [
            labels.box_size(label.text, self.scale)
            for label in self._labels.values()
            if label.shown
        ]
        if not sizes:
            return (0.0, 0.0)
        return (max(w for w, _ in sizes), max(h for _, h in sizes))


def camera_view(
    cam: viser.CameraHandle | None, css_size: tuple[float, float] | None = None
) -> labels.View | None:
    """The camera a page reported, as :func:`labels.place` takes it (None before it has),
    sized ``css_size`` (CSS px, the labels' unit) where the page has said it, else by the
    camera message's render size."""
    if cam is None or cam.update_timestamp == 0.0 or cam.image_width <= 0:
        return None
    width, height = css_size or (float(cam.image_width), float(cam.image_height))
    return labels.View(
        np.asarray(cam.position, dtype=np.float64),
        np.asarray(cam.look_at, dtype=np.float64),
        np.asarray(cam.up_direction, dtype=np.float64),
        float(cam.fov),
        width,
        height,
    )


def default_view(viewport: tuple[float, float, float], widest: tuple[float, float]) -> labels.View:
    """The framed docked camera for a ``(width, height, fov)`` viewport (no page yet)."""
    return labels.framed_view(framing.DOCKED, viewport, widest)
