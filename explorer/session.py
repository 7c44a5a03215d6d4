"""One browser tab's explorer: wires its panel, its state, its drawing and its worker.

The roles live elsewhere: :mod:`layout` builds the panel; :mod:`controls` checks
every value a client sends; :mod:`state` holds what the tab has computed,
torqued and walked; :mod:`drawing` draws it into the scenes and the texts;
:mod:`motion` animates; :mod:`camera` frames the scene; :mod:`classroom` opens files
and runs the presenter view; :mod:`worker` serves the latest :class:`Request` on one
thread (a burst of slider messages costs one or two computations), doing what
:mod:`actions` says.  A failing update is shown as a message and the tab keeps running.
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import AbstractContextManager
from typing import Any

import viser

from . import labels, links, model, presets, readout
from .actions import Actions
from .camera import TabCamera
from .classroom import Classroom
from .controls import Controls
from .drawing import Drawing
from .gimbal_scene import GimbalScene
from .layout import Layout
from .motion import Motion
from .params import Params
from .presets import DEFAULT
from .scene import StackScene
from .selector import PresetSelector
from .sky_scene import SkyScene
from .state import TabState
from .worker import Action, Request, Worker

REST_SECONDS = 0.05
"""Quiet time after an update before the predicted error and the accuracy map are drawn."""


class Session:
    """The explorer for one GUI and scene (a browser tab's, or the server's in tests)."""

    def __init__(
        self,
        gui: viser.GuiApi,
        scene: viser.SceneApi,
        *,
        client: viser.ClientHandle | None = None,
        catalog: list[model.Star] | None = None,
        atomic: Callable[[], AbstractContextManager[None]] | None = None,
        dev: bool = False,
        opening: links.Opening | None = None,
        base_url: str | None = None,
        opened: model.FlownCase | None = None,
        present: bool = False,
    ) -> None:
        self.gui = gui
        self.client = client
        self.catalog = catalog if catalog is not None else model.load_catalog()
        self.controls = Controls(gui, self._on_set)
        self.handles = self.controls.handles
        self.state = TabState()
        self.actions = Actions(self, atomic)
        self.last_error: str | None = None
        self.stack = StackScene(scene)
        self.sky = SkyScene(scene, self.catalog)
        self.closeup = GimbalScene(scene)
        self.camera = TabCamera(
            client, self.state, self.stack, self.sky, self.closeup, self.request
        )
        self.layout = Layout(gui, self.controls, self.catalog, self)
        # A preset is a scenario: the close-up stays as the student set it.
        self.presets = PresetSelector(
            self.layout.preset,
            self.layout.preset_text,
            self.controls,
            lambda p: self.apply_params(p.with_(closeup=self.params().closeup)),
            link_text=self.layout.link_text,
            base_url=base_url,
        )

        self.draw = Drawing(
            self.stack, self.sky, self.closeup, self.layout, self.controls, self.state
        )
        self.classroom = Classroom(
            gui,
            client,
            self.layout,
            self.controls,
            self.presets,
            self.camera,
            self.stack,
            self.draw,
            dev=dev,
        )
        self.worker = Worker(
            self.actions.serve,
            idle=self.actions.idle,
            rest=REST_SECONDS,
            on_error=self._on_error,
            name="explorer-session",
        )
        self.motion = Motion(self.stack, self.sky, self.closeup, self.worker.busy)
        self.presets.show_link()
        if client is not None:
            self.camera.follow()
            self.classroom.send_script()
        if present:
            self.layout.present_box.value = True  # runs present(True)
        if opened is not None:  # imu-explorer FILE.json
            self.presets.open(presets.readings_preset(opened))
        elif opening is not None and (opening.preset is not DEFAULT or opening.note):
            self.presets.load(opening.preset.name, note=opening.note)  # requests the update
        else:
            self.request()

    # The classroom's and the camera's, by the names the panel, the app and the tests use.
    def open_readings(self, name: str, data: bytes) -> bool:
        return self.classroom.open_readings(name, data)

    def on_upload(self, handle: Any) -> None:
        self.classroom.on_upload(handle)

    def refuse_upload(self, name: str, size: int) -> None:
        self.classroom.refuse_upload(name, size)

    def present(self, on: bool) -> None:
        self.classroom.present(on)

    def reset_camera(self) -> None:
        self.camera.reset()

    def on_css_size(self, value: str) -> None:
        self.camera.on_css_size(value)

    def label_view(self) -> labels.View:
        return self.camera.label_view()

    presenting = property(lambda self: self.camera.presenting)
    css_size = property(lambda self: self.camera.css_size)
    drawn = property(lambda self: self.actions.drawn)

    # The panel's widgets and the state, by the names the tests and the benchmark use.
    readout = property(lambda self: self.layout.readout)
    walk_text = property(lambda self: self.layout.walk_text)
    preset = property(lambda self: self.layout.preset)
    preset_text = property(lambda self: self.layout.preset_text)
    plan_text = property(lambda self: self.layout.plan_panel.text)
    plan_plot = property(lambda self: self.layout.plan_panel.plot)
    star_readout = property(lambda self: self.layout.star_panel.readout)
    map_text = property(lambda self: self.layout.map_text)
    map_html = property(lambda self: self.layout.map_html)
    export_text = property(lambda self: self.layout.readings_panel.export_text)
    attitude_folders = property(lambda self: self.layout.attitude_folders)
    step = property(lambda self: self.state.step)
    plan = property(lambda self: self.state.plan)
    view = property(lambda self: self.state.view)
    star = property(lambda self: self.state.star)
    computations = property(lambda self: self.state.computations)
    predict_seconds = property(lambda self: self.draw.predict_seconds)

    # Callbacks: record, wake the worker ------------------------------------------------------

    def _on_set(self, key: str) -> None:
        self.presets.control_set(key)
        self.request()

    def on_preset(self) -> None:
        self.presets.chosen()

    def reload(self, default: bool) -> None:
        self.presets.reload(default)

    def on_tab(self, name: str) -> None:
        if name not in (readout.TAB_DOCKED, readout.TAB_STARS):
            return
        self.state.tab = name
        self.layout.show_tab(name)
        self.camera.show_scenes(self.params().closeup)
        self.camera.reset()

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

    def close(self) -> None:
        self.worker.close()

    def _on_error(self, exc: BaseException) -> None:
        self.last_error = f"{type(exc).__name__}: {exc}"
        self.readout.content = (
            f"**Torquing angles**\n\n**Internal error:** {self.last_error}. "
            "The last good scene is kept; change a value to try again."
        )
