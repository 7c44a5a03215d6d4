"""One tab's panel: every folder, widget and button, in the order the page shows them.

:class:`Panel` builds the widgets once and keeps the handles the drawing writes to (the
readout, the walk-through text, the map) and the typed registry of its buttons
(:class:`~explorer.tab.widgets.Buttons`); the longer folders are their own classes, each in
a module named for it: :class:`~explorer.tab.walk_panel.WalkPanel`,
:class:`~explorer.tab.plan_panel.PlanPanel` (Maneuver plan),
:class:`~explorer.tab.readings_panel.ReadingsPanel` (Open and Export readings),
:class:`~explorer.tab.star_panel.StarPanel` (the two-star tab).  It decides nothing: a
button sends a :class:`~explorer.tab.worker.Request` through the handlers, a control goes
through :class:`~explorer.tab.controls.Controls`.  :meth:`Panel.enable` greys out the
controls that do nothing in a scenario.
"""

from __future__ import annotations

from typing import Any

import viser

from ..scenario import accuracy_map as accuracy
from ..scenario.params import LSQ_ATTITUDES, MAX_ATTITUDES, Method, Misidentified, Noise, Params
from ..scenario.plan import MAX_MGA_DEG
from ..scenario.presets import CHOICES, DEFAULT
from ..scenario.stars import Star
from ..text import accuracy_map, legends, presets
from .controls import Choice, Controls
from .plan_panel import PlanPanel
from .readings_panel import ReadingsPanel
from .star_panel import StarPanel
from .state import Screen
from .walk_panel import WalkPanel
from .widgets import Builder, Handlers
from .worker import Action, Request

RESET = "Reset to default"
RELOAD = "Reload the preset"
RENDER_NOTE_ID = "imu-render-note"
"""The panel line that replaces viser's software-WebGL popup: an ``add_html`` element holding
this id, which the page script fills when the popup appears."""
RENDER_NOTE_HTML = (
    f"<div id='{RENDER_NOTE_ID}' style='font-size: 0.8em; color: #666; padding: 0 0.75em'></div>"
)


class Panel:
    """The widgets of one tab's panel (docked folder, two-star folder)."""

    def __init__(
        self, gui: viser.GuiApi, controls: Controls, catalog: list[Star], handlers: Handlers
    ) -> None:
        self.gui = gui
        self.controls = controls
        self._build = build = Builder(gui, controls, handlers)
        self.buttons = build.buttons
        self._enabled: tuple[object, ...] | None = None
        self.tabs = gui.add_button_group(
            "Show", tuple(s.value for s in Screen), hint="each tab has its own scene"
        )
        self.tabs.on_click(lambda _event: handlers.on_tab(self.tabs.value))
        self.tab_text = gui.add_markdown(f"Showing: **{Screen.DOCKED.value}**")
        # Filled by the page script when viser's software-WebGL popup appears (it is hidden).
        self.render_note = gui.add_html(RENDER_NOTE_HTML)
        # Never shown: the page script reports the scene's CSS size into it.
        self.css_size = gui.add_text("scene size", initial_value="", visible=False)
        self.css_size.on_update(lambda _e: handlers.on_css_size(self.css_size.value))
        self.docked_folder = gui.add_folder("Docked alignment (1969)")
        with self.docked_folder:
            self._docked_top()
            self.walk = WalkPanel(build)
            self.walk_text = self.walk.text
            with build.folder("Legend"):
                gui.add_markdown(legends.LEGEND)
            with build.folder("Glossary", expand_by_default=False):
                gui.add_markdown(legends.GLOSSARY)
            self._method_and_attitudes()
            self._scenario()
            self._view_map_export()
        self.stars_folder = gui.add_folder("Two-star alignment (1972)", visible=False)
        with self.stars_folder:
            self.stars = StarPanel(build, catalog)

    def _docked_top(self) -> None:
        gui, build, b = self.gui, self._build, self.buttons
        intro = gui.add_markdown(legends.INTRO)
        self.preset: Any = gui.add_dropdown(
            "Preset",
            CHOICES,
            initial_value=DEFAULT.name,
            hint="teaching scenarios, each with its explanation below",
        )
        self.preset.on_update(lambda _e: build.handlers.on_preset())
        self.preset_text = gui.add_markdown(presets.preset_markdown(DEFAULT))
        self.link_text = gui.add_markdown(presets.link_markdown(None, DEFAULT))
        b.scenario = gui.add_button_group(
            "Scenario", (RESET, RELOAD), hint="back to a whole scenario"
        )
        b.scenario.on_click(lambda _e: build.handlers.reload(b.scenario.value == RESET))
        self.readout = gui.add_markdown("**Torquing angles**\n\ncomputing ...")
        b.torque = build.button(
            "Torque LM platform",
            Request(Action.TORQUE),
            "turn the LM platform about its Y, Z, X gyros by the selected method's angles",
        )
        b.play = build.button(
            "Play maneuver",
            Request(Action.PLAY),
            "animate attitude 1 to 2 to 3 about the eigen axes",
        )
        b.plan = build.button(
            "Plan maneuvers",
            Request(Action.PLAN),
            "set attitudes 2.. to the planner's: the smallest predicted error for the "
            f"method, |MGA| of both IMUs within {MAX_MGA_DEG:.0f} deg all along the maneuvers",
        )
        b.walk = build.button(
            "Start the walk-through",
            Request(Action.STEP, step=+1),
            "the chosen method step by step, with this scenario's numbers",
        )
        build.outside_walk += [intro, self.preset, self.preset_text, self.link_text, b.scenario]
        build.outside_walk += [self.readout, b.torque, b.play, b.plan, b.walk]
        self.plan = PlanPanel(build)

    def _method_and_attitudes(self) -> None:
        gui, c, build = self.gui, self.controls, self._build
        with build.folder("Method"):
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
        with build.folder("Attitudes"):
            c.dropdown(
                "attitude",
                "Show attitude",
                Choice.of_ints(tuple(range(1, MAX_ATTITUDES + 1))),
                "the attitude at which the stack is drawn (4 to 6: least squares only)",
            )
            self.attitude_folders = []
            for j in range(1, MAX_ATTITUDES + 1):
                folder = gui.add_folder(
                    f"Attitude {j} (CSM gimbals, deg)", expand_by_default=j == 1, visible=j <= 3
                )
                self.attitude_folders.append(folder)
                with folder:
                    for g in ("iga", "mga", "oga"):
                        c.slider(f"{g}{j}")

    def _scenario(self) -> None:
        c, build = self.controls, self._build
        with build.folder("Docking (deg)", expand_by_default=False):
            for key in ("mis_x", "mis_y", "mis_z", "docking_index", "flex"):
                c.slider(key)
        with build.folder("Platforms (deg)", expand_by_default=False):
            for key in ("lmp_x", "lmp_y", "lmp_z"):
                c.slider(key)
            c.checkbox(
                "desired_on",
                "Desired REFSMMAT option",
                "torque the LM to a desired platform instead of the CSM's",
            )
            for key in ("des_x", "des_y", "des_z"):
                c.slider(key)
        with build.folder("Reading noise", expand_by_default=False):
            c.dropdown(
                "noise",
                "Noise",
                Choice.of_enum(Noise),
                "what is done to every gimbal reading (CDU: rounded to 39.55 arcsec counts)",
            )
            c.slider("sigma")
            self.buttons.reseed = build.button(
                "New noise sample", Request(Action.RESEED), "draw the Gaussian noise again"
            )

    def _view_map_export(self) -> None:
        gui, c, build = self.gui, self.controls, self._build
        with build.folder("View", expand_by_default=False):
            # Not a scenario control: a preset or "Reset to default" leaves it as it is.
            self.present_box: Any = gui.add_checkbox(
                "Presenter view",
                False,
                hint="for a projector: larger text, a wider panel; PageDown/PageUp (a clicker) "
                "or the arrow keys step the walk-through",
            )
            self.present_box.on_update(
                lambda _e: build.handlers.present(bool(self.present_box.value))
            )
            c.checkbox("show_nb", "Navigation-base triads", "show each vehicle's NB axes")
            c.slider("exaggeration")
            c.checkbox(
                "closeup",
                "IMU close-up",
                "both IMUs as their gimbals (outer, middle, inner ring and the stable member), "
                "large, at the attitude shown, with |MGA| gauges",
            )
            reset = gui.add_button("Reset view", hint="put the camera back (arrow keys orbit it)")
            reset.on_click(lambda _event: build.handlers.reset_camera())
        with build.folder("Accuracy map", expand_by_default=False):
            self.map_html = gui.add_html(accuracy_map.html(1, accuracy.grid(1), []))
            self.map_text = gui.add_markdown("computing the map ...")
        self.readings = ReadingsPanel(build)

    def show_walk(self, step: int | None, count: int) -> None:
        self.walk.show(step, count)

    def show_tab(self, screen: Screen) -> None:
        self.docked_folder.visible = screen is Screen.DOCKED
        self.stars_folder.visible = screen is Screen.STARS
        self.tab_text.content = f"Showing: **{screen.value}**"

    def enable(self, p: Params) -> None:
        """Controls that do nothing visible in this scenario are disabled."""
        state = (
            p.desired_on,
            p.noise is Noise.GAUSSIAN,
            p.method is Method.MODE2,
            p.attitude_count(),
            p.lsq,
            p.ssigma > 0,
            p.misidentified is not Misidentified.NONE,
        )
        if state == self._enabled:
            return
        self._enabled = state
        desired, gauss, mode2, count, lsq, sighting_noise, misidentified = state
        for j, folder in enumerate(self.attitude_folders, start=1):
            folder.visible = j <= count
        h = self.controls.handles
        h["lsq_attitudes"].disabled = not lsq
        for key in ("des_x", "des_y", "des_z"):
            h[key].disabled = not desired
        h["sigma"].disabled = not gauss
        self.buttons.reseed.disabled = not gauss
        h["x_axis_attitude"].disabled = not mode2
        # The two-star tab's own: its noise and its misidentification, nothing of the docked tab.
        self.buttons.reseed_stars.disabled = not sighting_noise
        h["actual_star"].disabled = not misidentified
