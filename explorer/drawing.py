"""Drawing one tab: its state and the scenario's view into the scenes and the panel's texts.

:class:`Drawing` is the one place that writes the 3D scenes' poses (through
:mod:`scene`) and the readout, walk-through, prediction and map texts (from
:mod:`readout`) for a computed view.  It decides nothing about what to compute.
"""

from __future__ import annotations

import json
import time
from typing import Any

import numpy as np

import solver
from solver import DEG

from . import accuracy_map, model, plan_study, presenter, readout, walk_texts
from . import plan as planning
from .controls import Controls
from .exaggeration import exaggerated
from .gimbal_rings import gimbal_pose
from .gimbal_scene import GimbalScene, Imu
from .layout import WALK_IDLE, Layout
from .params import Noise, Params
from .scene import StackScene
from .sky_scene import SkyScene
from .state import TabState
from .walkthrough import tour


def set_text(markdown: Any, text: str) -> None:
    """Set a markdown's content only when it changed: viser parses it again at every set."""
    if markdown.content != text:
        markdown.content = text


class Drawing:
    """Draws a :class:`TabState` into one tab's scenes and panel."""

    def __init__(
        self,
        stack: StackScene,
        stars: SkyScene,
        closeup: GimbalScene,
        layout: Layout,
        controls: Controls,
        state: TabState,
    ) -> None:
        self.stack = stack
        self.stars = stars
        self.closeup = closeup
        self.layout = layout
        self.controls = controls
        self.state = state
        self._map_key: tuple[int, int] | None = None
        self._map_marks: tuple[int, list[tuple[float, float]]] | None = None
        self.scale = 1.0
        """The presenter view's scale for the map and the plot (1: the normal view); the
        next draw applies a new one."""
        self._scaled = 1.0
        self._stars_drawn: tuple[object, ...] | None = None
        self.predict_seconds = 0.0
        """How long the last predicted error and map took (the latency benchmark reports it)."""

    def lm_shown(
        self, view: model.DockedView, p: Params
    ) -> tuple[np.ndarray | None, str, float | None]:
        """The LM platform as drawn (the torqued one while torque state holds), its label and
        its exaggeration (None: drawn as it is; the caption states the factor)."""
        if not self.state.torqued(view):
            return None, "LM platform", None
        t = view.torqued(view.conventional_selected)
        if t is None:
            return None, "LM platform", None
        m, k = exaggerated(t, view.readings.refsmmat_lm_desired, p.exaggeration)
        return m, "LM platform, torqued", k

    def docked(self, view: model.DockedView, p: Params) -> None:
        """The docked scene (the last solved view if this one is refused) and its texts."""
        state = self.state
        shown = state.good_view or view
        step = state.step_of(shown)
        lm, label, factor = self.lm_shown(shown, p)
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
        predicted = (
            readout.predicted_markdown(None, view.mode, exact=False)
            if state.unpredicted(view)
            else state.predicted_text
        )
        self._readout(view, predicted)
        set_text(
            self.layout.walk_text,
            WALK_IDLE if state.step is None else walk_texts.walk_markdown(view, state.step),
        )
        self.layout.show_walk(state.step, len(tour(view.params)))
        if self._scaled != self.scale:
            self._rescale()

    def _rescale(self) -> None:
        """The map and the plot drawn again at the presenter view's scale (or back)."""
        self._scaled = scale = self.scale
        if self._map_marks is not None:
            self.layout.map_html.content = accuracy_map.html(*self._map_marks, scale)
        plot = self.layout.plan_panel.plot
        plot.height = round(planning.PLOT_HEIGHT_PX * scale)
        plot.padding = tuple(round(v * scale) for v in planning.PLOT_PADDING)  # type: ignore[assignment]
        if self.state.plan is not None:
            plot.axes = presenter.scaled_axes(planning.mga_plot(self.state.plan).axes, scale)  # type: ignore[assignment]

    def imus(self, view: model.DockedView, p: Params) -> None:
        """The IMU close-up at the attitude the stack is drawn at, from its readings."""
        shown = self.state.good_view or view
        r = shown.readings
        step = self.state.step_of(shown)
        attitude = min(p.attitude if step is None else step.attitude, len(r.csm_gimbals))
        j = attitude - 1
        self.closeup.show(
            {
                Imu.CSM: gimbal_pose(r.csm_attitudes[j], r.csm_gimbals[j]),
                Imu.LM: gimbal_pose(r.lm_attitudes[j], r.lm_gimbals[j]),
            },
            attitude,
        )

    def _readout(self, view: model.DockedView, predicted: str) -> None:
        set_text(
            self.layout.readout,
            readout.docked_markdown(
                view,
                torqued=self.state.torqued(view),
                notes=self.controls.notes(),
                predicted=predicted,
            ),
        )

    def star_tab(self, star: model.StarView, p: Params) -> None:
        torqued = self.state.stars_torqued(star)
        last = self._stars_drawn
        if last is not None and last[0] is star and last[1:] == (torqued, p.exaggeration):
            return  # nothing of the two-star tab changed
        self._stars_drawn = (star, torqued, p.exaggeration)
        platform = None
        if torqued:
            assert star.solution is not None
            platform = solver.torque_platform(star.refsmmat_present, star.solution.torquing)
        self.stars.show(star, p.exaggeration, platform)
        self.layout.star_panel.readout.content = readout.star_markdown(star, torqued=torqued)

    def star_moved(self) -> None:
        """The present platform was animated: draw the two-star tab again next time."""
        self._stars_drawn = None

    def predicted(self, view: model.DockedView) -> None:
        """The predicted error, the transfer's line and the accuracy map (once at rest)."""
        t0 = time.perf_counter()
        pred = model.predicted_error(view)
        p, state = view.params, self.state
        state.predicted_text = (
            readout.transfer_line(view)
            + "\n\n"
            + readout.predicted_markdown(
                pred, view.mode, exact=p.noise is Noise.NONE, flown=view.flown is not None
            )
        )
        state.predicted_for = view.readings
        self._readout(view, state.predicted_text)
        e = view.eigen
        assert e is not None and pred is not None
        theta = float(e.theta) / DEG
        marks = [(float(e.phi1) / DEG, theta)]
        if e.phi2 is not None:
            marks.append((float(e.phi2) / DEG, theta))
        key = (view.mode, hash(tuple(np.round(marks, 1).ravel())))
        if self._map_key != key:
            self._map_key = key
            self._map_marks = (view.mode, marks)
            self.layout.map_html.content = accuracy_map.html(view.mode, marks, self._scaled)
        at = accuracy_map.lookup(view.mode, marks[0][0], theta)
        self.layout.map_text.content = readout.map_caption(
            view.mode,
            at,
            float(pred.eigen.total) / solver.ARCSEC,
            readout.noise_label(pred.noise, pred.sigma_arcsec),
            e.phi2 is not None,
        )
        self.predict_seconds = time.perf_counter() - t0

    def plan_started(self) -> None:
        self.layout.plan_panel.folder.visible = True
        self.layout.plan_panel.text.content = "planning ..."

    def plan_refused(self, message: str) -> None:
        self.layout.plan_panel.text.content = readout.plan_refused_markdown(message)
        self.layout.plan_panel.plot.visible = self.layout.plan_panel.title.visible = False
        self.layout.handles["button:dispersion"].visible = False
        self.layout.plan_panel.study_text.content = ""

    def study_progress(self, done: int, total: int) -> None:
        self.layout.plan_panel.study_text.content = plan_study.progress_markdown(done, total)

    def study_stopped(self) -> None:
        self.layout.plan_panel.study_text.content = plan_study.STOPPED

    def study(self, result: solver.Dispersion) -> None:
        self.layout.plan_panel.study_text.content = plan_study.markdown(result)

    def plan(self, pv: planning.PlanView) -> None:
        self.layout.plan_panel.text.content = readout.plan_markdown(pv)
        plot = planning.mga_plot(pv)
        self.layout.plan_panel.plot.data = plot.data
        self.layout.plan_panel.plot.series = plot.series  # type: ignore[assignment]
        self.layout.plan_panel.plot.axes = presenter.scaled_axes(plot.axes, self._scaled)  # type: ignore[assignment]
        self.layout.plan_panel.plot.scales = plot.scales  # type: ignore[assignment]
        self.layout.plan_panel.plot.visible = self.layout.plan_panel.title.visible = True
        self.layout.handles["button:dispersion"].visible = True
        self.layout.plan_panel.study_text.content = ""  # a study was of the plan before

    def plan_staleness(self, p: Params) -> None:
        """Say so above the last plan once the attitudes (or the method) differ from it."""
        pv = self.state.plan
        if pv is None:
            return
        same = planning.plan_mode(p) == planning.plan_mode(pv.params) and all(
            getattr(p, key) == value for key, value in {**pv.changes, **pv.start}.items()
        )
        text = readout.plan_markdown(pv, stale=not same)
        if self.layout.plan_panel.text.content != text:
            self.layout.plan_panel.text.content = text

    def export(self, view: model.DockedView) -> str:
        """Show the readings as `imu-solve docked` JSON; returns the JSON text."""
        text = json.dumps(readout.export_document(view), indent=1)
        self.layout.readings_panel.export_text.content = (
            "Downloaded as `readings.json` (gimbal angles to the 0.01 deg the DSKY shows); "
            "run `imu-solve docked readings.json`:\n\n```json\n" + text + "\n```"
        )
        return text
