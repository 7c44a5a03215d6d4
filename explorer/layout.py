"""One tab's panel: every folder, widget and button, in the order the page shows them.

:class:`Layout` builds the widgets once and keeps the handles the session writes
to (the readout, the walk-through text, the map); the longer folders are their own
classes, each in a module named for it: :class:`~explorer.plan_panel.PlanPanel`
(Maneuver plan), :class:`~explorer.readings_panel.ReadingsPanel` (Open and Export
readings), :class:`~explorer.star_panel.StarPanel` (the two-star tab).  It decides nothing:
a button sends a :class:`~explorer.worker.Request` through ``handlers``, a control
goes through :class:`~explorer.controls.Controls`.  :meth:`Layout.enable` greys
out the controls that do nothing in a scenario.
"""

from __future__ import annotations

from typing import Any, Protocol

import viser

from . import accuracy_map, links, page_script, readout
from . import plan as planning
from .controls import Choice, Controls
from .model import Star
from .params import LSQ_ATTITUDES, MAX_ATTITUDES, Method, Misidentified, Noise, Params
from .plan_panel import PlanPanel
from .presets import CHOICES, DEFAULT
from .readings_panel import ReadingsPanel
from .star_panel import StarPanel
from .worker import Action, Request

RESET = "Reset to default"
RELOAD = "Reload the preset"
WALK_IDLE = (
    "The 1969 procedure step by step, with this scenario's numbers and the note's equation "
    "numbers. Press **Next** to start."
)


class Handlers(Protocol):
    """What the panel's buttons and selectors call (the session)."""

    def request(self, request: Request | Action | str | None = None) -> None: ...

    def on_tab(self, name: str) -> None: ...

    def on_preset(self) -> None: ...

    def reload(self, default: bool) -> None: ...

    def reset_camera(self) -> None: ...

    def on_upload(self, handle: Any) -> None: ...

    def present(self, on: bool) -> None: ...

    def on_css_size(self, value: str) -> None: ...


class Layout:
    """The widgets of one tab's panel (docked folder, two-star folder)."""

    def __init__(
        self, gui: viser.GuiApi, controls: Controls, catalog: list[Star], handlers: Handlers
    ) -> None:
        self.gui = gui
        self.controls = controls
        self.handles = controls.handles
        self._handlers = handlers
        self._enabled: tuple[object, ...] | None = None
        self._outside_walk: list[Any] = []
        """The docked panel's widgets besides the walk-through, hidden while it runs."""
        self.tabs = gui.add_button_group(
            "Show", (readout.TAB_DOCKED, readout.TAB_STARS), hint="each tab has its own scene"
        )
        self.tabs.on_click(lambda _event: handlers.on_tab(self.tabs.value))
        self.tab_text = gui.add_markdown(f"Showing: **{readout.TAB_DOCKED}**")
        # Filled by the page script when viser's software-WebGL popup appears (it is hidden).
        self.render_note = gui.add_html(page_script.RENDER_NOTE_HTML)
        # Never shown: the page script reports the scene's CSS size into it.
        self.css_size = gui.add_text("scene size", initial_value="", visible=False)
        self.css_size.on_update(lambda _e: self._handlers.on_css_size(self.css_size.value))
        self.docked_folder = gui.add_folder("Docked alignment (1969)")
        with self.docked_folder:
            self._docked_top()
            self.walk = WalkPanel(self, self._outside_walk)
            self.walk_text = self.walk.text
            self._outside_walk.append(legend := gui.add_folder("Legend"))
            with legend:
                gui.add_markdown(readout.LEGEND)
            self._outside_walk.append(
                glossary := gui.add_folder("Glossary", expand_by_default=False)
            )
            with glossary:
                gui.add_markdown(readout.GLOSSARY)
            self._method_and_attitudes()
            self._scenario()
            self._view_map_export()
        self.stars_folder = gui.add_folder("Two-star alignment (1972)", visible=False)
        with self.stars_folder:
            self.star_panel = StarPanel(self, catalog)

    def folder(self, label: str, **kwargs: Any) -> Any:
        """A folder of the docked panel that the walk-through hides while it runs."""
        handle = self.gui.add_folder(label, **kwargs)
        self._outside_walk.append(handle)
        return handle

    def button(self, label: str, request: Request, hint: str, key: str | None = None) -> Any:
        """A button that sends ``request``; its handle is ``handles["button:<key>"]``."""
        handle = self.gui.add_button(label, hint=hint)
        handle.on_click(lambda _event: self._handlers.request(request))
        assert request.action is not None
        self.handles[f"button:{key or request.action.value}"] = handle
        return handle

    def _docked_top(self) -> None:
        gui = self.gui
        intro = gui.add_markdown(readout.INTRO)
        self.preset: Any = gui.add_dropdown(
            "Preset",
            CHOICES,
            initial_value=DEFAULT.name,
            hint="teaching scenarios, each with its explanation below",
        )
        self.preset.on_update(lambda _e: self._handlers.on_preset())
        self.preset_text = gui.add_markdown(readout.preset_markdown(DEFAULT))
        self.link_text = gui.add_markdown(links.markdown(None, DEFAULT))
        row = gui.add_button_group("Scenario", (RESET, RELOAD), hint="back to a whole scenario")
        row.on_click(lambda _e: self._handlers.reload(row.value == RESET))
        self.handles["button:reset"] = row
        self.readout = gui.add_markdown("**Torquing angles**\n\ncomputing ...")
        self.button(
            "Torque LM platform",
            Request(Action.TORQUE),
            "turn the LM platform about its Y, Z, X gyros by the selected method's angles",
        )
        self.button(
            "Play maneuver",
            Request(Action.PLAY),
            "animate attitude 1 to 2 to 3 about the eigen axes",
        )
        self.button(
            "Plan maneuvers",
            Request(Action.PLAN),
            "set attitudes 2.. to the planner's: the smallest predicted error for the "
            f"method, |MGA| of both IMUs within {planning.MAX_MGA_DEG:.0f} deg all along the maneuvers",
        )
        self.button(
            "Start the walk-through",
            Request(Action.STEP, step=+1),
            "the chosen method step by step, with this scenario's numbers",
            "walk",
        )
        self._outside_walk += [intro, self.preset, self.preset_text, self.link_text, row]
        self._outside_walk.append(self.readout)
        self._outside_walk += [
            self.handles[f"button:{k}"] for k in ("torque", "play", "plan", "walk")
        ]
        self.plan_panel = PlanPanel(self)

    def _method_and_attitudes(self) -> None:
        gui, c = self.gui, self.controls
        with self.folder("Method"):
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
        with self.folder("Attitudes"):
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
        c = self.controls
        with self.folder("Docking (deg)", expand_by_default=False):
            for key in ("mis_x", "mis_y", "mis_z", "docking_index", "flex"):
                c.slider(key)
        with self.folder("Platforms (deg)", expand_by_default=False):
            for key in ("lmp_x", "lmp_y", "lmp_z"):
                c.slider(key)
            c.checkbox(
                "desired_on",
                "Desired REFSMMAT option",
                "torque the LM to a desired platform instead of the CSM's",
            )
            for key in ("des_x", "des_y", "des_z"):
                c.slider(key)
        with self.folder("Reading noise", expand_by_default=False):
            c.dropdown(
                "noise",
                "Noise",
                Choice.of_enum(Noise),
                "what is done to every gimbal reading (CDU: rounded to 39.55 arcsec counts)",
            )
            c.slider("sigma")
            self.button("New noise sample", Request(Action.RESEED), "draw the Gaussian noise again")

    def _view_map_export(self) -> None:
        gui, c = self.gui, self.controls
        with self.folder("View", expand_by_default=False):
            # Not a scenario control: a preset or "Reset to default" leaves it as it is.
            self.present_box: Any = gui.add_checkbox(
                "Presenter view",
                False,
                hint="for a projector: larger text, a wider panel; PageDown/PageUp (a clicker) "
                "or the arrow keys step the walk-through",
            )
            self.present_box.on_update(
                lambda _e: self._handlers.present(bool(self.present_box.value))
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
            reset.on_click(lambda _event: self._handlers.reset_camera())
        with self.folder("Accuracy map", expand_by_default=False):
            self.map_html = gui.add_html(accuracy_map.html(1, []))
            self.map_text = gui.add_markdown("computing the map ...")
        self.readings_panel = ReadingsPanel(self, self._handlers)

    def show_walk(self, step: int | None, count: int) -> None:
        self.walk.show(step, count)

    def show_tab(self, name: str) -> None:
        self.docked_folder.visible = name == readout.TAB_DOCKED
        self.stars_folder.visible = name == readout.TAB_STARS
        self.tab_text.content = f"Showing: **{name}**"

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
        self.handles["lsq_attitudes"].disabled = not lsq
        for key in ("des_x", "des_y", "des_z"):
            self.handles[key].disabled = not desired
        self.handles["sigma"].disabled = not gauss
        self.handles[f"button:{Action.RESEED.value}"].disabled = not gauss
        self.handles["x_axis_attitude"].disabled = not mode2
        # The two-star tab's own: its noise and its misidentification, nothing of the docked tab.
        self.handles["button:reseed_stars"].disabled = not sighting_noise
        self.handles["actual_star"].disabled = not misidentified


class WalkPanel:
    """The walk-through's folder: Next, Back and End above the step's text.

    While it runs, the rest of the docked panel (``outside``) is hidden, so the buttons
    sit at the top of the panel at every step, whatever the text's length, and come back
    as they were when it ends.
    """

    def __init__(self, layout: Layout, outside: list[Any]) -> None:
        self.handles = layout.handles
        self._outside = outside
        self._shown: tuple[int | None, int] | None = None
        self._visible_before: list[bool] = []
        with layout.gui.add_folder("Walk through the method"):
            layout.button("Next", Request(Action.STEP, step=+1), "the next step", "next")
            layout.button("Back", Request(Action.STEP, step=-1), "the previous step", "back")
            layout.button(
                "End the walk-through",
                Request(Action.STEP, step=None),
                "show the whole panel and scene again",
                "end",
            )
            self.text = layout.gui.add_markdown(WALK_IDLE)
        self.show(None, 1)

    def show(self, step: int | None, count: int) -> None:
        """Back, Next and End enabled where they do something; the rest of the panel hidden
        while a step is shown."""
        if self._shown == (step, count):
            return
        was = None if self._shown is None else self._shown[0]
        self._shown = (step, count)
        h = self.handles
        h["button:back"].disabled = step is None or step == 0
        h["button:next"].disabled = step is not None and step >= count - 1
        h["button:end"].disabled = step is None
        if (was is None) == (step is None):
            return
        if step is not None:
            self._visible_before = [w.visible for w in self._outside]
            for w in self._outside:
                w.visible = False
        else:
            for w, v in zip(self._outside, self._visible_before, strict=True):
                w.visible = v
