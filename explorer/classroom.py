"""A tab's classroom side: readings files opened, the presenter view, the page script.

:class:`Classroom` opens an uploaded ``imu-solve docked`` file as a preset, turns the
presenter view on and off (``--present``), and sends the page script that binds a
clicker's keys to the walk-through.
"""

from __future__ import annotations

from typing import Any

import viser

from . import page_script, presets, readings
from .camera import TabCamera
from .controls import Controls
from .drawing import Drawing
from .layout import Layout
from .scene import StackScene
from .selector import PresetSelector


class Classroom:
    """One tab's files and presenter view (``dev``: viser's developer settings shown)."""

    def __init__(
        self,
        gui: viser.GuiApi,
        client: viser.ClientHandle | None,
        layout: Layout,
        controls: Controls,
        selector: PresetSelector,
        camera: TabCamera,
        stack: StackScene,
        draw: Drawing,
        *,
        dev: bool,
    ) -> None:
        self.gui = gui
        self.client = client
        self.layout = layout
        self.handles = controls.handles
        self.presets = selector
        self.camera = camera
        self.stack = stack
        self.draw = draw
        self._dev = dev

    def open_readings(self, name: str, data: bytes) -> bool:
        """Show the readings of an uploaded file as measured; a bad file gets
        ``imu-solve``'s one-line message and the tab keeps its scenario."""
        panel = self.layout.readings_panel
        try:
            case = readings.load(name, data)
        except readings.ReadingsError as exc:
            panel.open_text.content = f"**Not opened:** `{exc}`"
            return False
        panel.open_text.content = (
            f"**Opened {case.file}:** shown as measured (Preset: *{presets.OPENED_PREFIX}"
            f"{case.file}*)."
        )
        self.presets.open(presets.readings_preset(case))
        return True

    def on_upload(self, handle: Any) -> None:
        """The "Open readings" button's file (a client's: its size checked again here)."""
        f = handle.value
        content = getattr(f, "content", b"")
        if len(content) > readings.MAX_BYTES:
            self.refuse_upload(str(getattr(f, "name", "?")), len(content))
            return
        self.open_readings(str(getattr(f, "name", "readings.json")), bytes(content))

    def refuse_upload(self, name: str, size: int) -> None:
        text = f"**Not opened:** `{readings.too_large(name, size)}`"
        self.layout.readings_panel.open_text.content = text

    def send_script(self) -> None:
        """The tab's page script: viser's developer settings hidden unless ``--dev``, the
        software-WebGL popup made a panel line, the clicker's keys bound to the walk-through,
        the presenter view's sizes."""
        ids = {
            name: self.handles[f"button:{key}"]._impl.uuid
            for name, key in (("next", "next"), ("back", "back"), ("start", "walk"))
        }
        source = page_script.script(
            dev=self._dev,
            buttons=ids,
            viewport=self.layout.css_size._impl.uuid,
            present=self.camera.presenting,
        )
        page_script.send(self.gui, source)

    def present(self, on: bool) -> None:
        """The presenter view (View > Presenter view, ``--present``): the panel's sizes
        scaled, the 3D labels with them, and the scene framed beside the wider panel."""
        if on == self.camera.presenting:
            return
        self.camera.presenting = on
        scale = page_script.PRESENT_SCALE if on else 1.0
        for layer in (self.stack.labels,):
            layer.present(on, scale)
        self.draw.scale = scale  # the map and the plot, at the next draw
        if self.client is not None:
            self.send_script()
        self.camera.reset()
