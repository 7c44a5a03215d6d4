"""The docked panel's "Open readings" and "Export readings" folders: a readings file in,
this scenario's readings out (``imu-solve docked`` JSON both ways)."""

from __future__ import annotations

from ..scenario import readings
from .widgets import Builder
from .worker import Action, Request


class ReadingsPanel:
    """The upload button and its message, the export button and its message."""

    def __init__(self, build: Builder) -> None:
        gui, handlers = build.gui, build.handlers
        with build.folder("Open readings", expand_by_default=False):
            gui.add_markdown(
                "Any `imu-solve docked` input (mode 1, 2 or lsq, as *Export readings* saves "
                f"it), at most {readings.MAX_BYTES // 1024} KiB: shown as measured, in this "
                "tab only."
            )
            self.open_button = gui.add_upload_button(
                "Open readings",
                icon=None,
                mime_type=".json,application/json",
                hint="a readings.json of your own, or a file from explorer/data/flown or assets/examples",
            )
            self.open_button.on_upload(lambda _e: handlers.on_upload(self.open_button))
            self.open_text = gui.add_markdown("")
        with build.folder("Export readings", expand_by_default=False):
            build.buttons.export = build.button(
                "Export readings",
                Request(Action.EXPORT),
                "download the readings as `imu-solve docked` JSON",
            )
            self.export_text = gui.add_markdown("")
