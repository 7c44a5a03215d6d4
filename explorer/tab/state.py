"""One tab's state besides its controls' values: what is computed, torqued and walked.

:class:`TabState` is touched only by the tab's worker thread (the GUI callbacks
only send requests), so it needs no lock.  No viser here: the tests drive it
with plain :class:`~explorer.scenario.params.Params`.  Each scenario is computed once
(:meth:`TabState.docked`, :meth:`TabState.stars`), by :mod:`explorer.scenario`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import Enum

from ..scenario.docked import docked_view
from ..scenario.flown import FlownCase
from ..scenario.measured import flown_view
from ..scenario.params import PHYSICS_FIELDS, STAR_KEYS, Params, changed
from ..scenario.plan import PlanView
from ..scenario.prediction import Prediction
from ..scenario.stars import Star, StarView, star_view
from ..scenario.tour import Step, tour, walk_refusal
from ..scenario.view import DockedView


class Screen(Enum):
    """Which of its two scenes a tab shows.  The value is the panel's label."""

    DOCKED = "Docked (1969)"
    STARS = "Two stars (1972)"


@dataclass
class TabState:
    """The tab's computed scenario, its torque and walk-through state, its last plan."""

    view: DockedView | None = None
    good_view: DockedView | None = None
    """The last view the eigen method solved (drawn while a scenario is refused)."""
    star: StarView | None = None
    star_params: Params | None = None
    torqued_for: object | None = None
    """The readings (scenario) whose LM platform has been torqued, if any."""
    star_torqued_for: StarView | None = None
    screen: Screen = Screen.DOCKED
    step: int | None = None
    """The walk-through's step (0-based), or None when it is not running."""
    plan: PlanView | None = None
    """The last maneuver plan made (the "Plan maneuvers" button)."""
    computations: int = 0
    """How many times the scenario has been recomputed (for the coalescing tests)."""
    prediction: Prediction | None = None
    """What is shown at rest, for :attr:`predicted_for`."""
    predicted_for: object | None = None
    """The readings the prediction (and the map) were last computed for."""

    def docked(self, p: Params, flown: FlownCase | None) -> DockedView:
        """The view of ``p`` (``flown``: the crew's readings), recomputed only if the
        scenario changed; another method's walk-through starts at its first step."""
        old = self.view
        if old is None or old.flown is not flown or changed(old.params, p, PHYSICS_FIELDS):
            view = docked_view(p) if flown is None else flown_view(flown, p)
            self.computations += 1
        else:
            view = replace(old, params=p)
        if self.step is not None and old is not None and tour(old.params) != tour(p):
            self.step = 0  # another method: its own walk-through, from its start
        self.view = view
        if view.eigen is not None:
            self.good_view = view
        return view

    def stars(self, p: Params, catalog: list[Star]) -> StarView:
        if self.star is None or changed(self.star_params, p, STAR_KEYS):
            self.star = star_view(p, catalog)
            self.star_params = p
        return self.star

    def walk(self, delta: int | None, p: Params) -> None:
        """Move the walk-through ``delta`` steps (clamped to the tour), or end it (None)."""
        if delta is None:
            self.step = None
            return
        i = -1 if self.step is None else self.step
        self.step = min(max(i + delta, 0), len(tour(p)) - 1)

    def step_of(self, view: DockedView) -> Step | None:
        """The walk-through step shown for ``view`` (None: not walking, or the method
        refused the scenario)."""
        if self.step is None or walk_refusal(view) is not None:
            return None
        return tour(view.params)[self.step]

    def torqued(self, view: DockedView) -> bool:
        return self.torqued_for is view.readings

    def stars_torqued(self, star: StarView) -> bool:
        return self.star_torqued_for is star and star.solution is not None

    def unpredicted(self, view: DockedView) -> bool:
        """The prediction shown is not this scenario's yet."""
        return self.predicted_for is not view.readings
