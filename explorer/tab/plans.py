"""Drawing one tab's "Maneuver plan" folder: the plan, its |MGA| plot and its dispersion.

The plan and the study are :mod:`explorer.scenario`'s, their texts and plot
:mod:`explorer.text`'s; this writes them into the folder's widgets.
"""

from __future__ import annotations

import solver

from ..scenario.params import Params
from ..scenario.plan import PlanView
from ..text import plan as planning
from ..text import study
from ..text.presenter import scaled_axes
from .panel import Panel
from .state import TabState


class PlanDrawing:
    """Writes the plan folder of ``panel`` for the plan in ``state``."""

    def __init__(self, panel: Panel, state: TabState) -> None:
        self.folder = panel.plan
        self.buttons = panel.buttons
        self.state = state
        self.scale = 1.0
        """The presenter view's scale of the plot (1: the normal view)."""

    def rescale(self, scale: float) -> None:
        """The plot drawn again at the presenter view's ``scale`` (or back)."""
        self.scale = scale
        plot = self.folder.plot
        plot.height = round(planning.PLOT_HEIGHT_PX * scale)
        plot.padding = tuple(round(v * scale) for v in planning.PLOT_PADDING)  # type: ignore[assignment]
        if self.state.plan is not None:
            plot.axes = scaled_axes(planning.mga_plot(self.state.plan).axes, scale)  # type: ignore[assignment]

    def started(self) -> None:
        self.folder.folder.visible = True
        self.folder.text.content = "planning ..."

    def refused(self, message: str) -> None:
        self.folder.text.content = planning.plan_refused_markdown(message)
        self.folder.plot.visible = self.folder.title.visible = False
        self.buttons.dispersion.visible = False
        self.folder.study_text.content = ""

    def plan(self, pv: PlanView) -> None:
        self.folder.text.content = planning.plan_markdown(pv)
        plot = planning.mga_plot(pv)
        widget = self.folder.plot
        widget.data = plot.data
        widget.series = plot.series  # type: ignore[assignment]
        widget.axes = scaled_axes(plot.axes, self.scale)  # type: ignore[assignment]
        widget.scales = plot.scales  # type: ignore[assignment]
        widget.visible = self.folder.title.visible = True
        self.buttons.dispersion.visible = True
        self.folder.study_text.content = ""  # a study was of the plan before

    def staleness(self, p: Params) -> None:
        """Say so above the last plan once the attitudes (or the method) differ from it."""
        pv = self.state.plan
        if pv is None:
            return
        text = planning.plan_markdown(pv, stale=not pv.fits(p))
        if self.folder.text.content != text:
            self.folder.text.content = text

    def study_progress(self, done: int, total: int) -> None:
        self.folder.study_text.content = study.progress_markdown(done, total)

    def study_stopped(self) -> None:
        self.folder.study_text.content = study.STOPPED

    def study(self, result: solver.Dispersion) -> None:
        self.folder.study_text.content = study.markdown(result)
