"""What one tab's worker thread does for each :class:`~explorer.worker.Request`.

:meth:`Actions.serve` computes the tab's views, runs the request's action (plan, study,
new sample, torque, walk-through step, play, export), draws in one wake-up of viser's
event loop, then lets the labels find room; :meth:`Actions.idle` draws the predicted
error once the controls rest.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable
from contextlib import AbstractContextManager
from typing import TYPE_CHECKING

import solver

from . import gimbal_rings, model, plan_study
from . import plan as planning
from .params import Method, Params
from .walkthrough import Kind
from .worker import Action, Request

if TYPE_CHECKING:
    from .session import Session


class _StudyStopped(Exception):
    """A newer request came while the plan's dispersion ran: the study gives way to it."""


class Actions:
    """The worker's side of the tab ``tab``: every request served on its thread."""

    def __init__(
        self, tab: Session, atomic: Callable[[], AbstractContextManager[None]] | None
    ) -> None:
        self.tab = tab
        client = tab.client
        self.atomic = atomic or (client.atomic if client is not None else contextlib.nullcontext)
        """viser's ``atomic()`` of whoever receives this tab's messages (the client's, or the
        server's in tests): one wake-up of viser's event loop per draw instead of one per
        message.  Only the drawing goes inside it, never the solver."""
        self.drawn = 0
        """How many updates have reached the scene and the readout (the latency benchmark's
        end point; the predicted error and the accuracy map follow)."""
        self._drawn = threading.Condition()
        self._closeup_key: tuple[object, ...] | None = None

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

    def serve(self, request: Request) -> bool:
        """Serve one request; True when the predicted error is still to come (at rest)."""
        action, state = request.action, self.tab.state
        p = self.tab.params()
        if action is Action.PLAN:
            self.plan(p)
            p = self.tab.params()
        if action is Action.DISPERSION:
            self.study(p)
        if action is Action.RESEED and request.stars:  # the sightings' own sample
            self.tab.controls.bump("star_seed")
            p = p.with_(star_seed=p.star_seed + 1)
        elif action is Action.RESEED:
            self.tab.controls.bump("seed")
            p = p.with_(seed=p.seed + 1)
        if action is Action.STEP:
            state.walk(request.step, p)
        # The flown preset shows the crew's readings as measured; any other, a simulation.
        view = state.docked(p, self.tab.presets.flown())
        star = state.stars(p, self.tab.catalog)
        if action is Action.TORQUE and request.stars:
            self.tab.draw.star_moved()
            if self.tab.motion.torque_stars(star):
                state.star_torqued_for = star
        elif action is Action.TORQUE:
            self.torque(view, p, view.conventional_selected)
        step = state.step_of(view)
        if action is Action.STEP and step is not None:
            if step.kind is Kind.MANEUVER:
                self.tab.motion.maneuver_leg(view, step)
            elif step.kind is Kind.TORQUE:
                self.torque(view, p, conventional=p.method is Method.CONVENTIONAL)
        with self.atomic():  # one wake-up of viser's event loop for the whole draw
            self.tab.layout.enable(p)
            self.tab.draw.plan_staleness(p)
            self.tab.draw.docked(view, p)
            self.show_closeup(view, p)
            self.tab.draw.star_tab(star, p)
        with self._drawn:
            self.drawn += 1  # the scene and the readout's angles are up to date
            self._drawn.notify_all()
        # Let the threads just woken (viser's event loop, which sends the scene, and any
        # waiter) take the GIL before the labels' pure-Python placement holds it for
        # milliseconds: else they wait for its 5 ms switch interval or a numpy call.
        time.sleep(0)
        with self.atomic():  # then the labels find room on screen, in one wake-up too
            self.tab.stack.labels.place(self.tab.camera.label_view())
            if self.tab.sky.root.visible:  # the names the page's camera puts under labels
                self.tab.sky.thin_names(self.tab.camera.page_view())
        if action is Action.PLAY and view.eigen is not None:
            self.tab.motion.play(view)
            self.tab.draw.docked(view, p)  # back to the shown attitude, torque state and all
        if action is Action.EXPORT:
            self.export(view)
        # The predicted error and the accuracy map follow, once the controls rest.
        return state.unpredicted(view) and view.eigen is not None

    def show_closeup(self, view: model.DockedView, p: Params) -> None:
        """Show the close-up (or the stack); lay it out and frame it afresh when it is turned
        on, or the attitude or the preset changes (not while a slider moves within them)."""
        self.tab.camera.show_scenes(p.closeup)
        if not p.closeup:
            self._closeup_key = None
            return
        shown = self.tab.state.good_view or view
        key = (p.attitude, self.tab.preset.value, self.tab.state.step)
        if key != self._closeup_key:
            self._closeup_key = key
            r = shown.readings
            j = min(p.attitude, len(r.csm_gimbals)) - 1
            csm = gimbal_rings.gimbal_pose(r.csm_attitudes[j], r.csm_gimbals[j])
            self.tab.closeup.place(gimbal_rings.layout(csm))
            self.tab.camera.reset()
        self.tab.draw.imus(view, p)

    def idle(self) -> None:
        view = self.tab.state.view
        if view is not None and view.eigen is not None and self.tab.state.unpredicted(view):
            self.tab.draw.predicted(view)

    def torque(self, view: model.DockedView, p: Params, conventional: bool) -> None:
        """Torque the LM platform; the torque state holds until the scenario changes (and
        only for the method the readout shows)."""
        if self.tab.motion.torque(view, p, conventional) and (
            view.conventional_selected == conventional
        ):
            self.tab.state.torqued_for = view.readings

    def plan(self, p: Params) -> None:
        """Plan from attitude 1 and set the attitudes through the controls (so validation,
        the preset's "(custom)" and the next update behave as for a student's own values)."""
        self.tab.draw.plan_started()
        try:
            pv = planning.plan_for(p)
        except ValueError as exc:
            self.tab.state.plan = None
            self.tab.draw.plan_refused(str(exc))
            return
        self.tab.state.plan = pv
        for key, value in pv.changes.items():
            self.tab.handles[key].value = value
        if p.method is Method.MODE2 and p.x_axis_attitude != 1:
            self.tab.handles["x_axis_attitude"].value = "1"  # the planner's mode 2 reads X at 1
        self.tab.draw.plan(pv)

    def study(self, p: Params) -> None:
        """The dispersion of the last plan, on this tab's worker; a newer request (a control
        moved, the tab closed) stops it between blocks."""
        pv = self.tab.state.plan
        if pv is None:
            return

        def progress(done: int, total: int) -> None:
            if self.tab.worker.busy():
                raise _StudyStopped
            self.tab.draw.study_progress(done, total)

        self.tab.draw.study_progress(0, plan_study.CASES)
        try:
            result = solver.dispersion(
                plan_study.problem_for(pv, p),
                cases=plan_study.CASES,
                seed=plan_study.SEED,
                progress=progress,
            )
        except _StudyStopped:
            self.tab.draw.study_stopped()
            return
        self.tab.draw.study(result)

    def export(self, view: model.DockedView) -> None:
        text = self.tab.draw.export(view)
        if self.tab.client is not None:
            self.tab.client.send_file_download(
                "readings.json", (text + "\n").encode(), save_immediately=True
            )
