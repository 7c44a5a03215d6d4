"""One browser tab's explorer: builds its panel, its state, its drawing and its worker, and
wires them.

The roles live elsewhere: :mod:`.panel` builds the panel (its buttons in the typed
:class:`~.widgets.Buttons`); :mod:`.controls` checks every value a client sends; :mod:`.state`
holds what the tab has computed, torqued and walked; :mod:`.drawing` draws it into the
scenes and the texts; :mod:`.motion` animates; :mod:`.camera` frames the scene;
:mod:`.classroom` opens files and runs the presenter view; :mod:`.worker` serves the latest
:class:`~.worker.Request` on one thread (a burst of slider messages costs one or two
computations), doing what :mod:`.actions` says.  A failing update is shown as a message and
the tab keeps running.  Reach a part by its name (``session.panel.readout``,
``session.state.view``); the session forwards nothing.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from contextlib import AbstractContextManager
from typing import Any

import viser

from ..scenario import presets
from ..scenario.flown import FlownCase
from ..scenario.links import Opening
from ..scenario.params import Params
from ..scenario.presets import DEFAULT
from ..scenario.stars import Star, load_catalog
from ..scene.gimbal_scene import GimbalScene
from ..scene.sky_scene import SkyScene
from ..scene.stack import StackScene
from ..text.presets import unknown_link_note
from .actions import Actions
from .camera import TabCamera
from .classroom import Classroom
from .controls import Controls
from .drawing import Drawing
from .motion import Motion
from .panel import Panel
from .parts import Parts
from .selector import PresetSelector
from .state import Screen, TabState
from .worker import Action, Request, Worker

REST_SECONDS = 0.05
"""Quiet time after an update before the predicted error and the accuracy map are drawn."""

PageScript = Callable[["Session", bool], None]
"""Sends a tab its page script, for the presenter view on or off (the server's)."""


class Session:
    """The explorer for one GUI and scene (a browser tab's, or the server's in tests)."""

    def __init__(
        self,
        gui: viser.GuiApi,
        scene: viser.SceneApi,
        *,
        client: viser.ClientHandle | None = None,
        catalog: list[Star] | None = None,
        atomic: Callable[[], AbstractContextManager[None]] | None = None,
        opening: Opening | None = None,
        base_url: str | None = None,
        opened: FlownCase | None = None,
        present: bool = False,
        page: PageScript | None = None,
    ) -> None:
        self.gui = gui
        self.client = client
        self.catalog = catalog if catalog is not None else load_catalog()
        self.controls = Controls(gui, self._on_set)
        self.state = TabState()
        self.last_error: str | None = None
        self.stack = StackScene(scene)
        self.sky = SkyScene(scene, self.catalog)
        self.closeup = GimbalScene(scene)
        self.camera = TabCamera(
            client, self.state, self.stack, self.sky, self.closeup, self.request
        )
        self.panel = Panel(gui, self.controls, self.catalog, self)
        # A preset is a scenario: the close-up stays as the student set it.
        self.presets = PresetSelector(
            self.panel.preset,
            self.panel.preset_text,
            self.controls,
            lambda p: self.apply_params(p.with_(closeup=self.params().closeup)),
            link_text=self.panel.link_text,
            base_url=base_url,
        )
        self.draw = Drawing(
            self.stack, self.sky, self.closeup, self.panel, self.controls, self.state
        )
        self.classroom = Classroom(
            self.panel,
            self.presets,
            self.camera,
            self.stack,
            self.draw,
            None if page is None else lambda on: page(self, on),
        )
        self.motion = Motion(self.stack, self.sky, self.closeup, self._busy)
        if atomic is None:
            atomic = client.atomic if client is not None else contextlib.nullcontext
        self.actions = Actions(
            Parts(
                controls=self.controls,
                state=self.state,
                panel=self.panel,
                presets=self.presets,
                draw=self.draw,
                motion=self.motion,
                stack=self.stack,
                sky=self.sky,
                closeup=self.closeup,
                camera=self.camera,
                catalog=self.catalog,
                busy=self._busy,
                # viser's atomic() of whoever receives this tab's messages: one wake-up of
                # its event loop per draw instead of one per message (never the solver).
                atomic=atomic,
                download=None if client is None else self._download,
            )
        )
        self.worker = Worker(
            self.actions.serve,
            idle=self.actions.idle,
            rest=REST_SECONDS,
            on_error=self._on_error,
            name="explorer-session",
        )
        self.presets.show_link()
        if client is not None:
            self.camera.follow()
            if page is not None:
                page(self, False)
        if present:
            self.classroom.present(True)
            self.panel.present_box.value = True  # its callback finds the view already on
        if opened is not None:  # imu-explorer FILE.json
            self.presets.open(presets.readings_preset(opened))
        elif opening is not None and (opening.preset is not DEFAULT or opening.note):
            note = None if opening.unknown is None else unknown_link_note(opening.unknown)
            self.presets.load(opening.preset.name, note=note)  # requests the update
        else:
            self.request()

    def _busy(self) -> bool:
        return self.worker.busy()

    def _download(self, name: str, data: bytes) -> None:
        assert self.client is not None
        self.client.send_file_download(name, data, save_immediately=True)

    # The panel's callbacks: record, wake the worker ------------------------------------------

    def _on_set(self, key: str) -> None:
        self.presets.control_set(key)
        self.request()

    def on_preset(self) -> None:
        self.presets.chosen()

    def reload(self, default: bool) -> None:
        self.presets.reload(default)

    def on_tab(self, name: str) -> None:
        if name not in {s.value for s in Screen}:
            return
        self.state.screen = screen = Screen(name)
        self.panel.show_tab(screen)
        self.camera.show_scenes(self.params().closeup)
        self.camera.reset()

    def reset_camera(self) -> None:
        self.camera.reset()

    def on_upload(self, handle: Any) -> None:
        self.classroom.on_upload(handle)

    def present(self, on: bool) -> None:
        self.classroom.present(on)

    def on_css_size(self, value: str) -> None:
        self.camera.on_css_size(value)

    def walk(self, delta: int | None) -> None:
        """Move the walk-through ``delta`` steps (Next +1, Back -1), or end it (None)."""
        self.request(Request(Action.STEP, step=delta))

    def apply_params(self, params: Params) -> None:
        """Set every control to ``params`` and recompute once."""
        self.controls.apply(params)
        self.request()

    def params(self) -> Params:
        return self.controls.params()

    # The worker ------------------------------------------------------------------------------

    def request(self, request: Request | Action | str | None = None) -> None:
        """Ask the worker for an update (with an optional action, or its name); returns at
        once."""
        self.worker.request(Request.of(request))

    def wait_idle(self, timeout: float = 10.0) -> bool:
        """Block until every request so far has been served (tests and benchmarks)."""
        return self.worker.wait_idle(timeout)

    def wait_drawn(self, count: int, timeout: float = 10.0) -> bool:
        """Block until more than ``count`` updates have reached the scene and the readout."""
        return self.actions.wait_drawn(count, timeout)

    def close(self, wait: float = 0.0) -> None:
        """Stop the tab's worker (see :meth:`Worker.close` for ``wait``, in seconds)."""
        self.worker.close(wait)

    def _on_error(self, exc: BaseException) -> None:
        self.last_error = f"{type(exc).__name__}: {exc}"
        self.panel.readout.content = (
            f"**Torquing angles**\n\n**Internal error:** {self.last_error}. "
            "The last good scene is kept; change a value to try again."
        )
