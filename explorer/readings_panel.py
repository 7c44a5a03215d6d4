"""The docked panel's "Open readings" and "Export readings" folders: a readings file in,
this scenario's readings out (``imu-solve docked`` JSON both ways)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import readings
from .worker import Action, Request

if TYPE_CHECKING:
    from .layout import Handlers, Layout


class ReadingsPanel:
    """The upload button and its message, the export button and its message."""

    def __init__(self, layout: Layout, handlers: Handlers) -> None:
        gui = layout.gui
        with layout.folder("Open readings", expand_by_default=False):
            gui.add_markdown(
                "Any `imu-solve docked` input (mode 1, 2 or lsq, as *Export readings* saves "
                f"it), at most {readings.MAX_BYTES // 1024} KiB: shown as measured, in this "
                "tab only."
            )
            self.open_button = gui.add_upload_button(
                "Open readings",
                icon=None,
                mime_type=".json,application/json",
                hint="a readings.json of your own, or a file from assets/flown or assets/examples",
            )
            self.open_button.on_upload(lambda _e: handlers.on_upload(self.open_button))
            self.open_text = gui.add_markdown("")
        with layout.folder("Export readings", expand_by_default=False):
            layout.button(
                "Export readings",
                Request(Action.EXPORT),
                "download the readings as `imu-solve docked` JSON",
            )
            self.export_text = gui.add_markdown("")
