"""The "Plan maneuvers" texts: the plan's table, and its |MGA| along the path as viser's uPlot
widget takes it (plain dicts and arrays).  Pure functions of the plan, no solver calls."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

import solver
from solver import ARCSEC, DEG

from ..scenario.plan import MAX_MGA_DEG, PlanView
from .words import escape, gimbals_text

FloatArray = npt.NDArray[np.float64]


def plan_markdown(view: PlanView, *, stale: bool = False) -> str:
    """The plan: per maneuver its rotation and the largest |MGA| of both IMUs along it;
    ``stale``: the scenario's attitudes or method have changed since."""
    plan, p = view.plan, view.params
    limit = plan.max_mga_limit / DEG
    k = plan.csm_gimbals.shape[0]
    if plan.mode is solver.PlanMode.LSQ:
        method = f"least squares over {k} attitudes"
    elif plan.mode is solver.PlanMode.MODE_2:
        method = "mode 2 (the docked X axis at attitude 1)"
    else:
        method = "mode 1" + (
            " (the conventional transfer needs no maneuver)"
            if p.method.name == "CONVENTIONAL"
            else ""
        )
    start = gimbals_text(plan.csm_gimbals[0])
    lines = [
        *(
            [
                "*The attitudes or the method have changed since this plan; press Plan "
                "maneuvers again for a new one.*",
                "",
            ]
            if stale
            else []
        ),
        f"**Maneuver plan** for {method}, from attitude 1 ({start}): attitudes 2 to {k} are "
        "set to it. The LM's gimbals follow from the nominal docking (docking index "
        f"{p.docking_index:+.1f} deg) and the LM platform as set.",
        "",
        f"Largest |MGA| along each maneuver, deg (limit {limit:.0f}, both IMUs):",
        "",
        "| maneuver | phi, deg | CSM | LM | limit |",
        "|:--|--:|--:|--:|--:|",
    ]
    for j, ((c, m), phi) in enumerate(zip(view.leg_max_deg(), plan.phi, strict=True)):
        lines.append(
            f"| {j + 1} to {j + 2} | {float(phi) / DEG:.1f} | {c:.2f} | {m:.2f} | {limit:.0f} |"
        )
    theta = "spread theta" if plan.mode is solver.PlanMode.LSQ else "theta"
    lines += [
        "",
        f"Predicted 1-sigma error of the plan: **{plan.predicted_error / ARCSEC:.1f} arcsec** "
        f"(CDU-quantized readings), {theta} = {plan.theta / DEG:.1f} deg; the largest |MGA| "
        f"anywhere along the path {plan.max_mga / DEG:.2f} deg.",
    ]
    if p.mis_x or p.mis_y or p.mis_z:
        lines += [
            "",
            "The planner cannot know the navigation-base misalignment (it is what the "
            "alignment finds): the LM's MGA flown differs from the plan's by up to it.",
        ]
    return "\n".join(lines)


def plan_refused_markdown(message: str) -> str:
    return f"**No maneuver plan:** {escape(message)}"


# The plot: |MGA| of both IMUs along the path, with the limit ---------------------------------

CSM_INK = "rgb(30, 90, 200)"  # blue
LM_INK = "rgb(225, 120, 0)"  # orange
LIMIT_INK = "rgb(220, 30, 30)"  # red
Y_MAX_DEG = 90.0
PLOT_HEIGHT_PX = 280
PLOT_PADDING = (16, 20, 0, 0)
"""Top, right, bottom, left, CSS px: room for the top tick's text."""
FONT = "14px sans-serif"
LABEL_FONT = "bold 14px sans-serif"
POINTS_PER_LEG = 181
"""Points drawn per maneuver (the plot's width is a few hundred px)."""


@dataclass(frozen=True)
class MgaPlot:
    """|MGA| along the path as viser's uPlot widget takes it (plain dicts, no viser here):
    x is the path in attitudes (1 at attitude 1, 2 at attitude 2, ...)."""

    data: tuple[FloatArray, ...]
    series: tuple[dict[str, object], ...]
    axes: tuple[dict[str, object], ...]
    scales: dict[str, dict[str, object]]
    legend: dict[str, object]


def mga_plot(view: PlanView) -> MgaPlot:
    """|MGA| (deg, 0-90) of the CSM (blue) and the LM (orange, dashed) along the planned
    maneuvers, and the limit (red), with axis labels and ticks in a real font."""
    return mga_plot_of(view.mga_csm_deg, view.mga_lm_deg, view.plan.max_mga_limit / DEG)


def mga_plot_of(csm_deg: FloatArray, lm_deg: FloatArray, limit: float) -> MgaPlot:
    """The plot of MGA ``(legs, n)`` of each IMU along each maneuver, deg, and the limit."""
    legs, n = csm_deg.shape
    pick = np.unique(np.linspace(0, n - 1, POINTS_PER_LEG).round().astype(int))
    f = np.linspace(0.0, 1.0, n)[pick]
    x = np.concatenate([j + 1 + f for j in range(legs)])
    csm = np.abs(csm_deg[:, pick]).ravel()
    lm = np.abs(lm_deg[:, pick]).ravel()
    axis = {"font": FONT, "labelFont": LABEL_FONT, "stroke": "#222", "labelSize": 24}
    return MgaPlot(
        data=(x, csm, lm, np.full_like(x, limit)),
        series=(
            {"label": "attitude"},
            {"label": "CSM", "stroke": CSM_INK, "width": 2.5},
            {"label": "LM", "stroke": LM_INK, "width": 2.5, "dash": (6.0, 3.0)},
            {"label": f"limit {limit:.0f} deg", "stroke": LIMIT_INK, "width": 3.0},
        ),
        axes=(
            {
                **axis,
                "label": "along the path, from attitude to attitude",
                "splits": tuple(float(j) for j in range(1, legs + 2)),
                "values": tuple(str(j) for j in range(1, legs + 2)),
                "size": 36,
            },
            {
                **axis,
                "label": "|MGA|, deg",
                # The limit is a tick: the red line says its own value.
                "splits": (0.0, 30.0, limit, Y_MAX_DEG),
                "values": ("0", "30", f"{limit:.0f}", f"{Y_MAX_DEG:.0f}"),
                "size": 44,
            },
        ),
        scales={
            "x": {"time": False, "range": (1.0, float(legs + 1))},
            "y": {"range": (0.0, Y_MAX_DEG)},
        },
        # viser draws uPlot's legend at 10 px: the title above the plot names the colours.
        legend={"show": False},
    )


def empty_plot() -> MgaPlot:
    """A plot of the plan's shape (four series over two legs) with nothing planned yet."""
    return mga_plot_of(np.zeros((2, 2)), np.zeros((2, 2)), MAX_MGA_DEG)
