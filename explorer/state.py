"""One tab's state besides its controls' values: what is computed, torqued and walked.

:class:`TabState` is touched only by the tab's worker thread (the GUI callbacks
only send requests), so it needs no lock.  No viser here: the tests drive it
with plain :class:`~explorer.params.Params`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from . import model, readout
from . import plan as planning
from .controls import PHYSICS_KEYS
from .params import STAR_KEYS, Method, Params
from .walkthrough import Step, tour


def walk_refusal(view: model.DockedView) -> str | None:
    """Why the chosen method cannot be walked through for this scenario (None: it can)."""
    p = view.params
    if p.method is Method.CONVENTIONAL:
        return view.conventional_error or (None if view.conventional else "no solution")
    if p.method is Method.LSQ:
        return view.lsq_error or (None if view.lsq else "no solution")
    return view.eigen_error or (None if view.eigen else "no solution")


def changed(old: Params | None, new: Params, keys: tuple[str, ...]) -> bool:
    return old is None or any(getattr(old, k) != getattr(new, k) for k in keys)


@dataclass
class TabState:
    """The tab's computed scenario, its torque and walk-through state, its last plan."""

    view: model.DockedView | None = None
    good_view: model.DockedView | None = None
    """The last view the eigen method solved (drawn while a scenario is refused)."""
    star: model.StarView | None = None
    star_params: Params | None = None
    torqued_for: object | None = None
    """The readings (scenario) whose LM platform has been torqued, if any."""
    star_torqued_for: model.StarView | None = None
    tab: str = readout.TAB_DOCKED
    step: int | None = None
    """The walk-through's step (0-based), or None when it is not running."""
    plan: planning.PlanView | None = None
    """The last maneuver plan made (the "Plan maneuvers" button)."""
    computations: int = 0
    """How many times the scenario has been recomputed (for the coalescing tests)."""
    predicted_for: object | None = None
    """The readings the predicted error (and the map) were last computed for."""
    predicted_text: str = ""

    def docked(self, p: Params, flown: model.FlownCase | None) -> model.DockedView:
        """The view of ``p`` (``flown``: the crew's readings), recomputed only if the
        scenario changed; another method's walk-through starts at its first step."""
        old = self.view
        if old is None or old.flown is not flown or changed(old.params, p, PHYSICS_KEYS):
            view = model.docked_view(p) if flown is None else model.flown_view(flown, p)
            self.computations += 1
        else:
            view = replace(old, params=p)
        if self.step is not None and old is not None and tour(old.params) != tour(p):
            self.step = 0  # another method: its own walk-through, from its start
        self.view = view
        if view.eigen is not None:
            self.good_view = view
        return view

    def stars(self, p: Params, catalog: list[model.Star]) -> model.StarView:
        if self.star is None or changed(self.star_params, p, STAR_KEYS):
            self.star = model.star_view(p, catalog)
            self.star_params = p
        return self.star

    def walk(self, delta: int | None, p: Params) -> None:
        """Move the walk-through ``delta`` steps (clamped to the tour), or end it (None)."""
        if delta is None:
            self.step = None
            return
        i = -1 if self.step is None else self.step
        self.step = min(max(i + delta, 0), len(tour(p)) - 1)

    def step_of(self, view: model.DockedView) -> Step | None:
        """The walk-through step shown for ``view`` (None: not walking, or the method
        refused the scenario)."""
        if self.step is None or walk_refusal(view) is not None:
            return None
        return tour(view.params)[self.step]

    def torqued(self, view: model.DockedView) -> bool:
        return self.torqued_for is view.readings

    def stars_torqued(self, star: model.StarView) -> bool:
        return self.star_torqued_for is star and star.solution is not None

    def unpredicted(self, view: model.DockedView) -> bool:
        """The predicted error shown is not this scenario's yet."""
        return self.predicted_for is not view.readings
