"""One browser tab's explorer: wires its panel, its state, its drawing and its worker.

The roles live elsewhere: :mod:`layout` builds the panel; :mod:`controls` checks
every value a client sends; :mod:`state` holds what the tab has computed,
torqued and walked; :mod:`drawing` draws it into the scenes and the texts;
:mod:`motion` animates; :mod:`worker` serves the latest :class:`Request` on one
thread (a burst of slider messages costs one or two computations).  A failing
update is shown as a message and the tab keeps running.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable
from contextlib import AbstractContextManager
from typing import Any

import numpy as np
import viser

import solver
from solver import DEG

from . import (
    framing,
    gimbal_rings,
    labels,
    links,
    model,
    page_script,
    plan_study,
    presets,
    readings,
    readout,
    sky,
)
from . import plan as planning
from .controls import Controls
from .drawing import Drawing
from .gimbal_scene import GimbalScene
from .label_layer import camera_view, default_view
from .layout import Layout
from .motion import Motion
from .params import Method, Params
from .presets import DEFAULT
from .scene import StackScene
from .selector import PresetSelector
from .sky_scene import SkyScene
from .state import TabState
from .walkthrough import Kind
from .worker import Action, Request, Worker

DEFAULT_VIEWPORT = (1280.0, 800.0, 50 * DEG)
"""Width, height (CSS px) and vertical field of view until the page reports its own."""
REST_SECONDS = 0.05
"""Quiet time after an update before the predicted error and the accuracy map are drawn."""


class _StudyStopped(Exception):
    """A newer request came while the plan's dispersion ran: the study gives way to it."""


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
        self._atomic = atomic or (client.atomic if client is not None else contextlib.nullcontext)
        """viser's ``atomic()`` of whoever receives this tab's messages (the client's, or the
        server's in tests): one wake-up of viser's event loop per draw instead of one per
        message.  Only the drawing goes inside it, never the solver."""
        self.catalog = catalog if catalog is not None else model.load_catalog()
        self.controls = Controls(gui, self._on_set)
        self.handles = self.controls.handles
        self.state = TabState()
        self.drawn = 0
        """How many updates have reached the scene and the readout (the latency benchmark's
        end point; the predicted error and the accuracy map follow)."""
        self._drawn = threading.Condition()
        self.last_error: str | None = None
        self._viewport: tuple[int, int] | None = None
        self.css_size: tuple[float, float] | None = None
        """The scene's size in CSS px, as the page script reports it (labels are measured
        in CSS px; the camera message's render size scales with the pixel ratio)."""
        self._camera_pose: object = None
        self._closeup_key: tuple[object, ...] | None = None
        self.stack = StackScene(scene)
        self.sky = SkyScene(scene, self.catalog)
        self.closeup = GimbalScene(scene)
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
        self.worker = Worker(
            self._serve,
            idle=self._idle,
            rest=REST_SECONDS,
            on_error=self._on_error,
            name="explorer-session",
        )
        self.motion = Motion(self.stack, self.sky, self.closeup, self.worker.busy)
        self.presenting = False
        self._dev = dev
        self.presets.show_link()
        if client is not None:
            client.camera.on_update(lambda _camera: self._on_camera())
            self.send_script()
        if present:
            self.layout.present_box.value = True  # runs present(True)
        if opened is not None:  # imu-explorer FILE.json
            self.presets.open(presets.readings_preset(opened))
        elif opening is not None and (opening.preset is not DEFAULT or opening.note):
            self.presets.load(opening.preset.name, note=opening.note)  # requests the update
        else:
            self.request()

    def open_readings(self, name: str, data: bytes) -> bool:
        """Show the readings of an uploaded file as measured; a bad file gets
        ``imu-solve``'s one-line message and the tab keeps its scenario."""
        try:
            case = readings.load(name, data)
        except readings.ReadingsError as exc:
            self.layout.readings_panel.open_text.content = f"**Not opened:** `{exc}`"
            return False
        self.layout.readings_panel.open_text.content = (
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
        self.layout.readings_panel.open_text.content = (
            f"**Not opened:** `{readings.too_large(name, size)}`"
        )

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
            present=self.presenting,
        )
        page_script.send(self.gui, source)

    def present(self, on: bool) -> None:
        """The presenter view (View > Presenter view, ``--present``): the panel's sizes
        scaled, the 3D labels with them, and the scene framed beside the wider panel."""
        if on == self.presenting:
            return
        self.presenting = on
        scale = page_script.PRESENT_SCALE if on else 1.0
        for layer in (self.stack.labels,):
            layer.present(on, scale)
        self.draw.scale = scale  # the map and the plot, at the next draw
        if self.client is not None:
            self.send_script()
        self.reset_camera()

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
        self._show_scenes(self.params().closeup)
        self.reset_camera()

    def _show_scenes(self, closeup: bool) -> None:
        """The tab's one scene: the sky, the close-up (View > IMU close-up) or the stack."""
        docked = self.state.tab == readout.TAB_DOCKED
        for root, shown in (
            (self.stack.root, docked and not closeup),
            (self.closeup.root, docked and closeup),
            (self.sky.root, not docked),
        ):
            if root.visible != shown:
                root.visible = shown

    def on_css_size(self, value: str) -> None:
        """The page's report of its scene's CSS size: frame for it when it changes."""
        size = page_script.css_size(value)
        if size is not None and size != self.css_size:
            self.css_size = size
            self.reset_camera()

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
                self.reset_camera()
        pose = (tuple(np.round(cam.position, 3)), tuple(np.round(cam.look_at, 3)), size)
        if pose != self._camera_pose:  # the labels follow the camera
            self._camera_pose = pose
            self.request()

    def walk(self, delta: int | None) -> None:
        """Move the walk-through ``delta`` steps (Next +1, Back -1), or end it (None)."""
        self.request(Request(Action.STEP, step=delta))

    def apply_params(self, params: Params) -> None:
        """Set every control to ``params`` and recompute once."""
        self.controls.apply(params)
        self.request()

    def params(self) -> Params:
        return self.controls.params()

    def reset_camera(self) -> None:
        """Frame this tab's scene in the window beside the panel (no-op without a browser)."""
        if self.client is None:
            return
        cam = self.client.camera
        direction = framing.VIEW_DIRECTION
        widest = (0.0, 0.0)
        if self.state.tab == readout.TAB_STARS:
            frame = sky.SKY_FRAME
        elif self.closeup.root.visible and self.closeup.layout is not None:
            frame = gimbal_rings.frame(self.closeup.layout)
            direction = self.closeup.layout.direction
        else:
            frame = framing.DOCKED
            widest = self.stack.labels.widest()
        width, height, fov = DEFAULT_VIEWPORT
        if cam.update_timestamp != 0.0 and cam.image_width > 0:
            width, height, fov = float(cam.image_width), float(cam.image_height), cam.fov
        if self.css_size is not None:
            width, height = self.css_size
        position, look_at = framing.camera_pose(
            frame, width, height, fov, widest, direction, presenting=self.presenting
        )
        cam.position = tuple(position)
        cam.look_at = tuple(look_at)
        self.request()  # the labels find room for the new camera

    def label_view(self) -> labels.View:
        """The camera the labels are laid out for: the page's, or the framed default."""
        cam = None if self.client is None else self.client.camera
        return camera_view(cam, self.css_size) or default_view(
            DEFAULT_VIEWPORT, self.stack.labels.widest()
        )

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
        deadline = time.monotonic() + timeout
        with self._drawn:
            while self.drawn <= count:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._drawn.wait(left)
        return True

    def close(self) -> None:
        self.worker.close()

    def _on_error(self, exc: BaseException) -> None:
        self.last_error = f"{type(exc).__name__}: {exc}"
        self.readout.content = (
            f"**Torquing angles**\n\n**Internal error:** {self.last_error}. "
            "The last good scene is kept; change a value to try again."
        )

    def _serve(self, request: Request) -> bool:
        """Serve one request; True when the predicted error is still to come (at rest)."""
        action, state = request.action, self.state
        p = self.params()
        if action is Action.PLAN:
            self._plan(p)
            p = self.params()
        if action is Action.DISPERSION:
            self._study(p)
        if action is Action.RESEED and request.stars:  # the sightings' own sample
            self.controls.bump("star_seed")
            p = p.with_(star_seed=p.star_seed + 1)
        elif action is Action.RESEED:
            self.controls.bump("seed")
            p = p.with_(seed=p.seed + 1)
        if action is Action.STEP:
            state.walk(request.step, p)
        # The flown preset shows the crew's readings as measured; any other, a simulation.
        view = state.docked(p, self.presets.flown())
        star = state.stars(p, self.catalog)
        if action is Action.TORQUE and request.stars:
            self.draw.star_moved()
            if self.motion.torque_stars(star):
                state.star_torqued_for = star
        elif action is Action.TORQUE:
            self._torque(view, p, view.conventional_selected)
        step = state.step_of(view)
        if action is Action.STEP and step is not None:
            if step.kind is Kind.MANEUVER:
                self.motion.maneuver_leg(view, step)
            elif step.kind is Kind.TORQUE:
                self._torque(view, p, conventional=p.method is Method.CONVENTIONAL)
        with self._atomic():  # one wake-up of viser's event loop for the whole draw
            self.layout.enable(p)
            self.draw.plan_staleness(p)
            self.draw.docked(view, p)
            self._closeup(view, p)
            self.draw.star_tab(star, p)
        with self._drawn:
            self.drawn += 1  # the scene and the readout's angles are up to date
            self._drawn.notify_all()
        # Let the threads just woken (viser's event loop, which sends the scene, and any
        # waiter) take the GIL before the labels' pure-Python placement holds it for
        # milliseconds: else they wait for its 5 ms switch interval or a numpy call.
        time.sleep(0)
        with self._atomic():  # then the labels find room on screen, in one wake-up too
            self.stack.labels.place(self.label_view())
        if action is Action.PLAY and view.eigen is not None:
            self.motion.play(view)
            self.draw.docked(view, p)  # back to the shown attitude, torque state and all
        if action is Action.EXPORT:
            self._export(view)
        # The predicted error and the accuracy map follow, once the controls rest.
        return state.unpredicted(view) and view.eigen is not None

    def _closeup(self, view: model.DockedView, p: Params) -> None:
        """Show the close-up (or the stack); lay it out and frame it afresh when it is turned
        on, or the attitude or the preset changes (not while a slider moves within them)."""
        self._show_scenes(p.closeup)
        if not p.closeup:
            self._closeup_key = None
            return
        shown = self.state.good_view or view
        key = (p.attitude, self.preset.value, self.state.step)
        if key != self._closeup_key:
            self._closeup_key = key
            r = shown.readings
            j = min(p.attitude, len(r.csm_gimbals)) - 1
            csm = gimbal_rings.gimbal_pose(r.csm_attitudes[j], r.csm_gimbals[j])
            self.closeup.place(gimbal_rings.layout(csm))
            self.reset_camera()
        self.draw.imus(view, p)

    def _idle(self) -> None:
        view = self.state.view
        if view is not None and view.eigen is not None and self.state.unpredicted(view):
            self.draw.predicted(view)

    def _torque(self, view: model.DockedView, p: Params, conventional: bool) -> None:
        """Torque the LM platform; the torque state holds until the scenario changes (and
        only for the method the readout shows)."""
        if self.motion.torque(view, p, conventional) and (
            view.conventional_selected == conventional
        ):
            self.state.torqued_for = view.readings

    def _plan(self, p: Params) -> None:
        """Plan from attitude 1 and set the attitudes through the controls (so validation,
        the preset's "(custom)" and the next update behave as for a student's own values)."""
        self.draw.plan_started()
        try:
            pv = planning.plan_for(p)
        except ValueError as exc:
            self.state.plan = None
            self.draw.plan_refused(str(exc))
            return
        self.state.plan = pv
        for key, value in pv.changes.items():
            self.handles[key].value = value
        if p.method is Method.MODE2 and p.x_axis_attitude != 1:
            self.handles["x_axis_attitude"].value = "1"  # the planner's mode 2 reads X at 1
        self.draw.plan(pv)

    def _study(self, p: Params) -> None:
        """The dispersion of the last plan, on this tab's worker; a newer request (a control
        moved, the tab closed) stops it between blocks."""
        pv = self.state.plan
        if pv is None:
            return

        def progress(done: int, total: int) -> None:
            if self.worker.busy():
                raise _StudyStopped
            self.draw.study_progress(done, total)

        self.draw.study_progress(0, plan_study.CASES)
        try:
            result = solver.dispersion(
                plan_study.problem_for(pv, p),
                cases=plan_study.CASES,
                seed=plan_study.SEED,
                progress=progress,
            )
        except _StudyStopped:
            self.draw.study_stopped()
            return
        self.draw.study(result)

    def _export(self, view: model.DockedView) -> None:
        text = self.draw.export(view)
        if self.client is not None:
            self.client.send_file_download(
                "readings.json", (text + "\n").encode(), save_immediately=True
            )
