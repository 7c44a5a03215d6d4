"""The docked panel's "Maneuver plan" folder: the plan, its |MGA| plot and its dispersion.

Hidden until the first "Plan maneuvers"; :class:`~explorer.tab.drawing.Drawing` fills it.
"""

from __future__ import annotations

from ..scenario import study
from ..scenario.plan import MAX_MGA_DEG
from ..text import plan as planning
from .widgets import Builder
from .worker import Action, Request


class PlanPanel:
    """The plan folder's widgets: the plan's text, the plot's title and the plot, the study."""

    def __init__(self, build: Builder) -> None:
        gui = build.gui
        self.folder = build.folder("Maneuver plan", visible=False)
        with self.folder:
            self.text = gui.add_markdown("")
            self.title = gui.add_markdown(
                "**|MGA| along the path**, attitude by attitude: "
                f"<span style='color:{planning.CSM_INK}'>**CSM** solid blue</span>, "
                f"<span style='color:{planning.LM_INK}'>**LM** dashed orange</span>, "
                f"<span style='color:{planning.LIMIT_INK}'>**the limit** red</span> "
                f"({MAX_MGA_DEG:.0f} deg)",
                visible=False,
            )
            empty = planning.empty_plot()  # the plan's shape: four series
            self.plot = gui.add_uplot(
                empty.data,
                empty.series,  # type: ignore[arg-type]  # uPlot's TypedDicts, as dicts
                axes=empty.axes,  # type: ignore[arg-type]
                scales=empty.scales,  # type: ignore[arg-type]
                legend=empty.legend,  # type: ignore[arg-type]
                height=planning.PLOT_HEIGHT_PX,
                padding=planning.PLOT_PADDING,
                visible=False,
            )
            build.buttons.dispersion = build.button(
                "Dispersion of this plan",
                Request(Action.DISPERSION),
                f"{study.CASES:,} simulated alignments of the plan: each method's "
                f"residual percentiles and its chance of a platform worse than "
                f"{study.THRESHOLD_ARCSEC:g} arcsec",
            )
            self.study_text = gui.add_markdown("")
