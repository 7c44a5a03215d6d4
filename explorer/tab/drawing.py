"""Drawing one tab: its state and the scenario's view into the scenes and the panel's texts.

:class:`Drawing` is the one place that writes the 3D scenes' poses (through
:mod:`explorer.scene`) and the readout, walk-through, prediction and map texts (from
:mod:`explorer.text`) for a computed view.  It computes nothing: every number comes from
:mod:`explorer.scenario`, once per scenario, through the view and the prediction.
"""

from __future__ import annotations

import json
import time
from typing import Any

import numpy as np

from solver import ARCSEC

from ..scenario import accuracy_map as accuracy
from ..scenario.gimbal_pose import gimbal_pose
from ..scenario.params import Noise, Params
from ..scenario.prediction import predicted_error
from ..scenario.stars import StarView
from ..scenario.tour import tour
from ..scenario.view import DockedView
from ..scenario.walk import walk_of
from ..scene.exaggeration import exaggerated
from ..scene.gimbal_scene import GimbalScene, Imu
from ..scene.sky_scene import SkyScene
from ..scene.stack import StackScene
from ..text import accuracy_map, docked, export, stars
from ..text.legends import WALK_IDLE
from ..text.walk import walk_markdown
from .controls import Controls
from .panel import Panel
from .plans import PlanDrawing
from .state import TabState


def set_text(markdown: Any, text: str) -> None:
    """Set a markdown's content only when it changed: viser parses it again at every set."""
    if markdown.content != text:
        markdown.content = text


class Drawing:
    """Draws a :class:`TabState` into one tab's scenes and panel."""

    def __init__(
        self,
        stack: StackScene,
        sky: SkyScene,
        closeup: GimbalScene,
        panel: Panel,
        controls: Controls,
        state: TabState,
    ) -> None:
        self.stack = stack
        self.sky = sky
        self.closeup = closeup
        self.panel = panel
        self.controls = controls
        self.state = state
        self.plans = PlanDrawing(panel, state)
        """The plan folder's: the plan, its plot and its study."""
        self._map_key: tuple[int, int] | None = None
        self._map_marks: tuple[int, tuple[tuple[float, float], ...]] | None = None
        self._predicted_text = ""
        self.scale = 1.0
        """The presenter view's scale for the map and the plot (1: the normal view); the
        next draw applies a new one."""
        self._scaled = 1.0
        self._stars_drawn: tuple[object, ...] | None = None
        self.predict_seconds = 0.0
        """How long the last predicted error and map took (the latency benchmark reports it)."""

    def lm_shown(self, view: DockedView, p: Params) -> tuple[np.ndarray | None, str, float | None]:
        """The LM platform as drawn (the torqued one while torque state holds), its label and
        its exaggeration (None: drawn as it is; the caption states the factor)."""
        if not self.state.torqued(view):
            return None, "LM platform", None
        t = view.torqued(view.conventional_selected)
        if t is None:
            return None, "LM platform", None
        m, k = exaggerated(t, view.readings.refsmmat_lm_desired, p.exaggeration)
        return m, "LM platform, torqued", k

    def docked(self, view: DockedView, p: Params) -> None:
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
        self._readout(view)
        set_text(
            self.panel.walk_text,
            WALK_IDLE if state.step is None else walk_markdown(walk_of(view, state.step)),
        )
        self.panel.show_walk(state.step, len(tour(view.params)))
        if self._scaled != self.scale:
            self._rescale()

    def _rescale(self) -> None:
        """The map and the plot drawn again at the presenter view's scale (or back)."""
        self._scaled = scale = self.scale
        if self._map_marks is not None:
            mode, marks = self._map_marks
            self.panel.map_html.content = accuracy_map.html(mode, accuracy.grid(mode), marks, scale)
        self.plans.rescale(scale)

    def imus(self, view: DockedView, p: Params) -> None:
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

    def _readout(self, view: DockedView) -> None:
        predicted = (
            docked.predicted_markdown(None, view.mode, exact=False)
            if self.state.unpredicted(view)
            else self._predicted_text
        )
        set_text(
            self.panel.readout,
            docked.docked_markdown(
                view,
                torqued=self.state.torqued(view),
                notes=self.controls.notes(),
                predicted=predicted,
            ),
        )

    def star_tab(self, star: StarView, p: Params) -> None:
        torqued = self.state.stars_torqued(star)
        last = self._stars_drawn
        if last is not None and last[0] is star and last[1:] == (torqued, p.exaggeration):
            return  # nothing of the two-star tab changed
        self._stars_drawn = (star, torqued, p.exaggeration)
        self.sky.show(star, p.exaggeration, star.torqued if torqued else None)
        self.panel.stars.readout.content = stars.star_markdown(star, torqued=torqued)

    def star_moved(self) -> None:
        """The present platform was animated: draw the two-star tab again next time."""
        self._stars_drawn = None

    def predicted(self, view: DockedView) -> None:
        """The predicted error, the transfer's line and the accuracy map (once at rest)."""
        t0 = time.perf_counter()
        pred = predicted_error(view)
        assert pred is not None
        p, state = view.params, self.state
        state.prediction, state.predicted_for = pred, view.readings
        self._predicted_text = (
            docked.transfer_line(view, pred)
            + "\n\n"
            + docked.predicted_markdown(
                pred, view.mode, exact=p.noise is Noise.NONE, flown=view.flown is not None
            )
        )
        self._readout(view)
        key = (view.mode, hash(tuple(np.round(pred.marks, 1).ravel())))
        if self._map_key != key:
            self._map_key = key
            self._map_marks = (view.mode, pred.marks)
            self.panel.map_html.content = accuracy_map.html(
                view.mode, accuracy.grid(view.mode), pred.marks, self._scaled
            )
        self.panel.map_text.content = accuracy_map.map_caption(
            view.mode,
            pred.map_arcsec,
            float(pred.eigen.total) / ARCSEC,
            docked.noise_label(pred.noise, pred.sigma_arcsec),
            len(pred.marks) > 1,
        )
        self.predict_seconds = time.perf_counter() - t0

    def export(self, view: DockedView) -> str:
        """Show the readings as `imu-solve docked` JSON; returns the JSON text."""
        text = json.dumps(export.export_document(view), indent=1)
        self.panel.readings.export_text.content = (
            "Downloaded as `readings.json` (gimbal angles to the 0.01 deg the DSKY shows); "
            "run `imu-solve docked readings.json`:\n\n```json\n" + text + "\n```"
        )
        return text
