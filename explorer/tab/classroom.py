"""A tab's classroom side: readings files opened, and the presenter view.

:class:`Classroom` opens an uploaded ``imu-solve docked`` file as a preset, and turns the
presenter view on and off (``--present``); the page script that binds a clicker's keys to
the walk-through and scales the panel is the server's, sent through ``page``.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from ..scenario import presets, readings
from ..scene.framing import PRESENT_SCALE
from ..scene.stack import StackScene
from ..text.words import code
from .camera import TabCamera
from .drawing import Drawing
from .panel import Panel
from .selector import PresetSelector


class Classroom:
    """One tab's files and presenter view; ``page(present)`` sends the tab's page script
    (None: no browser, as in the tests' tabs on the server's own scene)."""

    def __init__(
        self,
        panel: Panel,
        selector: PresetSelector,
        camera: TabCamera,
        stack: StackScene,
        draw: Drawing,
        page: Callable[[bool], None] | None,
    ) -> None:
        self.panel = panel
        self.presets = selector
        self.camera = camera
        self.stack = stack
        self.draw = draw
        self._page = page
        self._opening = threading.Lock()
        """Held while an uploaded file is opened."""

    def open_readings(self, name: str, data: bytes) -> bool:
        """Show the readings of an uploaded file as measured; a bad file gets
        ``imu-solve``'s one-line message and the tab keeps its scenario."""
        panel = self.panel.readings
        try:
            case = readings.load(name, data)
        except readings.ReadingsError as exc:
            panel.open_text.content = f"**Not opened:** {code(str(exc))}"
            return False
        self.presets.open(presets.readings_preset(case))
        # Said once it is shown. The file's name is the client's: in code spans.
        file = case.file or name
        panel.open_text.content = (
            f"**Opened {code(file)}:** shown as measured (Preset: "
            f"{code(presets.OPENED_PREFIX + file)})."
        )
        return True

    def on_upload(self, handle: Any) -> None:
        """The "Open readings" button's file (a client's: its size checked again here).
        One at a time: a file sent while the last is being opened is refused, not queued
        (40 in a burst kept the server busy 75 s)."""
        f = handle.value
        name = str(getattr(f, "name", "readings.json"))
        content = getattr(f, "content", b"")
        if len(content) > readings.MAX_BYTES:
            self.refuse(readings.too_large(name, len(content)))
            return
        if not self._opening.acquire(blocking=False):
            self.refuse(readings.busy(name))
            return
        try:
            self.open_readings(name, bytes(content))
        finally:
            self._opening.release()

    def refuse(self, why: str) -> None:
        """Say why an upload was not opened (``why``: one line, a client's name in it)."""
        self.panel.readings.open_text.content = f"**Not opened:** {code(why)}"

    def present(self, on: bool) -> None:
        """The presenter view (View > Presenter view, ``--present``): the panel's sizes
        scaled, the 3D labels with them, and the scene framed beside the wider panel."""
        if on == self.camera.presenting:
            return
        self.camera.presenting = on
        scale = PRESENT_SCALE if on else 1.0
        self.stack.labels.present(on, scale)
        self.draw.scale = scale  # the map and the plot, at the next draw
        if self._page is not None:
            self._page(on)
        self.camera.reset()
