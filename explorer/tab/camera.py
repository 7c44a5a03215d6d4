"""What one tab's window shows: which of its scenes, framed how, for which camera.

:class:`TabCamera` frames the scene beside the panel when the page first reports its
size, when the size changes and on "Reset view"; a camera the student moved asks for
an update, so that the labels follow it.
"""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np
import viser

from ..scene import closeup_layout, framing, labels, sky
from ..scene.gimbal_scene import GimbalScene
from ..scene.label_layer import camera_view, default_view
from ..scene.sky_scene import SkyScene
from ..scene.stack import StackScene
from .state import Screen, TabState

CSS_SIZE = re.compile(r"([1-9][0-9]{1,4})x([1-9][0-9]{1,4})")
"""What the page script reports: ``WIDTHxHEIGHT`` in CSS px."""


def css_size(value: object) -> tuple[float, float] | None:
    """The scene's ``(width, height)`` in CSS px from a page's report, or None for anything
    else (a client can send its own tab any text)."""
    m = CSS_SIZE.fullmatch(value) if isinstance(value, str) and len(value) <= 11 else None
    return None if m is None else (float(m[1]), float(m[2]))


class TabCamera:
    """The camera of one tab's client (None: the server's scene in tests, never framed)."""

    def __init__(
        self,
        client: viser.ClientHandle | None,
        state: TabState,
        stack: StackScene,
        sky_scene: SkyScene,
        closeup: GimbalScene,
        request: Callable[[], None],
    ) -> None:
        self.client = client
        self.state = state
        self.stack = stack
        self.sky = sky_scene
        self.closeup = closeup
        self._request = request
        self._viewport: tuple[int, int] | None = None
        self.css_size: tuple[float, float] | None = None
        """The scene's size in CSS px, as the page script reports it (labels are measured
        in CSS px; the camera message's render size scales with the pixel ratio)."""
        self._camera_pose: object = None
        self.presenting = False
        """The presenter view is on: the scene is framed beside its wider panel."""

    def follow(self) -> None:
        """Frame and label for the client's camera from now on (once the tab can serve)."""
        if self.client is not None:
            self.client.camera.on_update(lambda _camera: self._on_camera())

    def show_scenes(self, closeup: bool) -> None:
        """The tab's one scene: the sky, the close-up (View > IMU close-up) or the stack."""
        docked = self.state.screen is Screen.DOCKED
        for root, shown in (
            (self.stack.root, docked and not closeup),
            (self.closeup.root, docked and closeup),
            (self.sky.root, not docked),
        ):
            if root.visible != shown:
                root.visible = shown

    def on_css_size(self, value: str) -> None:
        """The page's report of its scene's CSS size: frame for it when it changes."""
        size = css_size(value)
        if size is not None and size != self.css_size:
            self.css_size = size
            self.reset()

    def _on_camera(self) -> None:
        """Frame the scene when the window first reports its size, and when it changes (the
        render size counts only until the page has said its CSS size: viser changes the
        render size when frames are slow, and the student's view must stay)."""
        assert self.client is not None
        cam = self.client.camera
        size = (int(cam.image_width), int(cam.image_height))
        if size != self._viewport:
            self._viewport = size
            if self.css_size is None:
                self.reset()
        pose = (tuple(np.round(cam.position, 3)), tuple(np.round(cam.look_at, 3)), size)
        if pose != self._camera_pose:  # the labels follow the camera
            self._camera_pose = pose
            self._request()

    def reset(self) -> None:
        """Frame this tab's scene in the window beside the panel (no-op without a browser)."""
        if self.client is None:
            return
        cam = self.client.camera
        direction = framing.VIEW_DIRECTION
        widest = (0.0, 0.0)
        if self.state.screen is Screen.STARS:
            frame = sky.SKY_FRAME
        elif self.closeup.root.visible and self.closeup.layout is not None:
            frame = closeup_layout.frame(self.closeup.layout)
            direction = self.closeup.layout.direction
        else:
            frame = framing.DOCKED
            widest = self.stack.labels.widest()
        width, height, fov = framing.DEFAULT_VIEWPORT
        if cam.update_timestamp != 0.0 and cam.image_width > 0:
            width, height, fov = float(cam.image_width), float(cam.image_height), cam.fov
        if self.css_size is not None:
            width, height = self.css_size
        position, look_at = framing.camera_pose(
            frame, width, height, fov, widest, direction, presenting=self.presenting
        )
        cam.position = tuple(position)
        cam.look_at = tuple(look_at)
        self._request()  # the labels find room for the new camera

    def label_view(self) -> labels.View:
        """The camera the labels are laid out for: the page's, or the framed default."""
        return self.page_view() or default_view(
            framing.DEFAULT_VIEWPORT, self.stack.labels.widest()
        )

    def page_view(self) -> labels.View | None:
        """The camera the page reported, in CSS px (None before it has)."""
        cam = None if self.client is None else self.client.camera
        return camera_view(cam, self.css_size)
