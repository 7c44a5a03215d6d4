"""One browser tab's explorer: wires its controls, its scenes, its worker and its texts.

The roles live elsewhere: :mod:`controls` builds the widgets and checks every
value a client sends; :mod:`worker` serves the latest request on one thread
(a burst of slider messages costs one or two computations); :mod:`animations`
yields the poses of the maneuver and the torquing; :mod:`readout` has every
text; :mod:`model` computes what is shown.  A failing update is shown as a
message and the tab keeps running.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator
from dataclasses import replace
from typing import Any

import numpy as np
import viser

import solver
from solver import DEG

from . import accuracy_map, animations, framing, labels, model, readout
from . import plan as planning
from .controls import PHYSICS_KEYS, Choice, Controls
from .params import LSQ_ATTITUDES, MAX_ATTITUDES, Method, Noise, Params
from .presets import APOLLO16, FLOWN, PRESET_NAMES, preset
from .scene import StackScene, StarsScene, exaggerated
from .walkthrough import Kind, steps
from .worker import Action, Worker

STAR_KEYS = ("star1", "star2", "smis_x", "smis_y", "smis_z", "ssigma", "seed")
REST_SECONDS = 0.05
"""Quiet time after an update before the predicted error and the accuracy map are drawn."""
CUSTOM = "(custom)"
DEFAULT_VIEWPORT = (1280.0, 800.0, 50 * DEG)
"""Width, height (CSS px) and vertical field of view until the page reports its own."""


class Session:
    """The explorer for one GUI and scene (a browser tab's, or the server's in tests)."""

    def __init__(
        self,
        gui: viser.GuiApi,
        scene: viser.SceneApi,
        *,
        client: viser.ClientHandle | None = None,
        catalog: list[model.Star] | None = None,
    ) -> None:
        self.gui = gui
        self.client = client
        self.catalog = catalog if catalog is not None else model.load_catalog()
        self.controls = Controls(gui, self._on_set)
        self.handles = self.controls.handles
        self.computations = 0
        """How many times the scenario has been recomputed (for the coalescing tests)."""
        self.drawn = 0
        """How many updates have reached the scene and the readout (the latency benchmark's
        end point; the predicted error and the accuracy map follow)."""
        self._drawn = threading.Condition()
        self.view: model.DockedView | None = None
        self.good_view: model.DockedView | None = None
        self.star: model.StarView | None = None
        self.star_params: Params | None = None
        self.torqued_for: object | None = None
        """The readings (scenario) whose LM platform has been torqued, if any."""
        self.star_torqued_for: model.StarView | None = None
        self.tab = readout.TAB_DOCKED
        self.step: int | None = None
        """The walk-through's step (0-based), or None when it is not running."""
        self.last_error: str | None = None
        self._predicted_for: object | None = None
        self._predicted_text = ""
        self._unpredicted: model.DockedView | None = None
        self._map_key: tuple[int, int] | None = None
        self._viewport: tuple[int, int] | None = None
        self._camera_pose: object = None
        self._enabled: tuple[object, ...] | None = None
        self._stars_drawn: tuple[object, ...] | None = None
        self.plan: planning.PlanView | None = None
        """The last maneuver plan made (the "Plan maneuvers" button)."""
        self.predict_seconds = 0.0
        """How long the last predicted error and map took (the latency benchmark reports it)."""

        self.stack = StackScene(scene)
        self.stars = StarsScene(scene)
        self._build_gui()
        self.worker = Worker(
            self._serve,
            idle=self._idle,
            rest=REST_SECONDS,
            on_error=self._on_error,
            name="explorer-session",
        )
        if client is not None:
            client.camera.on_update(lambda _camera: self._on_camera())
        self.request()

    # GUI -------------------------------------------------------------------------------------

    def _button(self, label: str, action: Action, hint: str) -> Any:
        handle = self.gui.add_button(label, hint=hint)
        handle.on_click(lambda _event: self.request(action))
        self.handles[f"button:{action.value}"] = handle
        return handle

    def _build_gui(self) -> None:
        gui, c = self.gui, self.controls
        self.tabs = gui.add_button_group(
            "Show", (readout.TAB_DOCKED, readout.TAB_STARS), hint="each tab has its own scene"
        )
        self.tabs.on_click(lambda _event: self._on_tab(self.tabs.value))
        self.tab_text = gui.add_markdown(f"Showing: **{readout.TAB_DOCKED}**")
        self.docked_folder = gui.add_folder("Docked alignment (1969)")
        with self.docked_folder:
            gui.add_markdown(readout.INTRO)
            self.preset: Any = gui.add_dropdown(
                "Preset",
                (CUSTOM, *PRESET_NAMES),
                initial_value=CUSTOM,
                hint="teaching scenarios, each with its explanation below",
            )
            self.preset.on_update(lambda _e: self._on_preset())
            self.preset_text = gui.add_markdown(
                "*Default scenario:* a realistic docking, the LM navigation base 0.30 deg from "
                "nominal. Pick a preset to see one point at a time."
            )
            self.readout = gui.add_markdown("**Torquing angles**\n\ncomputing ...")
            self._button(
                "Torque LM platform",
                Action.TORQUE,
                "turn the LM platform about its Y, Z, X gyros by the selected method's angles",
            )
            self._button(
                "Play maneuver", Action.PLAY, "animate attitude 1 to 2 to 3 about the eigen axes"
            )
            self._button(
                "Plan maneuvers",
                Action.PLAN,
                "set attitudes 2.. to the planner's: the smallest predicted error for the "
                "method, |MGA| of both IMUs within 70 deg all along the maneuvers",
            )
            self.plan_folder = gui.add_folder("Maneuver plan", visible=False)
            with self.plan_folder:
                self.plan_text = gui.add_markdown("")
                self.plan_title = gui.add_markdown(
                    "**|MGA| along the path**, attitude by attitude: "
                    f"<span style='color:{planning.CSM_INK}'>**CSM** solid blue</span>, "
                    f"<span style='color:{planning.LM_INK}'>**LM** dashed orange</span>, "
                    f"<span style='color:{planning.LIMIT_INK}'>**the limit** red</span> "
                    f"({planning.MAX_MGA_DEG:.0f} deg)",
                    visible=False,
                )
                empty = planning.empty_plot()  # the plan's shape: four series
                self.plan_plot = gui.add_uplot(
                    empty.data,
                    empty.series,  # type: ignore[arg-type]  # uPlot's TypedDicts, as dicts
                    axes=empty.axes,  # type: ignore[arg-type]
                    scales=empty.scales,  # type: ignore[arg-type]
                    legend=empty.legend,  # type: ignore[arg-type]
                    height=planning.PLOT_HEIGHT_PX,
                    padding=planning.PLOT_PADDING,
                    visible=False,
                )
            with gui.add_folder("Walk through the method"):
                self.walk_text = gui.add_markdown(
                    "The 1969 procedure step by step, with this scenario's numbers and the "
                    "note's equation numbers. Press **Next** to start."
                )
                back = gui.add_button("Back", hint="the previous step")
                back.on_click(lambda _e: self._walk(-1))
                forward = gui.add_button("Next", hint="the next step")
                forward.on_click(lambda _e: self._walk(+1))
                end = gui.add_button("End the walk-through", hint="show the whole scene again")
                end.on_click(lambda _e: self._walk(None))
                self.handles["button:back"] = back
                self.handles["button:next"] = forward
                self.handles["button:end"] = end
            with gui.add_folder("Legend"):
                gui.add_markdown(readout.LEGEND)
            with gui.add_folder("Glossary", expand_by_default=False):
                gui.add_markdown(readout.GLOSSARY)
            with gui.add_folder("Method"):
                c.dropdown(
                    "method",
                    "Method",
                    Choice.of_enum(Method),
                    "the solution the Torque button applies (both are in the readout)",
                )
                c.dropdown(
                    "x_axis_attitude",
                    "X-axis attitude",
                    Choice.of_ints((1, 2)),
                    "mode 2: the attitude whose readings give the docked X axis",
                )
                c.dropdown(
                    "lsq_attitudes",
                    "Attitudes (least squares)",
                    Choice.of_ints(LSQ_ATTITUDES),
                    "least squares: how many attitudes are flown and read (3 to 6)",
                )
            with gui.add_folder("Attitudes"):
                c.dropdown(
                    "attitude",
                    "Show attitude",
                    Choice.of_ints(tuple(range(1, MAX_ATTITUDES + 1))),
                    "the attitude at which the stack is drawn (4 to 6: least squares only)",
                )
                self.attitude_folders = []
                for j in range(1, MAX_ATTITUDES + 1):
                    folder = gui.add_folder(
                        f"Attitude {j} (CSM gimbals, deg)",
                        expand_by_default=j == 1,
                        visible=j <= 3,
                    )
                    self.attitude_folders.append(folder)
                    with folder:
                        for g in ("iga", "mga", "oga"):
                            c.slider(f"{g}{j}")
            with gui.add_folder("Docking (deg)", expand_by_default=False):
                for key in ("mis_x", "mis_y", "mis_z", "docking_index", "flex"):
                    c.slider(key)
            with gui.add_folder("Platforms (deg)", expand_by_default=False):
                for key in ("lmp_x", "lmp_y", "lmp_z"):
                    c.slider(key)
                c.checkbox(
                    "desired_on",
                    "Desired REFSMMAT option",
                    "torque the LM to a desired platform instead of the CSM's",
                )
                for key in ("des_x", "des_y", "des_z"):
                    c.slider(key)
            with gui.add_folder("Reading noise", expand_by_default=False):
                c.dropdown(
                    "noise",
                    "Noise",
                    Choice.of_enum(Noise),
                    "what is done to every gimbal reading (CDU: rounded to 39.55 arcsec counts)",
                )
                c.slider("sigma")
                self._button("New noise sample", Action.RESEED, "draw the Gaussian noise again")
            with gui.add_folder("View", expand_by_default=False):
                c.checkbox("show_nb", "Navigation-base triads", "show each vehicle's NB axes")
                c.slider("exaggeration")
                reset = gui.add_button(
                    "Reset view", hint="put the camera back (arrow keys orbit it)"
                )
                reset.on_click(lambda _event: self.reset_camera())
            with gui.add_folder("Accuracy map", expand_by_default=False):
                self.map_html = gui.add_html(accuracy_map.html(1, []))
                self.map_text = gui.add_markdown("computing the map ...")
            with gui.add_folder("Export readings", expand_by_default=False):
                self._button(
                    "Export readings",
                    Action.EXPORT,
                    "download the readings as `imu-solve docked` JSON",
                )
                self.export_text = gui.add_markdown("")
        self.stars_folder = gui.add_folder("Two-star alignment (1972)", visible=False)
        with self.stars_folder:
            gui.add_markdown(readout.STARS_INTRO)
            self.star_readout = gui.add_markdown("**Two-star torquing angles**\n\ncomputing ...")
            self._button(
                "Torque platform",
                Action.TORQUE,
                "turn the present platform about its Y, Z, X gyros by the 1972 solution",
            )
            with gui.add_folder("Legend"):
                gui.add_markdown(readout.STARS_LEGEND)
            names = tuple(f"{s.code} {s.name}" for s in self.catalog)
            stars = Choice(names, tuple(range(len(names))))
            c.dropdown("star1", "Star 1", stars, "first star sighted")
            c.dropdown("star2", "Star 2", stars, "second star sighted")
            for key in ("smis_x", "smis_y", "smis_z", "ssigma"):
                c.slider(key)
            self._button("New sighting sample", Action.RESEED, "draw the sighting noise again")

    def _enable(self, p: Params) -> None:
        """Controls that do nothing visible in this scenario are disabled."""
        state = (
            p.desired_on,
            p.noise is Noise.GAUSSIAN,
            p.method is Method.MODE2,
            p.attitude_count(),
            p.lsq,
        )
        if state == self._enabled:
            return
        self._enabled = state
        desired, gauss, mode2, count, lsq = state
        for j, folder in enumerate(self.attitude_folders, start=1):
            folder.visible = j <= count
        self.handles["lsq_attitudes"].disabled = not lsq
        for key in ("des_x", "des_y", "des_z"):
            self.handles[key].disabled = not desired
        self.handles["sigma"].disabled = not gauss
        self.handles[f"button:{Action.RESEED.value}"].disabled = not gauss
        self.handles["x_axis_attitude"].disabled = not mode2

    # Callbacks: record, wake the worker ------------------------------------------------------

    def _on_set(self, key: str) -> None:
        if key in PHYSICS_KEYS and self.preset.value != CUSTOM:
            if self.preset.value == APOLLO16:
                # The flown readings cannot follow a control: say what is shown instead.
                self.preset_text.content = readout.LEFT_FLOWN
            self.controls.suspended += 1
            try:
                self.preset.value = CUSTOM
            finally:
                self.controls.suspended -= 1
        self.request()

    def _on_preset(self) -> None:
        name = self.preset.value
        if name not in PRESET_NAMES:
            if name != CUSTOM:
                self.controls.note(f"preset: refused {readout.clip(name)}")
                self.preset.value = CUSTOM
            return
        if self.controls.suspended:
            return
        p = preset(name)
        self.preset_text.content = readout.preset_markdown(p)
        self.apply_params(p.params())

    def _on_tab(self, name: str) -> None:
        if name not in (readout.TAB_DOCKED, readout.TAB_STARS):
            return
        self.tab = name
        self.docked_folder.visible = name == readout.TAB_DOCKED
        self.stars_folder.visible = name == readout.TAB_STARS
        self.stack.root.visible = name == readout.TAB_DOCKED
        self.stars.root.visible = name == readout.TAB_STARS
        self.tab_text.content = f"Showing: **{name}**"
        self.reset_camera()

    def _on_camera(self) -> None:
        """Frame the scene when the window first reports its size, and when it changes."""
        assert self.client is not None
        cam = self.client.camera
        size = (int(cam.image_width), int(cam.image_height))
        if size != self._viewport:
            self._viewport = size
            self.reset_camera()
        pose = (tuple(np.round(cam.position, 3)), tuple(np.round(cam.look_at, 3)), size)
        if pose != self._camera_pose:  # the labels follow the camera
            self._camera_pose = pose
            self.request()

    def _walk(self, delta: int | None) -> None:
        tour = steps(self.params().mode())
        if delta is None:
            self.step = None
        else:
            i = -1 if self.step is None else self.step
            self.step = min(max(i + delta, 0), len(tour) - 1)
        self.request(Action.STEP)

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
        frame = framing.STARS if self.tab == readout.TAB_STARS else framing.DOCKED
        width, height, fov = DEFAULT_VIEWPORT
        if cam.update_timestamp != 0.0 and cam.image_width > 0:
            width, height, fov = float(cam.image_width), float(cam.image_height), cam.fov
        widest = self.stack.labels.widest() if self.tab == readout.TAB_DOCKED else (0.0, 0.0)
        position, look_at = framing.camera_pose(frame, width, height, fov, widest)
        cam.position = tuple(position)
        cam.look_at = tuple(look_at)
        self.request()  # the labels find room for the new camera

    # The worker ------------------------------------------------------------------------------

    def request(self, action: Action | str | None = None) -> None:
        """Ask the worker for an update (and an optional action, or its name); returns at once."""
        self.worker.request(Action(action) if isinstance(action, str) else action)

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

    def _serve(self, action: Action | None) -> None:
        p = self.params()
        if action is Action.PLAN:
            self._plan(p)
            p = self.params()
        if action is Action.RESEED:
            self.controls.bump("seed")
            p = p.with_(seed=p.seed + 1)
        old = self.view
        # The flown preset shows the crew's readings as measured; any other, a simulation.
        flown = FLOWN if self.preset.value == APOLLO16 else None
        if (
            old is None
            or old.flown is not flown
            or any(getattr(old.params, k) != getattr(p, k) for k in PHYSICS_KEYS)
        ):
            view = model.docked_view(p) if flown is None else model.flown_view(flown, p)
            self.computations += 1
            if self.step is not None and old is not None and old.mode != view.mode:
                self.step = min(self.step, len(steps(view.mode)) - 1)
        else:
            view = replace(old, params=p)
        self.view = view
        if view.eigen is not None:
            self.good_view = view
        self._enable(p)
        self._plan_staleness(p)
        if self.star_params is None or any(
            getattr(self.star_params, k) != getattr(p, k) for k in STAR_KEYS
        ):
            self.star = model.star_view(p, self.catalog)
            self.star_params = p
        assert self.star is not None
        if action is Action.TORQUE and self.tab == readout.TAB_STARS:
            self._torque_stars(self.star, p)
        elif action is Action.TORQUE:
            self._torque(view, p)
        step = self._step_of(view)
        if action is Action.STEP and step is not None:
            self._step_animation(view, p)
        self._draw(view, p)
        self._draw_stars(self.star, p)
        with self._drawn:
            self.drawn += 1  # the scene and the readout's angles are up to date
            self._drawn.notify_all()
        self.stack.labels.place(self.label_view())  # then the labels find room on screen
        if action is Action.PLAY and view.eigen is not None:
            self._play(view, p)
        if action is Action.EXPORT:
            self._export(view)
        # The predicted error and the accuracy map follow, once the controls rest.
        fresh = self._predicted_for is not view.readings
        self._unpredicted = view if fresh and view.eigen is not None else None
        self.worker.idle_pending = self._unpredicted is not None

    def _step_of(self, view: model.DockedView) -> Any:
        if self.step is None or view.eigen is None:
            return None
        return steps(view.mode)[self.step]

    def _lm_shown(
        self, view: model.DockedView, p: Params
    ) -> tuple[np.ndarray | None, str, float | None]:
        """The LM platform as drawn (the torqued one while torque state holds), its label and
        its exaggeration (None: drawn as it is)."""
        if self.torqued_for is not view.readings:
            return None, "LM platform", None
        t = view.torqued(view.conventional_selected)
        if t is None:
            return None, "LM platform", None
        m, k = exaggerated(t, view.readings.refsmmat_lm_desired, p.exaggeration)
        return m, "LM platform, torqued", k

    def label_view(self) -> labels.View:
        """The camera the labels are laid out for: the page's, or the framed default."""
        cam = None if self.client is None else self.client.camera
        if cam is not None and cam.update_timestamp != 0.0 and cam.image_width > 0:
            return labels.View(
                np.asarray(cam.position, dtype=np.float64),
                np.asarray(cam.look_at, dtype=np.float64),
                np.asarray(cam.up_direction, dtype=np.float64),
                float(cam.fov),
                float(cam.image_width),
                float(cam.image_height),
            )
        width, height, fov = DEFAULT_VIEWPORT
        position, look_at = framing.camera_pose(
            framing.DOCKED, width, height, fov, self.stack.labels.widest()
        )
        return labels.View(position, look_at, np.array([0.0, 0.0, 1.0]), fov, width, height)

    def _draw(self, view: model.DockedView, p: Params) -> None:
        shown = self.good_view or view
        step = self._step_of(shown)
        lm, label, factor = self._lm_shown(shown, p)
        self.stack.show(
            shown,
            min(p.attitude, len(shown.readings.csm_gimbals)) if step is None else step.attitude,
            show_nb=p.show_nb,
            exaggeration=p.exaggeration,
            lm_platform=lm,
            lm_label=label,
            lm_factor=factor,
            only=None if step is None else step.objects,
        )
        fresh = self._predicted_for is not view.readings
        predicted = (
            readout.predicted_markdown(None, view.mode, exact=False)
            if fresh
            else (self._predicted_text)
        )
        self.readout.content = readout.docked_markdown(
            view,
            torqued=self.torqued_for is view.readings,
            notes=self.controls.notes(),
            predicted=predicted,
        )
        if self.step is None:
            self.walk_text.content = (
                "The 1969 procedure step by step, with this scenario's numbers and the note's "
                "equation numbers. Press **Next** to start."
            )
        else:
            self.walk_text.content = (
                readout.walk_markdown(view, self.step)
                if (view.eigen is not None)
                else "The eigen vector method refuses this scenario: fix the geometry first."
            )

    def _draw_stars(self, star: model.StarView, p: Params) -> None:
        torqued = self.star_torqued_for is star and star.solution is not None
        last = self._stars_drawn
        if last is not None and last[0] is star and last[1:] == (torqued, p.exaggeration):
            return  # nothing of the two-star tab changed
        self._stars_drawn = (star, torqued, p.exaggeration)
        platform = None
        if torqued:
            assert star.solution is not None
            platform = solver.torque_platform(star.refsmmat_present, star.solution.torquing)
        self.stars.show(star, p.exaggeration, platform)
        self.star_readout.content = readout.star_markdown(star, torqued=torqued)

    def _idle(self) -> None:
        view = self._unpredicted
        if view is None:
            return
        self._unpredicted = None
        t0 = time.perf_counter()
        pred = model.predicted_error(view)
        p = view.params
        self._predicted_text = (
            readout.transfer_line(view)
            + "\n\n"
            + readout.predicted_markdown(
                pred, view.mode, exact=p.noise is Noise.NONE, flown=view.flown is not None
            )
        )
        self._predicted_for = view.readings
        self.readout.content = readout.docked_markdown(
            view,
            torqued=self.torqued_for is view.readings,
            notes=self.controls.notes(),
            predicted=self._predicted_text,
        )
        e = view.eigen
        assert e is not None and pred is not None
        theta = float(e.theta) / DEG
        marks = [(float(e.phi1) / DEG, theta)]
        if e.phi2 is not None:
            marks.append((float(e.phi2) / DEG, theta))
        key = (view.mode, hash(tuple(np.round(marks, 1).ravel())))
        if self._map_key != key:
            self._map_key = key
            self.map_html.content = accuracy_map.html(view.mode, marks)
        at = accuracy_map.lookup(view.mode, marks[0][0], theta)
        self.map_text.content = readout.map_caption(
            view.mode,
            at,
            float(pred.eigen.total) / solver.ARCSEC,
            readout.noise_label(pred.noise, pred.sigma_arcsec),
            e.phi2 is not None,
        )
        self.predict_seconds = time.perf_counter() - t0

    # Animations ------------------------------------------------------------------------------

    def _paced(self, poses: Iterator[Any]) -> Iterator[Any]:
        """One pose a frame; stops early when a newer request waits."""
        for pose in poses:
            if self.worker.busy():
                return
            yield pose
            time.sleep(animations.FRAME_SECONDS)

    def _play(self, view: model.DockedView, p: Params) -> None:
        """Animate the stack from attitude 1 to 2 (to 3, or to k for least squares), each leg
        about its own axis."""
        r = view.readings
        legs = len(r.csm_gimbals) - 1 if view.lsq_selected else 2 if view.mode == 1 else 1
        for b_csm, b_lm in self._paced(animations.maneuver(r, legs)):
            self.stack.pose_stack(b_csm, b_lm)
        if not self.worker.busy():
            time.sleep(0.5)
        self._draw(view, p)  # back to the shown attitude, torque state and all

    def _plan(self, p: Params) -> None:
        """Plan from attitude 1 and set the attitudes through the controls (so validation,
        the preset's "(custom)" and the next update behave as for a student's own values)."""
        self.plan_folder.visible = True
        self.plan_text.content = "planning ..."
        try:
            pv = planning.plan_for(p)
        except ValueError as exc:
            self.plan = None
            self.plan_text.content = readout.plan_refused_markdown(str(exc))
            self.plan_plot.visible = self.plan_title.visible = False
            return
        self.plan = pv
        for key, value in pv.changes.items():
            self.handles[key].value = value
        if p.method is Method.MODE2 and p.x_axis_attitude != 1:
            self.handles["x_axis_attitude"].value = "1"  # the planner's mode 2 reads X at 1
        self.plan_text.content = readout.plan_markdown(pv)
        plot = planning.mga_plot(pv)
        self.plan_plot.data = plot.data
        self.plan_plot.series = plot.series  # type: ignore[assignment]
        self.plan_plot.axes = plot.axes  # type: ignore[assignment]
        self.plan_plot.scales = plot.scales  # type: ignore[assignment]
        self.plan_plot.visible = self.plan_title.visible = True

    def _plan_staleness(self, p: Params) -> None:
        """Say so above the last plan once the attitudes (or the method) differ from it."""
        pv = self.plan
        if pv is None:
            return
        same = planning.plan_mode(p) == planning.plan_mode(pv.params) and all(
            getattr(p, key) == value for key, value in {**pv.changes, **pv.start}.items()
        )
        text = readout.plan_markdown(pv, stale=not same)
        if self.plan_text.content != text:
            self.plan_text.content = text

    def _step_animation(self, view: model.DockedView, p: Params) -> None:
        """A maneuver step flies the stack there; the torque step torques the platform."""
        step = self._step_of(view)
        if step is None:
            return
        if step.kind is Kind.MANEUVER:
            for b_csm, b_lm in self._paced(animations.maneuver(view.readings, 1, step.index - 2)):
                self.stack.pose_stack(b_csm, b_lm)
        elif step.kind is Kind.TORQUE:
            self._torque(view, p.with_(method=Method.MODE1 if view.mode == 1 else Method.MODE2))

    def _torque(self, view: model.DockedView, p: Params) -> None:
        """Turn the LM triad about its Y, then Z, then X gyro axis by the selected solution,
        then draw it with the errors exaggerated like the result triads.  The torque state
        holds until the scenario changes."""
        conventional = p.method is Method.CONVENTIONAL
        sol = view.conventional if conventional else view.eigen
        if sol is None:
            return
        r = view.readings
        self.stack.pose_lm_platform(r.refsmmat_lm)
        last = r.refsmmat_lm
        for m in self._paced(animations.torque(r.refsmmat_lm, sol.torquing)):
            self.stack.pose_lm_platform(m)
            last = m
        if self.worker.busy():
            return
        des = r.refsmmat_lm_desired
        for f in self._paced(animations.frames(0.5)):
            self.stack.pose_lm_platform(exaggerated(last, des, 1 + f * (p.exaggeration - 1))[0])
        if view.conventional_selected == conventional:
            self.torqued_for = r

    def _torque_stars(self, star: model.StarView, p: Params) -> None:
        if star.solution is None:
            return
        self._stars_drawn = None  # the present platform has moved: draw it again afterwards
        for m in self._paced(animations.torque(star.refsmmat_present, star.solution.torquing)):
            self.stars.pose_present(m)
        if not self.worker.busy():
            self.star_torqued_for = star

    def _export(self, view: model.DockedView) -> None:
        doc = readout.export_document(view)
        text = json.dumps(doc, indent=1)
        self.export_text.content = (
            "Downloaded as `readings.json` (gimbal angles to the 0.01 deg the DSKY shows); "
            "run `imu-solve docked readings.json`:\n\n```json\n" + text + "\n```"
        )
        if self.client is not None:
            self.client.send_file_download(
                "readings.json", (text + "\n").encode(), save_immediately=True
            )
